"""Merit and demerit (§2.6, Figure 2, and the values §2.6 works out; docs/model.md pitfalls P1-P2)."""

from __future__ import annotations

from fractions import Fraction

import pytest
from hypothesis import given
from hypothesis import strategies as st

from skinnerlab.language import parse_conjunction, parse_predicate
from skinnerlab.language.term import TemporalTag, Term
from skinnerlab.records import PredictorRecord
from skinnerlab.subjects.skinnerbot import demerit, merit
from skinnerlab.subjects.skinnerbot.predictor import LivePredictor
from skinnerlab.subjects.skinnerbot.reinforcer import ReinforcerState

#: r, n, M(r, n), D(r, n), to 4 decimals, worked out from §2.6's formulas.
WORKED = [
    (0, 0, 0.0000, 1.0000),
    (1, 1, 0.2000, 1.0000),
    (0, 1, 0.0000, 1.0000),
    (1, 2, 0.2062, 0.8571),
    (2, 2, 0.4125, 1.0000),
    (1, 3, 0.2028, 0.6508),
    (2, 3, 0.4056, 0.8254),
    (3, 3, 0.6083, 1.0000),
    (3, 4, 0.5297, 0.8393),
    (4, 6, 0.5361, 0.7460),
    (2, 13, 0.1399, 0.2468),
    (3, 10, 0.2647, 0.4000),
    (0, 2, 0.0, 0.7143),
    (0, 3, 0.0, 0.4762),
    (0, 4, 0.0, 0.3571),
    (0, 5, 0.0, 0.2857),
    (10, 10, 0.8825, 1.0000),
    (20, 30, 0.6406, 0.6825),
    (50, 100, 0.4941, 0.5071),
]


@pytest.mark.parametrize(("r", "n", "m", "d"), WORKED, ids=[f"r{r}-n{n}" for r, n, _, _ in WORKED])
def test_worked_values(r: int, n: int, m: float, d: float) -> None:
    assert round(merit(r, n), 4) == m
    assert round(demerit(r, n), 4) == d


def test_the_papers_three_values() -> None:
    """§2.6: 'true 6 times and followed by reward 4 times has an estimated reward rate of 0.667, and a merit of
    0.536'; 'true twice, and followed by reward each time … a merit of only 0.413'. The estimated rate is what
    both bounds close on when the same rate is sampled heavily: 4000 of 6000 gives 0.667 from each."""
    assert round(merit(4000, 6000), 3) == 0.667
    assert round(demerit(4000, 6000), 3) == 0.667
    assert merit(4, 6) < 0.667 < demerit(4, 6)
    assert round(merit(4, 6), 3) == 0.536
    # M(2, 2) = 0.4125 exactly: the paper rounds half up to 0.413 (Python's round() gives 0.412).
    assert merit(2, 2) == pytest.approx(0.413, abs=0.0005 + 1e-12)
    assert merit(4, 6) == pytest.approx(0.536111, abs=1e-6)
    assert merit(2, 2) == pytest.approx(0.4125, abs=1e-12)


def _paper_merit(r: int, n: int) -> Fraction:
    """§2.6's merit in exact rationals, written from the paper's equation, not from the package:
    M(r, n) = (r / n) · max(0.2, 1 − 1.175 / n), and 0 for n = 0."""
    if n == 0:
        return Fraction(0)
    return Fraction(r, n) * max(Fraction(1, 5), 1 - Fraction(1175, 1000) / n)


def _paper_demerit(r: int, n: int) -> Fraction:
    """§2.6's demerit in exact rationals: D(r, n) = min(1, r / n + (n − r) / (0.7 · n²)), and 1 for n = 0."""
    if n == 0:
        return Fraction(1)
    return min(Fraction(1), Fraction(r, n) + Fraction(n - r) / (Fraction(7, 10) * n * n))


def test_merit_and_demerit_match_the_papers_equations_exactly() -> None:
    """Every r ≤ n ≤ 40 against the equations in exact arithmetic (the package computes in floats)."""
    for n in range(41):
        for r in range(n + 1):
            assert merit(r, n) == pytest.approx(float(_paper_merit(r, n)), rel=1e-12, abs=1e-15), (r, n)
            assert demerit(r, n) == pytest.approx(float(_paper_demerit(r, n)), rel=1e-12, abs=1e-15), (r, n)


@pytest.mark.parametrize(("r", "n", "m", "d"), WORKED, ids=[f"r{r}-n{n}" for r, n, _, _ in WORKED])
def test_the_worked_table_agrees_with_the_equations(r: int, n: int, m: float, d: float) -> None:
    """The hand-worked WORKED table and the exact equations agree, so neither can drift on its own."""
    assert round(float(_paper_merit(r, n)), 4) == m
    assert round(float(_paper_demerit(r, n)), 4) == d


def test_constants_order_the_three_cases() -> None:
    """§2.6: 'The constants in the merit equation were chosen so that M(4,6) > M(2,2) > M(2,3).'"""
    assert merit(4, 6) > merit(2, 2) > merit(2, 3)
    assert merit(2, 3) == pytest.approx(0.405556, abs=1e-6)


@pytest.mark.parametrize("r", [0, 1, 5])
def test_no_samples_means_merit_0_and_demerit_1(r: int) -> None:
    """§2.6 'For n = 0 the merit is defined to be 0 and the demerit 1' (docs/model.md P1: a port had
    these the wrong way round)."""
    assert merit(r, 0) == 0.0
    assert demerit(r, 0) == 1.0
    assert isinstance(merit(r, 0), float)
    assert isinstance(demerit(r, 0), float)


def test_float_division() -> None:
    """Pitfall 12.2: ``r / n`` on integers must not truncate."""
    assert merit(1, 3) == pytest.approx((1 / 3) * (1 - 1.175 / 3), rel=1e-12)
    assert merit(1, 3) > 0.2
    assert demerit(1, 3) == pytest.approx(1 / 3 + 2 / (0.7 * 9), rel=1e-12)
    assert merit(2, 3) == pytest.approx((2 / 3) * (1 - 1.175 / 3), rel=1e-12)
    for value in (merit(1, 3), demerit(1, 3), merit(3, 7), demerit(3, 7)):
        assert isinstance(value, float)


def test_the_floor_binds_only_at_n_1() -> None:
    """max(0.2, 1 − 1.175/n): the 0.2 floor binds only for n < 1.469, i.e. n = 1."""
    assert merit(1, 1) == pytest.approx(0.2)
    for n in range(2, 50):
        assert merit(n, n) == pytest.approx(1 - 1.175 / n, rel=1e-12)


@pytest.mark.parametrize("rate", [0.0, 0.25, 0.5, 0.75, 1.0])
def test_both_converge_to_the_rate(rate: float) -> None:
    """§2.6: 'As n approaches ∞, merit and demerit both converge to r/n.'"""
    gaps = []
    for n in (100, 1_000, 10_000, 1_000_000):
        r = round(rate * n)
        assert merit(r, n) <= r / n <= demerit(r, n)
        assert r / n - merit(r, n) <= 1.175 / n + 1e-15
        assert demerit(r, n) - r / n <= 1 / (0.7 * n) + 1e-15
        gaps.append(demerit(r, n) - merit(r, n))
    assert gaps == sorted(gaps, reverse=True)
    assert gaps[-1] < 2e-6
    assert merit(round(rate * 1_000_000), 1_000_000) == pytest.approx(rate, abs=2e-6)
    assert demerit(round(rate * 1_000_000), 1_000_000) == pytest.approx(rate, abs=2e-6)


@given(st.integers(min_value=0, max_value=10_000).flatmap(lambda n: st.tuples(st.integers(0, n), st.just(n))))
def test_merit_and_demerit_bound_the_rate(pair: tuple[int, int]) -> None:
    """Merit is a lower and demerit an upper bound on the reward rate, both within 0..1."""
    r, n = pair
    m, d = merit(r, n), demerit(r, n)
    assert 0.0 <= m <= d <= 1.0
    if n:
        assert m <= r / n <= d


@given(
    st.integers(min_value=0, max_value=5_000).flatmap(lambda n: st.tuples(st.integers(0, n), st.just(n))),
    st.sampled_from(["created", "deleted", "snapshot"]),
)
def test_a_predictor_record_gives_merit_and_demerit_to_six_places(pair: tuple[int, int], event: str) -> None:
    """The trace's record of a predictor: its counts, and its merit and demerit rounded to six places."""
    r, n = pair
    water = parse_predicate("RECEIVE(water)")
    state = ReinforcerState(water, 0, "primary", 0, frozenset({Term(water, TemporalTag.NOW)}))
    predictor = LivePredictor(7, state, parse_conjunction("HEAR(pump) & GOTO(dispenser)"), 0)
    predictor.successes, predictor.applications = r, n
    record = predictor.record(12, event, "why")  # type: ignore[arg-type]
    assert record == PredictorRecord(
        t=12,
        event=event,  # type: ignore[arg-type]
        id=7,
        text="RECEIVE(water) ← HEAR(pump) & GOTO(dispenser)",
        consequent="RECEIVE(water)",
        applications=n,
        successes=r,
        merit=round(merit(r, n), 6),
        demerit=round(demerit(r, n), 6),
        reason="why",
    )
