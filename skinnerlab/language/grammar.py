"""Parsing predictors, conjunctions, terms and predicates from text (grammar ``predictor.lark``).

The grammar is LALR (fast: tens of thousands of predictors a second) and transforms straight to
the immutable values of this package, without building a parse tree. Every parse error becomes a
:class:`~skinnerlab.errors.PredictorSyntaxError` worded for people ("expected a term after '&'"),
never lark's terminal names.

Before Lark sees it, every text is checked against the limits of :mod:`.limits`: at most
``MAX_TEXT_LENGTH`` (10,000) characters and ``MAX_NESTING`` (64) levels of brackets, so that any
input costs linear time and memory. A predictor's identifier is a whole number up to
``MAX_INTEGER`` (2**63 - 1).
"""

from __future__ import annotations

from functools import cache
from typing import Any, NoReturn

from lark import Lark, Token, Transformer, v_args
from lark.exceptions import UnexpectedCharacters, UnexpectedInput, UnexpectedToken

from skinnerlab.errors import PredictorSyntaxError, did_you_mean
from skinnerlab.language.conjunction import Conjunction
from skinnerlab.language.limits import check_integer, check_text, position, shown_number
from skinnerlab.language.predicate import Predicate
from skinnerlab.language.predictor import Predictor
from skinnerlab.language.term import TemporalTag, Term
from skinnerlab.resources import grammar_path

__all__ = ["parse_conjunction", "parse_predicate", "parse_predictor", "parse_term"]

_TAGS = {tag.value: tag for tag in TemporalTag}
_START = ("predictor", "conjunction", "term", "predicate")


class _TextFaultError(Exception):
    """Raised inside the transformer; carries the token the fault is at."""

    def __init__(self, message: str, line: int, column: int, colon_before: int | None = None) -> None:
        super().__init__(message)
        self.message, self.line, self.column = message, line, column
        # A tag's fault points at its ':', which may be separated from the tag by whitespace:
        # the offset of the tag name, from which _parse finds the ':' in the text.
        self.colon_before = colon_before


@v_args(inline=True)
class _ToValues(Transformer):
    """Builds values from the grammar's rules; positions travel as ``(value, line, column)``."""

    def predictor(self, identifier, consequent, conjunction, rate) -> Predictor:
        return Predictor(consequent, conjunction, rate, identifier)

    def identifier(self, _hash, number: Token) -> int:
        text = number.value
        if not text.isdigit():
            raise _TextFaultError(
                f"a predictor's identifier is a whole number, not '{text}'", number.line, number.column
            )
        try:
            return check_integer(text, "a predictor's identifier")
        except ValueError as error:
            raise _TextFaultError(str(error), number.line, number.column) from None

    def consequent(self, located, tag) -> Predicate:
        predicate, _line, _column = located
        if tag is not None:
            raise _TextFaultError(
                f"the consequent '{predicate}' takes no temporal tag: it is the reinforcer predicted for the next step",
                tag[1],
                tag[2],
                tag[3],
            )
        return predicate

    def conjunction(self, *located_terms) -> Conjunction:
        seen: set[Term] = set()
        for term, line, column in located_terms:
            if term in seen:
                raise _TextFaultError(f"term '{term}' appears twice in the conjunction", line, column)
            seen.add(term)
        return Conjunction(term for term, _line, _column in located_terms)

    def term(self, located, tag) -> tuple[Term, int, int]:
        predicate, line, column = located
        return Term(predicate, TemporalTag.NOW if tag is None else tag[0]), line, column

    def tag(self, name: Token) -> tuple[TemporalTag, int, int, int]:
        tag = _TAGS.get(name.value)
        column = name.column - 1  # point at the ':'
        if tag is None:
            hint = did_you_mean(name.value, _TAGS)
            hint = hint.replace("'", "':", 1) if hint else ""
            raise _TextFaultError(
                f"unknown temporal tag ':{name.value}'; expected one of {TemporalTag.names()}{hint}",
                name.line,
                column,
                name.start_pos,
            )
        return tag, name.line, column, name.start_pos

    def predicate(self, name: Token, argument) -> tuple[Predicate, int, int]:
        value = argument[0] if isinstance(argument, tuple) else argument.value
        return Predicate(name.value, value), name.line, name.column

    def rate(self, number: Token) -> float:
        value = float(number.value)
        if not 0.0 <= value <= 1.0:
            raise _TextFaultError(
                f"reward rate {shown_number(number.value)} is outside 0..1", number.line, number.column
            )
        return value


@cache
def _parser() -> Lark:
    return Lark(
        grammar_path("predictor.lark").read_text(encoding="utf-8"),
        parser="lalr",
        lexer="basic",
        start=list(_START),
        transformer=_ToValues(),
        maybe_placeholders=True,
    )


def _parse(text: str, start: str) -> Any:
    if not isinstance(text, str):
        raise TypeError(f"expected the text of a {start}, not {type(text).__name__}")
    check_text(text, f"the {start}")
    try:
        return _parser().parse(text, start=start)
    except _TextFaultError as fault:
        line, column = fault.line, fault.column
        if fault.colon_before is not None:
            line, column = position(text, text.rfind(":", 0, fault.colon_before))
        raise PredictorSyntaxError(fault.message, text, line, column) from None
    except UnexpectedInput as error:
        _reword(error, text, start)


def parse_predictor(text: str) -> Predictor:
    """Parse ``[id:] CONSEQUENT ← term & ... [rate]``; raises PredictorSyntaxError."""
    return _parse(text, "predictor")


def parse_conjunction(text: str) -> Conjunction:
    """Parse ``term & term & ...``; raises PredictorSyntaxError."""
    return _parse(text, "conjunction")


def parse_term(text: str) -> Term:
    """Parse one temporal predicate, ``PRESS(switch1):past``; raises PredictorSyntaxError."""
    return _parse(text, "term")[0]


def parse_predicate(text: str) -> Predicate:
    """Parse one predicate, ``CAN(PRESS(bar))``; raises PredictorSyntaxError."""
    return _parse(text, "predicate")[0]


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


def _tokens_before(text: str, position: int) -> list[Token]:
    """The tokens that end at or before ``position`` (lexing stops at a bad character)."""
    tokens: list[Token] = []
    try:
        for token in _parser().lex(text[:position]):
            tokens.append(token)
    except UnexpectedCharacters:
        pass
    return tokens


def _innermost_open(tokens: list[Token]) -> str | None:
    """The name before the innermost '(' that is still open, for "expected ')' to close ...""."""
    stack: list[str] = []
    for before, token in zip([None, *tokens], tokens, strict=False):
        if token.type == "_LPAR":
            stack.append(before.value if before is not None else "")
        elif token.type == "_RPAR" and stack:
            stack.pop()
    return stack[-1] if stack else None


def _accepted_after(prefix: str, start: str) -> set[str]:
    """What the parser would accept after ``prefix`` (for a character the lexer rejects)."""
    try:
        interactive = _parser().parse_interactive(prefix, start=start)
        interactive.exhaust_lexer()
        return set(interactive.accepts())
    except (UnexpectedInput, _TextFaultError):
        return set()


def _found(error: UnexpectedInput) -> str:
    if isinstance(error, UnexpectedCharacters):
        return f"the character '{error.char}'"
    token = error.token
    if token.type == "$END":
        return "the end of the text"
    return f"'{token.value}'"


def _expected_words(expected: set[str]) -> str:
    order = list(_WORDS)
    ranked = sorted(expected, key=lambda name: order.index(name) if name in order else len(order))
    words = [_WORDS.get(name, name) for name in ranked if name != "HASH"]
    if not words:
        return "nothing more"
    return words[0] if len(words) == 1 else ", ".join(words[:-1]) + " or " + words[-1]


def _message(error: UnexpectedInput, text: str, start: str) -> str:
    if isinstance(error, UnexpectedToken):
        position = error.token.start_pos if error.token.type != "$END" else len(text)
        # lark leaves both sets empty when the fault is found after a reduction; ask again
        expected = set(error.accepts or error.expected) or _accepted_after(text[:position], start)
    else:
        position = error.pos_in_stream
        expected = _accepted_after(text[:position], start)
    position = len(text) if position is None else position
    tokens = _tokens_before(text, position)
    found = _found(error)
    previous = tokens[-1] if tokens else None
    kind = previous.type if previous is not None else None
    before = tokens[-2] if len(tokens) > 1 else None

    if previous is None:
        return f"expected {_WHAT[start]}, found {found}"
    if kind == "_AND":
        return f"expected a term after '&', found {found}"
    if kind == "_ARROW":
        return f"expected a term after '{previous.value}', found {found}"
    if kind == "_COLON" and before is not None and before.type == "NUMBER":
        return f"expected the consequent after '{before.value}:', found {found}"
    if kind == "_COLON":
        return f"expected a temporal tag after ':', one of {TemporalTag.names()}; found {found}"
    if kind == "_LPAR":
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
    return f"expected {_expected_words(expected)}, found {found}"


def _reword(error: UnexpectedInput, text: str, start: str) -> NoReturn:
    message = _message(error, text, start)
    line, column = error.line, error.column
    if isinstance(error, UnexpectedToken) and error.token.type == "$END":
        lines = text.splitlines() or [""]
        line, column = len(lines), len(lines[-1]) + 1
    if line is None or line < 1:
        line, column = 1, 1
    raise PredictorSyntaxError(message, text, line, column) from None
