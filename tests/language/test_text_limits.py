"""The languages' documented limits: hostile text fails fast with a located syntax error of its notation.

Issue 10, items 6, 9 and 10: deep nesting used memory quadratic in the depth (and a MemoryError on
a megabyte), 900 'not's a RecursionError, and a 5,000-digit identifier a plain ValueError.
"""

from __future__ import annotations

import tracemalloc
from collections.abc import Callable
from typing import Any

import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from skinnerlab.errors import ExpressionSyntaxError, NotationError, PredictorSyntaxError
from skinnerlab.language import Conjunction, Predicate, Predictor, Term, parse_predicate, parse_predictor
from skinnerlab.language.expression import MIN_GEOMETRIC_P, AllOf, Fixed, Flag, Geometric, Not, Uniform, substitute
from skinnerlab.language.expression_grammar import (
    parse_condition,
    parse_duration,
    parse_effect,
    parse_generator,
    parse_pattern,
)
from skinnerlab.language.grammar import parse_conjunction, parse_term
from skinnerlab.language.limits import MAX_INTEGER, MAX_NESTING, MAX_TEXT_LENGTH

PARSERS: list[Callable[[str], Any]] = [
    parse_predictor,
    parse_conjunction,
    parse_term,
    parse_predicate,
    parse_condition,
    parse_effect,
    parse_duration,
    parse_generator,
    parse_pattern,
]
EXPRESSION_PARSERS = PARSERS[4:]
#: The error each parser raises: its own notation's.
SYNTAX_ERROR: dict[Callable[[str], Any], type[NotationError]] = {
    **dict.fromkeys(PARSERS[:4], PredictorSyntaxError),
    **dict.fromkeys(EXPRESSION_PARSERS, ExpressionSyntaxError),
}


def nested(depth: int, inner: str = "bar") -> str:
    return "CAN(" * depth + inner + ")" * depth


def raised(parse: Callable[[str], Any], text: str) -> NotationError:
    with pytest.raises(SYNTAX_ERROR[parse]) as caught:
        parse(text)
    return caught.value


# --- item 6: nesting and length, checked before Lark ----------------------------------------


@pytest.mark.parametrize("parse", [parse_predicate, parse_pattern, parse_condition])
def test_nesting_up_to_the_limit_parses(parse: Callable[[str], Any]) -> None:
    value = parse(nested(MAX_NESTING - 1, "PRESS(bar)"))  # MAX_NESTING levels of brackets in all
    assert str(value) == nested(MAX_NESTING - 1, "PRESS(bar)")


@pytest.mark.parametrize("parse", [parse_predicate, parse_pattern, parse_condition])
def test_nesting_one_past_the_limit_is_refused_at_the_bracket(parse: Callable[[str], Any]) -> None:
    text = nested(MAX_NESTING + 1)
    error = raised(parse, text)
    assert (error.line, error.column) == (1, 4 * MAX_NESTING + 4), error  # the '(' of the 65th CAN
    assert f"nested more than {MAX_NESTING} deep" in error.message


def test_nesting_past_the_limit_is_located_on_its_own_line() -> None:
    text = "HEAR(pump) <-\n  " + nested(MAX_NESTING + 3)
    error = raised(parse_predictor, text)
    assert (error.line, error.column) == (2, 3 + 4 * MAX_NESTING + 3)


@pytest.mark.parametrize("depth", [10_000, 250_000])
def test_deep_nesting_costs_memory_linear_in_the_text(depth: int) -> None:
    text = nested(depth)  # 10k deep took 270 MB (quadratic), 250k deep a MemoryError
    tracemalloc.start()
    try:
        error = raised(parse_predicate, text)
        _size, peak = tracemalloc.get_traced_memory()
    finally:
        tracemalloc.stop()
    assert "characters long" in error.message or "nested more than" in error.message
    assert peak < 20 * len(text) + 1_000_000, f"peak {peak:,} bytes for {len(text):,} characters"


def test_a_megabyte_of_text_is_refused_at_the_first_character_past_the_limit() -> None:
    text = "HEAR(pump) <- " + " & ".join(["PRESS(bar)"] * 80_000)
    error = raised(parse_predictor, text)
    assert (error.line, error.column) == (1, MAX_TEXT_LENGTH + 1)
    assert f"{len(text):,} characters long; at most {MAX_TEXT_LENGTH:,}" in error.message
    assert len(str(error)) < 400, "the message quotes a window of the text, not all of it"


@pytest.mark.parametrize("parse", PARSERS)
def test_every_parser_refuses_text_over_the_length_limit(parse: Callable[[str], Any]) -> None:
    error = raised(parse, " " * MAX_TEXT_LENGTH + "x")
    assert "characters long" in error.message


def test_text_at_the_length_limit_parses() -> None:
    terms = " & ".join(f"PRESS(b{i})" for i in range(700))
    text = f"HEAR(pump) <- {terms}"
    text += " " * (MAX_TEXT_LENGTH - len(text))
    assert len(text) == MAX_TEXT_LENGTH
    assert len(parse_predictor(text).antecedent) == 700


# --- item 9: 'not' nests too; the walkers over parsed values stay shallow -------------------


def test_nots_up_to_the_limit_parse_and_print() -> None:
    condition = parse_condition("not " * MAX_NESTING + "$correction")
    assert str(condition) == "not " * MAX_NESTING + "$correction"


@pytest.mark.parametrize("count", [MAX_NESTING + 1, 900, 1000, 2_400])
def test_too_many_nested_nots_are_refused_at_the_first_one_past_the_limit(count: int) -> None:
    error = raised(parse_condition, "not " * count + "$correction")
    assert (error.line, error.column) == (1, 4 * MAX_NESTING + 1)
    assert "'not'" in error.message


def test_nots_and_brackets_add_up() -> None:
    half = MAX_NESTING // 2
    assert parse_condition("(" * half + "not " * half + "$c" + ")" * half)
    error = raised(parse_condition, "(" * half + "not " * (half + 1) + "$c" + ")" * half)
    assert error.column == half + 4 * half + 1


def test_nots_side_by_side_do_not_nest() -> None:
    text = " & ".join(["not not $correction"] * 300)  # 600 'not's, none deeper than 2
    condition = parse_condition(text)
    assert isinstance(condition, AllOf) and len(condition.operands) == 300


def test_nots_in_a_guard_nest_like_any_condition() -> None:
    assert parse_effect("light := on unless " + "not " * MAX_NESTING + "$correction").guard is not None
    error = raised(parse_effect, "light := on unless " + "not " * (MAX_NESTING + 1) + "$correction")
    assert error.column == len("light := on unless ") + 4 * MAX_NESTING + 1


def test_values_built_in_python_walk_at_any_depth() -> None:
    deep: Any = Flag("correction")
    for _ in range(5_000):
        deep = Not(deep)
    assert str(deep) == "not " * 5_000 + "$correction"
    predicate = Predicate("PRESS", "$side")
    for _ in range(5_000):
        predicate = Predicate("CAN", predicate)
    assert predicate.innermost == "$side"
    ground = substitute(predicate, {"side": "left"})
    assert ground.innermost == "left" and str(ground).count("CAN(") == 5_000


# --- item 10: whole numbers are bounded --------------------------------------------------------


@pytest.mark.parametrize("digits", [20, 5_000])
def test_a_huge_predictor_identifier_is_a_worded_syntax_error(digits: int) -> None:
    error = raised(parse_predictor, "9" * digits + ": HEAR(pump) <- PRESS(bar)")
    assert (error.line, error.column) == (1, 1)
    assert f"at most {MAX_INTEGER:,}" in error.message and "identifier" in error.message


def test_the_largest_identifier_parses_and_one_more_does_not() -> None:
    assert parse_predictor(f"{MAX_INTEGER}: HEAR(pump) <- PRESS(bar)").identifier == MAX_INTEGER
    assert parse_predictor(f"#000{MAX_INTEGER}: HEAR(pump) <- PRESS(bar)").identifier == MAX_INTEGER
    raised(parse_predictor, f"{MAX_INTEGER + 1}: HEAR(pump) <- PRESS(bar)")
    with pytest.raises(ValueError, match="above the limit"):
        Predictor(Predicate("HEAR", "pump"), Conjunction([Term(Predicate("PRESS", "bar"))]), None, MAX_INTEGER + 1)


@pytest.mark.parametrize(
    ("text", "column"),
    [
        ("9" * 5_000, 1),
        (str(MAX_INTEGER + 1), 1),
        ("uniform(1, " + "9" * 5_000 + ")", 12),
        ("uniform(" + "9" * 30 + ", 5)", 9),
    ],
)
def test_huge_step_counts_are_worded_syntax_errors(text: str, column: int) -> None:
    for parse in (parse_duration, parse_generator):
        error = raised(parse, text)
        assert (error.line, error.column) == (1, column)
        assert "is too large" in error.message and len(error.message) < 200


@pytest.mark.parametrize("rate", ["1e400", "-1e400", "1" * 400, "0." + "0" * 5000 + "1e5002"])
def test_rates_that_overflow_are_out_of_range(rate: str) -> None:
    error = raised(parse_predictor, f"HEAR(pump) <- PRESS(bar) [{rate}]")
    assert "outside 0..1" in error.message and len(error.message) < 120


# --- item 8 (the values): a duration's domain is checked when it is built -----------------------


@pytest.mark.parametrize("p", ["1e-10", "1e-17", "1e-400", "0", "0.0", "-0.5", "1.5", "1e400"])
def test_geometric_chances_out_of_range_are_refused_when_parsed(p: str) -> None:
    error = raised(parse_duration, f"geometric({p})")
    assert error.column == len("geometric(") + 1
    assert f"at least {MIN_GEOMETRIC_P:g}" in error.message


@pytest.mark.parametrize("p", [MIN_GEOMETRIC_P, 1e-3, 0.5, 1.0])
def test_geometric_chances_in_range_parse(p: float) -> None:
    assert parse_duration(f"geometric({p!r})") == Geometric(p)


@pytest.mark.parametrize(
    "build",
    [
        lambda: Geometric(float("nan")),
        lambda: Geometric(1e-17),
        lambda: Geometric(float("inf")),
        lambda: Uniform(5, 2),
        lambda: Uniform(-1, 2),
        lambda: Uniform(0, MAX_INTEGER + 1),
        lambda: Fixed(-1),
        lambda: Fixed(MAX_INTEGER + 1),
    ],
)
def test_durations_built_in_python_are_held_to_the_same_limits(build: Callable[[], Any]) -> None:
    with pytest.raises(ValueError):
        build()


# --- the property: any text within the limits parses or raises its notation's syntax error ------

ALPHABET = "CANPRESbar$x_-01239 ().,:&|<-←[]#*=!ntoifuslegm\n\t\r\x0c\u2028é٣²"
fragments = st.sampled_from(
    ["not ", "CAN(", "PRESS(", "(", ")", " & ", " | ", "$x", "bar", ":past", "<-", "[0.5]", "9" * 25, "uniform("]
)
texts = st.one_of(
    st.text(ALPHABET, max_size=300),
    st.lists(fragments, max_size=120).map("".join),
    st.builds(lambda n, inner: "not " * n + inner, st.integers(0, 2 * MAX_NESTING), st.sampled_from(["$x", "(a"])),
    st.builds(lambda n: "CAN(" * n + "x" + ")" * n, st.integers(0, 2 * MAX_NESTING)),
)


@settings(max_examples=300, deadline=None)
@given(texts, st.sampled_from(PARSERS))
def test_any_text_parses_or_raises_a_located_syntax_error(text: str, parse: Callable[[str], Any]) -> None:
    try:
        parse(text)
    except SYNTAX_ERROR[parse] as error:
        assert 1 <= error.line <= len((text + "x").splitlines())  # lines as str.splitlines counts them, \r too
        assert error.column >= 1
        assert error.context()  # the caret can always be drawn


@settings(max_examples=50, deadline=None)
@given(st.integers(MAX_NESTING + 1, 4 * MAX_NESTING), st.sampled_from([parse_predicate, parse_condition]))
def test_nesting_just_past_the_limit_raises_at_the_right_column(depth: int, parse: Callable[[str], Any]) -> None:
    error = raised(parse, nested(depth))
    assert error.column == 4 * (MAX_NESTING + 1)


@pytest.mark.parametrize(
    ("text", "column"), [("$A)", 3), ("a = b)", 6), ("always)", 7), ("PRESS(x))", 9), ("not $c)", 7)]
)
def test_a_stray_closing_bracket_in_a_condition_is_worded(text: str, column: int) -> None:
    # Found by the property above: lark gives no expected tokens here, and the message crashed (IndexError).
    error = raised(parse_condition, text)
    assert (error.line, error.column) == (1, column)
    assert error.message == "expected '&', '|' or the end of the text, found ')'" or "'='" in error.message


@pytest.mark.parametrize(
    ("text", "message"),
    [
        ("9" * 5_000 + ": HEAR(pump) <- PRESS(bar)", "argument 1:1:1: a predictor's identifier 9999999999..."),
        ("HEAR(pump) <- " + nested(1_000), "argument 1:1:274: the predictor is nested more than 64 deep"),
        ("HEAR(pump) <- PRESS(bar)" + " " * 1_000_000, "argument 1:1:10001: the predictor is 1,000,024 characters"),
    ],
)
def test_predictor_fmt_reports_hostile_predictors_without_a_traceback(text: str, message: str) -> None:
    from typer.testing import CliRunner

    from skinnerlab.cli import app

    result = CliRunner().invoke(app, ["predictor", "fmt", text])
    assert result.exit_code == 1 and isinstance(result.exception, SystemExit), result.exception
    assert result.stderr.startswith(message), result.stderr[:300]
    assert len(result.stderr) < 500
