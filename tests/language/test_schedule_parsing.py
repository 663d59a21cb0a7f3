"""Every schedule of issue 11, section 1, parses to the value it means and prints in canonical form."""

from __future__ import annotations

import subprocess
import sys
from fractions import Fraction

import pytest

from skinnerlab.language.schedule import (
    Compound,
    Continuous,
    Differential,
    Extinction,
    Interval,
    LimitedHold,
    Progressive,
    Ratio,
    Schedule,
    SecondOrder,
    Time,
    TimeSchedule,
)
from skinnerlab.language.schedule_grammar import SCHEDULE_GRAMMAR, parse_schedule


def s(value: str) -> Time:
    return Time(Fraction(value))


def ms(value: str) -> Time:
    return Time(Fraction(value) / 1000, "ms")


def minutes(value: str) -> Time:
    return Time(Fraction(value) * 60, "min")


FR5, FI30 = Ratio("FR", 5), Interval("FI", s("30"))

EXAMPLES: list[tuple[str, Schedule, str]] = [
    # Simple schedules; a number without a unit is in seconds.
    ("CRF", Continuous(), "CRF"),
    ("EXT", Extinction(), "EXT"),
    ("FR5", FR5, "FR5"),
    ("FR 5", FR5, "FR5"),
    ("VR10", Ratio("VR", 10), "VR10"),
    ("RR20", Ratio("RR", 20), "RR20"),
    ("FI30s", FI30, "FI30s"),
    ("FI 30-s", FI30, "FI30s"),
    ("FI30", FI30, "FI30s"),
    ("FI 5 min", Interval("FI", minutes("5")), "FI5min"),
    ("VI60s", Interval("VI", s("60")), "VI60s"),
    ("VI3000ms", Interval("VI", ms("3000")), "VI3000ms"),
    ("RI10s", Interval("RI", s("10")), "RI10s"),
    ("FT30s", TimeSchedule("FT", s("30")), "FT30s"),
    ("VT60s", TimeSchedule("VT", s("60")), "VT60s"),
    ("RT15s", TimeSchedule("RT", s("15")), "RT15s"),
    ("VI2.5s", Interval("VI", s("2.5")), "VI2.5s"),
    ("VI 1-min", Interval("VI", minutes("1")), "VI1min"),
    ("FI 30 sec", FI30, "FI30s"),
    ("VI 500 msec", Interval("VI", ms("500")), "VI500ms"),
    # Modifiers.
    ("DRL5s", Differential("DRL", s("5")), "DRL5s"),
    ("DRH2s", Differential("DRH", s("2")), "DRH2s"),
    ("DRO10s", Differential("DRO", s("10")), "DRO10s"),
    ("FI30 LH10", LimitedHold(FI30, s("10")), "FI30s LH10s"),
    ("VI 60-s LH 2.5-s", LimitedHold(Interval("VI", s("60")), s("2.5")), "VI60s LH2.5s"),
    ("PR(linear, start=1, increment=5)", Progressive("linear", 1, 5), "PR(linear, start=1, increment=5)"),
    ("PR(exponential)", Progressive("exponential"), "PR(exponential)"),
    ("PR(exponential, start=2)", Progressive("exponential", 2), "PR(exponential, start=2)"),
    ("PR 5", Progressive("linear", 5, 5), "PR(linear, start=5, increment=5)"),
    ("PR(linear)", Progressive("linear", 1, 1), "PR(linear, start=1, increment=1)"),
    ("PR(increment=2, start=3)", Progressive("linear", 3, 2), "PR(linear, start=3, increment=2)"),
    # Compounds.
    ("Chain(FR5, FI30s)", Compound("Chain", (FR5, FI30)), "Chain(FR5, FI30s)"),
    ("Tand(VR20, DRL5s)", Compound("Tand", (Ratio("VR", 20), Differential("DRL", s("5")))), "Tand(VR20, DRL5s)"),
    ("Mult(FR5, EXT, BO=5s)", Compound("Mult", (FR5, Extinction()), blackout=s("5")), "Mult(FR5, EXT, BO=5s)"),
    ("Mix(FR5, FR10)", Compound("Mix", (FR5, Ratio("FR", 10))), "Mix(FR5, FR10)"),
    (
        "Conc(VI30s, VI60s, COD=2s)",
        Compound("Conc", (Interval("VI", s("30")), Interval("VI", s("60"))), changeover_delay=s("2")),
        "Conc(VI30s, VI60s, COD=2s)",
    ),
    ("Alt(FR10, FI5min)", Compound("Alt", (Ratio("FR", 10), Interval("FI", minutes("5")))), "Alt(FR10, FI5min)"),
    ("Conj(FR5, FI30s)", Compound("Conj", (FR5, FI30)), "Conj(FR5, FI30s)"),
    ("Mult(FR5, EXT, BO=0)", Compound("Mult", (FR5, Extinction()), blackout=s("0")), "Mult(FR5, EXT, BO=0s)"),
    # Nested, and second order.
    (
        "Conc(Chain(FR5, FI30 LH5), Mult(FR5(FI3), EXT), COD=1.5)",
        Compound(
            "Conc",
            (
                Compound("Chain", (FR5, LimitedHold(FI30, s("5")))),
                Compound("Mult", (SecondOrder(FR5, Interval("FI", s("3"))), Extinction())),
            ),
            changeover_delay=s("1.5"),
        ),
        "Conc(Chain(FR5, FI30s LH5s), Mult(FR5(FI3s), EXT), COD=1.5s)",
    ),
    ("FR5(FI30)", SecondOrder(FR5, FI30), "FR5(FI30s)"),
    ("FI 10 min (FR10)", SecondOrder(Interval("FI", minutes("10")), Ratio("FR", 10)), "FI10min(FR10)"),
    (
        "FR3(FR5(FI30 LH10))",
        SecondOrder(Ratio("FR", 3), SecondOrder(FR5, LimitedHold(FI30, s("10")))),
        "FR3(FR5(FI30s LH10s))",
    ),
    ("PR 5(FR10)", SecondOrder(Progressive("linear", 5, 5), Ratio("FR", 10)), "PR(linear, start=5, increment=5)(FR10)"),
    ("FR2(Chain(FR5, FI30s))", SecondOrder(Ratio("FR", 2), Compound("Chain", (FR5, FI30))), "FR2(Chain(FR5, FI30s))"),
]


@pytest.mark.parametrize(("text", "value", "canonical"), EXAMPLES, ids=[text for text, _v, _c in EXAMPLES])
def test_every_example_parses_to_its_value_and_prints_canonically(text: str, value: Schedule, canonical: str) -> None:
    parsed = parse_schedule(text)
    assert parsed == value
    assert str(parsed) == canonical
    assert parse_schedule(canonical) == value
    assert str(parse_schedule(canonical)) == canonical


@pytest.mark.parametrize(
    ("text", "canonical"),
    [
        ("conc(vi30s, vi60s, cod=2s)", "Conc(VI30s, VI60s, COD=2s)"),
        ("CONC(VI30s, VI60s, COD=2s)", "Conc(VI30s, VI60s, COD=2s)"),
        ("CHAIN(fr5,FI30S)", "Chain(FR5, FI30s)"),
        ("tand(vr20, drl5s)", "Tand(VR20, DRL5s)"),
        ("MULT(FR5, ext, bo=5s)", "Mult(FR5, EXT, BO=5s)"),
        ("mIx(FR5,FR10)", "Mix(FR5, FR10)"),
        ("alt(FR10, FI 5 MIN)", "Alt(FR10, FI5min)"),
        ("conj(FR5, fi30)", "Conj(FR5, FI30s)"),
        ("crf", "CRF"),
        ("fi30 lh10", "FI30s LH10s"),
        ("pr(LINEAR, START=1, Increment=5)", "PR(linear, start=1, increment=5)"),
        ("Pr(Exponential)", "PR(exponential)"),
        ("vi3000MS", "VI3000ms"),
        ("  Conc(\n  VI30s,\n  VI60s,\n  COD=2s\n)\n", "Conc(VI30s, VI60s, COD=2s)"),
        ("FR\t5", "FR5"),
    ],
)
def test_names_in_any_case_and_any_spacing(text: str, canonical: str) -> None:
    assert str(parse_schedule(text)) == canonical


def test_the_parser_is_built_once() -> None:
    assert SCHEDULE_GRAMMAR.parser is SCHEDULE_GRAMMAR.parser


def test_a_non_text_is_a_type_error() -> None:
    with pytest.raises(TypeError, match="expected the text of a schedule, not int"):
        parse_schedule(5)  # type: ignore[arg-type]


def test_parse_schedule_is_exported_from_the_language_on_first_use() -> None:
    probe = (
        "import sys, skinnerlab.language as language;"
        "before = 'skinnerlab.language.schedule_grammar' in sys.modules;"
        "from skinnerlab.language import parse_schedule;"
        "from skinnerlab.language.schedule_grammar import parse_schedule as direct;"
        "print(before, parse_schedule is direct, parse_schedule('fr 5'))"
    )
    done = subprocess.run([sys.executable, "-c", probe], capture_output=True, text=True, check=True)
    assert done.stdout.split() == ["False", "True", "FR5"]
    with pytest.raises(AttributeError, match="has no attribute 'parse_schedules'"):
        import skinnerlab.language

        skinnerlab.language.parse_schedules  # noqa: B018
