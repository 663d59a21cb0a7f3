"""Schedule values written by hand (language/schedule.py): canonical printing, exact times, refusals, whole steps."""

from __future__ import annotations

from collections.abc import Callable
from fractions import Fraction

import pytest

from skinnerlab.language.schedule import (
    UNITS,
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
    Unit,
    to_steps,
)


def seconds(value: int | str, unit: Unit = "s") -> Time:
    """``value`` written in ``unit``, as a Time."""
    return Time(Fraction(value) * UNITS[unit], unit)


@pytest.mark.parametrize(
    ("schedule", "text"),
    [
        (Continuous(), "CRF"),
        (Extinction(), "EXT"),
        (Ratio("FR", 5), "FR5"),
        (Ratio("RR", 20), "RR20"),
        (Interval("VI", seconds(3000, "ms")), "VI3000ms"),
        (Interval("FI", seconds(5, "min")), "FI5min"),
        (Interval("VI", seconds("2.5")), "VI2.5s"),
        (TimeSchedule("FT", seconds(30)), "FT30s"),
        (Differential("DRL", seconds(5)), "DRL5s"),
        (LimitedHold(Interval("FI", seconds(30)), seconds(10)), "FI30s LH10s"),
        (Progressive(), "PR(linear, start=1, increment=1)"),
        (Progressive("linear", 5, 5), "PR(linear, start=5, increment=5)"),
        (Progressive("exponential"), "PR(exponential)"),
        (
            Compound("Conc", (Interval("VI", seconds(30)), Interval("VI", seconds(60))), changeover_delay=seconds(2)),
            "Conc(VI30s, VI60s, COD=2s)",
        ),
        (Compound("Mult", (Ratio("FR", 5), Extinction()), blackout=seconds(5)), "Mult(FR5, EXT, BO=5s)"),
        (
            Compound("Chain", (Ratio("FR", 5), Compound("Tand", (Ratio("VR", 20), Differential("DRL", seconds(5)))))),
            "Chain(FR5, Tand(VR20, DRL5s))",
        ),
        (SecondOrder(Ratio("FR", 5), Interval("FI", seconds(30))), "FR5(FI30s)"),
    ],
)
def test_each_schedule_prints_in_canonical_form(schedule: object, text: str) -> None:
    assert str(schedule) == text


def test_times_are_exact_and_equal_whatever_their_unit() -> None:
    assert Interval("VI", seconds(3000, "ms")) == Interval("VI", seconds(3))
    assert hash(seconds(3000, "ms")) == hash(seconds(3))
    assert seconds(1, "min") != seconds(59)
    assert seconds("0.1").seconds == Fraction(1, 10)  # no float rounding


@pytest.mark.parametrize(
    ("build", "message"),
    [
        (lambda: Ratio("FR", 0), "at least one response"),
        (lambda: Time(Fraction(-1)), "cannot be negative"),
        (lambda: Compound("Conc", (Ratio("FR", 5),)), "at least two components"),
        (lambda: Compound("Chain", (Ratio("FR", 5), Ratio("FR", 2)), changeover_delay=seconds(2)), "COD belongs"),
        (lambda: Compound("Conc", (Ratio("FR", 5), Ratio("FR", 2)), blackout=seconds(2)), "BO separates"),
        (lambda: Progressive("linear", 0, 1), "start >= 1"),
    ],
)
def test_values_refuse_what_the_notation_cannot_mean(build: Callable[[], object], message: str) -> None:
    with pytest.raises(ValueError, match=message):
        build()


def test_times_become_whole_numbers_of_steps() -> None:
    assert to_steps(seconds(5, "min"), seconds(1)) == 300
    assert to_steps(seconds(3000, "ms"), seconds(500, "ms")) == 6
    with pytest.raises(ValueError, match=r"0.5s is not a whole number of steps of 1s \(0.5 steps\)"):
        to_steps(seconds("0.5"), seconds(1))
    with pytest.raises(ValueError, match="longer than 0 s"):
        to_steps(seconds(5), seconds(0))
