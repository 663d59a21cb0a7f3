"""The schedule protocols (issue 11 §4) and benchmarks/schedules.py's table code.

Structural and cheap: each protocol loads and names the schedules its stages are documented to run; the
experiment script's figures (d', the matching fit, medians, the Markdown table, the markers) are checked on
synthetic records with hand-computed values. The experiment itself is slow and is not run here.
"""

from __future__ import annotations

import importlib.util
import math
import statistics
import sys
from pathlib import Path
from types import ModuleType, SimpleNamespace
from typing import Any

import pytest
from measured_block import BEGIN, END

from skinnerlab.language.schedule import Interval
from skinnerlab.protocol import load_protocol

ROOT = Path(__file__).resolve().parents[1]
SCRIPT = ROOT / "benchmarks" / "schedules.py"

#: Each protocol's schedule stages and what they run, in the canonical notation, operandum by operandum.
SCHEDULES: dict[str, dict[str, dict[str, str]]] = {
    "fr": {"crf": {"PRESS(lever)": "CRF"}, "fr5": {"PRESS(lever)": "FR5"}, "fr10": {"PRESS(lever)": "FR10"}},
    "vr": {"crf": {"PRESS(lever)": "CRF"}, "vr5": {"PRESS(lever)": "VR5"}, "vr10": {"PRESS(lever)": "VR10"}},
    "fi": {"crf": {"PRESS(lever)": "CRF"}, "fi20": {"PRESS(lever)": "FI20s"}, "fi40": {"PRESS(lever)": "FI40s"}},
    "vi": {"crf": {"PRESS(lever)": "CRF"}, "vi20": {"PRESS(lever)": "VI20s"}, "vi40": {"PRESS(lever)": "VI40s"}},
    "drl": {"crf": {"PRESS(lever)": "CRF"}, "drl5": {"PRESS(lever)": "DRL5s"}, "drl10": {"PRESS(lever)": "DRL10s"}},
    "progressive-ratio": {
        "crf": {"PRESS(lever)": "CRF"},
        "pr": {"PRESS(lever)": "PR(linear, start=1, increment=2)"},
    },
    "concurrent-vi": {
        "crf-left": {"PRESS(left)": "CRF"},
        "crf-right": {"PRESS(right)": "CRF"},
        "vi15-vi90": {"PRESS(left)": "VI15s", "PRESS(right)": "VI90s"},
        "vi20-vi60": {"PRESS(left)": "VI20s", "PRESS(right)": "VI60s"},
        "vi30-vi30": {"PRESS(left)": "VI30s", "PRESS(right)": "VI30s"},
        "vi60-vi20": {"PRESS(left)": "VI60s", "PRESS(right)": "VI20s"},
        "vi90-vi15": {"PRESS(left)": "VI90s", "PRESS(right)": "VI15s"},
    },
    "chained-schedule": {"crf": {"PRESS(lever)": "CRF"}, "chain": {"PRESS(lever)": "Chain(FR5, FI20s)"}},
    "multiple-schedule": {
        "crf": {"PRESS(lever)": "CRF"},
        "baseline": {"PRESS(lever)": "Mult(VI30s, VI30s)"},
        "discrimination": {"PRESS(lever)": "Mult(VI30s, EXT)"},
    },
    "go-no-go": {},  # trials, not a schedule: see test_go_no_go_scores_detection_by_the_cue
}


def _path(name: str) -> Path:
    path = ROOT / "protocols" / f"{name}.yaml"
    if not path.exists():  # progressive-ratio and go-no-go use keys merged from other branches
        pytest.skip(f"{path.name} is not in protocols/ yet")
    return path


@pytest.mark.parametrize("name", sorted(SCHEDULES))
def test_each_protocol_loads_and_names_its_schedules(name: str) -> None:
    protocol = load_protocol(_path(name)).protocol
    assert protocol.name == name
    assert protocol.step.seconds == 1, "the schedule protocols state a step of one second"
    found = {
        stage.name: {str(operandum): str(schedule) for operandum, schedule in stage.schedule.operanda.items()}
        for stage in protocol.stages
        if stage.schedule is not None
    }
    assert found == SCHEDULES[name]
    first = protocol.stages[0]
    assert first.name == "magazine" and first.free_reinforcement is not None, "magazine training comes first"
    for stage in protocol.stages:
        if stage.schedule is not None:
            assert stage.trial is None and stage.steps is not None
            assert [str(effect) for effect in stage.schedule.reinforce] == ["pump := running"]


@pytest.mark.parametrize("name", sorted(SCHEDULES))
def test_each_protocol_cites_the_schedule_literature(name: str) -> None:
    protocol = load_protocol(_path(name)).protocol
    assert any("Touretzky" in reference for reference in protocol.references)
    assert len(protocol.references) >= 2
    assert "free-operant" in protocol.tags or "trials" in protocol.tags


def test_the_concurrent_stages_share_a_changeover_delay_and_span_both_preferences() -> None:
    protocol = load_protocol(_path("concurrent-vi")).protocol
    pairs = [stage.schedule for stage in protocol.stages if stage.schedule and len(stage.schedule.operanda) == 2]
    assert len(pairs) == 5
    assert {str(schedule.changeover_delay) for schedule in pairs} == {"2s"}
    ratios = []
    for schedule in pairs:
        intervals = list(schedule.operanda.values())
        assert all(isinstance(s, Interval) and s.kind == "VI" for s in intervals)
        left, right = (float(s.time.seconds) for s in intervals if isinstance(s, Interval))
        ratios.append(right / left)  # programmed reinforcer ratio, left over right
    assert ratios == [6.0, 3.0, 1.0, 1 / 3, 1 / 6]


def test_the_signalled_compounds_light_each_component() -> None:
    chained = load_protocol(_path("chained-schedule")).protocol.stages[-1].schedule
    multiple = load_protocol(_path("multiple-schedule")).protocol.stages[-1].schedule
    assert chained is not None and multiple is not None
    assert [str(effect) for effect in chained.stimuli] == ["light := red", "light := green"]
    assert [str(effect) for effect in multiple.stimuli] == ["light := green", "light := red"]
    assert str(multiple.component_duration) == "60s"


def test_go_no_go_scores_detection_by_the_cue() -> None:
    protocol = load_protocol(_path("go-no-go")).protocol
    stage = protocol.stages[-1]
    assert stage.detection is not None and (stage.detection.variable, stage.detection.signal) == ("cue", "go")
    assert stage.trial is not None and "cue" in stage.trial.variables


def test_progressive_ratio_ends_at_a_breakpoint() -> None:
    protocol = load_protocol(_path("progressive-ratio")).protocol
    criterion = protocol.stages[-1].criterion
    assert criterion is not None and getattr(criterion, "breakpoint", None) == 300


# --- benchmarks/schedules.py on synthetic records ------------------------------------------------------------------


@pytest.fixture(scope="module")
def script() -> ModuleType:
    spec = importlib.util.spec_from_file_location("schedules_experiment", SCRIPT)
    assert spec is not None and spec.loader is not None
    module = importlib.util.module_from_spec(spec)
    sys.modules[spec.name] = module  # dataclasses look their module up
    spec.loader.exec_module(module)
    return module


def measures(stage: str, **fields: Any) -> SimpleNamespace:
    """A stand-in for a /measures record with the named fields (read by duck typing, as the script does)."""
    values: dict[str, Any] = {
        "index": 0,
        "response_rate": None,
        "post_reinforcement_pause": None,
        "run_rate": None,
        "reinforcers": 0,
        "breakpoint": None,
        "responses": {},
        "reinforced": {},
        "components": [],
        "irt": None,
    }
    values.update(fields)
    return SimpleNamespace(topic="/measures", stage=stage, **values)


def trial(stage: str, cue: str, outcome: str | None) -> SimpleNamespace:
    return SimpleNamespace(topic="/trial", stage=stage, outcome=outcome, variables={"cue": cue}, correction=False)


def test_a_stage_d_prime_is_the_analyses_one_and_none_without_both_kinds_of_trial(script: ModuleType) -> None:
    z = statistics.NormalDist().inv_cdf
    # 2 go trials: a hit and an omission (a miss); 2 no-go: a false alarm and an omission (a correct rejection)
    trials = [
        trial("s", "go", "correct"),
        trial("s", "go", None),
        trial("s", "nogo", "incorrect"),
        trial("s", "nogo", None),
    ]
    assert script.stage_d_prime(trials, "cue", "go") == pytest.approx(z(1.5 / 3) - z(1.5 / 3))
    assert script.stage_d_prime(trials[:1] + trials[3:], "cue", "go") == pytest.approx(2 * z(0.75))  # 1.349
    assert script.stage_d_prime(trials[:2], "cue", "go") is None  # no noise trial
    assert script.stage_d_prime([], "cue", "go") is None


def step(t: int, action: str | None = None, received: bool = False) -> SimpleNamespace:
    return SimpleNamespace(topic="/step", stage="s", t=t, action=action, received=["water"] if received else [])


def test_the_quarter_life_pools_the_intervals_between_reinforcers(script: ModuleType) -> None:
    press = "PRESS(lever)"
    steps = [
        step(-3, press),  # before the first reinforcer: in no interval
        step(0, received=True),
        step(2, press),  # interval 0-10: at 0.2, 0.6, 0.8, 1.0
        step(6, press),
        step(7, "GOTO(dispenser)"),  # not an operandum
        step(8, press),
        step(10, press, received=True),
        step(12, press),  # interval 10-20: at 0.2, 0.4, 0.8, 1.0
        step(14, press),
        step(18, press),
        step(20, press, received=True),
        step(21, press),  # after the last reinforcer: in no interval
    ]
    # pooled and sorted: 0.2, 0.2, 0.4, 0.6, 0.8, 0.8, 1.0, 1.0; a quarter of the 8 responses by 0.2
    assert script.quarter_life(steps, {press}) == pytest.approx(0.2)
    # interval 10-20 alone: 0.2, 0.4, 0.8, 1.0; its first response is a quarter of 4
    assert script.quarter_life(steps[6:], {press}) == pytest.approx(0.2)
    # a late run: responses at 7, 8, 9, 10 of 0-10 give 0.7
    late = [step(0, received=True), *(step(t, press) for t in (7, 8, 9)), step(10, press, received=True)]
    assert script.quarter_life(late, {press}) == pytest.approx(0.7)
    assert script.quarter_life(steps[:2], {press}) is None  # no complete interval
    assert script.quarter_life(steps, {"PRESS(other)"}) is None


def test_the_fit_is_read_as_sensitivity_and_bias(script: ModuleType) -> None:
    assert script.fitted({"a": 0.8, "b": 1.25, "log_b": 0.097, "r2": 1.0, "stages": 5}) == (0.8, 1.25)
    assert script.fitted(None) is None


def test_a_run_summary_takes_stages_components_matching_and_d_prime(script: ModuleType) -> None:
    records = [
        step(0, received=True),
        step(4, "PRESS(left)"),
        step(5, "PRESS(left)", received=True),  # one interval, 0-5: responses at 0.8 and 1.0
        measures(
            "crf",
            response_rate=20.0,
            reinforcers=60,
            responses={"PRESS(left)": 60},
            irt={"q1": 2, "median": 3, "q3": 4, "n": 59},
        ),
        # B1/B2 = 3, R1/R2 = 2; then B1/B2 = 1/3, R1/R2 = 1/2: a = log 3 / log 2, b = 1
        measures("p1", reinforcers=30, responses={"L": 300, "R": 100}, reinforced={"L": 20, "R": 10}),
        measures("p2", reinforcers=30, responses={"L": 100, "R": 300}, reinforced={"L": 10, "R": 20}),
        measures("p3", reinforcers=5, responses={"L": 100, "R": 0}, reinforced={"L": 5, "R": 0}),  # not fitted
        measures(
            "mult",
            response_rate=10.0,
            components=[
                {"component": 0, "schedule": "VI30s", "response_rate": 15.0, "reinforcers": 9},
                # an entry as a record with attributes, not a mapping: read alike
                SimpleNamespace(
                    component=1, schedule="EXT", response_rate=5.0, reinforcers=0, post_reinforcement_pause=None
                ),
            ],
        ),
        trial("gng", "go", "correct"),
        trial("gng", "nogo", "correct"),
        measures("gng", reinforcers=1),
        measures("crf", response_rate=30.0),  # the stage again, after a regression
    ]
    run = script.summarise_run(records, {"gng": ("cue", "go")})
    assert list(run.rows) == [
        "crf",
        "p1",
        "p2",
        "p3",
        "mult",
        "mult [c0 VI30s]",
        "mult [c1 EXT]",
        "gng",
        "crf #2",
    ]
    assert run.rows["crf"].response_rate == 20.0 and run.rows["crf #2"].response_rate == 30.0
    assert run.rows["crf"].irt_median == 3 and run.rows["crf #2"].irt_median is None
    assert run.rows["crf"].quarter_life == pytest.approx(0.8) and run.rows["p1"].quarter_life is None
    assert run.rows["mult [c1 EXT]"].response_rate == 5.0 and run.rows["mult [c0 VI30s]"].reinforcers == 9
    # one hit, one correct rejection: H = 1.5 / 2, F = 0.5 / 2, d' = 2 z(0.75)
    assert run.rows["gng"].d_prime == pytest.approx(2 * statistics.NormalDist().inv_cdf(0.75))
    assert run.rows["p1"].d_prime is None
    a, b = run.matching
    assert a == pytest.approx(math.log(3) / math.log(2)) and b == pytest.approx(1.0)


def test_median_ignores_missing_values(script: ModuleType) -> None:
    assert script.median([3, None, 1, 2]) == 2
    assert script.median([None, None]) is None
    assert script.median([1.0, 4.0]) == 2.5


def test_the_table_pairs_the_skinnerbot_with_the_random_subject(script: ModuleType) -> None:
    figures = script.StageFigures
    run = script.RunFigures

    def one(rate: float | None, reinforcers: int, fit: tuple[float, float] | None) -> Any:
        return run({"vi20": figures(response_rate=rate, reinforcers=reinforcers)}, fit)

    runs = {
        "vi": {
            "own": [one(10.0, 100, (0.9, 1.0)), one(14.0, 120, (0.7, 1.2)), one(12.0, 110, None)],
            "random": [one(50.0, 140, None), one(None, 150, None)],
        }
    }
    text = script.table(runs, {"vi": {"vi20": "`PRESS(lever): VI20s`"}})
    rows = [line for line in text.splitlines() if line.startswith("| vi ")]
    # median rate 12 / 50 (the None left out); reinforcers 110 / 145; no PRP, IRT, run rate, breakpoint or d'
    assert rows[0] == "| vi | vi20 | `PRESS(lever): VI20s` | 12 / 50 | — | — | — | 110 / 145 | — | — | — |"
    # matching: a = median(0.9, 0.7) = 0.8, b = 1.1 over the skinnerbot's 2 fitted seeds, none for random
    assert rows[1] == "| vi | 0.8 / — | 1.1 / — | 2 / 0 |"


def test_the_table_goes_between_the_markers_and_staleness_is_detected(script: ModuleType) -> None:
    doc = f"# Schedules\n\nprose\n\n{BEGIN}\nold table\n{END}\n\nmore prose\n"
    updated = script.with_measured(doc, "new table\n")
    assert updated == f"# Schedules\n\nprose\n\n{BEGIN}\nnew table\n{END}\n\nmore prose\n"
    assert script.is_stale(doc, "new table\n")
    assert not script.is_stale(updated, "new table\n")
    with pytest.raises(SystemExit, match="markers"):
        script.with_measured("no markers here", "x")


def test_the_doc_has_the_markers_and_names_every_protocol(script: ModuleType) -> None:
    doc = (ROOT / "docs" / "schedules.md").read_text(encoding="utf-8")
    assert doc.index(BEGIN) < doc.index(END)
    for name in script.PROTOCOLS:
        assert f"{name}.yaml" in doc
