"""``skinnerlab.sweep_results``: the table written and read back, per-run figures, quartiles and medians per point."""

from __future__ import annotations

import statistics
from pathlib import Path
from typing import Any

import pytest
from hypothesis import given
from hypothesis import strategies as st

from skinnerlab.errors import SweepError
from skinnerlab.sweep_results import (
    FIGURES,
    by_point,
    is_results_table,
    quartiles,
    read_results,
    run_figures,
    sweep_summary,
    write_results,
)


def _row(run: str, seed: int, key: Any, index: int, stage: str, **figures: Any) -> dict[str, Any]:
    base = {name: 0 for name in FIGURES}
    base.update(
        run_id=run, seed=seed, subject="skinnerbot", k=key, stage_index=index, stage=stage, run_reason="completed"
    )
    base.update(figures)
    return base


ROWS = [  # two runs at k=1 (two stages each), one at k=2 that ended in its first stage
    _row("a", 1, 1, 0, "s1", trials=10, steps=100, run_steps=300, reinforcers=5, accuracy_last_20=0.5),
    _row("a", 1, 1, 1, "s2", trials=20, steps=200, run_steps=300, reinforcers=7, accuracy_last_20=0.9),
    _row("b", 2, 1, 0, "s1", trials=10, steps=120, run_steps=400, reinforcers=4, accuracy_last_20=0.4),
    _row("b", 2, 1, 1, "s2", trials=20, steps=280, run_steps=400, reinforcers=8, accuracy_last_20=0.7),
    _row("c", 1, 2, 0, "s1", trials=30, steps=900, run_steps=900, reinforcers=2, accuracy_last_20=0.2),
]
ROWS[4]["run_reason"] = "max_steps"


def test_a_run_is_summed_over_its_stages_and_judged_by_its_last() -> None:
    runs = run_figures(ROWS, ["k"])
    assert [(r["k"], r["seed"], r["trials"], r["steps"], r["reinforcers"], r["accuracy"]) for r in runs] == [
        (1, 1, 30, 300, 12, 0.9),
        (1, 2, 30, 400, 12, 0.7),
        (2, 1, 30, 900, 2, 0.2),
    ]
    assert [r["completed"] for r in runs] == [True, True, False]
    staged = run_figures(ROWS, ["k"], "s2")
    found = [(r["trials"], r["steps"], r["accuracy"]) for r in staged]
    assert found == [(20, 200, 0.9), (20, 280, 0.7), (None, None, None)]  # run c never ended s2


def test_the_summary_has_the_medians_per_grid_point() -> None:
    points = sweep_summary(ROWS, ["k"])
    assert points[0] == {
        "k": 1,
        "runs": 2,
        "completed": 2,
        "accuracy": pytest.approx(0.8),
        "trials": 30,
        "steps": 350,
        "reinforcers": 12,
        "predictors": 0,
    }
    assert points[1]["k"] == 2 and points[1]["completed"] == 0 and points[1]["steps"] == 900


@given(st.lists(st.floats(-1e6, 1e6), min_size=1, max_size=30))
def test_quartiles_bracket_the_median(values: list[float]) -> None:
    low, middle, high = quartiles(sorted(values))
    assert low <= middle <= high
    assert middle == pytest.approx(statistics.median(values))
    assert min(values) <= low and high <= max(values)


def test_an_unknown_figure_gets_a_suggestion() -> None:
    with pytest.raises(SweepError, match="did you mean 'steps'"):
        by_point(run_figures(ROWS, ["k"]), ["k"], "step")


def test_the_table_reads_back_as_written_and_a_mixed_column_becomes_texts(tmp_path: Path) -> None:
    write_results(tmp_path, "p", ["k"], [dict(row) for row in ROWS])
    rows, keys, protocol = read_results(tmp_path)
    assert (keys, protocol) == (("k",), "p")
    assert [row["steps"] for row in rows] == [100, 200, 120, 280, 900]
    assert is_results_table(tmp_path / "results.parquet") and is_results_table(tmp_path / "results.csv")
    mixed = [dict(ROWS[0]), {**ROWS[4], "k": "fast"}]
    write_results(tmp_path, "p", ["k"], mixed)
    assert [row["k"] for row in read_results(tmp_path)[0]] == ["1", "fast"]


def test_a_table_not_written_by_a_sweep_is_refused(tmp_path: Path) -> None:
    (tmp_path / "results.parquet").write_bytes(b"PAR1 not really")
    with pytest.raises(SweepError, match="not a results table written by skinnerlab sweep"):
        read_results(tmp_path)
    with pytest.raises(SweepError, match=r"no results\.parquet"):
        read_results(tmp_path / "elsewhere")
