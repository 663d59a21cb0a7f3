"""Malformed schedules raise ScheduleSyntaxError at the fault's line and column, worded for people."""

from __future__ import annotations

import pickle
from typing import NamedTuple

import pytest

from skinnerlab.errors import NotationError, ScheduleSyntaxError, SkinnerlabError
from skinnerlab.language.limits import MAX_NESTING, MAX_TEXT_LENGTH
from skinnerlab.language.schedule import Ratio, SecondOrder
from skinnerlab.language.schedule_grammar import parse_schedule


class Bad(NamedTuple):
    """A text that must not parse, where the error must point, and exactly what it must say."""

    text: str
    line: int
    column: int
    message: str


START = "expected a schedule such as 'FR5', 'VI60s' or 'Conc(VI30s, VI60s, COD=2s)'"
SECOND_ORDER = "the outer schedule of a second-order schedule is a ratio, an interval or a PR"

CORPUS = [
    # Empty, and what is not a schedule.
    Bad("", 1, 1, f"{START}, found the end of the text"),
    Bad("  \n ", 2, 2, f"{START}, found the end of the text"),
    Bad("5", 1, 1, f"{START}, found '5'"),
    Bad("LH10", 1, 1, f"{START}, found 'LH'"),
    # Compounds need two components.
    Bad("Conc(FR5)", 1, 1, "Conc needs at least two components, not 1"),
    Bad("Conj(FR5)", 1, 1, "Conj needs at least two components, not 1"),
    Bad("Mult(BO=5s)", 1, 1, "Mult needs at least two components, not 0"),
    Bad("Alt()", 1, 5, "expected a schedule after 'Alt(', found ')'"),
    # COD only on Conc, BO only between successive components.
    Bad("Mult(FR5, FR10, COD=2s)", 1, 17, "COD belongs to Conc, not to Mult"),
    Bad("Chain(FR5, FR10, cod=2s)", 1, 18, "COD belongs to Conc, not to Chain"),
    Bad("Alt(FR5, FR6, BO=1s)", 1, 15, "BO separates successive components, which Alt does not have"),
    Bad("Conc(VI30, VI60, CDO=2s)", 1, 18, "unknown keyword 'CDO' for Conc; expected COD; did you mean 'COD'?"),
    Bad("Conj(FR5, FI30, X=1)", 1, 17, "unknown keyword 'X' for Conj; Conj takes none"),
    # LH only on a simple schedule.
    Bad("Conc(VI30, VI60) LH10", 1, 18, "LH (limited hold) applies to a simple schedule, not to Conc(VI30s, VI60s)"),
    Bad("Tand(FR5, FI30s)\n  LH10", 2, 3, "LH (limited hold) applies to a simple schedule, not to Tand(FR5, FI30s)"),
    Bad("FR5(FI30) LH10", 1, 11, "LH (limited hold) applies to a simple schedule, not to FR5(FI30s)"),
    Bad("FI30 LH10 LH5", 1, 11, "expected the end of the text, found 'LH'"),
    Bad("FR5 LH", 1, 7, "expected a time after 'LH', such as 'LH10s'; found the end of the text"),
    Bad("FI30 LH0", 1, 8, "the limited hold must be longer than 0, not 0"),
    # Unclosed and unmatched parentheses.
    Bad("Chain(FR5, FI30s", 1, 17, "expected ',' or ')' to close 'Chain(', found the end of the text"),
    Bad("Conc(VI30s,\nVI60s,\nCOD=2s", 3, 7, "expected ',' or ')' to close 'Conc(', found the end of the text"),
    Bad("Conc(FR5 FR6)", 1, 10, "expected ',' or ')' to close 'Conc(', found 'FR'"),
    Bad("FR5(FI30", 1, 9, "expected ')' to close 'FR5(', found the end of the text"),
    Bad("Conc(FR5(FI30, FR6)", 1, 14, "expected ')' to close 'FR5(', found ','"),
    Bad("FI 30-s(FR5", 1, 12, "expected ')' to close 'FI30-s(', found the end of the text"),
    Bad("FR5)", 1, 4, "expected the end of the text, found ')'"),
    Bad("Chain(FR5,)", 1, 11, "expected a schedule or a keyword argument such as 'BO=5s' after ',', found ')'"),
    Bad("Chain(FR5, FI30s)(FR5)", 1, 18, "expected 'LH' or the end of the text, found '('"),
    # Keywords come after positional arguments, once each.
    Bad(
        "Mult(BO=5s, FR5, EXT)",
        1,
        13,
        "a positional argument after the keyword argument 'BO=5s'; Mult's keyword arguments come last",
    ),
    Bad(
        "Conc(VI30s, VI60s, COD=2s, FR5)",
        1,
        28,
        "a positional argument after the keyword argument 'COD=2s'; Conc's keyword arguments come last",
    ),
    Bad(
        "PR(start=2, linear)",
        1,
        13,
        "a positional argument after the keyword argument 'start=2'; PR's keyword arguments come last",
    ),
    Bad("Conc(VI30, VI60, COD=2s, cod=3s)", 1, 26, "keyword 'cod' is given twice to Conc"),
    Bad("Mult(FR5, EXT, BO=5s, BO=2s)", 1, 23, "keyword 'BO' is given twice to Mult"),
    Bad("PR(linear, start=1, start=2)", 1, 21, "keyword 'start' is given twice to PR"),
    Bad("Conc(VI30, VI60, COD=)", 1, 22, "expected a value after 'COD=', found ')'"),
    # Negative values.
    Bad("FI -5s", 1, 4, "the interval of FI cannot be negative, not -5s"),
    Bad("FR-5", 1, 3, "the ratio of FR cannot be negative, not -5"),
    Bad("Mult(FR5, EXT, BO=-1s)", 1, 19, "the blackout (BO) cannot be negative, not -1s"),
    Bad("Conc(VI30, VI60, COD=-2)", 1, 22, "the changeover delay (COD) cannot be negative, not -2"),
    Bad("FI30 LH-10", 1, 8, "the limited hold cannot be negative, not -10"),
    Bad("PR(linear, increment=-1)", 1, 22, "PR's increment cannot be negative, not -1"),
    # Unknown names, with did-you-mean.
    Bad("FX5", 1, 1, "unknown schedule 'FX'; did you mean 'FR5', 'FI5' or 'FT5'?"),
    Bad("FX5s", 1, 1, "unknown schedule 'FX'; did you mean 'FI5s' or 'FT5s'?"),
    Bad("VX30s", 1, 1, "unknown schedule 'VX'; did you mean 'VI30s' or 'VT30s'?"),
    Bad("DRX5s", 1, 1, "unknown schedule 'DRX'; did you mean 'DRL5s', 'DRH5s' or 'DRO5s'?"),
    Bad("Chian(FR5, FR6)", 1, 1, "unknown schedule 'Chian'; did you mean 'Chain'?"),
    Bad("Chain(FR5,\n  FX5)", 2, 3, "unknown schedule 'FX'; did you mean 'FR5', 'FI5' or 'FT5'?"),
    Bad("Concurrent(VI30, VI60)", 1, 1, "unknown schedule 'Concurrent'; did you mean 'Conc'?"),
    Bad("Tandem(FR5, FI30)", 1, 1, "unknown schedule 'Tandem'; did you mean 'Tand'?"),
    Bad("Mult(FR5, Extinction)", 1, 11, "unknown schedule 'Extinction'; did you mean 'EXT'?"),
    Bad("Conjunctive(FR5, FI30)", 1, 1, "unknown schedule 'Conjunctive'; did you mean 'Conj'?"),
    Bad("Schedule(FR5, FI30)", 1, 1, "unknown schedule 'Schedule'"),
    Bad("PR(lineer)", 1, 4, "unknown PR series 'lineer'; expected linear or exponential; did you mean 'linear'?"),
    Bad("PR(linear, exponential)", 1, 12, "PR takes one series, linear or exponential; found a second, 'exponential'"),
    Bad("PR(linear, step=5)", 1, 12, "unknown keyword 'step' for PR; expected start or increment"),
    Bad("FI30x", 1, 5, "unknown unit 'x'; expected ms, s or min; did you mean 's'?"),
    Bad("FI30 hours", 1, 6, "unknown unit 'hours'; expected ms, s or min"),
    # Zero and fractional ratios, zero times.
    Bad("FR0", 1, 3, "the ratio of FR must be at least 1, not 0"),
    Bad("VR 0", 1, 4, "the ratio of VR must be at least 1, not 0"),
    Bad("FR2.5", 1, 3, "the ratio of FR is a whole number, not 2.5"),
    Bad("FR5s", 1, 4, "the ratio of FR is a number of responses and takes no unit ('s')"),
    Bad("PR 0", 1, 4, "the step of PR must be at least 1, not 0"),
    Bad("PR(linear, start=0)", 1, 18, "PR's start must be at least 1, not 0"),
    Bad("PR(linear, start=1.5)", 1, 18, "PR's start is a whole number, not 1.5"),
    Bad("PR(exponential, increment=5)", 1, 17, "the exponential series (Richardson & Roberts 1996) has no increment"),
    Bad("FI0", 1, 3, "the interval of FI must be longer than 0, not 0"),
    Bad("VT 0 min", 1, 4, "the time of VT must be longer than 0, not 0min"),
    Bad("DRO0.0s", 1, 4, "the time of DRO must be longer than 0, not 0.0s"),
    # Second order needs a ratio, interval or PR outside.
    Bad("CRF(FR5)", 1, 1, f"CRF cannot count the completions of FR5: {SECOND_ORDER}"),
    Bad("Conc(FR1, FT5s(FR5))", 1, 11, f"FT5s cannot count the completions of FR5: {SECOND_ORDER}"),
    # Missing pieces after a name.
    Bad("FR", 1, 3, "expected the number of responses after 'FR', such as 'FR5'; found the end of the text"),
    Bad("FI", 1, 3, "expected a time after 'FI', such as 'FI30s'; found the end of the text"),
    Bad("Conc(DRL, FR5)", 1, 9, "expected a time after 'DRL', such as 'DRL30s'; found ','"),
    Bad(
        "PR",
        1,
        3,
        "expected a step ('PR 5') or arguments ('PR(linear, start=1, increment=5)') after 'PR', "
        "found the end of the text",
    ),
    Bad("PR()", 1, 4, "expected 'linear', 'exponential' or a keyword such as 'start=1' after 'PR(', found ')'"),
    Bad("PR(FR5)", 1, 4, "expected 'linear', 'exponential' or a keyword such as 'start=1' after 'PR(', found 'FR'"),
    Bad("FI 30-", 1, 7, "expected a unit (ms, s or min) after '-', found the end of the text"),
    Bad("FR5 FR10", 1, 5, "expected a unit (ms, s or min), 'LH', '(' or the end of the text, found 'FR'"),
    Bad("FR5 $", 1, 5, "expected a unit (ms, s or min), 'LH', '(' or the end of the text, found the character '$'"),
    # Limits of whole numbers and decimals.
    Bad(
        "FR99999999999999999999",
        1,
        3,
        "the ratio of FR 99999999999999999999 is too large; at most 9,223,372,036,854,775,807 is allowed",
    ),
    Bad("FI1.0000000001s", 1, 3, "the interval of FI has more than 9 decimal places: 1.0000000001"),
]


@pytest.mark.parametrize("bad", CORPUS, ids=[bad.text for bad in CORPUS])
def test_error_is_located_and_worded(bad: Bad) -> None:
    with pytest.raises(ScheduleSyntaxError) as caught:
        parse_schedule(bad.text)
    error = caught.value
    assert (error.line, error.column, error.message) == (bad.line, bad.column, bad.message)
    assert error.text == bad.text
    assert str(error).startswith(f"{bad.line}:{bad.column}: {bad.message}\n")


def test_the_caret_points_at_the_fault() -> None:
    with pytest.raises(ScheduleSyntaxError) as caught:
        parse_schedule("Conc(VI30s, VI60s,\n     FX5)")
    assert caught.value.context() == "       FX5)\n       ^"


def test_a_schedule_error_is_a_notation_error_and_pickles() -> None:
    with pytest.raises(ScheduleSyntaxError) as caught:
        parse_schedule("Mult(FR5, FR10, COD=2s)")
    error = caught.value
    assert isinstance(error, NotationError) and isinstance(error, SkinnerlabError) and isinstance(error, ValueError)
    loaded = pickle.loads(pickle.dumps(error))
    assert type(loaded) is ScheduleSyntaxError
    assert str(loaded) == str(error)


def _nested(depth: int) -> str:
    """A second-order schedule ``depth`` brackets deep: FR2(FR2(...(FR1)...))."""
    return "FR2(" * depth + "FR1" + ")" * depth


def test_nesting_to_the_limit_parses() -> None:
    schedule = parse_schedule(_nested(MAX_NESTING))
    depth = 0
    while isinstance(schedule, SecondOrder):
        schedule, depth = schedule.unit, depth + 1
    assert (depth, schedule) == (MAX_NESTING, Ratio("FR", 1))


def test_nesting_past_the_limit_is_refused_where_it_passes() -> None:
    text = _nested(MAX_NESTING + 1)
    with pytest.raises(ScheduleSyntaxError) as caught:
        parse_schedule(text)
    assert (caught.value.line, caught.value.column) == (1, 4 * MAX_NESTING + 4)
    assert caught.value.message.startswith(f"the schedule is nested more than {MAX_NESTING} deep here ('(')")


def test_a_text_past_the_length_limit_is_refused() -> None:
    text = "Conc(" + ", ".join(["FR5"] * (MAX_TEXT_LENGTH // 5)) + ")"
    assert len(text) > MAX_TEXT_LENGTH
    with pytest.raises(ScheduleSyntaxError, match=f"at most {MAX_TEXT_LENGTH:,} are allowed"):
        parse_schedule(text)
