"""The analyses over a run's records: matching-law fit, outcomes by variable, detection and d', in the summary."""

from __future__ import annotations

import json
import math
from pathlib import Path

import pytest

from skinnerlab.records import MeasuresRecord, Outcome, Record, RunRecord, StageRecord, StepRecord, TrialRecord
from skinnerlab.trace import TraceWriter, read_trace
from skinnerlab.trace.analyses import (
    by_variable,
    d_prime,
    detection_specs,
    detection_table,
    matching,
    matching_fit,
    stage_measures,
)
from skinnerlab.trace.indexed import open_trace
from skinnerlab.trace.tables import accuracy, summary, summary_table

L, R = "PRESS(left)", "PRESS(right)"


def measures(stage: str, start: int, t: int, responses: dict[str, int], reinforced: dict[str, int]) -> MeasuresRecord:
    total, steps = sum(responses.values()), t - start + 1
    return MeasuresRecord(
        t=t,
        stage=stage,
        index=0,
        start=start,
        steps=steps,
        responses=responses,
        reinforcers=sum(reinforced.values()),
        reinforced=reinforced,
        response_rate=100 * total / steps,
        post_reinforcement_pause=None,
        irt=None,
        run_rate=None,
    )


def test_matching_fit_by_hand() -> None:
    # log R: 0, 1, 2; log B: 0, 1, 1 -> a = 0.5, log b = 1/6, r2 = 1 - (1/6)/(2/3) = 0.75
    fit = matching_fit([(1, 1), (10, 10), (100, 10)])
    assert fit is not None
    assert fit["a"] == pytest.approx(0.5)
    assert fit["log_b"] == pytest.approx(1 / 6)
    assert fit["b"] == pytest.approx(10 ** (1 / 6))
    assert fit["r2"] == pytest.approx(0.75)
    assert fit["stages"] == 3


def test_matching_fit_needs_two_different_ratios() -> None:
    assert matching_fit([(2, 3)]) is None
    assert matching_fit([(2, 3), (2, 5)]) is None


@pytest.mark.parametrize(("a", "b"), [(1.0, 2.0), (0.8, 1.0), (0.6, 0.5)])
def test_matching_recovers_known_sensitivity_and_bias(a: float, b: float) -> None:
    ratios = [1 / 8, 1 / 2, 1, 3, 8]
    points = [(r, b * r**a) for r in ratios]
    fit = matching_fit(points)
    assert fit is not None
    assert fit["a"] == pytest.approx(a) and fit["b"] == pytest.approx(b) and fit["r2"] == pytest.approx(1.0)


def test_matching_over_stage_records() -> None:
    records = [
        measures("one", 0, 99, {L: 200, R: 100}, {L: 10, R: 10}),  # R 1, B 2
        measures("two", 100, 199, {L: 400, R: 50}, {L: 40, R: 10}),  # R 4, B 8
        measures("three", 200, 299, {L: 100, R: 100}, {L: 10, R: 20}),  # R 1/2, B 1
        measures("no-right-reinforcers", 300, 399, {L: 100, R: 100}, {L: 10, R: 0}),
        measures("one-operandum", 400, 499, {L: 100}, {L: 10}),
    ]
    result = matching(records)
    assert [stage["stage"] for stage in result["stages"]] == ["one", "two", "three"]
    assert result["stages"][1] == {
        "stage": "two",
        "index": 0,
        "operanda": [L, R],
        "responses": [400, 50],
        "reinforcers": [40, 10],
        "response_ratio": 8.0,
        "reinforcer_ratio": 4.0,
    }
    fit = result["fit"]  # B1/B2 = 2 (R1/R2)^1
    assert (
        fit["a"] == pytest.approx(1.0)
        and fit["b"] == pytest.approx(2.0)
        and fit["log_b"] == pytest.approx(math.log10(2))
    )


def trial(t: int, outcome: Outcome | None, cue: str, side: str = "left") -> TrialRecord:
    return TrialRecord(t=t, stage="s", trial=t, index=t, start=t, outcome=outcome, variables={"cue": cue, "side": side})


TRIALS = (
    [trial(i, "correct", "go") for i in range(8)]
    + [trial(8, "incorrect", "go"), trial(9, "omission", "go")]
    + [trial(10, "incorrect", "nogo")]
    + [trial(11 + i, "correct", "nogo", "right") for i in range(6)]
    + [trial(17 + i, "omission", "nogo", "right") for i in range(3)]
)


def test_d_prime_by_hand() -> None:
    # H = 8.5/11 = 0.7727, F = 1.5/11 = 0.1364; z(H) = 0.748, z(F) = -1.097 (normal table)
    assert d_prime(8, 2, 1, 9) == pytest.approx(1.845, abs=1e-3)
    # no false alarms at all is still finite: H = 5.5/6, F = 0.5/6
    assert d_prime(5, 0, 0, 5) == pytest.approx(2 * 1.383, abs=2e-3)


def test_detection_table() -> None:
    table = detection_table(TRIALS, "cue", "go")
    assert {key: table[key] for key in ("hits", "misses", "false_alarms", "correct_rejections")} == {
        "hits": 8,
        "misses": 2,
        "false_alarms": 1,
        "correct_rejections": 9,
    }
    assert table["hit_rate"] == 0.8 and table["false_alarm_rate"] == 0.1
    assert table["d_prime"] == pytest.approx(1.845, abs=1e-3)


def test_by_variable() -> None:
    table = by_variable(TRIALS)
    assert table["cue"] == {
        "go": {"correct": 8, "incorrect": 1, "omission": 1},
        "nogo": {"correct": 6, "incorrect": 1, "omission": 3},
    }
    assert table["side"] == {
        "left": {"correct": 8, "incorrect": 2, "omission": 1},
        "right": {"correct": 6, "incorrect": 0, "omission": 3},
    }


def test_detection_specs_from_the_resolved_protocol() -> None:
    resolved = {
        "stages": [{"name": "a", "detection": None}, {"name": "b", "detection": {"variable": "cue", "signal": "go"}}]
    }
    assert detection_specs({"protocol.resolved.json": json.dumps(resolved).encode()}) == {"b": ("cue", "go")}
    assert detection_specs({}) == {}
    assert detection_specs({"protocol.resolved.json": b"not json"}) == {}


def test_stage_measures_pairs_each_stage_with_its_own() -> None:
    stages = [
        StageRecord(
            t=9,
            stage="a",
            index=0,
            start=0,
            reason="steps",
            trials=0,
            steps=10,
            reinforcers=0,
            correct=0,
            incorrect=0,
            omissions=0,
        ),
        StageRecord(
            t=19,
            stage="b",
            index=1,
            start=10,
            reason="steps",
            trials=0,
            steps=10,
            reinforcers=0,
            correct=0,
            incorrect=0,
            omissions=0,
        ),
    ]
    found = measures("b", 10, 19, {L: 1}, {L: 0})
    assert stage_measures(stages, [found]) == [None, found]


def synthetic_trace(path: Path) -> Path:
    """A go/no-go stage (20 trials, one a step) and two concurrent stages, with their measures."""
    records: list[Record] = []
    for t, record in enumerate(TRIALS):
        records.append(
            StepRecord(t=t, stage="s", trial=t + 1, phase="cue", percepts=[], available=[], action=None, devices={})
        )
        records.append(record.model_copy(update={"trial": t + 1, "index": t + 1}))
    records.append(measures("s", 0, 19, {"PRESS(bar)": 0}, {"PRESS(bar)": 0}))
    records.append(
        StageRecord(
            t=19,
            stage="s",
            index=0,
            start=0,
            reason="trials",
            trials=20,
            steps=20,
            reinforcers=0,
            correct=14,
            incorrect=2,
            omissions=4,
        )
    )
    for index, (start, resp, rein) in enumerate(
        [(20, {L: 30, R: 10}, {L: 9, R: 3}), (30, {L: 10, R: 10}, {L: 4, R: 4})]
    ):
        name = f"conc{index}"
        for t in range(start, start + 10):
            records.append(
                StepRecord(t=t, stage=name, trial=21, phase=None, percepts=[], available=[], action=None, devices={})
            )
        records.append(measures(name, start, start + 9, resp, rein))
        records.append(
            StageRecord(
                t=start + 9,
                stage=name,
                index=index + 1,
                start=start,
                reason="steps",
                trials=0,
                steps=10,
                reinforcers=sum(rein.values()),
                correct=0,
                incorrect=0,
                omissions=0,
            )
        )
    records.append(RunRecord(t=39, reason="completed", steps=40, stages_completed=3))
    resolved = {
        "stages": [
            {"name": "s", "detection": {"variable": "cue", "signal": "go"}},
            {"name": "conc0"},
            {"name": "conc1"},
        ]
    }
    attachments = [("protocol.resolved.json", "application/json", json.dumps(resolved).encode())]
    with TraceWriter(path, metadata={"run": {"protocol": "gng", "seed": "1"}}, attachments=attachments) as writer:
        for record in records:
            writer.write(record)
    return path


@pytest.mark.parametrize("reader", [read_trace, open_trace])
def test_summary_holds_the_analyses(tmp_path: Path, reader: object) -> None:
    trace = reader(synthetic_trace(tmp_path / "t.mcap"))  # type: ignore[operator]
    figures = summary(trace)
    go_nogo, conc0, conc1 = figures["stages"]
    assert go_nogo["detection"]["hits"] == 8 and go_nogo["detection"]["correct_rejections"] == 9
    assert go_nogo["by_variable"]["cue"]["nogo"] == {"correct": 6, "incorrect": 1, "omission": 3}
    assert conc0["measures"]["responses"] == {L: 30, R: 10} and conc1["detection"] is None
    assert conc0["by_variable"] == {}
    fit = figures["matching"]["fit"]  # (R 3, B 3) and (R 1, B 1): a = 1, b = 1
    assert fit["a"] == pytest.approx(1.0) and fit["b"] == pytest.approx(1.0) and fit["stages"] == 2
    text = summary_table(figures)
    assert "s: detection cue = go: hits 8, misses 2, false alarms 1, correct rejections 9" in text
    assert f"conc0: responses {L} 30, {R} 10; rate 400/100 steps" in text
    assert "matching over 2 stages: a 1.000, b 1.000" in text


def _scoring_trials() -> list[TrialRecord]:
    """Go/no-go trials of which the correction trials would change every figure if they were counted."""
    plan = [("go", "correct", False), ("nogo", "incorrect", False), ("nogo", "correct", True), ("go", "omission", True)]
    return [
        TrialRecord(t=n, stage="s", trial=n + 1, index=n + 1, start=n, outcome=outcome, correction=correction,
                    variables={"cue": cue})
        for n, (cue, outcome, correction) in enumerate(plan)
    ]  # fmt: skip


def test_correction_trials_are_not_scored_by_the_analyses() -> None:
    """A correction trial (§4.1) counts in neither the outcomes by variable, the detection table nor accuracy."""
    trials = _scoring_trials()
    assert by_variable(trials) == {
        "cue": {
            "go": {"correct": 1, "incorrect": 0, "omission": 0},
            "nogo": {"correct": 0, "incorrect": 1, "omission": 0},
        }
    }
    table = detection_table(trials, "cue", "go")
    assert (table["hits"], table["misses"], table["false_alarms"], table["correct_rejections"]) == (1, 0, 1, 0)
    assert accuracy(trials) == 0.5
    assert accuracy(trials[2:]) is None  # only correction trials: nothing was judged
