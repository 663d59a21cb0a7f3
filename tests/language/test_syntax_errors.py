"""Malformed predictors raise PredictorSyntaxError at the right line and column, in plain words."""

from __future__ import annotations

import pickle
from collections.abc import Callable
from typing import Any, NamedTuple

import pytest

from skinnerlab.errors import PredictorSyntaxError, SkinnerlabError
from skinnerlab.language import parse_conjunction, parse_predicate, parse_predictor, parse_term


class Bad(NamedTuple):
    """A text that must not parse, where the error must point, and what it must say."""

    parse: Callable[[str], Any]
    text: str
    line: int
    column: int
    message: str


P, C, T, PR = parse_predictor, parse_conjunction, parse_term, parse_predicate

CORPUS = [
    # Empty and missing pieces.
    Bad(P, "", 1, 1, "expected a predictor such as 'RECEIVE(water) ← HEAR(pump) & GOTO(dispenser)'"),
    Bad(P, "   ", 1, 4, "expected a predictor such as"),
    Bad(P, "RECEIVE(water)", 1, 15, "expected '←' (or '<-') after the consequent, found the end of the text"),
    Bad(P, "RECEIVE(water) HEAR(pump)", 1, 16, "expected '←' (or '<-') after the consequent, found 'HEAR'"),
    Bad(P, "X(a) -> Y(b)", 1, 6, "expected '←' (or '<-') after the consequent, found the character '-'"),
    Bad(P, "X(a) < - Y(b)", 1, 6, "found the character '<'"),
    Bad(P, "RECEIVE(water) <-", 1, 18, "expected a term after '<-', found the end of the text"),
    Bad(P, "RECEIVE(water) ← ", 1, 18, "expected a term after '←', found the end of the text"),
    Bad(P, "X(a) <- 3", 1, 9, "expected a term after '<-', found '3'"),
    # Dangling and doubled '&'.
    Bad(P, "RECEIVE(water) <- HEAR(pump) &", 1, 31, "expected a term after '&', found the end of the text"),
    Bad(P, "RECEIVE(water) <- HEAR(pump) & & GOTO(dispenser)", 1, 32, "expected a term after '&', found '&'"),
    Bad(P, "X(a) <- Y(b) Z(c)", 1, 14, "expected '&' between terms, found 'Z'"),
    # Parentheses.
    Bad(P, "RECEIVE(water <- HEAR(pump)", 1, 15, "expected ')' to close 'RECEIVE(', found '<-'"),
    Bad(P, "X(a) <- CAN(PRESS(bar)", 1, 23, "expected ')' to close 'CAN(', found the end of the text"),
    Bad(P, "X(a) <- Y(b & Z(c)", 1, 13, "expected ')' to close 'Y(', found '&'"),
    Bad(P, "X(a b) <- Y(b)", 1, 5, "expected ')' to close 'X(', found 'b'"),
    Bad(P, "X() <- Y(b)", 1, 3, "expected an argument (a name or a predicate) after 'X(', found ')'"),
    Bad(P, "X <- Y(b)", 1, 3, "expected '(' after the predicate name 'X', found '<-'"),
    Bad(P, "X(Y(Z(a))) <- Y(b)))", 1, 19, "found ')'"),
    # Temporal tags.
    Bad(P, "X(a) <- Y(b):future", 1, 13, "unknown temporal tag ':future'; expected one of :fut, :now, :prev"),
    Bad(P, "X(a) <- Y(b):future", 1, 13, "did you mean ':fut'?"),
    Bad(P, "X(a) <- Y(b):PAST", 1, 13, "did you mean ':past'?"),
    Bad(P, "X(a) <- Y(b): future", 1, 13, "unknown temporal tag ':future'"),
    Bad(P, "X(a) <- Y(b):\n  future", 1, 13, "unknown temporal tag ':future'"),
    Bad(P, "X(a) <- Y(b): & Z(c)", 1, 15, "expected a temporal tag after ':', one of :fut, :now, :prev"),
    Bad(P, "X(a) <- Y(b):fut:past", 1, 17, "found ':'"),
    Bad(P, "RECEIVE(water):fut <- HEAR(pump)", 1, 15, "consequent 'RECEIVE(water)' takes no temporal tag"),
    Bad(P, "X(a): fut <- Y(b)", 1, 5, "the consequent 'X(a)' takes no temporal tag"),
    # Reward rates.
    Bad(P, "X(a) <- Y(b) [1.5]", 1, 15, "reward rate 1.5 is outside 0..1"),
    Bad(P, "X(a) <- Y(b) [-0.2]", 1, 15, "reward rate -0.2 is outside 0..1"),
    Bad(P, "X(a) <- Y(b) [1e3]", 1, 15, "reward rate 1e3 is outside 0..1"),
    Bad(P, "X(a) <- Y(b) [0.5", 1, 18, "expected ']' to close the reward rate, found the end of the text"),
    Bad(P, "X(a) <- Y(b) []", 1, 15, "expected a number (the reward rate) after '[', found ']'"),
    Bad(P, "X(a) <- Y(b) [0.5] & Z(c)", 1, 20, "expected the end of the predictor after the reward rate"),
    # Duplicate terms.
    Bad(P, "X(a) <- Y(b) & Y(b)", 1, 16, "term 'Y(b)' appears twice in the conjunction"),
    Bad(P, "X(a) <- Y(b):past & Z(c) & Y(b):past", 1, 28, "term 'Y(b):past' appears twice"),
    # Identifiers.
    Bad(P, "1.5: X(a) <- Y(b)", 1, 1, "a predictor's identifier is a whole number, not '1.5'"),
    Bad(P, "-3: X(a) <- Y(b)", 1, 1, "a predictor's identifier is a whole number, not '-3'"),
    Bad(P, "# X(a) <- Y(b)", 1, 3, "expected the predictor's number after '#', found 'X'"),
    Bad(P, "3 X(a) <- Y(b)", 1, 3, "expected ':' after the predictor's number 3, found 'X'"),
    Bad(P, "3: <- Y(b)", 1, 4, "expected the consequent after '3:', found '<-'"),
    # Unexpected characters; columns count characters, so '←' is one column.
    Bad(P, "X(a) <- Y(b) $", 1, 14, "found the character '$'"),
    Bad(P, "X(a,b) <- Y(b)", 1, 4, "expected ')' to close 'X(', found the character ','"),
    Bad(P, "X(a) ← Y(b) & é(c)", 1, 15, "expected a term after '&', found the character 'é'"),
    Bad(P, "X(-a) <- Y(b)", 1, 3, "found the character '-'"),
    # Multi-line text: the line is counted and the column is within that line.
    Bad(P, "RECEIVE(water) <-\n    HEAR(pump) &\n    & GOTO(dispenser)", 3, 5, "expected a term after '&'"),
    Bad(P, "X(a)\n<- Y(b):futur", 2, 8, "unknown temporal tag ':futur'"),
    Bad(P, "X(a) <-\n  Y(b) &\n  ", 3, 3, "expected a term after '&', found the end of the text"),
    Bad(P, "X(a) <-\n  Y(b) & Y(b)", 2, 10, "term 'Y(b)' appears twice"),
    Bad(P, "X(a)\n  Y(b)", 2, 3, "expected '←' (or '<-') after the consequent, found 'Y'"),
    # parse_conjunction.
    Bad(C, "", 1, 1, "expected a term such as 'HEAR(pump)' or 'PRESS(switch1):past'"),
    Bad(C, "SEE(light) &", 1, 13, "expected a term after '&', found the end of the text"),
    Bad(C, "SEE(light) & SEE(light)", 1, 14, "term 'SEE(light)' appears twice in the conjunction"),
    Bad(C, "SEE(light):sometime", 1, 11, "unknown temporal tag ':sometime'"),
    Bad(C, "SEE(light) PRESS(bar)", 1, 12, "expected '&' between terms, found 'PRESS'"),
    Bad(C, "SEE(light) <- PRESS(bar)", 1, 12, "expected '&', ':' or the end of the text, found '<-'"),
    Bad(C, "SEE(light) [1.0]", 1, 12, "expected '&', ':' or the end of the text, found '['"),
    # parse_term.
    Bad(T, "", 1, 1, "expected a term such as 'HEAR(pump)'"),
    Bad(T, "PRESS(switch1):", 1, 16, "expected a temporal tag after ':'"),
    Bad(T, "PRESS(switch1) & SEE(light)", 1, 16, "expected ':' or the end of the text, found '&'"),
    Bad(T, "PRESS(switch1):prev extra", 1, 21, "expected the end of the text, found 'extra'"),
    # parse_predicate.
    Bad(PR, "SEE", 1, 4, "expected '(' after the predicate name 'SEE', found the end of the text"),
    Bad(PR, "SEE(light", 1, 10, "expected ')' to close 'SEE(', found the end of the text"),
    Bad(PR, "3(x)", 1, 1, "expected a predicate such as 'SEE(light)', found '3'"),
    Bad(PR, "(light)", 1, 1, "expected a predicate such as 'SEE(light)', found '('"),
    Bad(PR, "SEE(light):past", 1, 11, "expected the end of the text, found ':'"),
]

IDS = [f"{bad.parse.__name__}:{bad.text!r}" for bad in CORPUS]

# Names from the grammar and from lark's internals that a user must never see.
INTERNAL = ["_AND", "_ARROW", "_COLON", "_LPAR", "_RPAR", "_LSQB", "_RSQB", "NAME", "NUMBER", "HASH"]
INTERNAL += ["$END", "__ANON", "Token(", "UnexpectedToken", "UnexpectedCharacters", "Tree("]


def _error(bad: Bad) -> PredictorSyntaxError:
    with pytest.raises(PredictorSyntaxError) as caught:
        bad.parse(bad.text)
    return caught.value


def test_the_corpus_is_large_enough() -> None:
    assert len(CORPUS) >= 25
    assert {bad.parse for bad in CORPUS} == {P, C, T, PR}


@pytest.mark.parametrize("bad", CORPUS, ids=IDS)
def test_position_and_message(bad: Bad) -> None:
    error = _error(bad)
    assert (error.line, error.column) == (bad.line, bad.column)
    assert bad.message in error.message
    assert error.text == bad.text


@pytest.mark.parametrize("bad", CORPUS, ids=IDS)
def test_no_internal_names_in_the_message(bad: Bad) -> None:
    error = _error(bad)
    leaked = [name for name in INTERNAL if name in error.message]
    assert not leaked, f"{error.message!r} names {leaked}"


@pytest.mark.parametrize("bad", CORPUS, ids=IDS)
def test_str_has_position_message_and_caret(bad: Bad) -> None:
    error = _error(bad)
    lines = bad.text.splitlines() or [""]
    source = lines[bad.line - 1]
    expected = f"{bad.line}:{bad.column}: {error.message}\n  {source}\n  {' ' * (bad.column - 1)}^"
    assert str(error) == expected
    assert error.context() == f"  {source}\n  {' ' * (bad.column - 1)}^"


@pytest.mark.parametrize("bad", CORPUS, ids=IDS)
def test_lark_is_not_in_the_exception_chain(bad: Bad) -> None:
    error = _error(bad)
    assert error.__cause__ is None
    assert error.__suppress_context__


def test_caret_under_the_fault() -> None:
    error = _error(Bad(P, "RECEIVE(water) <- HEAR(pump) &", 1, 31, ""))
    assert str(error) == (
        "1:31: expected a term after '&', found the end of the text\n"
        "  RECEIVE(water) <- HEAR(pump) &\n"
        "                                ^"
    )


def test_unknown_tag_without_a_close_match_has_no_hint() -> None:
    error = _error(Bad(P, "X(a) <- Y(b):xyz", 1, 13, ""))
    assert error.message == "unknown temporal tag ':xyz'; expected one of :fut, :now, :prev, :past"


def test_the_error_is_a_value_error_and_a_skinnerlab_error() -> None:
    error = _error(Bad(P, "X(a) <-", 1, 8, ""))
    assert isinstance(error, ValueError)
    assert isinstance(error, SkinnerlabError)
    assert error.exit_code == 1


def test_the_error_pickles() -> None:
    error = _error(Bad(P, "X(a) <- Y(b):future", 1, 13, ""))
    loaded = pickle.loads(pickle.dumps(error))
    assert type(loaded) is PredictorSyntaxError
    assert (loaded.message, loaded.text, loaded.line, loaded.column) == (
        error.message,
        error.text,
        error.line,
        error.column,
    )
    assert str(loaded) == str(error)


@pytest.mark.parametrize("parse", [P, C, T, PR], ids=lambda f: f.__name__)
@pytest.mark.parametrize("value", [None, b"X(a) <- Y(b)", 3])
def test_non_text_is_a_type_error(parse: Callable[[str], Any], value: object) -> None:
    with pytest.raises(TypeError, match="expected the text of a"):
        parse(value)  # type: ignore[arg-type]
