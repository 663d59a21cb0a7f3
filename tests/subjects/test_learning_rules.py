"""The skinnerbot's learning rules, one per test, driven step by step through Skinnerbot.act
(§2.3-§2.6, §2.1.2, §3.1; docs/model.md readings R4, R6-R12, R14, R20, R24 and pitfalls P3, P4,
P7, P8).

The world is tiny (bot_support): actions GOTO(a), GOTO(b), PRESS(bar); primary reinforcer
RECEIVE(water). A step's action is forced where the test needs to know which terms hold; the
reward at step T follows what held at T−1. Most tests keep NOT(reinforced) out of the
conjunctions (persistence 0, ``quiet``) so that the candidates are few and known.
"""

from __future__ import annotations

import random
from collections import Counter

import pytest
from bot_support import (
    ACTIONS,
    CONTEXT,
    GOTO_A,
    GOTO_B,
    PRESS_BAR,
    WATER,
    C,
    Driver,
    P,
    make_bot,
    teach_pair,
    text_of,
)

from skinnerlab.language import parse_term
from skinnerlab.parameters import PredictorsParameters
from skinnerlab.subjects import Observation
from skinnerlab.subjects.skinnerbot import NOT_REINFORCED, PredictorsSubject
from skinnerlab.subjects.skinnerbot.conjunctions import NULL

#: Every test runs with one pick on a tie (the default) and with §2.6's two (tests/subjects/conftest.py); a
#: scenario that needs two predictors from one tie says so by passing ``picks_on_tie=2`` itself.
pytestmark = pytest.mark.usefixtures("picks_on_tie")

#: A scenario that needs two predictors from one tie (SEE(light) and PRESS(bar) at the first, lit press) runs
#: with two picks only; test_one_pick_makes_one_of_two_tied_predictors is what one pick does there.
TWO_PICKS = pytest.mark.parametrize("picks_on_tie", [2], indirect=True, ids=["picks2"])

PRESS_RULE = "RECEIVE(water) ← PRESS(bar)"
LIGHT_RULE = "RECEIVE(water) ← SEE(light)"


def _press_learner(seed: int = 0, **parameters: object) -> Driver:
    """A fresh learner whose first, unexpected reward follows a lone PRESS(bar): the one term that
    held, so ``RECEIVE(water) ← PRESS(bar)`` is the one predictor created."""
    driver = Driver(make_bot(seed, quiet=True, **parameters))
    driver.step("", "PRESS(bar)")
    driver.step("", "GOTO(a)", reward=True)
    assert driver.live() == [PRESS_RULE]
    return driver


def _press(driver: Driver, *, reward: bool, light: bool = False) -> None:
    """PRESS(bar) now, the reward (or none) at the next step."""
    driver.step("SEE(light)" if light else "", "PRESS(bar)")
    driver.step("", "GOTO(a)", reward=reward)


# -- creation (§2.6) -------------------------------------------------------------------------------


def test_creation_only_when_the_reinforcer_has_just_been_received() -> None:
    driver = Driver(make_bot(quiet=True))
    for percepts, action in [("SEE(light)", "PRESS(bar)"), ("", "GOTO(a)"), ("HEAR(pump)", "GOTO(b)")] * 4:
        driver.step(percepts, action)
    assert driver.created() == []
    assert driver.bot.predictors() == []
    driver.step("HEAR(pump)", "GOTO(a)")
    driver.step("", "GOTO(b)", reward=True)
    records = driver.predictor_records("created")
    assert records and {r.t for r in records} == {driver.t - 1}
    assert {r.reason for r in records} == {"unexpected reward"}
    assert {r.consequent for r in records} == {"RECEIVE(water)"}


def test_creation_only_after_an_unexpected_reward_or_a_false_alarm(picks_on_tie: int) -> None:
    """A reward the predictors expected, with no false alarm since the last one, creates nothing;
    one false alarm makes the next reward create predictors (§2.6): of the two tied best (M(1, 1) =
    0.2 each, one term each), both with two picks, one of them with one."""
    driver = _press_learner()
    assert driver.predictor_records("created")[0].reason == "unexpected reward"
    driver.idle(10)
    for _ in range(3):
        _press(driver, reward=True)
        assert driver.created(driver.t - 1) == []
        driver.idle(10)
    assert driver.predictor(PRESS_RULE).successes == 3
    _press(driver, reward=False)  # the false alarm
    assert driver.created() == [PRESS_RULE]
    driver.idle(10)
    _press(driver, reward=True)
    records = driver.predictor_records("created", driver.t - 1)
    # PRESS(bar), the best, is taken; the next best tie, and picks_on_tie of them are picked
    tied = {"RECEIVE(water) ← GOTO(b):past", "RECEIVE(water) ← GOTO(b):prev"}
    texts = [r.text for r in records]
    assert len(texts) == len(set(texts)) == picks_on_tie
    assert set(texts) <= tied
    assert {r.reason for r in records} == {"after a false alarm"}


def test_candidates_are_conjunctions_that_held_at_the_previous_step() -> None:
    """Only conjunctions that would have predicted the reward just received become predictors: a
    conjunction with a better merit that did not hold is passed over."""
    driver = _press_learner()
    driver.idle(10)
    for _ in range(3):  # expected rewards: no creation, but SEE(light) scores 3 of 3
        _press(driver, reward=True, light=True)
        driver.idle(10)
    state, registry = driver.state(), driver.bot.registry
    light = registry.single(parse_term("SEE(light)"))
    assert state.merit_of(registry, light) == pytest.approx(0.608333, abs=1e-6)  # M(3, 3)
    driver.step("HEAR(pump)", "GOTO(a)")
    driver.step("", "GOTO(b)", reward=True)  # unexpected: PRESS(bar) did not hold
    held = driver.bot.memory.retrospective_terms()
    assert held == {parse_term(t) for t in ("HEAR(pump)", "GOTO(a)", "GOTO(b):prev", "GOTO(b):past")}
    created = driver.predictor_records("created", driver.t - 1)
    assert [r.text for r in created] == ["RECEIVE(water) ← HEAR(pump)"]  # M(1, 1) = 0.2, the top
    assert created[0].reason == "unexpected reward"
    for predictor in driver.bot.predictors():
        if predictor.created == driver.t - 1:
            assert predictor.conjunction.term_set <= held
    assert LIGHT_RULE not in driver.live()


def _three_way_tie(seed: int, picks: int) -> list[str]:
    """SEE(light), HEAR(pump) and PRESS(bar) held before the first reward; their pairs and triple
    are in the table too (white-box), all at r = n = 1: seven conjunctions tied at M(1, 1) = 0.2."""
    driver = Driver(make_bot(seed, quiet=True, picks_on_tie=picks))
    state, registry = driver.state(), driver.bot.registry
    for text in (
        "SEE(light) & HEAR(pump)",
        "SEE(light) & PRESS(bar)",
        "HEAR(pump) & PRESS(bar)",
        "SEE(light) & HEAR(pump) & PRESS(bar)",
    ):
        state.add_larger(registry, C(text))
    driver.step("SEE(light) HEAR(pump)", "PRESS(bar)")
    driver.step("", "GOTO(a)", reward=True)
    scores = {round(state.merit_of(registry, c), 6) for c in [*state.larger] if len(c) > 1}
    assert scores == {0.2}
    return driver.created()


SINGLES = {"RECEIVE(water) ← SEE(light)", "RECEIVE(water) ← HEAR(pump)", "RECEIVE(water) ← PRESS(bar)"}


def test_ties_go_to_the_fewest_terms_and_two_are_picked_at_random() -> None:
    """§2.6: 'If several conjunctions are tied for top score, the ones with the fewest number of
    terms are selected. If there are still several candidates, two are chosen at random'
    (docs/model.md P7: not one)."""
    picked = Counter()
    for seed in range(20):
        created = _three_way_tie(seed, picks=2)
        assert len(created) == 2
        assert len(set(created)) == 2
        assert set(created) <= SINGLES  # no pair or triple, though tied on merit
        picked[frozenset(created)] += 1
    assert len(picked) == 3  # every pair of the three singles is drawn by some seed


def test_one_pick_on_a_tie_with_picks_on_tie_1() -> None:
    picked = Counter()
    for seed in range(20):
        created = _three_way_tie(seed, picks=1)
        assert len(created) == 1
        assert set(created) <= SINGLES
        picked[created[0]] += 1
    assert set(picked) == SINGLES


def test_a_single_top_candidate_makes_a_single_predictor() -> None:
    """docs/model.md R20: pick min(picks_on_tie, k) of the k tied candidates: one here, with one pick or two."""
    driver = _press_learner()
    assert len(driver.created()) == 1


def test_a_conjunction_already_a_predictor_is_not_created_twice() -> None:
    """Pitfall 12.3: PRESS(bar) has the top merit at the reward after a false alarm, but it is a
    predictor already, so the new predictors are the next best; and it is listed once."""
    driver = _press_learner()
    driver.idle(10)
    for _ in range(3):
        _press(driver, reward=True)
        driver.idle(10)
    _press(driver, reward=False)
    driver.idle(10)
    _press(driver, reward=True)
    state, registry = driver.state(), driver.bot.registry
    held = [
        c for c in [NULL, *registry.singles(), *state.larger] if c.term_set <= driver.bot.memory.retrospective_terms()
    ]
    best = max(
        (c for c in held if c is not NULL and state.holds_in_table(c)), key=lambda c: state.merit_of(registry, c)
    )
    assert best == C("PRESS(bar)")
    assert driver.created().count(PRESS_RULE) == 1
    assert PRESS_RULE not in driver.created(driver.t - 1)
    texts = driver.live()
    assert len(texts) == len(set(texts))
    press = driver.predictor(PRESS_RULE)
    assert state.predictors.count(press) == 1
    assert driver.bot.by_conjunction[press.conjunction] == [press]


# -- deletion (§2.6; docs/model.md R8, P4) ---------------------------------------------------------


def test_rule_1_a_false_alarm_with_a_low_demerit_deletes() -> None:
    """Default minimum demerit 0.3: a never-successful predictor survives false alarms 1-4
    (D(0, 4) = 0.357) and goes at the 5th (D(0, 5) = 0.286) (docs/model.md R8)."""
    driver = _press_learner()
    press = driver.predictor(PRESS_RULE)
    for alarm in range(1, 5):
        _press(driver, reward=False)
        assert press.alive, alarm
        assert driver.deleted() == []
    assert press.demerit == pytest.approx(0.357143, abs=1e-6)
    _press(driver, reward=False)
    assert not press.alive
    [record] = driver.deleted()
    assert record.text == PRESS_RULE
    assert record.t == driver.t - 1  # the step at which the false alarm was judged
    assert record.reason.startswith("rule 1")
    assert (record.applications, record.successes) == (5, 0)
    assert record.demerit == pytest.approx(0.285714, abs=1e-6)
    assert PRESS_RULE not in driver.live()


def test_rule_1_spares_a_demerit_above_the_minimum() -> None:
    """With the minimum at 0.25, D(0, 5) = 0.286 is above it; D(0, 6) = 0.238 is not."""
    driver = _press_learner(deletion={"false_alarm_demerit": 0.25})
    press = driver.predictor(PRESS_RULE)
    for _ in range(5):
        _press(driver, reward=False)
    assert press.alive
    assert press.demerit == pytest.approx(0.285714, abs=1e-6)
    _press(driver, reward=False)
    assert not press.alive
    assert driver.deleted()[0].demerit == pytest.approx(0.238095, abs=1e-6)
    assert driver.deleted()[0].reason.startswith("rule 1")


def _water_deletions(driver: Driver) -> list:
    """The deletions of water predictors (SEE(light), once acquired, has predictors of its own)."""
    return [r for r in driver.deleted() if r.consequent == "RECEIVE(water)"]


def test_one_pick_makes_one_of_two_tied_predictors() -> None:
    """At the first, lit press SEE(light) and PRESS(bar) tie (M(1, 1) = 0.2, one term each, §2.6): two picks
    make both (the scenarios marked TWO_PICKS start so), one pick makes one of them, either by the draw."""
    made = Counter()
    for seed in range(12):
        one = Driver(make_bot(seed, quiet=True, picks_on_tie=1))
        _press(one, reward=True, light=True)
        assert len(one.live()) == 1
        made[one.live()[0]] += 1
        two = Driver(make_bot(seed, quiet=True, picks_on_tie=2))
        _press(two, reward=True, light=True)
        assert sorted(two.live()) == sorted([PRESS_RULE, LIGHT_RULE])
    assert set(made) == {PRESS_RULE, LIGHT_RULE}


def _displacement(minimum: int) -> tuple[Driver, list[tuple[int, int, bool]]]:
    """PRESS(bar) and SEE(light) both predict water; PRESS(bar) then gives two false alarms
    (unlit presses) and both succeed at every lit press. Returns, per lit press, the weak
    predictor's applications, successes and whether it is alive."""
    driver = Driver(make_bot(quiet=True, deletion={"displace_min_applications": minimum}))
    _press(driver, reward=True, light=True)
    assert sorted(driver.live()) == sorted([PRESS_RULE, LIGHT_RULE])
    weak, strong = driver.predictor(PRESS_RULE), driver.predictor(LIGHT_RULE)
    _press(driver, reward=False)
    _press(driver, reward=False)
    history = []
    for _ in range(9):
        _press(driver, reward=True, light=True)
        history.append((weak.applications, weak.successes, weak.alive))
        assert strong.alive and strong.successes == strong.applications
    return driver, history


@TWO_PICKS
def test_rule_2_a_confidently_worse_predictor_is_displaced() -> None:
    """At a correct prediction, a predictor whose demerit is below another successful predictor's
    merit goes: at the 6th lit press D(6, 8) = 0.795 < M(6, 6) = 0.804 (at the 5th, D(5, 7) =
    0.773 > M(5, 5) = 0.765)."""
    driver, history = _displacement(5)
    assert history[:5] == [(3, 1, True), (4, 2, True), (5, 3, True), (6, 4, True), (7, 5, True)]
    assert history[5] == (8, 6, False)
    [record] = _water_deletions(driver)
    assert record.text == PRESS_RULE
    assert record.reason.startswith("rule 2")
    assert record.demerit == pytest.approx(0.794643, abs=1e-6)
    assert (record.applications, record.successes) == (8, 6)


@TWO_PICKS
def test_rule_2_waits_for_the_minimum_number_of_applications() -> None:
    """With a minimum of 10 applications the weak predictor survives the 6th and 7th lit presses,
    though its demerit is already below the other's merit (D(7, 9) = 0.813 < M(7, 7) = 0.832),
    and goes at the 8th, its 10th application (docs/model.md R8)."""
    driver, history = _displacement(10)
    assert history[5] == (8, 6, True)
    assert history[6] == (9, 7, True)
    assert history[7] == (10, 8, False)
    [record] = _water_deletions(driver)
    assert record.text == PRESS_RULE
    assert record.reason.startswith("rule 2")
    assert (record.applications, record.successes) == (10, 8)


@TWO_PICKS
@pytest.mark.parametrize(("cooldown", "again"), [(500, False), (0, True)])
def test_a_displaced_conjunction_is_not_proposed_again_at_once(cooldown: int, again: bool) -> None:
    """docs/model.md R20: no churn. After rule 2 displaced PRESS(bar), it is the best candidate not already a
    predictor at the next creation (single terms only, max_terms = 1), but within the cooldown
    it is passed over."""
    driver = Driver(make_bot(quiet=True, max_terms=1, deletion={"cooldown": cooldown}))
    _press(driver, reward=True, light=True)
    _press(driver, reward=False)
    _press(driver, reward=False)
    for _ in range(6):
        _press(driver, reward=True, light=True)
    assert [(r.text, r.reason[:6]) for r in _water_deletions(driver)] == [(PRESS_RULE, "rule 2")]
    driver.step("SEE(light)", "GOTO(a)")
    driver.step("", "GOTO(a)")  # a false alarm of SEE(light)
    _press(driver, reward=True, light=True)
    created = driver.created(driver.t - 1)
    assert len(created) == 1
    assert (created == [PRESS_RULE]) is again


def _subset_case(preset: object = None, **deletion: object) -> tuple[Driver, int, int]:
    """SEE(light) and PRESS(bar) become predictors at the first reward; after one unlit false
    alarm the pair SEE(light) & PRESS(bar) (kept in the table from the start, white-box) is the
    best new candidate and becomes a third predictor. Returns the driver and the ids of the
    SEE(light) and the pair predictors (``preset``, if given, is the learner's preset)."""
    driver = Driver(make_bot(quiet=True, deletion=deletion, **({"preset": preset} if preset else {})))
    driver.state().add_larger(driver.bot.registry, C("SEE(light) & PRESS(bar)"))
    _press(driver, reward=True, light=True)
    driver.idle(10)
    _press(driver, reward=False)
    driver.idle(10)
    _press(driver, reward=True, light=True)
    assert driver.created(driver.t - 1) == ["RECEIVE(water) ← SEE(light) & PRESS(bar)"]
    return driver, driver.predictor(LIGHT_RULE).id, driver.predictor("RECEIVE(water) ← SEE(light) & PRESS(bar)").id


@TWO_PICKS
def test_rule_3_keeps_a_rule_that_says_what_to_do() -> None:
    """With ``deletion.subset_keeps_instrumental`` (docs/model.md R22; not the default), a Pavlovian subset
    (SEE(light), no action) never stands in for SEE(light) & PRESS(bar): it cannot drive behaviour, and it
    is 'as good' only because the subject presses."""
    # no margin: only SEE(light) (never a false alarm) is as good as the pair; PRESS(bar) is not
    driver, _light_id, _pair_id = _subset_case(subset_merit_tolerance=0.0, subset_keeps_instrumental=True)
    light = driver.predictor(LIGHT_RULE)
    pair = driver.predictor("RECEIVE(water) ← SEE(light) & PRESS(bar)")
    for _ in range(15):
        _press(driver, reward=True, light=True)
    assert light.applications >= 10 and light.merit >= pair.merit
    assert pair.alive


@TWO_PICKS
@pytest.mark.parametrize("literal", [{}, {"subset_keeps_instrumental": False}, {"preset": "paper"}])
def test_literal_rule_3_replaces_an_instrumental_rule_by_its_pavlovian_subset(literal: dict[str, object]) -> None:
    """§2.6's literal rule 3 (docs/model.md R22: the default, ``deletion.subset_keeps_instrumental`` false,
    and ``preset: paper``): in the case above, SEE(light), which never had a false alarm and has no
    action, does as well as SEE(light) & PRESS(bar) and so replaces it."""
    preset = literal.get("preset")
    deletion = {key: value for key, value in literal.items() if key != "preset"}
    driver, light_id, pair_id = _subset_case(preset, subset_merit_tolerance=0.0, **deletion)
    assert driver.bot.parameters.deletion.subset_keeps_instrumental is False
    light = driver.predictor(LIGHT_RULE)
    pair = driver.predictor("RECEIVE(water) ← SEE(light) & PRESS(bar)")
    presses = 0
    while pair.alive and presses < 20:
        _press(driver, reward=True, light=True)
        presses += 1
    assert not pair.alive and light.alive
    [record] = [r for r in driver.deleted() if r.id == pair_id]
    assert record.reason == f"rule 3: predictor {light_id} does as well with fewer terms"


@TWO_PICKS
def test_rule_3_a_predictor_with_an_equally_good_subset_is_deleted() -> None:
    """The pair goes by rule 3 once PRESS(bar), a subset that keeps its action, is nearly as good
    (merit within subset_merit_tolerance) and both have subset_min_applications applications (with the
    instrumental reading, so that SEE(light) is not the subset that replaces it)."""
    driver, _light_id, pair_id = _subset_case(subset_merit_tolerance=0.1, subset_keeps_instrumental=True)
    press = driver.predictor(PRESS_RULE)
    pair = driver.predictor("RECEIVE(water) ← SEE(light) & PRESS(bar)")
    presses = 0
    while pair.alive and presses < 40:
        _press(driver, reward=True, light=True)
        presses += 1
    assert not pair.alive
    [record] = [r for r in driver.deleted() if r.id == pair_id]
    assert record.reason == f"rule 3: predictor {press.id} does as well with fewer terms"
    assert record.applications >= 10 and press.applications >= 10
    assert press.merit >= record.merit - 0.1
    assert press.alive


@TWO_PICKS
def test_rule_3_needs_enough_trials_of_both_predictors() -> None:
    """The reading of docs/model.md: 'reasonable confidence that the two predictors are equivalent'
    needs trials of both, so a young predictor is not deleted at its first application."""
    driver, _light_id, pair_id = _subset_case(subset_merit_tolerance=1.0)
    pair = driver.predictor("RECEIVE(water) ← SEE(light) & PRESS(bar)")
    while pair.alive and pair.applications < 9:
        _press(driver, reward=True, light=True)
    assert pair.alive and pair.applications == 9
    _press(driver, reward=True, light=True)
    assert not pair.alive
    [record] = [r for r in driver.deleted() if r.id == pair_id]
    assert record.applications == 10


@TWO_PICKS
def test_rule_3_thresholds_are_settings() -> None:
    """With 3 applications enough and a wide margin, the pair goes as soon as both it and PRESS(bar)
    have 3 applications (the instrumental reading, as above)."""
    driver, _light_id, pair_id = _subset_case(
        subset_merit_tolerance=1.0, subset_min_applications=3, subset_keeps_instrumental=True
    )
    press = driver.predictor(PRESS_RULE)
    pair = driver.predictor("RECEIVE(water) ← SEE(light) & PRESS(bar)")
    for _ in range(3):
        if pair.alive:
            _press(driver, reward=True, light=True)
    assert not pair.alive
    assert [r.reason for r in driver.deleted() if r.id == pair_id] == [
        f"rule 3: predictor {press.id} does as well with fewer terms"
    ]


# -- growth of conjunctions (§2.3; docs/model.md R6, R7) -------------------------------------------


def _seeded_table(**parameters: object) -> Driver:
    """A learner whose water table is seeded (white-box) with n and r per conjunction, then shown
    HEAR(pump), SEE(light) and GOTO(a) before an unexpected reward. After that reward:

    ============ ==== ==== ======= ======
    conjunction   n    r    rate    held
    ============ ==== ==== ======= ======
    null          101  11   0.109   yes
    HEAR(pump)    11   10   0.909   yes
    GOTO(a)       61   11   0.180   yes
    SEE(light)    6    2    0.333   yes
    GOTO(b)       30   1    0.033   no
    PRESS(bar)    20   0    0       no
    ============ ==== ==== ======= ======

    Over the whole table (population SD, docs/model.md R6) the rate bar is 0.261 + 0.310 = 0.570: HEAR(pump)
    only; the count bar 5.83 + 4.88 = 10.71: the null conjunction and GOTO(a), not HEAR(pump)
    (10). So HEAR(pump) is best by rate alone, GOTO(a) by count alone, SEE(light) by neither.
    Judged among the single terms only, the bars are 0.622 and 9.51: the same two are best.
    """
    driver = Driver(make_bot(quiet=True, **parameters))
    state, registry = driver.state(), driver.bot.registry
    seeds = {
        "HEAR(pump)": (10, 9),
        "GOTO(a)": (60, 10),
        "SEE(light)": (5, 1),
        "GOTO(b)": (30, 1),
        "PRESS(bar)": (20, 0),
    }
    registry.satisfied_count[NULL], state.rewarded[NULL] = 100, 10
    for text, (n, r) in seeds.items():
        single = registry.single(parse_term(text))
        registry.satisfied_count[single], state.rewarded[single] = n, r
    driver.step("HEAR(pump) SEE(light)", "GOTO(a)")
    driver.step("", "GOTO(b)", reward=True)
    return driver


def _pairs(driver: Driver) -> set[str]:
    return {str(c) for c in driver.state().larger if len(c) >= 2}


@pytest.mark.parametrize("pools", ["predicates", "separate", "one"])
def test_best_conjunctions_grow_by_rate_or_by_count(pools: str) -> None:
    """§2.3: best conjunctions that held (the null conjunction, GOTO(a) by count, HEAR(pump) by
    rate) combine with the best single terms that held (HEAR(pump), GOTO(a)); SEE(light) held but
    is not best, GOTO(b) and PRESS(bar) did not hold."""
    driver = _seeded_table(best_pools=pools)
    assert driver.created() == ["RECEIVE(water) ← HEAR(pump)"]  # M(10, 11) = 0.812, the top merit
    assert _pairs(driver) == {"GOTO(a) & HEAR(pump)"}
    state, registry = driver.state(), driver.bot.registry
    assert state.samples(registry, C("GOTO(a) & HEAR(pump)")) == 0  # counted from the next step (docs/model.md R7)


def test_a_stricter_best_threshold_grows_less() -> None:
    """With best_sd = 2 the rate bar is 0.880 (HEAR(pump) still best) and the count bar 15.6 (none):
    no best conjunction to extend HEAR(pump) with but itself, so nothing grows."""
    assert _pairs(_seeded_table(best_sd=2.0)) == set()
    assert _pairs(_seeded_table(best_sd=0.0)) >= {"GOTO(a) & HEAR(pump)"}


@pytest.mark.parametrize("max_terms", [1, 2, 3])
def test_growth_is_capped_at_max_terms(max_terms: int) -> None:
    """Conjunctions grow to max_terms terms and no further. Over seeds 0-3: with one pick, seed 0 picks only
    SEE(light) at the first reward, which never gives a false alarm here, so nothing calls for more growth
    after the first pairs; the other seeds (and every seed with two picks) reach the cap."""
    reached = []
    for seed in range(4):
        driver = Driver(make_bot(seed, quiet=True, max_terms=max_terms))
        for _ in range(6):
            driver.step("HEAR(pump) SEE(light)", "PRESS(bar)")
            driver.step("AT(a)", "GOTO(b)", reward=True)
            driver.step("HEAR(pump)", "PRESS(bar)")
            driver.step("AT(a)", "GOTO(b)")  # a false alarm of a PRESS(bar) rule: the next reward grows
        sizes = {len(c) for c in driver.state().larger if len(c) >= 2}
        assert max(sizes, default=1) <= max_terms
        assert all(len(p.conjunction) <= max_terms for p in driver.bot.predictors())
        reached.append(max(sizes, default=1) == max_terms)
    assert sum(reached) >= 3, reached


def _expected_reward_with_the_light(**parameters: object) -> set[str]:
    """The conjunctions grown at an expected reward (PRESS(bar) predicted it, no false alarm since
    the last reward) at which SEE(light) held with PRESS(bar). best_sd = 0 makes every term with
    a rate or count at least the mean 'best', so SEE(light) (1 of 1) and PRESS(bar) both are."""
    driver = _press_learner(best_sd=0.0, **parameters)
    before = _pairs(driver)
    driver.idle(10)
    _press(driver, reward=True, light=True)
    assert driver.predictor(PRESS_RULE).successes == 1
    assert driver.created(driver.t - 1) == []
    return _pairs(driver) - before


def test_growth_at_every_reward_when_asked() -> None:
    assert "PRESS(bar) & SEE(light)" in _expected_reward_with_the_light(grow_on="every-reward")


def test_growth_waits_for_a_reward_that_calls_for_new_predictors_by_default() -> None:
    """The default reading (grow_on='trigger', docs/model.md): an expected reward grows nothing,
    as it creates nothing (§2.6); growing 'on each receipt' (docs/model.md R7) is grow_on='every-reward'."""
    assert "PRESS(bar) & SEE(light)" not in _expected_reward_with_the_light()
    assert "PRESS(bar) & SEE(light)" in _expected_reward_with_the_light(grow_on="every-reward")


# -- conditioned reinforcers (§2.4; docs/model.md R10, P8) -----------------------------------------


def test_a_stimulus_in_a_good_predictor_becomes_a_reinforcer() -> None:
    """RECEIVE(water) ← HEAR(pump) & GOTO(a) succeeds at each trial; at its 3rd success its merit
    reaches M(3, 3) = 0.608 ≥ 0.5 and HEAR(pump) becomes a level-1 reinforcer whose tables start
    at that step; at the next pump onset it gets predictors of its own."""
    driver = Driver(make_bot(quiet=True))
    rule = teach_pair(driver, "HEAR(pump)", "GOTO(a)")
    hear = P("HEAR(pump)")
    driver.idle(9)
    for success in (1, 2):
        driver.step("HEAR(pump)", "GOTO(a)")
        driver.step("", "GOTO(b)", reward=True)
        assert rule.successes == success
        assert hear not in driver.bot.reinforcers
        driver.idle(9)
    driver.step("HEAR(pump)", "GOTO(a)")
    driver.step("", "GOTO(b)", reward=True)
    acquired_at = driver.t - 1
    assert rule.merit == pytest.approx(0.608333, abs=1e-6)
    [record] = driver.reinforcer_records("acquired")
    assert (record.t, record.reinforcer, record.level) == (acquired_at, "HEAR(pump)", 1)
    assert record.reason == f"in predictor {rule.id}"
    state, registry = driver.state(hear), driver.bot.registry
    assert (state.kind, state.level, state.acquired) == ("stimulus", 1, acquired_at)
    assert state.rewarded == {}
    assert state.samples(registry, NULL) == 0
    assert state.samples(registry, registry.single(parse_term("GOTO(b)"))) == 0
    driver.idle(3)
    assert state.samples(registry, NULL) == 3
    assert driver.state(WATER).samples(registry, NULL) > 90
    driver.idle(6)
    driver.step("HEAR(pump)", "GOTO(a)")  # onset: HEAR(pump) is received
    records = driver.predictor_records("created", driver.t - 1)
    assert records and {r.consequent for r in records} == {"HEAR(pump)"}
    assert {r.reason for r in records} == {"unexpected reward"}
    assert state.received_count == 1


def test_acquisition_waits_for_the_acquisition_merit() -> None:
    driver = Driver(make_bot(quiet=True, acquisition_merit=0.7))
    rule = teach_pair(driver, "HEAR(pump)", "GOTO(a)")
    driver.idle(9)
    for _ in range(3):
        driver.step("HEAR(pump)", "GOTO(a)")
        driver.step("", "GOTO(b)", reward=True)
        driver.idle(9)
    assert rule.successes == 3
    assert driver.reinforcer_records("acquired") == []
    driver.step("HEAR(pump)", "GOTO(a)")
    driver.step("", "GOTO(b)", reward=True)  # M(4, 4) = 0.706
    assert [r.reinforcer for r in driver.reinforcer_records("acquired")] == ["HEAR(pump)"]


def _acquire_the_pump(driver: Driver) -> None:
    """Teach RECEIVE(water) ← HEAR(pump) & GOTO(a) and reward it until HEAR(pump) is acquired."""
    rule = teach_pair(driver, "HEAR(pump)", "GOTO(a)")
    driver.idle(9)
    for _ in range(3):
        driver.step("HEAR(pump)", "GOTO(a)")
        driver.step("", "GOTO(b)", reward=True)
        driver.idle(9)
    assert rule.successes == 3
    assert P("HEAR(pump)") in driver.bot.reinforcers


@pytest.mark.parametrize(("counting", "received"), [("onset", 1), ("presence", 3)])
def test_a_stimulus_reinforcer_is_received_at_its_onset(counting: str, received: int) -> None:
    """A pump heard for three steps running is one receipt (docs/model.md R23: counting every
    step of presence gives endless false alarms); 'presence' is the other reading."""
    driver = Driver(make_bot(quiet=True, stimulus_counting=counting))
    _acquire_the_pump(driver)
    state = driver.state(P("HEAR(pump)"))
    assert state.received_count == 0
    for _ in range(3):
        driver.step("HEAR(pump)", "GOTO(b)")
    assert state.received_count == received
    driver.idle(2)
    assert state.received_count == received


def test_places_actions_and_internal_predicates_never_become_stimulus_reinforcers() -> None:
    """docs/model.md R10: AT (controllable through GOTO), actions and NOT(reinforced) stay out of the chain,
    though good predictors hold them; HEAR(pump) in the same position is acquired."""
    driver = Driver(make_bot(picks_on_tie=50))
    for _ in range(12):  # NOT(reinforced) true at the first step of each 9-step cycle
        driver.step("AT(b)", "PRESS(bar)")
        driver.step("AT(b) HEAR(pump)", "GOTO(a)")
        driver.step("AT(a)", "GOTO(b)", reward=True)
        for _ in range(6):
            driver.step("AT(b)", "GOTO(b)")
    kinds = {str(p): (s.kind, s.level) for p, s in driver.bot.reinforcers.items()}
    assert kinds == {"RECEIVE(water)": ("primary", 0), "HEAR(pump)": ("stimulus", 1)}
    assert [r.reinforcer for r in driver.reinforcer_records("acquired")] == ["HEAR(pump)"]
    good = [p for p in driver.bot.predictors() if p.merit >= 0.5 and p.successes]
    names = {t.predicate.name for p in good for t in p.conjunction}
    assert {"AT", "GOTO", "PRESS", "NOT", "HEAR"} <= names
    for predictor in driver.bot.predictors():  # a reinforcer's own :now and :fut never explain it
        own = {parse_term(str(predictor.reinforcer.predicate)), parse_term(f"{predictor.reinforcer.predicate}:fut")}
        assert not predictor.conjunction.term_set & own, text_of(predictor)


# -- CAN goals and NOT(reinforced) (§2.4-§2.5, §3.1; docs/model.md R4, R24) ------------------------

NO_PRESS = (GOTO_A, GOTO_B)


def test_an_impasse_creates_a_can_goal_one_level_below() -> None:
    """RECEIVE(water) ← SEE(light) & PRESS(bar): with the light off nothing is blocked; with the
    light on and PRESS(bar) not available here, CAN(PRESS(bar)) becomes a level-1 goal."""
    driver = Driver(make_bot(quiet=True))
    rule = teach_pair(driver, "SEE(light)", "PRESS(bar)")
    driver.idle(9)
    decision = driver.step("AT(a)", available=NO_PRESS)
    assert decision.predictor is None
    assert driver.reinforcer_records() == []
    driver.step("AT(a) SEE(light)", available=NO_PRESS)
    [record] = driver.reinforcer_records("acquired")
    assert (record.t, record.reinforcer, record.level) == (driver.t - 1, "CAN(PRESS(bar))", 1)
    assert record.reason == f"impasse of predictor {rule.id}"
    state = driver.state(P("CAN(PRESS(bar))"))
    assert (state.kind, state.level) == ("can", 1)
    driver.step("AT(a) SEE(light)", available=NO_PRESS)
    assert len(driver.reinforcer_records("acquired")) == 1  # made once


@TWO_PICKS
def test_a_can_goal_is_pursued_only_when_requested() -> None:
    """Once CAN(PRESS(bar)) has predictors (it is 'received' whenever PRESS(bar) is available), they
    act only while a predictor of another goal is blocked for want of PRESS(bar): the decision
    then names the requester (Figure 5's [req by 211])."""
    driver = Driver(make_bot(quiet=True))
    rule = teach_pair(driver, "SEE(light)", "PRESS(bar)")
    driver.idle(9)
    driver.step("AT(a) SEE(light)", "GOTO(b)", available=NO_PRESS)  # the impasse
    for _ in range(4):
        driver.step("AT(b)", "GOTO(a)")  # PRESS(bar) available at b
        driver.step("AT(a)", "GOTO(b)", available=NO_PRESS)
    can = driver.state(P("CAN(PRESS(bar))"))
    assert "CAN(PRESS(bar)) ← GOTO(b)" in driver.live()
    assert can.predictors
    driver.idle(9)
    unrequested = driver.step("AT(a)", available=NO_PRESS)
    assert (unrequested.predictor, unrequested.requested_by) == (None, None)
    requested = driver.step("AT(a) SEE(light)", available=NO_PRESS)
    assert requested.requested_by == rule.id
    assert requested.action == GOTO_B
    assert requested.predictor in {p.id for p in can.predictors}
    direct = driver.step("AT(b) SEE(light)")
    assert (direct.action, direct.predictor, direct.requested_by) == (PRESS_BAR, rule.id, None)


def test_not_reinforced_holds_when_no_reinforcer_is_in_working_memory() -> None:
    """§3.1, docs/model.md R4: NOT(reinforced) is true while no reinforcer is remembered: none before the
    first water, gone while RECEIVE(water) is in memory (6 steps), back at the 7th step after."""
    driver = Driver(make_bot(quiet=True))
    assert NOT_REINFORCED in driver.step("", "PRESS(bar)").internal
    assert NOT_REINFORCED not in driver.step("", "GOTO(a)", reward=True).internal
    marks = [NOT_REINFORCED in driver.step("", "GOTO(b)").internal for _ in range(7)]
    assert marks == [False] * 6 + [True]


def test_not_reinforced_counts_acquired_stimuli_but_not_can_goals() -> None:
    """HEAR(pump) does not unset NOT(reinforced) before it is a reinforcer, and does once it is;
    a CAN goal in working memory does not (Figure 5, step 2982: CAN(POKE(poke-port))
    NOT(reinforced))."""
    driver = Driver(make_bot(quiet=True))
    assert NOT_REINFORCED in driver.step("HEAR(pump)", "GOTO(b)").internal
    _acquire_the_pump(driver)
    assert NOT_REINFORCED not in driver.step("HEAR(pump)", "GOTO(b)").internal
    marks = [NOT_REINFORCED in driver.step("", "GOTO(b)").internal for _ in range(7)]
    assert marks == [False] * 6 + [True]

    driver = Driver(make_bot(quiet=True))
    teach_pair(driver, "SEE(light)", "PRESS(bar)")
    driver.idle(9)
    driver.step("AT(a) SEE(light)", "GOTO(b)", available=NO_PRESS)  # CAN(PRESS(bar)) acquired
    driver.idle(9)
    decision = driver.step("AT(b)")
    assert decision.internal == (P("CAN(PRESS(bar))"), NOT_REINFORCED)
    assert P("CAN(PRESS(bar))") in driver.bot.memory.at(0)


# -- nonstationarity (§2.1.2, §3.1; docs/model.md R11) ---------------------------------------------


def _established(successes: int = 20, **nonstationarity: object) -> Driver:
    driver = _press_learner(nonstationarity=nonstationarity)
    for _ in range(successes):
        _press(driver, reward=True)
    assert driver.created() == [PRESS_RULE]
    return driver


def test_an_established_predictor_turning_bad_resets_its_reinforcer() -> None:
    """After 20 successes, the 1st false alarm leaves the window's demerit D(9, 10) = 0.914 above
    the long-run merit M(11, 11) = 0.893; the 2nd gives D(8, 10) = 0.829 < M(12, 12) = 0.902: the
    water tables are reset (baseline taken, rewards cleared) and the predictors' counts zeroed."""
    driver = _established()
    press = driver.predictor(PRESS_RULE)
    _press(driver, reward=False)
    assert driver.reinforcer_records("reset") == []
    assert (press.applications, press.successes) == (21, 20)
    _press(driver, reward=False)
    [record] = driver.reinforcer_records("reset")
    assert (record.t, record.reinforcer, record.level) == (driver.t - 1, "RECEIVE(water)", 0)
    assert record.reason == f"predictor {press.id} turned unreliable"
    state, registry = driver.state(), driver.bot.registry
    assert state.resets == 1
    assert state.rewarded == {}
    assert state.baseline == registry.satisfied_count
    assert state.samples(registry, NULL) == 0
    assert (press.applications, press.successes, list(press.recent)) == (0, 0, [])
    assert press.alive  # the predictors themselves are kept
    _press(driver, reward=False)
    assert state.samples(registry, NULL) == 2
    assert (press.applications, press.successes) == (1, 0)


def test_a_predictor_must_be_established_before_its_window() -> None:
    """established_applications = 15: with 10 + k applications before the window, the reset waits
    for the 5th false alarm (M(15, 15) = 0.922 > D(5, 10) = 0.571)."""
    driver = _established(established_applications=15)
    for alarm in range(1, 5):
        _press(driver, reward=False)
        assert driver.reinforcer_records("reset") == [], alarm
    _press(driver, reward=False)
    assert len(driver.reinforcer_records("reset")) == 1


def test_a_predictor_must_have_been_good_before_its_window() -> None:
    """established_merit = 0.95: the record before the window, at most M(20, 20) = 0.941 in ten
    false alarms, is not good enough, so nothing resets."""
    driver = _established(established_merit=0.95)
    for _ in range(10):
        _press(driver, reward=False)
    assert driver.reinforcer_records("reset") == []
    assert driver.predictor(PRESS_RULE).applications == 30


def test_no_reset_when_disabled() -> None:
    driver = _established(enabled=False)
    for _ in range(10):
        _press(driver, reward=False)
    assert driver.reinforcer_records("reset") == []
    assert driver.state().resets == 0
    assert driver.predictor(PRESS_RULE).applications == 30


def test_no_reset_without_an_established_record() -> None:
    """Five successes are no record: the predictor fails until rule 1 deletes it, unreset."""
    driver = _established(successes=5)
    press = driver.predictor(PRESS_RULE)
    for _ in range(30):
        if press.alive:
            _press(driver, reward=False)
    assert not press.alive
    assert driver.reinforcer_records("reset") == []
    assert driver.deleted()[0].reason.startswith("rule 1")


@pytest.mark.parametrize(("max_resets", "expected"), [(None, 2), (1, 1)])
def test_max_resets_limits_the_resets(max_resets: int | None, expected: int) -> None:
    driver = _press_learner(nonstationarity={"max_resets": max_resets})
    for _ in range(2):  # twice: established, then wrong
        for _ in range(20):
            _press(driver, reward=True)
        for _ in range(3):
            _press(driver, reward=False)
    assert len(driver.reinforcer_records("reset")) == expected
    assert driver.state().resets == expected


@TWO_PICKS
@pytest.mark.parametrize("scope", ["all", "failing"])
def test_reset_scope(scope: str) -> None:
    """SEE(light) and PRESS(bar) both predict water 20 times; then unlit presses fail. 'all' zeroes
    both predictors' counts; 'failing' spares SEE(light), still right in its window."""
    driver = Driver(make_bot(quiet=True, nonstationarity={"scope": scope}))
    _press(driver, reward=True, light=True)
    press, light = driver.predictor(PRESS_RULE), driver.predictor(LIGHT_RULE)
    for _ in range(20):
        _press(driver, reward=True, light=True)
    _press(driver, reward=False)
    _press(driver, reward=False)
    [record] = driver.reinforcer_records("reset")
    assert record.reason == f"predictor {press.id} turned unreliable"
    assert (press.applications, press.successes) == (0, 0)
    if scope == "all":
        assert (light.applications, light.successes) == (0, 0)
    else:
        assert (light.applications, light.successes, list(light.recent)) == (20, 20, [True] * 10)
    assert driver.state().rewarded == {}


# -- action selection (§2.5; docs/model.md R12-R14) ------------------------------------------------


def _fixed(*predictors: str, levels: dict[str, int] | None = None, exploration: float = 0.0, seed: int = 0) -> Driver:
    """The predictors subject: the skinnerbot's working memory and action selection, no learning."""
    parameters = PredictorsParameters(predictors=list(predictors), levels=levels or {}, exploration=exploration)
    return Driver(PredictorsSubject(CONTEXT, random.Random(seed), parameters))


def test_a_predictor_missing_only_an_available_action_selects_it() -> None:
    driver = _fixed("7: RECEIVE(water) ← HEAR(pump) & PRESS(bar)")
    decision = driver.step("AT(b) HEAR(pump)")
    assert (decision.action, decision.predictor, decision.requested_by) == (PRESS_BAR, 7, None)


def test_a_learned_predictor_selects_its_action() -> None:
    driver = _press_learner()
    press = driver.predictor(PRESS_RULE)
    for _ in range(3):
        decision = driver.step("")
        assert (decision.action, decision.predictor) == (PRESS_BAR, press.id)


def test_a_lower_level_reinforcer_comes_first() -> None:
    """§2.5: the skinnerbot 'will always act to secure a more basic reward': water (level 0)
    before the pump (level 1), whatever the order or the ids; between two stimuli, the lower level."""
    driver = _fixed("1: HEAR(pump) ← SEE(light) & PRESS(bar)", "2: RECEIVE(water) ← HEAR(pump) & GOTO(a)")
    assert driver.bot.reinforcers[P("HEAR(pump)")].level == 1
    decision = driver.step("AT(b) HEAR(pump) SEE(light)")
    assert (decision.action, decision.predictor) == (GOTO_A, 2)
    for first, second, winner in [(1, 2, PRESS_BAR), (2, 1, GOTO_B)]:
        driver = _fixed(
            "1: HEAR(pump) ← SEE(light) & PRESS(bar)",
            "2: SEE(switch1) ← SEE(light) & GOTO(b)",
            levels={"HEAR(pump)": first, "SEE(switch1)": second},
        )
        decision = driver.step("AT(a) SEE(light)")
        assert decision.action == winner


def test_goto_makes_at_fut_true() -> None:
    """§2.4: AT(x):fut 'can be made true by a GOTO action, or if it is already' there, by staying."""
    driver = _fixed("4: RECEIVE(water) ← HEAR(pump) & AT(a):fut")
    away = driver.step("AT(b) HEAR(pump)")
    assert (away.action, away.predictor) == (GOTO_A, 4)
    there = driver.step("AT(a) HEAR(pump)")
    assert (there.action, there.predictor) == (GOTO_A, 4)  # GOTO(here): stay put


def test_clueless_when_no_predictor_applies() -> None:
    """Figure 5, step 2990: no predictor can be satisfied, so the action is random ('C')."""
    driver = _fixed("4: RECEIVE(water) ← HEAR(pump) & AT(a):fut", seed=3)
    actions = Counter()
    for _ in range(60):
        decision = driver.step("AT(b)")
        assert decision.predictor is None
        assert decision.requested_by is None
        actions[decision.action] += 1
    assert set(actions) == set(ACTIONS)


@pytest.mark.parametrize("exploration", [0.0, 1.0])
def test_exploration(exploration: float) -> None:
    """exploration = 1 always acts at random (and says no predictor chose); 0 never does. A
    learner pressing for water that comes after every press keeps its predictor throughout."""
    driver = _press_learner(exploration=exploration, seed=5)
    press = driver.predictor(PRESS_RULE)
    actions = Counter()
    pressed = False
    for _ in range(300):
        decision = driver.step("", reward=pressed)
        pressed = decision.action == PRESS_BAR
        actions[decision.action] += 1
        if exploration:
            assert decision.predictor is None
        else:
            assert (decision.action, decision.predictor) == (PRESS_BAR, press.id)
    assert press.alive
    if exploration:
        assert all(70 <= actions[a] <= 130 for a in ACTIONS), actions
    else:
        assert actions == Counter({PRESS_BAR: 300})


def test_default_exploration_is_occasional() -> None:
    """§2.5 'with high probability': the default 0.1 acts at random about one step in ten."""
    driver = _press_learner(exploration=0.1, seed=11)
    random_steps = 0
    pressed = False
    for _ in range(500):
        decision = driver.step("", reward=pressed)
        pressed = decision.action == PRESS_BAR
        random_steps += decision.predictor is None
    assert 25 <= random_steps <= 80


def test_no_available_action_gives_no_action() -> None:
    for driver in (_fixed("7: RECEIVE(water) ← HEAR(pump) & PRESS(bar)"), Driver(make_bot())):
        decision = driver.step("HEAR(pump)", available=())
        assert decision.action is None
        assert decision.predictor is None
        assert decision.requested_by is None


def test_an_observation_is_all_the_subject_needs() -> None:
    """The subject takes Observations and answers with one of the available actions."""
    bot = make_bot(seed=2)
    for t in range(20):
        available = (GOTO_A, PRESS_BAR) if t % 2 else (GOTO_B,)
        decision = bot.act(Observation(t, frozenset({P("AT(a)")}), available, frozenset()))
        assert decision.action in available
