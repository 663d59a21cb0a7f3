"""A sweep's results table: one row per run x stage, every swept key a column, written as
``DIR/results.parquet`` and ``DIR/results.csv``, and read back for summaries and plots.

A row's figures are the ones a run already gives (:class:`skinnerlab.run.StageFigures`, from its
StageRecord and the predictors it made) and the trace summary's (``skinnerlab.trace.summary``: the
last-20 accuracy and the stage's schedule measures), never computed a second way.
"""

from __future__ import annotations

import contextlib
import json
from collections.abc import Sequence
from pathlib import Path
from typing import Any

from skinnerlab.batch import SeedFigures
from skinnerlab.errors import SweepError
from skinnerlab.outputs import write_replacing

__all__ = [
    "FIGURES",
    "METRICS",
    "RESULTS_CSV",
    "RESULTS_PARQUET",
    "by_point",
    "is_results_table",
    "quartiles",
    "read_results",
    "require_pyarrow",
    "run_figures",
    "stage_rows",
    "sweep_summary",
    "write_results",
]

RESULTS_PARQUET = "results.parquet"
RESULTS_CSV = "results.csv"

FIGURES = (
    "stage_index",
    "stage",
    "stage_reason",
    "run_reason",
    "run_steps",
    "trials",
    "steps",
    "reinforcers",
    "correct",
    "incorrect",
    "omissions",
    "accuracy",
    "accuracy_last_20",
    "predictors_created",
    "predictors_deleted",
    "response_rate",
    "post_reinforcement_pause",
    "irt_median",
    "run_rate",
    "breakpoint",
)
"""A stage's columns after ``run_id``, ``seed``, ``subject`` and the swept keys: the StageRecord's and
StageFigures' counts, the trace summary's last-20 accuracy, and the stage's schedule measures (None
where a stage has none)."""

_METADATA_KEY = b"skinnerlab.sweep"
"""The parquet schema metadata that marks a results table as one a sweep wrote (and names its keys)."""


def stage_rows(figures: SeedFigures, summary: dict[str, Any]) -> tuple[dict[str, Any], ...]:
    """A run's rows, one per stage that ended: its StageFigures and the trace summary's figures for it."""
    rows = []
    for index, (stage, entry) in enumerate(zip(figures.stages, summary["stages"], strict=False)):
        record = stage.record
        measures = entry.get("measures") or {}
        irt = measures.get("irt") or {}
        rows.append(
            {
                "subject": summary.get("subject"),
                "stage_index": index,
                "stage": record.stage,
                "stage_reason": record.reason,
                "run_reason": figures.reason,
                "run_steps": figures.steps,
                "trials": record.trials,
                "steps": record.steps,
                "reinforcers": record.reinforcers,
                "correct": record.correct,
                "incorrect": record.incorrect,
                "omissions": record.omissions,
                "accuracy": stage.accuracy,
                "accuracy_last_20": entry.get("accuracy_last_20"),
                "predictors_created": stage.predictors_created,
                "predictors_deleted": stage.predictors_deleted,
                "response_rate": measures.get("response_rate"),
                "post_reinforcement_pause": measures.get("post_reinforcement_pause"),
                "irt_median": irt.get("median"),
                "run_rate": measures.get("run_rate"),
                "breakpoint": measures.get("breakpoint"),
            }
        )
    return tuple(rows)


def is_results_table(path: Path) -> bool:
    """Whether ``path`` is a results table a sweep wrote (parquet: its schema metadata; CSV: its header)."""
    if path.suffix == ".csv":
        with contextlib.suppress(OSError), path.open("rb") as stream:
            return stream.read(len(_CSV_HEAD)) == _CSV_HEAD
        return False
    try:
        import pyarrow.parquet as pq

        metadata = pq.read_schema(path).metadata or {}
    except Exception:
        return False
    return _METADATA_KEY in metadata


_CSV_HEAD = b"run_id,seed,"


def _columns(keys: Sequence[str]) -> list[str]:
    return ["run_id", "seed", "subject", *keys, *FIGURES]


def require_pyarrow() -> None:
    """Raise a SweepError naming the extra when pyarrow is missing (before a sweep runs, not after)."""
    try:
        import pyarrow  # noqa: F401
    except ImportError:
        raise SweepError("a sweep's results table needs pyarrow: pip install 'skinnerlab[sweep]'") from None


def write_results(directory: Path, protocol: str, keys: Sequence[str], rows: list[dict[str, Any]]) -> None:
    """DIR/results.parquet and DIR/results.csv from a sweep's rows (each written whole, then renamed)."""
    import csv

    require_pyarrow()
    import pyarrow as pa
    import pyarrow.parquet as pq

    columns = _columns(keys)
    types = {name: _arrow_type(name, rows) for name in columns}  # first: a mixed column becomes JSON texts
    table = pa.table({name: pa.array([row.get(name) for row in rows], type=types[name]) for name in columns})
    meta = {"protocol": protocol, "keys": list(keys)}
    table = table.replace_schema_metadata({_METADATA_KEY: json.dumps(meta).encode("utf-8")})
    write_replacing(
        directory / RESULTS_PARQUET, lambda p: pq.write_table(table, p), ours=is_results_table, error=SweepError
    )

    def write_csv(partial: Path) -> None:
        with partial.open("w", newline="", encoding="utf-8") as stream:
            writer = csv.DictWriter(stream, fieldnames=columns, extrasaction="ignore")
            writer.writeheader()
            writer.writerows(rows)

    write_replacing(directory / RESULTS_CSV, write_csv, ours=is_results_table, error=SweepError)


def _arrow_type(name: str, rows: Sequence[dict[str, Any]]) -> Any:
    """A column's type: int or float for numbers (float if any value is), else strings (None stays null)."""
    import pyarrow as pa

    values = [row.get(name) for row in rows if row.get(name) is not None]
    if values and all(isinstance(v, bool) for v in values):
        return pa.bool_()
    if values and all(isinstance(v, int) and not isinstance(v, bool) for v in values):
        return pa.int64()
    if values and all(isinstance(v, int | float) and not isinstance(v, bool) for v in values):
        return pa.float64()
    if not values:
        return pa.float64() if name in FIGURES and name not in ("stage", "stage_reason", "run_reason") else pa.string()
    for row in rows:  # a column of mixed values (a swept key of texts and numbers): all as JSON texts
        if row.get(name) is not None and not isinstance(row[name], str):
            row[name] = json.dumps(row[name])
    return pa.string()


def read_results(directory: str | Path) -> tuple[list[dict[str, Any]], tuple[str, ...], str]:
    """A sweep's results table: its rows, its swept keys and its protocol's name."""
    directory = Path(directory)
    path = directory / RESULTS_PARQUET
    if not path.is_file():
        raise SweepError(f"{directory} has no {RESULTS_PARQUET}: is it a sweep's --out directory?")
    if not is_results_table(path):
        raise SweepError(f"{path} is not a results table written by skinnerlab sweep")
    import pyarrow.parquet as pq

    table = pq.read_table(path)
    meta = json.loads((table.schema.metadata or {})[_METADATA_KEY])
    return table.to_pylist(), tuple(meta["keys"]), str(meta["protocol"])


METRICS = ("accuracy", "trials", "steps", "reinforcers", "predictors")
"""What a sweep is summarised and plotted by, per run: the last-20 accuracy of the stage the run ended in
(or of the chosen stage), and its trials, steps, reinforcers and predictors created (summed over its
stages, or the chosen stage's). Any other numeric column of the table names a stage's own figure."""


def run_figures(rows: Sequence[dict[str, Any]], keys: Sequence[str], stage: str | None = None) -> list[dict[str, Any]]:
    """One entry per run (in table order): its grid point, seed, whether it completed, and :data:`METRICS`.

    With ``stage``, the figures are that stage's (its last entry, if it was gone back to); a run that
    never ended that stage has None for each.
    """
    by_run: dict[str, list[dict[str, Any]]] = {}
    for row in rows:
        by_run.setdefault(row["run_id"], []).append(row)
    runs = []
    for stages in by_run.values():
        first = stages[0]
        entry: dict[str, Any] = {key: first[key] for key in keys}
        entry["seed"] = first["seed"]
        entry["completed"] = first["run_reason"] == "completed"
        chosen = [row for row in stages if stage is None or row["stage"] == stage]
        last = max(chosen, key=lambda row: row["stage_index"]) if chosen else None
        entry["accuracy"] = None if last is None else last["accuracy_last_20"]
        if stage is None:
            entry["trials"] = sum(row["trials"] for row in stages)
            entry["steps"] = first["run_steps"]
            entry["reinforcers"] = sum(row["reinforcers"] for row in stages)
            entry["predictors"] = sum(row["predictors_created"] for row in stages)
        else:
            for metric, column in (("trials", "trials"), ("steps", "steps"), ("reinforcers", "reinforcers")):
                entry[metric] = None if last is None else last[column]
            entry["predictors"] = None if last is None else last["predictors_created"]
        for column, value in (last or {}).items():
            if column not in entry and column not in keys and isinstance(value, int | float):
                entry[column] = value
        runs.append(entry)
    return runs


def quartiles(values: Sequence[float]) -> tuple[float, float, float]:
    """The first quartile, median and third quartile (inclusive method; one value is all three)."""
    import statistics

    if len(values) == 1:
        return values[0], values[0], values[0]
    q1, median, q3 = statistics.quantiles(values, n=4, method="inclusive")
    return q1, median, q3


def by_point(
    runs: Sequence[dict[str, Any]], keys: Sequence[str], metric: str
) -> list[tuple[tuple[Any, ...], int, tuple[float, float, float] | None]]:
    """Per grid point (in order of first appearance): its values, how many runs have ``metric``, its quartiles."""
    if runs and metric not in runs[0] and not any(metric in run for run in runs):
        known = sorted({name for run in runs for name in run if name not in keys and name != "seed"})
        from skinnerlab.errors import did_you_mean

        raise SweepError(f"no figure '{metric}' in the results" + did_you_mean(metric, known) + f" (known: {known})")
    values: dict[tuple[Any, ...], list[float]] = {}
    for run in runs:
        point = tuple(run[key] for key in keys)
        found = values.setdefault(point, [])
        value = run.get(metric)
        if isinstance(value, int | float) and not isinstance(value, bool):
            found.append(float(value))
    return [(point, len(found), quartiles(sorted(found)) if found else None) for point, found in values.items()]


def sweep_summary(
    rows: Sequence[dict[str, Any]], keys: Sequence[str], stage: str | None = None
) -> list[dict[str, Any]]:
    """Per grid point: its values, runs, runs completed, and the median of each of :data:`METRICS`."""
    runs = run_figures(rows, keys, stage)
    medians = {metric: by_point(runs, keys, metric) for metric in METRICS}
    points = []
    for index, (point, _, _) in enumerate(medians["accuracy"]):
        mine = [run for run in runs if tuple(run[key] for key in keys) == point]
        entry: dict[str, Any] = dict(zip(keys, point, strict=True))
        entry["runs"] = len(mine)
        entry["completed"] = sum(1 for run in mine if run["completed"])
        for metric in METRICS:
            spread = medians[metric][index][2]
            entry[metric] = None if spread is None else spread[1]
        points.append(entry)
    return points
