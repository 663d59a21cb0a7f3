"""Properties of the schedule state machines over arbitrary response sequences (hypothesis): FR n
reinforces exactly every n-th response, EXT never, FT regardless of responses, DRL never sooner than
t after the last response, VI's and VR's means hold, and the same seed gives the same times."""

from __future__ import annotations

import math
import random
from fractions import Fraction

from hypothesis import given, settings
from hypothesis import strategies as st

from skinnerlab.engine.schedule_intervals import GeometricDraw, Progression, fleshler_hoffman, richardson_roberts
from skinnerlab.engine.schedules import start
from skinnerlab.language.schedule import (
    Compound,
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

SECOND = Time(Fraction(1))
presses = st.lists(st.booleans(), min_size=1, max_size=300)


def t(seconds: int) -> Time:
    """A time of whole seconds."""
    return Time(Fraction(seconds))


def reinforced(schedule: Schedule, pressed: list[bool], seed: int = 0, **options: object) -> list[int]:
    """The steps (1, 2, ...) at which ``schedule`` reinforces, responding where ``pressed`` is True."""
    state = start(schedule, step=SECOND, rng=random.Random(seed), **options)  # type: ignore[arg-type]
    return [k for k, press in enumerate(pressed, 1) if state.step(0 if press else None)]


@given(st.integers(1, 12), presses)
def test_fr_reinforces_exactly_every_nth_response(n: int, pressed: list[bool]) -> None:
    response_steps = [k for k, press in enumerate(pressed, 1) if press]
    assert reinforced(Ratio("FR", n), pressed) == response_steps[n - 1 :: n]


@given(presses, st.integers(0, 2**32))
def test_ext_never_reinforces(pressed: list[bool], seed: int) -> None:
    assert reinforced(Extinction(), pressed, seed) == []


@given(st.integers(1, 20), presses)
def test_ft_reinforces_every_t_steps_regardless_of_responses(interval: int, pressed: list[bool]) -> None:
    assert reinforced(TimeSchedule("FT", t(interval)), pressed) == list(range(interval, len(pressed) + 1, interval))


@given(st.integers(1, 15), presses)
def test_drl_reinforces_exactly_the_responses_at_least_t_after_the_last(interval: int, pressed: list[bool]) -> None:
    times = reinforced(Differential("DRL", t(interval)), pressed)
    previous, expected = 0, []
    for k, press in enumerate(pressed, 1):
        if press:
            if k - previous >= interval:
                expected.append(k)
            previous = k
    assert times == expected


@given(st.integers(1, 20), presses)
def test_fi_never_reinforces_sooner_than_its_interval_after_the_last_reinforcer(
    interval: int, pressed: list[bool]
) -> None:
    times = reinforced(Interval("FI", t(interval)), pressed)
    assert all(b - a >= interval for a, b in zip([0, *times], times, strict=False))
    assert all(pressed[k - 1] for k in times)


@settings(max_examples=60)
@given(st.integers(1, 120), st.integers(1, 40))
def test_a_fleshler_hoffman_progression_has_its_mean_exactly_and_no_empty_value(mean: int, count: int) -> None:
    values = fleshler_hoffman(mean, count)
    assert len(values) == count
    assert sum(values) == mean * count
    assert min(values) >= 1
    assert list(values) == sorted(values)


def test_a_fleshler_hoffman_progression_rounds_the_formula() -> None:
    # each value is within one step (plus what raising empty values to 1 takes) of the exact formula
    mean, count = 60, 20
    exact = [
        mean
        * (1 + math.log(count) + (count - n) * math.log(count - n or 1) - (count - n + 1) * math.log(count - n + 1))
        for n in range(1, count + 1)
    ]
    assert all(abs(v - e) < 1 for v, e in zip(fleshler_hoffman(mean, count), exact, strict=True))


@settings(max_examples=30, deadline=None)
@given(st.integers(1, 60), st.integers(1, 20), st.integers(0, 2**32))
def test_vi_mean_interval_is_exact_over_every_cycle(mean: int, count: int, seed: int) -> None:
    # responding at every step, the intervals between reinforcers are the drawn intervals; over whole
    # cycles of the progression their mean is the schedule's mean
    cycles = 3
    pressed = [True] * (mean * count * cycles)
    times = reinforced(Interval("VI", t(mean)), pressed, seed, progression=count)
    assert len(times) == count * cycles
    assert times[-1] == mean * count * cycles
    gaps = [b - a for a, b in zip([0, *times], times, strict=False)]
    assert sorted(gaps[:count]) == list(fleshler_hoffman(mean, count))


@settings(max_examples=20, deadline=None)
@given(st.integers(2, 30), st.integers(0, 2**32))
def test_exponential_vi_mean_interval_converges(mean: int, seed: int) -> None:
    draws = GeometricDraw(mean, random.Random(seed))
    n = 20_000
    sample = [draws.draw() for _ in range(n)]
    # geometric with p = 1/mean: variance (1 - p)/p², so the sample mean's sd is below mean/sqrt(n)
    assert abs(sum(sample) / n - mean) < 5 * mean / math.sqrt(n)
    assert min(sample) >= 1


@settings(max_examples=20, deadline=None)
@given(st.integers(2, 30), st.integers(0, 2**32))
def test_ri_mean_interval_converges(mean: int, seed: int) -> None:
    pressed = [True] * (mean * 2000)
    times = reinforced(Interval("RI", t(mean)), pressed, seed)
    n = len(times)
    assert abs(times[-1] / n - mean) < 6 * mean / math.sqrt(n)


@settings(max_examples=30, deadline=None)
@given(st.integers(1, 30), st.integers(1, 20), st.integers(0, 2**32))
def test_vr_mean_ratio_is_exact_over_every_cycle(mean: int, count: int, seed: int) -> None:
    pressed = [True] * (mean * count * 2)
    times = reinforced(Ratio("VR", mean), pressed, seed, progression=count)
    assert len(times) == 2 * count
    assert times[-1] == len(pressed)


@given(st.lists(st.integers(1, 9), min_size=1, max_size=9), st.integers(0, 2**32))
def test_a_progression_draws_every_value_once_per_cycle(values: list[int], seed: int) -> None:
    progression = Progression(tuple(values), random.Random(seed))
    for _ in range(3):
        assert sorted(progression.draw() for _ in values) == sorted(values)


def test_the_richardson_roberts_series() -> None:
    assert [richardson_roberts(n) for n in range(1, 19)] == [
        1, 2, 4, 6, 9, 12, 15, 20, 25, 32, 40, 50, 62, 77, 95, 118, 145, 178,
    ]  # fmt: skip
    assert all(richardson_roberts(n) == round(5 * math.exp(0.2 * n)) - 5 for n in range(1, 60))


@given(st.integers(1, 5), st.integers(0, 5), presses)
def test_pr_linear_reinforces_at_the_growing_ratios(first: int, increment: int, pressed: list[bool]) -> None:
    response_steps = [k for k, press in enumerate(pressed, 1) if press]
    expected, needed, ratio = [], first, first
    for number, k in enumerate(response_steps, 1):
        if number == needed:
            expected.append(k)
            ratio += increment
            needed += ratio
    assert reinforced(Progressive("linear", first, increment), pressed) == expected


SCHEDULES: list[Schedule] = [
    Ratio("VR", 5),
    Ratio("RR", 4),
    Interval("VI", t(8)),
    Interval("RI", t(6)),
    TimeSchedule("VT", t(7)),
    TimeSchedule("RT", t(9)),
    LimitedHold(Interval("VI", t(6)), t(3)),
    Compound("Mix", (Ratio("VR", 3), Interval("VI", t(5))), blackout=t(2)),
    Compound("Conc", (Interval("VI", t(5)), Ratio("RR", 3)), changeover_delay=t(2)),
    Compound("Chain", (Ratio("RR", 2), Interval("RI", t(4)))),
    SecondOrder(Ratio("VR", 3), Interval("VI", t(3))),
]


@settings(deadline=None)
@given(st.sampled_from(SCHEDULES), presses, st.integers(0, 2**32), st.sampled_from(["fleshler-hoffman", "exponential"]))
def test_the_same_seed_gives_the_same_reinforcement_times(
    schedule: Schedule, pressed: list[bool], seed: int, variable: str
) -> None:
    first = reinforced(schedule, pressed, seed, variable=variable)
    assert reinforced(schedule, pressed, seed, variable=variable) == first


def test_different_seeds_give_different_times() -> None:
    pressed = [True] * 400
    runs = {tuple(reinforced(Interval("VI", t(10)), pressed, seed)) for seed in range(5)}
    assert len(runs) > 1


@given(st.lists(st.sampled_from([None, 0, 1]), min_size=1, max_size=200), st.integers(1, 6))
def test_conc_never_reinforces_a_response_within_the_cod_of_a_changeover(
    operanda: list[int | None], delay: int
) -> None:
    schedule = Compound("Conc", (Ratio("FR", 1), Ratio("FR", 1)), changeover_delay=t(delay))
    state = start(schedule, step=SECOND, rng=random.Random(0))
    last, changeover = None, None
    for k, operandum in enumerate(operanda, 1):
        delivered = state.step(operandum)
        if operandum is None:
            assert not delivered
            continue
        if last is not None and operandum != last:
            changeover = k
        last = operandum
        blocked = changeover is not None and k - changeover < delay
        assert delivered == (not blocked)
