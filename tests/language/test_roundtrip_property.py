"""Hypothesis: random predicates, terms, conjunctions and predictors survive print → parse → print."""

from __future__ import annotations

import re
from pathlib import Path

from hypothesis import given, settings
from hypothesis import strategies as st

from skinnerlab.language import (
    ASCII_ARROW,
    Conjunction,
    Predicate,
    Predictor,
    TemporalTag,
    Term,
    parse_conjunction,
    parse_predicate,
    parse_predictor,
    parse_term,
)

GRAMMAR = Path(__file__).resolve().parents[2] / "grammars" / "predictor.lark"
NAME_PATTERN = re.search(r"^NAME: /(.+)/$", GRAMMAR.read_text(encoding="utf-8"), re.MULTILINE)
assert NAME_PATTERN is not None, "the grammar has no NAME terminal"
NAME = re.compile(NAME_PATTERN.group(1))

EXAMPLES = settings(max_examples=200, deadline=None)

LETTERS = "ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz"
WORD = LETTERS + "0123456789_"

# A name is a word that does not start with a digit, with optional inner hyphenated parts:
# PRESS, sw1-loc, DROP-AT, _x, e5, poke-port-2.
names = st.builds(
    lambda head, body, parts: head + body + "".join("-" + part for part in parts),
    st.sampled_from(LETTERS + "_"),
    st.text(WORD, max_size=6),
    st.lists(st.text(WORD, min_size=1, max_size=4), max_size=2),
)


def predicates(depth: int = 3) -> st.SearchStrategy[Predicate]:
    """Predicates nested up to ``depth`` levels: X(a), CAN(PRESS(bar)), A(B(C(d)))."""
    argument = names if depth == 1 else st.one_of(names, predicates(depth - 1))
    return st.builds(Predicate, names, argument)


tags = st.sampled_from(list(TemporalTag))
terms = st.builds(Term, predicates(), tags)
conjunctions = st.lists(terms, min_size=1, max_size=5, unique=True).map(Conjunction)
rates = st.none() | st.floats(min_value=0.0, max_value=1.0, allow_nan=False)
identifiers = st.none() | st.integers(min_value=0, max_value=10**12)
predictors = st.builds(Predictor, predicates(), conjunctions, rates, identifiers)
arrows = st.booleans()
# Whitespace between tokens, as common.WS allows; the empty string glues tokens together.
gaps = st.sampled_from(["", " ", "  ", "\t", "\n", " \n  ", "\r\n", "\f"])


@EXAMPLES
@given(names)
def test_generated_names_match_the_grammars_name(name: str) -> None:
    assert NAME.fullmatch(name)


@EXAMPLES
@given(predicates())
def test_predicate_roundtrip(predicate: Predicate) -> None:
    text = str(predicate)
    assert parse_predicate(text) is predicate
    assert str(parse_predicate(text)) == text


@EXAMPLES
@given(terms)
def test_term_roundtrip(term: Term) -> None:
    text = str(term)
    assert parse_term(text) is term
    assert text.endswith(f":{term.tag.value}") == (term.tag is not TemporalTag.NOW)


@EXAMPLES
@given(conjunctions)
def test_conjunction_roundtrip(conjunction: Conjunction) -> None:
    text = str(conjunction)
    again = parse_conjunction(text)
    assert again == conjunction
    assert again.terms == conjunction.terms  # written order is kept
    assert str(again) == text


@EXAMPLES
@given(predictors, arrows)
def test_predictor_roundtrip(predictor: Predictor, ascii: bool) -> None:
    text = predictor.text(ascii=ascii)
    again = parse_predictor(text)
    assert again == predictor
    assert hash(again) == hash(predictor)
    assert (again.identifier, again.reward_rate) == (predictor.identifier, predictor.reward_rate)
    assert again.text(ascii=ascii) == text
    assert str(parse_predictor(str(predictor))) == str(predictor)
    assert (ASCII_ARROW in text) == ascii


def _predicate_tokens(predicate: Predicate) -> list[str]:
    argument = predicate.argument
    inner = _predicate_tokens(argument) if isinstance(argument, Predicate) else [argument]
    return [predicate.name, "(", *inner, ")"]


def _predictor_tokens(predictor: Predictor, ascii: bool, hashmark: bool) -> list[str]:
    tokens: list[str] = []
    if predictor.identifier is not None:
        tokens += [*(["#"] if hashmark else []), str(predictor.identifier), ":"]
    tokens += [*_predicate_tokens(predictor.consequent), ASCII_ARROW if ascii else "←"]
    for index, term in enumerate(predictor.antecedent):
        tokens += [*(["&"] if index else []), *_predicate_tokens(term.predicate)]
        if term.tag is not TemporalTag.NOW:
            tokens += [":", term.tag.value]
    if predictor.reward_rate is not None:
        tokens += ["[", repr(predictor.reward_rate), "]"]
    return tokens


@EXAMPLES
@given(predictors, arrows, st.booleans(), st.data())
def test_whitespace_between_tokens_does_not_matter(
    predictor: Predictor, ascii: bool, hashmark: bool, data: st.DataObject
) -> None:
    tokens = _predictor_tokens(predictor, ascii, hashmark)
    spaced = data.draw(st.lists(gaps, min_size=len(tokens) + 1, max_size=len(tokens) + 1))
    text = spaced[0] + "".join(token + gap for token, gap in zip(tokens, spaced[1:], strict=True))
    again = parse_predictor(text)
    assert again == predictor
    assert str(again) == str(predictor)


@EXAMPLES
@given(conjunctions, st.data())
def test_whitespace_in_conjunctions_does_not_matter(conjunction: Conjunction, data: st.DataObject) -> None:
    pieces = [str(term).replace("(", " ( ").replace(")", " ) ").replace(":", " : ") for term in conjunction]
    gap = data.draw(gaps)
    text = f"{gap}&{gap}".join(pieces)
    assert parse_conjunction(text).terms == conjunction.terms
