"""End-to-end learning: the skinnerbot acquires the paper's predictors in the shipped protocols.

Magazine training (§2.3), bar pressing with a CAN goal (§2.4-§2.5) and the four DMTS stages
(§3.1, §4.1) with a few seeds each; Figure 4's rules as a fixed set solve the final stage. These
runs take a second or two each; the seed sweeps behind the issue's figures are in
``benchmarks/dmts_learning.py``.
"""

from __future__ import annotations

import pytest

from skinnerlab.engine import ListSink, simulate
from skinnerlab.paper import FIGURE_4
from skinnerlab.parameters import PredictorsParameters
from skinnerlab.protocol import load_protocol
from skinnerlab.records import PredictorRecord, RunRecord, StageRecord, StepRecord, TrialRecord


def run(path: str, seed: int, overrides: tuple[str, ...] = ()) -> ListSink:
    sink = ListSink()
    simulate(load_protocol(path, overrides).protocol, sink, seed=seed)
    return sink


def alive_at_end(sink: ListSink) -> set[str]:
    """The predictors alive when the run ended (the last snapshot)."""
    end = sink.of(RunRecord)[-1].t
    return {p.text for p in sink.of(PredictorRecord) if p.event == "snapshot" and p.t == end}


def last_accuracy(sink: ListSink, stage: str, window: int = 20) -> float:
    outcomes = [t.outcome for t in sink.of(TrialRecord) if t.stage == stage][-window:]
    judged = outcomes.count("correct") + outcomes.count("incorrect")
    return outcomes.count("correct") / judged


@pytest.mark.parametrize("seed", [0, 1, 2, 3])
def test_magazine_training_learns_to_go_to_the_dispenser_at_the_pump(seed: int) -> None:
    """§2.3: RECEIVE(water) ← HEAR(pump) & GOTO(dispenser), or its AT(dispenser):fut twin."""
    alive = alive_at_end(run("protocols/magazine.yaml", seed))
    assert alive & {"RECEIVE(water) ← GOTO(dispenser) & HEAR(pump)", "RECEIVE(water) ← HEAR(pump) & AT(dispenser):fut"}


def bar_pressing_learnt(seed: int) -> bool:
    """§2.4-§2.5 in one run: HEAR(pump) ← PRESS(bar); CAN(PRESS(bar)) from the impasse at the
    dispenser; then the subject shuttles between the bar (ne-corner) and the dispenser."""
    sink = run("protocols/barpress.yaml", seed)
    alive = alive_at_end(sink)
    if "HEAR(pump) ← PRESS(bar)" not in alive or not any(t.startswith("CAN(PRESS(bar)) ←") for t in alive):
        return False
    pressing = [s for s in sink.of(StepRecord) if s.stage == "bar-press"][-30:]  # once it has learnt
    places = [next(p for p in s.percepts if p.startswith("AT(")) for s in pressing]
    shuttle = sum(place in ("AT(ne-corner)", "AT(dispenser)") for place in places) / len(places)
    presses = sum(s.action == "PRESS(bar)" for s in pressing)
    drinks = sum("RECEIVE(water)" in s.received for s in pressing)
    return shuttle > 0.8 and presses >= 6 and drinks >= 0.6 * presses


def test_bar_pressing_learns_the_pump_and_the_can_goal_and_shuttles() -> None:
    """Measured: the whole outcome in 4 of seeds 0-7 (0, 2, 4, 7). In the others the learner settles on
    a correct but larger rule, such as HEAR(pump) ← GOTO(ne-corner):prev & PRESS(bar); with no false
    alarm and no unexpected pump left it stops creating predictors (§2.6: "a strictly minimal set of
    predictors is not always attained"), and that rule, never blocked at the dispenser, raises no
    CAN goal. Every seed learns that pressing runs the pump."""
    learnt = [seed for seed in range(8) if bar_pressing_learnt(seed)]
    assert len(learnt) >= 4, learnt
    for seed in range(8):
        end = run("protocols/barpress.yaml", seed)
        last = end.of(RunRecord)[-1].t
        pump = [p for p in end.of(PredictorRecord) if p.event == "snapshot" and p.t == last]
        assert any(
            p.consequent == "HEAR(pump)" and "PRESS(bar)" in p.text.split("← ")[1].split(" & ") and p.merit >= 0.8
            for p in pump
        ), seed


@pytest.mark.parametrize("seed", [0, 1])
def test_dmts_all_four_stages_and_the_final_stage_is_learnt(seed: int) -> None:
    """§3.1, §4.1: 10 + 20 + 20 + 120 trials, and ≥ 80% correct over the last 20 trials."""
    sink = run("protocols/dmts.yaml", seed)
    stages = sink.of(StageRecord)
    assert [(s.stage, s.trials, s.reason) for s in stages] == [
        ("magazine", 10, "trials"),
        ("switch-press", 20, "trials"),
        ("light-poke", 20, "trials"),
        ("delayed-match", 120, "trials"),
    ]
    assert last_accuracy(sink, "delayed-match") >= 0.8
    alive = alive_at_end(sink)
    for switch in ("switch1", "switch2"):  # the crucial match relation of §2.2, in some form
        assert any(
            text.startswith("HEAR(pump) ←") and f"PRESS({switch}):past" in text and f"& PRESS({switch})" in text
            for text in alive
        ), switch


@pytest.mark.parametrize("seed", [0, 1, 2])
def test_figure4_rules_perform_the_final_stage(seed: int) -> None:
    """Figure 4's ten predictors, as a fixed set, solve the final DMTS stage (≥ 95% correct)."""
    protocol = load_protocol("protocols/dmts.yaml").protocol
    stage = protocol.model_copy(
        update={
            "stages": [protocol.stages[3]],
            "subject": PredictorsParameters(predictors=list(FIGURE_4), exploration=0.1),
        }
    )
    sink = ListSink()
    simulate(stage, sink, seed=seed)
    record = sink.of(StageRecord)[0]
    assert record.trials == 120
    assert record.correct / (record.correct + record.incorrect) >= 0.95
