"""Every duration draw is total: a whole number of steps for any rule the loader lets through.

Issue 10, item 8: ``geometric(p)`` with p below ~1e-16 validated and then crashed the run with a
ZeroDivisionError in the draw. The values now refuse such p, and the draw caps what it cannot compute.
"""

from __future__ import annotations

import math
import random

import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from skinnerlab.engine.variables import MAX_DRAWN_STEPS, VariableDrawer, draw_duration
from skinnerlab.language.expression import MIN_GEOMETRIC_P, Fixed, Geometric, Uniform, VariableDuration
from skinnerlab.language.limits import MAX_INTEGER


class _Extreme(random.Random):
    """A generator whose every ``random()`` is the largest float below 1: the longest geometric draw."""

    def random(self) -> float:
        return 1.0 - 2.0**-53


def _unchecked_geometric(p: float) -> Geometric:
    """A Geometric holding any float, as if built around its validation (the draw must still be total)."""
    value = object.__new__(Geometric)
    object.__setattr__(value, "p", p)
    return value


@settings(max_examples=300, deadline=None)
@given(st.floats(MIN_GEOMETRIC_P, 1.0), st.integers(0, 2**32))
def test_a_geometric_draw_is_a_whole_number_of_steps(p: float, seed: int) -> None:
    steps = draw_duration(Geometric(p), random.Random(seed), {})
    assert isinstance(steps, int) and 1 <= steps <= MAX_DRAWN_STEPS


def test_the_longest_geometric_draw_at_the_smallest_chance_is_finite() -> None:
    steps = draw_duration(Geometric(MIN_GEOMETRIC_P), _Extreme(), {})
    assert steps == 1 + int(math.log(2.0**-53) / math.log(1.0 - MIN_GEOMETRIC_P))
    assert 10**10 < steps < 10**11


@pytest.mark.parametrize("p", [1e-17, 1e-300, 5e-324, 0.0, -0.5, float("nan"), float("-inf")])
def test_a_geometric_draw_of_a_chance_the_loader_refuses_is_capped_not_an_error(p: float) -> None:
    for rng in (random.Random(1), _Extreme()):
        assert draw_duration(_unchecked_geometric(p), rng, {}) == MAX_DRAWN_STEPS


@settings(max_examples=100, deadline=None)
@given(st.floats(MIN_GEOMETRIC_P, 0.999), st.integers(0, 2**32))
def test_the_geometric_draw_is_unchanged_for_valid_chances(p: float, seed: int) -> None:
    # The same formula and the same use of the generator as before, so traces keep their bytes.
    expected_rng = random.Random(seed)
    expected = 1 + int(math.log(1.0 - expected_rng.random()) / math.log(1.0 - p))
    rng = random.Random(seed)
    assert draw_duration(Geometric(p), rng, {}) == expected
    assert rng.random() == expected_rng.random()


@pytest.mark.parametrize(
    "duration",
    [Fixed(0), Fixed(MAX_INTEGER), Uniform(0, MAX_INTEGER), Uniform(MAX_INTEGER, MAX_INTEGER), Geometric(1.0)],
)
def test_durations_at_the_limits_draw(duration: Fixed | Uniform | Geometric) -> None:
    steps = draw_duration(duration, random.Random(0), {})
    assert 0 <= steps <= MAX_DRAWN_STEPS


def test_a_variable_duration_is_capped() -> None:
    assert draw_duration(VariableDuration("delay"), random.Random(0), {"delay": str(10**30)}) == MAX_DRAWN_STEPS
    assert draw_duration(VariableDuration("delay"), random.Random(0), {"delay": "7"}) == 7


def test_trial_variables_drawn_from_durations_at_the_limits() -> None:
    drawer = VariableDrawer({"wait": Uniform(MAX_INTEGER - 1, MAX_INTEGER)}, random.Random(3))
    assert int(drawer.draw()["wait"]) in (MAX_INTEGER - 1, MAX_INTEGER)
