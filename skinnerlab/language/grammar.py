"""The predictor notation (grammar ``predictor.lark``): predictors, conjunctions, terms and predicates.

Only what is particular to predictors is here: the transformer that builds the immutable values of
this package straight from the grammar's rules (no parse tree), and the words for lark's terminals.
The machinery (the cached LALR parser, the limits, locating and wording errors) is
:mod:`.parsing`'s; every parse error is a :class:`~skinnerlab.errors.PredictorSyntaxError` worded
for people ("expected a term after '&'"), never lark's terminal names.

The limits of :mod:`.limits` apply, checked before Lark sees the text: at most ``MAX_TEXT_LENGTH``
(10,000) characters and ``MAX_NESTING`` (64) levels of brackets, so that any input costs linear
time and memory. A predictor's identifier is a whole number up to ``MAX_INTEGER`` (2**63 - 1).
"""

from __future__ import annotations

from typing import Any, cast

from lark import Token, Transformer, v_args

from skinnerlab.errors import PredictorSyntaxError, did_you_mean
from skinnerlab.language.conjunction import Conjunction
from skinnerlab.language.limits import check_integer, shown_number
from skinnerlab.language.parsing import Grammar, TextFaultError, Unexpected
from skinnerlab.language.predicate import Predicate
from skinnerlab.language.predictor import Predictor
from skinnerlab.language.term import TemporalTag, Term

__all__ = ["PREDICTOR_GRAMMAR", "parse_conjunction", "parse_predicate", "parse_predictor", "parse_term"]

_TAGS = {tag.value: tag for tag in TemporalTag}

_Located = tuple[Predicate, int]
"""A predicate (or term) with the offset it starts at, for a fault found later (a term repeated)."""
_Tagged = tuple[TemporalTag, int]
"""A temporal tag with the offset of its name."""


@v_args(inline=True)
class _ToValues(Transformer[Token, Any]):
    """Builds values from the grammar's rules; positions travel as ``(value, offset)``."""

    def predictor(
        self, identifier: int | None, consequent: Predicate, conjunction: Conjunction, rate: float | None
    ) -> Predictor:
        return Predictor(consequent, conjunction, rate, identifier)

    def identifier(self, _hash: Token | None, number: Token) -> int:
        text = number.value
        if not text.isdigit():
            raise TextFaultError.at(number, f"a predictor's identifier is a whole number, not '{text}'")
        try:
            return check_integer(text, "a predictor's identifier")
        except ValueError as error:
            raise TextFaultError.at(number, str(error)) from None

    def consequent(self, located: _Located, tag: _Tagged | None) -> Predicate:
        predicate, _offset = located
        if tag is not None:
            raise TextFaultError(
                f"the consequent '{predicate}' takes no temporal tag: it is the reinforcer predicted for the next step",
                tag[1],
                back_to=":",
            )
        return predicate

    def conjunction(self, *located_terms: tuple[Term, int]) -> Conjunction:
        seen: set[Term] = set()
        for term, offset in located_terms:
            if term in seen:
                raise TextFaultError(f"term '{term}' appears twice in the conjunction", offset)
            seen.add(term)
        return Conjunction(term for term, _offset in located_terms)

    def term(self, located: _Located, tag: _Tagged | None) -> tuple[Term, int]:
        predicate, offset = located
        return Term(predicate, TemporalTag.NOW if tag is None else tag[0]), offset

    def tag(self, name: Token) -> _Tagged:
        """The tag and the offset of its name; a fault in it is at its ':' (``TextFaultError.back_to``)."""
        tag = _TAGS.get(name.value)
        if tag is None:
            hint = did_you_mean(name.value, _TAGS)
            hint = hint.replace("'", "':", 1) if hint else ""
            raise TextFaultError(
                f"unknown temporal tag ':{name.value}'; expected one of {TemporalTag.names()}{hint}",
                name.start_pos or 0,
                back_to=":",
            )
        return tag, name.start_pos or 0

    def predicate(self, name: Token, argument: _Located | Token) -> _Located:
        value = argument[0] if isinstance(argument, tuple) else argument.value
        return Predicate(name.value, value), name.start_pos or 0

    def rate(self, number: Token) -> float:
        value = float(number.value)
        if not 0.0 <= value <= 1.0:
            raise TextFaultError.at(number, f"reward rate {shown_number(number.value)} is outside 0..1")
        return value


def parse_predictor(text: str) -> Predictor:
    """Parse ``[id:] CONSEQUENT ← term & ... [rate]``; raises PredictorSyntaxError."""
    return cast("Predictor", PREDICTOR_GRAMMAR.parse(text, "predictor"))


def parse_conjunction(text: str) -> Conjunction:
    """Parse ``term & term & ...``; raises PredictorSyntaxError."""
    return cast("Conjunction", PREDICTOR_GRAMMAR.parse(text, "conjunction"))


def parse_term(text: str) -> Term:
    """Parse one temporal predicate, ``PRESS(switch1):past``; raises PredictorSyntaxError."""
    return cast("Term", PREDICTOR_GRAMMAR.parse(text, "term")[0])


def parse_predicate(text: str) -> Predicate:
    """Parse one predicate, ``CAN(PRESS(bar))``; raises PredictorSyntaxError."""
    return cast("Predicate", PREDICTOR_GRAMMAR.parse(text, "predicate")[0])


# --- wording lark's errors -------------------------------------------------------------------

_WORDS = {
    "NAME": "a name",
    "NUMBER": "a number",
    "_ARROW": "'←' (or '<-')",
    "_AND": "'&'",
    "_COLON": "':'",
    "_LPAR": "'('",
    "_RPAR": "')'",
    "_LSQB": "'['",
    "_RSQB": "']'",
    "HASH": "'#'",
    "$END": "the end of the text",
}
_WHAT = {
    "predictor": "a predictor such as 'RECEIVE(water) ← HEAR(pump) & GOTO(dispenser)'",
    "conjunction": "a term such as 'HEAR(pump)' or 'PRESS(switch1):past'",
    "term": "a term such as 'HEAR(pump)' or 'PRESS(switch1):past'",
    "predicate": "a predicate such as 'SEE(light)'",
}


def _innermost_open(tokens: list[Token]) -> str | None:
    """The name before the innermost '(' that is still open, for "expected ')' to close ...""."""
    stack: list[str] = []
    for before, token in zip([None, *tokens], tokens, strict=False):
        if token.type == "_LPAR":
            stack.append(before.value if before is not None else "")
        elif token.type == "_RPAR" and stack:
            stack.pop()
    return stack[-1] if stack else None


def _message(grammar: Grammar, fault: Unexpected) -> str:
    """A fault after the first token, worded by what came before it."""
    tokens, found, expected = fault.tokens, fault.found, fault.expected
    previous = tokens[-1]
    kind = previous.type
    before = tokens[-2] if len(tokens) > 1 else None
    if kind == "_AND":
        return f"expected a term after '&', found {found}"
    if kind == "_ARROW":
        return f"expected a term after '{previous.value}', found {found}"
    if kind == "_COLON" and before is not None and before.type == "NUMBER":
        return f"expected the consequent after '{before.value}:', found {found}"
    if kind == "_COLON":
        return f"expected a temporal tag after ':', one of {TemporalTag.names()}; found {found}"
    if kind == "_LPAR" and before is not None:
        return f"expected an argument (a name or a predicate) after '{before.value}(', found {found}"
    if kind == "HASH":
        return f"expected the predictor's number after '#', found {found}"
    if kind == "_LSQB":
        return f"expected a number (the reward rate) after '[', found {found}"
    if kind == "NUMBER" and "_RSQB" in expected:
        return f"expected ']' to close the reward rate, found {found}"
    if kind == "NUMBER":
        return f"expected ':' after the predictor's number {previous.value}, found {found}"
    if kind == "_RSQB":
        return f"expected the end of the predictor after the reward rate, found {found}"
    if expected == {"_LPAR"}:
        return f"expected '(' after the predicate name '{previous.value}', found {found}"
    if "_RPAR" in expected and "_AND" not in expected and "_ARROW" not in expected:
        opened = _innermost_open(tokens)
        return f"expected ')' to close '{opened}(', found {found}"
    if "_ARROW" in expected:
        return f"expected '←' (or '<-') after the consequent, found {found}"
    if "_AND" in expected and found[:1] == "'" and found[1:2].isalpha():
        return f"expected '&' between terms, found {found}"
    return grammar.listing(fault)


PREDICTOR_GRAMMAR = Grammar(
    "predictor.lark",
    starts=_WHAT,
    transformer=_ToValues,
    words=_WORDS,
    error=PredictorSyntaxError,
    hidden=frozenset({"HASH"}),
    message=_message,
)
"""The predictor notation (§2.3-§4.2 of the paper; Figures 4 and 6): ``[id:] CONSEQUENT ← term & ... [rate]``."""
