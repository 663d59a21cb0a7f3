"""benchmarks/experiments.py (issue 13 §4): its outcome classification on small hand-made record lists, and its
table. The real runs are the script's; here each outcome is shown to turn on what it names."""

from __future__ import annotations

from pathlib import Path
from typing import Any

import experiments  # benchmarks/ is on the path (tests/conftest.py)
import pytest

from skinnerlab.records import PredictorRecord, Record, ReinforcerRecord, StageRecord, StepRecord, TrialRecord

ROOT = Path(__file__).resolve().parents[1]


def created(t: int, ident: int, text: str, reason: str = "unexpected reward") -> PredictorRecord:
    return PredictorRecord(t=t, event="created", id=ident, text=text, consequent=text.split(" ← ")[0], reason=reason)


def deleted(t: int, ident: int, text: str) -> PredictorRecord:
    return PredictorRecord(t=t, event="deleted", id=ident, text=text, consequent=text.split(" ← ")[0], reason="rule 1")


def step(t: int, stage: str, action: str | None = None, received: tuple[str, ...] = ()) -> StepRecord:
    return StepRecord(
        t=t,
        stage=stage,
        trial=1,
        phase=None,
        percepts=[],
        available=[],
        action=action,
        devices={},
        received=list(received),
    )


def trial(t: int, stage: str, outcome: Any, correction: bool = False) -> TrialRecord:
    return TrialRecord(t=t, stage=stage, trial=t, index=t, start=t, outcome=outcome, correction=correction)


def stage(name: str, start: int, end: int, index: int = 0) -> StageRecord:
    return StageRecord(
        t=end,
        stage=name,
        index=index,
        start=start,
        reason="steps",
        trials=0,
        steps=end - start + 1,
        reinforcers=0,
        correct=0,
        incorrect=0,
        omissions=0,
    )


def reset(t: int, reinforcer: str = "HEAR(pump)") -> ReinforcerRecord:
    return ReinforcerRecord(t=t, event="reset", reinforcer=reinforcer, level=1)


# -- reading predictors ----------------------------------------------------------------------------------------


def test_a_rule_is_its_consequent_and_the_set_of_its_terms() -> None:
    assert experiments.rule("A ← B & C") == experiments.rule("A ← C & B")
    assert experiments.rule("A ← B & C") != experiments.rule("A ← B")
    assert experiments.rule("A ← B")[0] == "A"


def test_the_live_rules_are_those_created_and_not_deleted() -> None:
    records = [created(1, 1, "A ← B"), created(2, 2, "A ← C"), deleted(3, 1, "A ← B"), created(4, 3, "A ← C & D")]
    assert experiments.live_rules(records) == {experiments.rule("A ← C"), experiments.rule("A ← D & C")}


# -- magazine training -----------------------------------------------------------------------------------------

ONE = "RECEIVE(water) ← GOTO(dispenser)"
TWO = "RECEIVE(water) ← HEAR(pump)"
THREE = "RECEIVE(water) ← GOTO(dispenser) & HEAR(pump)"  # the paper writes HEAR(pump) & GOTO(dispenser)


def test_magazine_the_papers_order_and_the_end() -> None:
    records: list[Record] = [
        created(5, 1, ONE),
        created(10, 2, TWO),
        deleted(12, 1, ONE),
        created(20, 3, THREE),
        deleted(25, 2, TWO),
    ]
    figures = experiments.classify_magazine(records)
    assert figures["#3 alive at the end"] is True
    assert figures["#1, #2, #3 created in the paper's order"] is True
    assert figures["the first water predictor is #1"] is True
    assert figures["water predictors created"] == 3.0


def test_magazine_out_of_order_or_missing() -> None:
    swapped = experiments.classify_magazine([created(5, 1, TWO), created(10, 2, ONE), created(20, 3, THREE)])
    assert swapped["#1, #2, #3 created in the paper's order"] is False
    assert swapped["the first water predictor is #1"] is False
    no_two = experiments.classify_magazine([created(5, 1, ONE), created(20, 3, THREE), deleted(30, 3, THREE)])
    assert no_two["#1, #2, #3 created in the paper's order"] is False
    assert no_two["#3 alive at the end"] is False
    fut = experiments.classify_magazine([created(5, 1, "RECEIVE(water) ← HEAR(pump) & AT(dispenser):fut")])
    assert fut["#3 alive at the end"] is False
    assert fut["#3 or §4.1's AT(dispenser):fut form alive at the end"] is True


@pytest.mark.parametrize(("visits", "early"), [(0, True), (2, True), (3, False)])
def test_magazine_the_first_water_is_early_before_the_third_visit(visits: int, early: bool) -> None:
    """GOTO(dispenser) steps before the step that brought the first water (the visit that brought it not counted)."""
    actions = ["GOTO(dispenser)"] * visits + ["GOTO(sw1-loc)"] * 3 + ["GOTO(dispenser)"]
    steps = [step(t, "magazine", a) for t, a in enumerate(actions)]
    steps.append(step(len(actions), "magazine", "GOTO(port-loc)", received=("RECEIVE(water)",)))
    figures = experiments.classify_magazine([*steps, created(len(actions), 1, ONE)])
    assert figures["the first water came before the third GOTO(dispenser)"] is early
    assert figures["the first water predictor is #1, the first water early"] is early


# -- bar pressing ----------------------------------------------------------------------------------------------

PUMP = "HEAR(pump) ← PRESS(bar)"
CAN = "CAN(PRESS(bar)) ← AT(ne-corner):fut"


def _presses(correct: int, incorrect: int) -> list[Record]:
    return [trial(i, "bar-press", "correct" if i < correct else "incorrect") for i in range(correct + incorrect)]


def test_barpress_the_full_outcome_needs_the_three_rules_and_the_shuttle() -> None:
    rules = [created(1, 1, THREE), created(2, 2, PUMP), created(3, 3, CAN)]
    full = experiments.classify_barpress([*rules, *_presses(19, 1)])
    assert full["the full §2.5 outcome (the three rules and the shuttle)"] is True
    assert full["shuttle: 18 of the last 20 presses followed by drinking"] is True
    no_can = experiments.classify_barpress([*rules[:2], *_presses(20, 0)])
    assert no_can["the full §2.5 outcome (the three rules and the shuttle)"] is False
    assert no_can["HEAR(pump) ← PRESS(bar) alive at the end"] is True
    sloppy = experiments.classify_barpress([*rules, *_presses(17, 3)])
    assert sloppy["shuttle: 18 of the last 20 presses followed by drinking"] is False
    larger = experiments.classify_barpress([created(2, 2, "HEAR(pump) ← NOT(reinforced):past & PRESS(bar)")])
    assert larger["HEAR(pump) ← PRESS(bar) alive at the end"] is False
    assert larger["a HEAR(pump) rule with PRESS(bar) alive at the end"] is True


# -- toy sorting -----------------------------------------------------------------------------------------------


def test_toysort_the_two_rules_of_section_4_2() -> None:
    pink = "SENSE(reward) ← DROP-AT(loc1) & HOLDING(pink-toy)"
    green = "SENSE(reward) ← HOLDING(green-toy) & DROP-AT(loc3)"
    sorts = [trial(i, "sort", "correct" if i % 10 else "incorrect") for i in range(40)]
    both = experiments.classify_toysort([created(1, 1, pink), created(2, 2, green), *sorts])
    assert both["both alive at the end"] is True
    assert both["last-20 sort accuracy"] == pytest.approx(0.9)
    assert both["sorting: 18 of the last 20 toys sorted"] is True
    one = experiments.classify_toysort([created(1, 1, pink), created(2, 2, green), deleted(3, 2, green)])
    assert (one["the pink rule alive at the end"], one["the green rule alive at the end"]) == (True, False)
    assert one["both alive at the end"] is False


# -- extinction ------------------------------------------------------------------------------------------------


def _extinction(early_every: int, late_every: int, resets: list[Record]) -> list[Record]:
    """200 steps of CRF pressing every 4th step, then 400 of extinction: the first 50 pressing every
    ``early_every`` steps, the last 200 every ``late_every`` (0: never)."""
    before = [step(t, "continuous", "PRESS(lever)" if t % 4 == 0 else "GOTO(dispenser)") for t in range(200)]
    during = []
    for i in range(400):
        every = early_every if i < 50 else late_every if i >= 200 else 8
        during.append(step(200 + i, "extinction", "PRESS(lever)" if every and i % every == 0 else "GOTO(rear-wall)"))
    spans = [stage("continuous", 0, 199), stage("extinction", 200, 599, 1)]
    return [*before, *during, *spans, *resets]


def test_extinction_burst_fall_and_reset() -> None:
    figures = experiments.classify_extinction(_extinction(2, 0, [reset(205)]))
    assert figures["presses per 100 steps, last 200 before"] == 25.0
    assert figures["presses per 100 steps, fastest 50-step bin of the first 200 of extinction"] == 50.0
    assert figures["presses per 100 steps, last 200 of extinction"] == 0.0
    assert figures["burst, fall and HEAR(pump) reset"] is True
    assert figures["a HEAR(pump) reset already before extinction"] is False


def test_extinction_without_a_burst_a_fall_or_the_reset() -> None:
    flat = experiments.classify_extinction(_extinction(5, 4, [reset(150)]))
    assert flat["a burst: a 50-step bin of the first 200 steps pressed faster than the last 200 before"] is False
    assert flat["responding falls: under half the rate before, in the last 200 steps"] is False
    assert flat["a nonstationarity reset of HEAR(pump) in extinction"] is False
    assert flat["a HEAR(pump) reset already before extinction"] is True
    water = experiments.classify_extinction(_extinction(2, 0, [reset(210, "RECEIVE(water)")]))
    assert water["any nonstationarity reset in extinction"] is True
    assert water["a nonstationarity reset of HEAR(pump) in extinction"] is False


# -- DMTS's predictor economy ----------------------------------------------------------------------------------


def test_dmts_accuracy_on_non_correction_trials_and_the_economy() -> None:
    trials: list[Record] = []
    for i in range(20):
        trials.append(trial(100 + 2 * i, "delayed-match", "correct" if i % 5 else "incorrect"))
        trials.append(trial(101 + 2 * i, "delayed-match", "correct", correction=True))
    switch = "SEE(switch1) ← AT(port-loc):past"
    records = [
        stage("switch-press", 0, 99),
        stage("delayed-match", 100, 200, 1),
        created(5, 1, switch),
        deleted(6, 1, switch),
        created(150, 2, switch, reason="after a false alarm"),
        created(160, 3, "SEE(light) ← NOT(reinforced):past & PRESS(switch1)"),
        created(170, 4, "CAN(PRESS(switch2)) ← SEE(switch2) & GOTO(sw2-loc)"),
        *trials,
    ]
    figures = experiments.classify_dmts(records)
    assert figures["last-20 accuracy (non-correction trials)"] == pytest.approx(0.8)  # 16 of 20, not 36 of 40
    assert figures["last-20 accuracy ≥ 0.8 (non-correction trials)"] is True
    assert figures["predictors created"] == 4.0
    assert figures["for SEE(switch1)/SEE(switch2)"] == 2.0
    assert figures["share for SEE(switch1)/SEE(switch2)"] == pytest.approx(0.5)
    assert figures["for SEE(switch1)/SEE(switch2), at an unexpected one"] == 1.0
    assert figures["re-created (a rule created before)"] == 1.0
    assert figures["for CAN(PRESS(..))"] == 1.0
    assert figures["in the final stage"] == 3.0


# -- the table -------------------------------------------------------------------------------------------------


def test_the_table_counts_outcomes_and_gives_medians_of_figures() -> None:
    results = [
        experiments.Result("x", "default", seed, {"an outcome": seed < 2, "a figure": float(seed)}) for seed in range(5)
    ] + [experiments.Result("x", "other", seed, {"an outcome": True, "a figure": 0.5}) for seed in range(3)]
    lines = experiments.summary_table(results, ["default", "missing", "other"]).splitlines()
    assert lines[0] == "| | `default` | `other` |"
    assert lines[2] == "| an outcome | 2/5 | 3/3 |"
    assert lines[3] == "| a figure | 2 | 0.500 |"


def test_each_changed_experiment_is_measured_on_its_protocol_before_the_change() -> None:
    names = {e.name: [v.name for v in experiments.variants_of(e)] for e in experiments.EXPERIMENTS.values()}
    assert "default, protocol before" in names["extinction"] and "default, protocol before" not in names["dmts"]
    assert all(n[:2] == ["default", "preset=paper"] for n in names.values())
    assert experiments.protocol_text("extinction", None) == (ROOT / "protocols" / "extinction.yaml").read_text()
    assert all(
        v.revision == experiments.BEFORE
        for e in experiments.EXPERIMENTS.values()
        for v in experiments.variants_of(e)
        if v.name == "default, protocol before"
    )
