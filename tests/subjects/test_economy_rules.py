"""The two readings measured for DMTS's predictor economy (issue 13 §4; docs/experiments.md), each under both values:
``creation_min_merit`` (a floor on a candidate's merit at creation, §2.6 has none) and ``deletion.cooldown_rule_1``
(rule 1's deletions cool down as rules 2 and 3 do, docs/model.md R20). Driven step by step in bot_support's tiny
world, as tests/subjects/test_learning_rules.py."""

from __future__ import annotations

import pytest
from bot_support import Driver, make_bot

from skinnerlab.parameters import SkinnerbotParameters
from skinnerlab.subjects.skinnerbot.merit import merit

pytestmark = pytest.mark.usefixtures("picks_on_tie")

PRESS_RULE = "RECEIVE(water) ← PRESS(bar)"


def _press(driver: Driver, *, reward: bool) -> None:
    """PRESS(bar) now, the reward (or none) at the next step, then a quiet pause."""
    driver.step("", "PRESS(bar)")
    driver.step("", "GOTO(a)", reward=reward)
    driver.idle(10)


def test_the_defaults_keep_todays_behaviour() -> None:
    defaults = SkinnerbotParameters()
    assert defaults.creation_min_merit == 0.0
    assert defaults.deletion.cooldown_rule_1 is False


@pytest.mark.parametrize(("floor", "at_first"), [(0.0, True), (0.25, False)])
def test_a_floor_on_merit_waits_for_a_second_reward(floor: float, at_first: bool) -> None:
    """A lone press rewarded once has merit M(1, 1) = 0.2: made a predictor at once without a floor; with a floor
    of 0.25 (above any M(1, n)) only at the second rewarded press, at M(2, 2) = 0.4125."""
    driver = Driver(make_bot(quiet=True, max_terms=1, creation_min_merit=floor))
    _press(driver, reward=True)
    assert (PRESS_RULE in driver.live()) is at_first
    assert merit(1, 1) < 0.25 < merit(2, 2)
    _press(driver, reward=True)
    assert PRESS_RULE in driver.live()
    created = [r for r in driver.predictor_records("created") if r.text == PRESS_RULE]
    assert len(created) == 1
    assert (created[0].t == 1) is at_first  # the first reward is at step 1, the second at step 13


@pytest.mark.parametrize("floor", [0.0, 0.25])
def test_with_a_floor_no_candidate_below_it_is_made_a_predictor(floor: float) -> None:
    """Each predictor's conjunction, read in the table the step it was made, has a merit of at least the floor;
    without one, this run makes predictors below 0.25 (so the floor has something to refuse)."""
    driver = Driver(make_bot(quiet=True, max_terms=2, creation_min_merit=floor))
    seen: set[int] = set()
    merits: list[float] = []

    def step(percepts: str, action: str, *, reward: bool = False) -> None:
        driver.step(percepts, action, reward=reward)
        for p in driver.bot.predictors():
            if p.id not in seen:
                seen.add(p.id)
                merits.append(driver.state().merit_of(driver.bot.registry, p.conjunction))

    for reward in (True, False, True, True, False, True):
        step("SEE(light)" if reward else "", "PRESS(bar)")
        step("", "GOTO(a)", reward=reward)
        for _ in range(10):
            step("", "GOTO(b)")
    assert merits
    assert all(m >= floor for m in merits), merits
    assert any(m < 0.25 for m in merits) is (floor == 0.0), merits


@pytest.mark.parametrize(("cooled", "again"), [(False, True), (True, False)])
def test_rule_1_deletions_cool_down_only_when_asked(cooled: bool, again: bool) -> None:
    """PRESS(bar) is made a predictor at the first reward, deleted by rule 1 after its false alarms, and is the best
    candidate at the next unexpected reward: proposed again at once by default, passed over within the cooldown
    when rule 1's deletions cool down."""
    driver = Driver(make_bot(quiet=True, max_terms=1, deletion={"cooldown": 500, "cooldown_rule_1": cooled}))
    _press(driver, reward=True)
    assert driver.live() == [PRESS_RULE]
    for _ in range(10):
        if PRESS_RULE not in driver.live():
            break
        _press(driver, reward=False)
    [deleted] = [r for r in driver.deleted() if r.text == PRESS_RULE]
    assert deleted.reason.startswith("rule 1")
    before = len(driver.predictor_records("created"))
    _press(driver, reward=True)
    made = [r.text for r in driver.predictor_records("created")[before:]]
    assert (PRESS_RULE in made) is again
