"""Parsing protocol expressions (grammar ``expression.lark``): conditions, effects, durations.

Like the predictor parser, this one is LALR and transforms straight to values; its errors are
:class:`~skinnerlab.errors.PredictorSyntaxError` worded for people, located at the fault.

The same limits of :mod:`.limits` apply, checked before Lark sees the text: at most
``MAX_TEXT_LENGTH`` (10,000) characters, ``MAX_NESTING`` (64) levels of brackets and ``not``;
whole numbers up to ``MAX_INTEGER`` (2**63 - 1); ``geometric(p)`` needs
``MIN_GEOMETRIC_P`` ≤ p ≤ 1 (see :mod:`skinnerlab.language.expression`).
"""

from __future__ import annotations

from functools import cache
from typing import Any

from lark import Lark, Token, Transformer, v_args
from lark.exceptions import UnexpectedCharacters, UnexpectedInput, UnexpectedToken

from skinnerlab.errors import PredictorSyntaxError
from skinnerlab.language.expression import (
    MIN_GEOMETRIC_P,
    AllOf,
    Alternate,
    Always,
    AnyOf,
    Assign,
    Balanced,
    Condition,
    Duration,
    Equals,
    Fixed,
    Flag,
    Generator,
    Geometric,
    Holds,
    Never,
    Not,
    OtherThan,
    RandomChoice,
    Reference,
    Uniform,
    VariableDuration,
    geometric_range_message,
)
from skinnerlab.language.limits import check_integer, check_text, shown_number
from skinnerlab.language.predicate import Predicate
from skinnerlab.resources import grammar_path

__all__ = ["parse_condition", "parse_duration", "parse_effect", "parse_generator", "parse_pattern"]


class _TextFaultError(Exception):
    def __init__(self, message: str, token: Token) -> None:
        super().__init__(message)
        self.message, self.line, self.column = message, token.line, token.column


@v_args(inline=True)
class _ToValues(Transformer):
    """Builds expression values; each callback is one grammar rule or alias."""

    def condition(self, *operands: Condition) -> Condition:
        return operands[0] if len(operands) == 1 else AnyOf(operands)

    def disjunct(self, *operands: Condition) -> Condition:
        return operands[0] if len(operands) == 1 else AllOf(operands)

    def negation(self, operand: Condition) -> Not:
        return Not(operand)

    def always(self, _token: Token) -> Always:
        return Always()

    def never(self, _token: Token) -> Never:
        return Never()

    def equals(self, left: Reference, right: Reference) -> Equals:
        return Equals(left, right)

    def differs(self, left: Reference, right: Reference) -> Equals:
        return Equals(left, right, negated=True)

    def holds(self, pattern: Predicate) -> Holds:
        return Holds(pattern)

    def flag(self, token: Token) -> Flag:
        return Flag(token.value[1:])

    def operand(self, token: Token) -> Reference:
        return Reference(token.value)

    def pattern(self, name: Token, argument: Token | Predicate) -> Predicate:
        return Predicate(name.value, argument if isinstance(argument, Predicate) else argument.value)

    def effect(self, device: Reference, state: Reference, guard) -> Assign:
        if guard is None:
            return Assign(device, state)
        condition, unless = guard
        return Assign(device, state, condition, unless)

    def if_guard(self, _keyword: Token, condition: Condition) -> tuple[Condition, bool]:
        return condition, False

    def unless_guard(self, _keyword: Token, condition: Condition) -> tuple[Condition, bool]:
        return condition, True

    def fixed(self, token: Token) -> Fixed:
        return Fixed(_steps(token, "the number of steps"))

    def uniform(self, _keyword: Token, low: Token, high: Token) -> Uniform:
        low_steps, high_steps = _steps(low, "uniform()'s low end"), _steps(high, "uniform()'s high end")
        if low_steps > high_steps:
            raise _TextFaultError(f"uniform({low}, {high}): the low end is above the high end", low)
        return Uniform(low_steps, high_steps)

    def geometric(self, _keyword: Token, p: Token) -> Geometric:
        value = float(p.value)  # a float of any length converts in linear time; 1e400 is inf
        if not MIN_GEOMETRIC_P <= value <= 1.0:
            raise _TextFaultError(geometric_range_message(shown_number(p.value)), p)
        return Geometric(value)

    def variable_duration(self, token: Token) -> VariableDuration:
        return VariableDuration(token.value[1:])

    def generator(self, duration: Duration) -> Duration:
        return duration

    def values(self, *tokens: Token) -> tuple[str, ...]:
        seen: set[str] = set()
        for token in tokens:
            if token.value in seen:
                raise _TextFaultError(f"value '{token.value}' is listed twice", token)
            seen.add(token.value)
        return tuple(token.value for token in tokens)

    def alternate(self, _keyword: Token, values: tuple[str, ...]) -> Alternate:
        return Alternate(values)

    def random_choice(self, _keyword: Token, values: tuple[str, ...]) -> RandomChoice:
        return RandomChoice(values)

    def balanced(self, _keyword: Token, values: tuple[str, ...]) -> Balanced:
        return Balanced(values)

    def other_than(self, _keyword: Token, variable: Token) -> OtherThan:
        return OtherThan(variable.value[1:])


def _steps(token: Token, what: str) -> int:
    """A whole number of steps from an INT token, bounded by MAX_INTEGER (a located fault otherwise)."""
    try:
        return check_integer(token.value, what)
    except ValueError as error:
        raise _TextFaultError(str(error), token) from None


_START = ("condition", "effect", "duration", "generator", "pattern")
#: Words that nest what follows them, counted by the limit on nesting: ``not not $x`` is two deep.
_NESTING_KEYWORDS = frozenset({"not"})


@cache
def _parser() -> Lark:
    return Lark(
        grammar_path("expression.lark").read_text(encoding="utf-8"),
        parser="lalr",
        lexer="contextual",
        start=list(_START),
        transformer=_ToValues(),
        maybe_placeholders=True,
    )


_WORDS = {
    "NAME": "a name",
    "VARIABLE": "a $variable",
    "INT": "a whole number",
    "NUMBER": "a number",
    "STAR": "'*'",
    "ALWAYS": "'always'",
    "NEVER": "'never'",
    "_NOT": "'not'",
    "IF": "'if'",
    "UNLESS": "'unless'",
    "UNIFORM": "'uniform(...)'",
    "GEOMETRIC": "'geometric(...)'",
    "ALTERNATE": "'alternate(...)'",
    "RANDOM": "'random(...)'",
    "BALANCED": "'balanced(...)'",
    "OTHER": "'other(...)'",
    "_ASSIGN": "':='",
    "_EQ": "'='",
    "_NE": "'!='",
    "_AND": "'&'",
    "_OR": "'|'",
    "_LPAR": "'('",
    "_RPAR": "')'",
    "_COMMA": "','",
    "$END": "the end of the text",
}
_WHAT = {
    "condition": "a condition such as 'AT(sw1-loc) & switch1 = extended' or 'always'",
    "effect": "an effect such as 'light := on'",
    "duration": "a duration such as '6', 'uniform(9, 15)' or 'geometric(0.2)'",
    "generator": "a value rule such as 'alternate(switch1, switch2)' or 'uniform(2, 5)'",
    "pattern": "a predicate such as 'PRESS(switch1)' or 'GOTO(*)'",
}
_AFTER = {
    "_AND": "after '&'",
    "_OR": "after '|'",
    "_NOT": "after 'not'",
    "_ASSIGN": "after ':='",
    "_EQ": "after '='",
    "_NE": "after '!='",
    "IF": "after 'if'",
    "UNLESS": "after 'unless'",
    "_COMMA": "after ','",
}


def _expected(words: set[str]) -> str:
    order = list(_WORDS)
    ranked = sorted(words, key=lambda name: order.index(name) if name in order else len(order))
    phrases = [_WORDS.get(name, name) for name in ranked]
    if not phrases:
        return "nothing more here"
    return phrases[0] if len(phrases) == 1 else ", ".join(phrases[:-1]) + " or " + phrases[-1]


def _accepted_after(prefix: str, start: str) -> set[str]:
    """What the parser would accept after ``prefix`` (lark's own sets are empty after a reduction)."""
    try:
        interactive = _parser().parse_interactive(prefix, start=start)
        interactive.exhaust_lexer()
        return set(interactive.accepts())
    except (UnexpectedInput, _TextFaultError):
        return set()


def _last_token_type(prefix: str) -> str | None:
    """The type of the last token in ``prefix`` (None if there is none or it does not lex)."""
    last = None
    try:
        for token in _parser().lex(prefix):
            last = token.type
    except UnexpectedCharacters:
        pass
    return last


def _reword(error: UnexpectedInput, text: str, start: str) -> PredictorSyntaxError:
    if isinstance(error, UnexpectedToken):
        expected = set(error.accepts or error.expected)
        found = "the end of the text" if error.token.type == "$END" else f"'{error.token.value}'"
        position = len(text) if error.token.type == "$END" else error.token.start_pos
        expected = expected or _accepted_after(text[:position], start)
    else:
        found = f"the character '{error.char}'"
        position = error.pos_in_stream
        expected = _accepted_after(text[:position], start)
    previous = _last_token_type(text[:position])
    if previous is None:
        message = f"expected {_WHAT[start]}, found {found}"
    elif "ALWAYS" in expected and previous in _AFTER:
        message = f"expected a condition {_AFTER[previous]}, found {found}"
    elif previous in _AFTER:
        message = f"expected {_expected(expected)} {_AFTER[previous]}, found {found}"
    else:
        message = f"expected {_expected(expected)}, found {found}"
    lines = text[:position].split("\n")
    line, column = len(lines), len(lines[-1]) + 1
    if found.startswith("the end"):
        line, column = text.count("\n") + 1, len(text.split("\n")[-1]) + 1
    return PredictorSyntaxError(message, text, line, column)


def _parse(text: str, start: str) -> Any:
    if not isinstance(text, str):
        raise PredictorSyntaxError(f"expected {_WHAT[start]} as text, found {type(text).__name__}", "", 1, 1)
    check_text(text, f"the {start}", keywords=_NESTING_KEYWORDS)
    try:
        return _parser().parse(text, start=start)
    except _TextFaultError as fault:
        raise PredictorSyntaxError(fault.message, text, fault.line, fault.column) from None
    except UnexpectedInput as error:
        raise _reword(error, text, start) from None


def parse_condition(text: str) -> Condition:
    """Parse a condition: ``AT(sw1-loc) & switch1 = extended``, ``not $correction``, ``always``."""
    return _parse(text, "condition")


def parse_effect(text: str) -> Assign:
    """Parse an effect: ``light := on``, ``$other := extended unless $correction``."""
    return _parse(text, "effect")


def parse_duration(text: str) -> Duration:
    """Parse a duration in steps: ``6``, ``uniform(9, 15)``, ``geometric(0.2)``, ``$delay``."""
    return _parse(text, "duration")


def parse_generator(text: str) -> Generator:
    """Parse a trial variable's rule: ``alternate(switch1, switch2)``, ``other($sample)``, ..."""
    return _parse(text, "generator")


def parse_pattern(text: str) -> Predicate:
    """Parse a predicate pattern: ``PRESS($sample)``, ``GOTO(*)``, ``SEE(light)``."""
    return _parse(text, "pattern")
