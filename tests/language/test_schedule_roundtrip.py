"""Hypothesis: generated schedules survive print → parse → print, and so do their spelling variants.

The variants are what the literature writes for the same schedule: names in any case, spaces
(or none) between tokens, ``30-s`` and ``30 sec`` for ``30s``, a bare number for seconds,
``PR 5`` for ``PR(linear, start=5, increment=5)``, keywords in any order, defaults left out.
"""

from __future__ import annotations

from fractions import Fraction

from hypothesis import given, settings
from hypothesis import strategies as st

from skinnerlab.language.schedule import (
    COMPOUND_KINDS,
    UNITS,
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
    Simple,
    Time,
    TimeSchedule,
)
from skinnerlab.language.schedule_grammar import parse_schedule

EXAMPLES = settings(max_examples=300, deadline=None)


def times(positive: bool = True) -> st.SearchStrategy[Time]:
    """Times written as a decimal with up to 3 places, in s, ms or min."""
    digits = st.integers(min_value=1 if positive else 0, max_value=10**7)
    return st.builds(
        lambda number, places, unit: Time(Fraction(number, 10**places) * UNITS[unit], unit),
        digits,
        st.integers(min_value=0, max_value=3),
        st.sampled_from(list(UNITS)),
    )


counts = st.integers(min_value=1, max_value=10**9)
ratios = st.builds(Ratio, st.sampled_from(["FR", "VR", "RR"]), counts)
intervals = st.builds(Interval, st.sampled_from(["FI", "VI", "RI"]), times())
progressives = st.builds(Progressive, st.just("linear"), counts, st.integers(min_value=0, max_value=10**6)) | st.builds(
    Progressive, st.just("exponential"), counts
)
simples: st.SearchStrategy[Simple] = st.one_of(
    st.just(Continuous()),
    st.just(Extinction()),
    ratios,
    intervals,
    st.builds(TimeSchedule, st.sampled_from(["FT", "VT", "RT"]), times()),
    st.builds(Differential, st.sampled_from(["DRL", "DRH", "DRO"]), times()),
    progressives,
)
held: st.SearchStrategy[Schedule] = simples | st.builds(LimitedHold, simples, times())


@st.composite
def compounds(draw: st.DrawFn, children: st.SearchStrategy[Schedule]) -> Compound:
    kind = draw(st.sampled_from(COMPOUND_KINDS))
    components = tuple(draw(st.lists(children, min_size=2, max_size=4)))
    blackout = draw(st.none() | times(positive=False)) if kind in ("Mult", "Mix", "Chain", "Tand") else None
    changeover = draw(st.none() | times(positive=False)) if kind == "Conc" else None
    return Compound(kind, components, blackout, changeover)  # type: ignore[arg-type]


def _extend(children: st.SearchStrategy[Schedule]) -> st.SearchStrategy[Schedule]:
    second_order = st.builds(SecondOrder, ratios | intervals | progressives, children)
    return compounds(children) | second_order


schedules: st.SearchStrategy[Schedule] = st.recursive(held, _extend, max_leaves=12)


@EXAMPLES
@given(schedules)
def test_print_parse_print(schedule: Schedule) -> None:
    text = str(schedule)
    again = parse_schedule(text)
    assert again == schedule
    assert hash(again) == hash(schedule)
    assert str(again) == text


# --- spelling variants ----------------------------------------------------------------------------

gaps = st.sampled_from(["", " ", "  ", "\t", "\n", " \n  ", "\r\n"])
spaces = st.sampled_from([" ", "  ", "\t", "\n"])
"""Whitespace that must separate two words (a unit and 'LH', a name and 'LH')."""
UNIT_SPELLINGS = {"s": ["s", "sec", "S", "Sec"], "ms": ["ms", "msec", "MS"], "min": ["min", "MIN", "Min"]}


def _case(draw: st.DrawFn, word: str) -> str:
    return "".join(c.upper() if draw(st.booleans()) else c.lower() for c in word)


def _time(draw: st.DrawFn, time: Time) -> str:
    number = str(time)[: -len(time.unit)]
    if time.unit == "s" and draw(st.booleans()):
        return number  # a bare number is in seconds
    hyphen = draw(gaps) + "-" if draw(st.booleans()) else ""
    return number + hyphen + draw(gaps) + draw(st.sampled_from(UNIT_SPELLINGS[time.unit]))


def _arguments(draw: st.DrawFn, positional: list[str], keywords: list[tuple[str, str]]) -> str:
    keywords = draw(st.permutations(keywords))
    parts = positional + [f"{_case(draw, name)}{draw(gaps)}={draw(gaps)}{value}" for name, value in keywords]
    return (
        "("
        + draw(gaps)
        + "".join(f"{draw(gaps) + ',' + draw(gaps) if i else ''}{p}" for i, p in enumerate(parts))
        + draw(gaps)
        + ")"
    )


def _written(draw: st.DrawFn, schedule: Schedule) -> str:
    """One way the literature may write ``schedule``."""
    match schedule:
        case Continuous() | Extinction():
            return _case(draw, str(schedule))
        case Ratio(kind, responses):
            return _case(draw, kind) + draw(gaps) + str(responses)
        case Interval(kind, time) | TimeSchedule(kind, time) | Differential(kind, time):
            return _case(draw, kind) + draw(gaps) + _time(draw, time)
        case Progressive("linear", start, increment) if start == increment and draw(st.booleans()):
            return _case(draw, "PR") + draw(gaps) + str(start)
        case Progressive(series, start, increment):
            keywords = [] if start == 1 and draw(st.booleans()) else [("start", str(start))]
            if series == "linear" and not (increment == 1 and draw(st.booleans())):
                keywords.append(("increment", str(increment)))
            named = series == "exponential" or not keywords or draw(st.booleans())
            return _case(draw, "PR") + draw(gaps) + _arguments(draw, [_case(draw, series)] if named else [], keywords)
        case LimitedHold(inner, hold):
            return _written(draw, inner) + draw(spaces) + _case(draw, "LH") + draw(gaps) + _time(draw, hold)
        case Compound(kind, components, blackout, changeover):
            keywords = [
                (name, _time(draw, time)) for name, time in (("BO", blackout), ("COD", changeover)) if time is not None
            ]
            positional = [_written(draw, component) for component in components]
            return _case(draw, kind) + draw(gaps) + _arguments(draw, positional, keywords)
        case SecondOrder(outer, unit):
            return _written(draw, outer) + draw(gaps) + "(" + draw(gaps) + _written(draw, unit) + draw(gaps) + ")"
    raise AssertionError(f"no spelling for {schedule!r}")


@EXAMPLES
@given(schedules, st.data())
def test_case_and_spacing_variants_parse_to_the_same_schedule(schedule: Schedule, data: st.DataObject) -> None:
    text = _written(data.draw, schedule)
    again = parse_schedule(text)
    assert again == schedule, text
    assert str(again) == str(schedule)
