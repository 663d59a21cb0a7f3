"""Schedule values (language/schedule.py): their checks, exact times, canonical printing and to_steps."""

from __future__ import annotations

from fractions import Fraction

import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from skinnerlab.language.schedule import (
    Compound,
    Continuous,
    Differential,
    Extinction,
    Interval,
    LimitedHold,
    Progressive,
    Ratio,
    SecondOrder,
    Time,
    TimeSchedule,
    to_steps,
)


def seconds(value: str, unit: str = "s") -> Time:
    """A time from its decimal text, in ``unit`` (``seconds("2.5")`` is 2.5 s)."""
    scale = {"ms": Fraction(1, 1000), "s": Fraction(1), "min": Fraction(60)}[unit]
    return Time(Fraction(value) * scale, unit)  # type: ignore[arg-type]


@pytest.mark.parametrize(
    ("time", "printed"),
    [
        (seconds("30"), "30s"),
        (seconds("2.5"), "2.5s"),
        (seconds("3000", "ms"), "3000ms"),
        (seconds("0.5", "min"), "0.5min"),
        (seconds("0.001"), "0.001s"),
        (seconds("2.000000001"), "2.000000001s"),
        (seconds("0.125", "ms"), "0.125ms"),
        (Time(Fraction(1, 3)), "1/3s"),  # only code makes a time no decimal writes
    ],
)
def test_a_time_prints_its_exact_number_in_its_unit(time: Time, printed: str) -> None:
    assert str(time) == printed


@settings(max_examples=200, deadline=None)
@given(st.integers(min_value=0, max_value=10**15), st.integers(min_value=0, max_value=9))
def test_every_terminating_decimal_prints_exactly(digits: int, places: int) -> None:
    value = Fraction(digits, 10**places)
    printed = str(Time(value))
    assert printed.endswith("s")
    assert Fraction(printed[:-1]) == value
    assert "/" not in printed


def test_a_time_equals_the_same_span_in_another_unit() -> None:
    assert seconds("3000", "ms") == seconds("3") == seconds("0.05", "min")
    assert hash(Interval("VI", seconds("3000", "ms"))) == hash(Interval("VI", seconds("3")))
    assert str(Interval("VI", seconds("3000", "ms"))) == "VI3000ms"


@pytest.mark.parametrize(
    ("make", "message"),
    [
        (lambda: Time(Fraction(-1)), "a time cannot be negative"),
        (lambda: Time(Fraction(1), "h"), "unknown unit 'h'"),  # type: ignore[arg-type]
        (lambda: Ratio("FR", 0), "FR needs at least one response, not 0"),
        (lambda: Interval("FI", seconds("0")), "the interval of FI must be longer than 0, not 0s"),
        (lambda: TimeSchedule("VT", seconds("0", "min")), "the time of VT must be longer than 0, not 0min"),
        (lambda: Differential("DRO", seconds("0")), "the time of DRO must be longer than 0"),
        (lambda: LimitedHold(Interval("FI", seconds("30")), seconds("0")), "the limited hold must be longer than 0"),
        (lambda: Progressive("linear", 0, 1), "PR needs start >= 1 and increment >= 0"),
        (lambda: Progressive("linear", 1, -1), "PR needs start >= 1 and increment >= 0"),
        (
            lambda: Progressive("exponential", 1, 5),
            "the exponential series (Richardson & Roberts 1996) has no increment",
        ),
        (lambda: Compound("Conc", (Ratio("FR", 5),)), "Conc needs at least two components, not 1"),
        (
            lambda: Compound("Mult", (Ratio("FR", 5), Extinction()), changeover_delay=seconds("2")),
            "COD belongs to Conc, not to Mult",
        ),
        (
            lambda: Compound("Conc", (Ratio("FR", 5), Extinction()), blackout=seconds("2")),
            "BO separates successive components, which Conc does not have",
        ),
    ],
)
def test_values_refuse_what_no_schedule_means(make: object, message: str) -> None:
    with pytest.raises(ValueError, match=message.replace("(", r"\(").replace(")", r"\)")):
        make()  # type: ignore[operator]


def test_limited_hold_only_on_a_simple_schedule() -> None:
    conc = Compound("Conc", (Interval("VI", seconds("30")), Interval("VI", seconds("60"))))
    with pytest.raises(ValueError, match=r"LH applies to a simple schedule, not to Conc\(VI30s, VI60s\)"):
        LimitedHold(conc, seconds("5"))  # type: ignore[arg-type]
    held = LimitedHold(Interval("FI", seconds("30")), seconds("10"))
    with pytest.raises(ValueError, match="LH applies to a simple schedule"):
        LimitedHold(held, seconds("5"))  # type: ignore[arg-type]


@pytest.mark.parametrize("outer", [Continuous(), Extinction(), TimeSchedule("FT", seconds("5"))])
def test_second_order_counts_with_a_ratio_interval_or_pr(outer: object) -> None:
    with pytest.raises(ValueError, match="a second-order schedule counts with a ratio, interval or PR"):
        SecondOrder(outer, Ratio("FR", 2))  # type: ignore[arg-type]
    assert str(SecondOrder(Progressive("linear", 5, 5), Interval("FI", seconds("30")))) == (
        "PR(linear, start=5, increment=5)(FI30s)"
    )


@pytest.mark.parametrize(
    ("time", "step", "steps"),
    [
        (seconds("30"), seconds("1"), 30),
        (seconds("2.5"), seconds("0.5"), 5),
        (seconds("1", "min"), seconds("100", "ms"), 600),
    ],
)
def test_to_steps_divides_exactly(time: Time, step: Time, steps: int) -> None:
    assert to_steps(time, step) == steps


def test_to_steps_refuses_a_remainder_and_a_zero_step() -> None:
    with pytest.raises(ValueError, match=r"2.5s is not a whole number of steps of 1s \(2.5 steps\)"):
        to_steps(seconds("2.5"), seconds("1"))
    with pytest.raises(ValueError, match="a step must last longer than 0 s"):
        to_steps(seconds("2"), seconds("0"))
