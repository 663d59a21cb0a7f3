"""The readings that make or break DMTS learning (docs/model.md R3, R11, R23, and "What was measured"
there), as regression tests: with the default the four stages are learnt; flipped, they are not.

Measured over 40 seeds by ``python benchmarks/departures.py`` (its table is in docs/model.md): PRESS
persistence of 4 instead of the paper's 8 breaks learning (the sample press has faded by the match
press), and counting stimuli while present rather than at onset weakens it. These tests check the same
on a few seeds each.
"""

from __future__ import annotations

import statistics

import pytest

from skinnerlab.engine import ListSink, simulate
from skinnerlab.protocol import load_protocol
from skinnerlab.records import ReinforcerRecord, TrialRecord

SEEDS = (0, 1, 2)


def final_accuracy(overrides: tuple[str, ...], seed: int) -> float:
    """Correct of the last 20 judged delayed-match trials that offered both switches: a correction trial
    (§4.1) offers only the right one, so counting it would credit a subject that cannot tell them apart."""
    sink = ListSink()
    simulate(load_protocol("protocols/dmts.yaml", overrides).protocol, sink, seed=seed)
    outcomes = [t.outcome for t in sink.of(TrialRecord) if t.stage == "delayed-match" and not t.correction][-20:]
    judged = outcomes.count("correct") + outcomes.count("incorrect")
    return outcomes.count("correct") / judged if judged else 0.0


@pytest.fixture(scope="module")
def default_accuracy() -> float:
    return statistics.fmean(final_accuracy((), seed) for seed in SEEDS)


def test_the_defaults_learn_dmts(default_accuracy: float) -> None:
    assert default_accuracy >= 0.85


def test_press_persistence_of_four_breaks_learning(default_accuracy: float) -> None:
    """§2.2: PRESS lasts 8 steps; with 4 the sample press is forgotten before the match press."""
    flipped = statistics.fmean(final_accuracy(("subject.persistence.PRESS=4",), seed) for seed in SEEDS)
    assert flipped < 0.7 < default_accuracy


def test_stimuli_counted_while_present_weaken_learning(default_accuracy: float) -> None:
    """docs/model.md R23: a stimulus reinforcer counted as received on every step it is present, not at its
    onset, gives false alarms at every step after the first (over 40 seeds in docs/model.md's table, far
    fewer seeds learn)."""
    flipped = statistics.fmean(final_accuracy(("subject.stimulus_counting=presence",), seed) for seed in SEEDS)
    assert flipped < 0.8 and flipped < default_accuracy - 0.1


def test_without_the_reset_the_final_stage_is_not_learnt(default_accuracy: float) -> None:
    """§2.1.2, §3.1 (docs/model.md R11): with the paper's readings of the deletion rules, the stale stage-2/3
    predictors are not displaced by themselves; the nonstationarity reset is what lets stage 4 be learnt."""
    flipped = statistics.fmean(final_accuracy(("subject.nonstationarity.enabled=false",), seed) for seed in SEEDS)
    assert flipped < 0.7 < default_accuracy


def test_the_reset_fires_when_stage_four_changes_the_contingencies() -> None:
    """§3.1: at stage 4 the pump's established predictors turn unreliable and its reinforcer is reset (as
    often as the criterion holds: ``max_resets`` none, the paper's; its limit is unit-tested)."""
    sink = ListSink()
    simulate(load_protocol("protocols/dmts.yaml").protocol, sink, seed=0)
    resets = [r for r in sink.of(ReinforcerRecord) if r.event == "reset"]
    stage4 = next(t.start for t in sink.of(TrialRecord) if t.stage == "delayed-match")
    assert any(r.reinforcer == "HEAR(pump)" and r.t >= stage4 for r in resets)
    assert not any(r.t < stage4 and r.reinforcer == "HEAR(pump)" for r in resets)  # nothing changed before it
