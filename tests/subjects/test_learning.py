"""End-to-end learning: the skinnerbot acquires the paper's predictors in the shipped protocols.

Magazine training (§2.3), bar pressing with a CAN goal (§2.4-§2.5) and the four DMTS stages
(§3.1, §4.1) with a few seeds each; Figure 4's rules as a fixed set solve the final stage. These
runs take a second or two each; the seed sweeps behind the issue's figures are in
``benchmarks/dmts_learning.py``.
"""

from __future__ import annotations

import math
from collections import Counter
from statistics import median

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
    """Measured: the whole outcome in 6 of seeds 0-7 and 21 of seeds 0-29 (3 of 8 before barpress.yaml's magazine
    training was cut short in issue 13 §4). Where it is not, the learner may settle on
    a correct but larger rule, such as HEAR(pump) ← GOTO(ne-corner):prev & PRESS(bar); with no false
    alarm and no unexpected pump left it stops creating predictors (§2.6: "a strictly minimal set of
    predictors is not always attained"), and that rule, never blocked at the dispenser, raises no
    CAN goal. Every seed learns that pressing runs the pump: a HEAR(pump) rule with PRESS(bar) right in at least
    four of five applications (its rate, not its merit: a nonstationarity reset late in the stage zeroes the
    counts)."""
    learnt = [seed for seed in range(8) if bar_pressing_learnt(seed)]
    assert len(learnt) >= 6, learnt
    for seed in range(8):
        end = run("protocols/barpress.yaml", seed)
        last = end.of(RunRecord)[-1].t
        pump = [p for p in end.of(PredictorRecord) if p.event == "snapshot" and p.t == last]
        assert any(
            p.consequent == "HEAR(pump)"
            and "PRESS(bar)" in p.text.split("← ")[1].split(" & ")
            and p.applications >= 3
            and p.successes >= 0.8 * p.applications
            for p in pump
        ), seed


def latencies(sink: ListSink, stage: str, phase: str) -> list[int]:
    """Per trial of ``stage``, the steps spent in ``phase`` (how long the subject took to respond)."""
    counts = Counter(s.trial for s in sink.of(StepRecord) if s.stage == stage and s.phase == phase)
    return [counts[trial] for trial in sorted(counts)]


def chance_of_at_least(correct: int, judged: int, p: float = 0.5) -> float:
    """P(X ≥ correct) for X ~ Binomial(judged, p): how likely a subject choosing at random does this well."""
    return sum(math.comb(judged, k) * p**k * (1 - p) ** (judged - k) for k in range(correct, judged + 1))


@pytest.mark.parametrize("seed", [0, 1])
def test_dmts_all_four_stages_and_the_final_stage_is_learnt(seed: int) -> None:
    """§3.1, §4.1, measured on seeds 0-5: the subject presses the lone switch sooner (median of the first 5
    switch-press trials 18-22 steps, of the last 5 at most 3), pokes sooner when the light comes on (first 5
    trials 9-16, last 10 at most 2), and in the full task, judged on the trials that offer both switches (a
    correction trial offers only the right one, §4.1), is right in ≥ 16 of the last 20, above the first 20
    and beyond chance (p < 0.01 for a coin)."""
    sink = run("protocols/dmts.yaml", seed)
    assert [(s.stage, s.reason) for s in sink.of(StageRecord)] == [
        ("magazine", "trials"),
        ("switch-press", "trials"),
        ("light-poke", "trials"),
        ("delayed-match", "trials"),
    ]
    press = latencies(sink, "switch-press", "present")
    assert median(press[-5:]) <= 3 < median(press[:5])
    poke = latencies(sink, "light-poke", "light")
    assert median(poke[-10:]) <= 2 < median(poke[:5])
    choices = [t.outcome for t in sink.of(TrialRecord) if t.stage == "delayed-match" and not t.correction]
    judged = [o for o in choices if o in ("correct", "incorrect")]
    first, last = judged[:20].count("correct"), judged[-20:].count("correct")
    assert last >= 16 and last > first
    assert chance_of_at_least(last, 20) < 0.01
    alive = alive_at_end(sink)
    for switch in ("switch1", "switch2"):  # the crucial match relation of §2.2, in some form
        assert any(
            text.startswith("HEAR(pump) ←") and f"PRESS({switch}):past" in text and f"& PRESS({switch})" in text
            for text in alive
        ), switch


def final_stage_choices(seed: int, exploration: float) -> tuple[list[str], list[StepRecord]]:
    """Figure 4's ten predictors as a fixed set in the final DMTS stage: the outcomes of the trials that
    offered both switches, and the steps at which a switch was pressed in the match phase."""
    protocol = load_protocol("protocols/dmts.yaml").protocol
    stage = protocol.model_copy(
        update={
            "stages": [protocol.stages[3]],
            "subject": PredictorsParameters(predictors=list(FIGURE_4), exploration=exploration),
        }
    )
    sink = ListSink()
    simulate(stage, sink, seed=seed)
    judged = [t.outcome for t in sink.of(TrialRecord) if not t.correction and t.outcome in ("correct", "incorrect")]
    switches = ("PRESS(switch1)", "PRESS(switch2)")
    return judged, [s for s in sink.of(StepRecord) if s.phase == "match" and s.action in switches]


@pytest.mark.parametrize("seed", [0, 1, 2])
def test_figure4_rules_perform_the_final_stage(seed: int) -> None:
    """Figure 4's ten predictors, as a fixed set, solve the final DMTS stage: ≥ 95% correct on the trials that
    offer both switches, nearly every trial (of 120) ends in a choice, and the match presses are the rules'
    (measured on seeds 0-2: 120 of 120 right, 115-118 of 120 presses by a rule). The control, the same set
    choosing at random (exploration 1.0), is right in 42-51 of 90-103 and never by a rule."""
    judged, presses = final_stage_choices(seed, 0.1)
    assert len(judged) >= 110
    assert judged.count("correct") / len(judged) >= 0.95
    assert sum(s.predictor is not None for s in presses) >= 0.9 * len(presses)
    judged, presses = final_stage_choices(seed, 1.0)
    assert judged.count("correct") / len(judged) < 0.7
    assert all(s.predictor is None for s in presses)
