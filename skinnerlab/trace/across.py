"""Summaries across seeds: many traces of one protocol in a few figures per stage.

``summarize_traces`` reads each trace (one that cannot be read is listed, not fatal) and gives, per
stage in protocol order, the median and range of trials, steps and accuracy over the last 20
trials, the predictors created, and how many seeds completed every stage; ``summary_table_across``
prints it as plain aligned text. The batch runner prints it at the end; ``trace summary DIR``
recomputes it from the traces on disk.
"""

from __future__ import annotations

import json
import statistics
from collections import Counter
from collections.abc import Iterable, Sequence
from pathlib import Path
from typing import Any

from skinnerlab.errors import SkinnerlabError, TraceError
from skinnerlab.trace.reader import Trace, read_trace
from skinnerlab.trace.tables import LAST_TRIALS, accuracy, summary

__all__ = ["expand_runs", "protocol_stages", "summarize_traces", "summary_table_across"]

Number = int | float


def expand_runs(paths: Iterable[Path | str]) -> list[Path]:
    """Trace files named, with each directory replaced by its ``*.mcap`` files in sorted order."""
    found: list[Path] = []
    for path in map(Path, paths):
        if path.is_dir():
            inside = sorted(item for item in path.glob("*.mcap") if item.is_file())
            if not inside:
                raise TraceError(f"{path} holds no *.mcap traces")
            found.extend(inside)
        else:
            found.append(path)
    return found


def protocol_stages(trace: Trace) -> list[str] | None:
    """The names of the protocol's stages, in order, from the resolved protocol attached to the trace."""
    resolved = trace.attachments.get("protocol.resolved.json")
    if resolved is None:
        return None
    try:
        stages = json.loads(resolved)["stages"]
        return [str(stage["name"]) for stage in stages]
    except (ValueError, KeyError, TypeError):
        return None


def _spread(values: Sequence[Number | None]) -> dict[str, Number | None]:
    """Median, minimum and maximum of the values that are not None (all None when there are none)."""
    known = [value for value in values if value is not None]
    if not known:
        return {"median": None, "min": None, "max": None}
    median = statistics.median(known)
    if isinstance(median, float) and median.is_integer() and all(isinstance(value, int) for value in known):
        median = int(median)
    return {"median": median, "min": min(known), "max": max(known)}


def _stage_order(traces: Sequence[Trace]) -> list[str]:
    """Stage names in protocol order: the attached protocol's, then any others in order of appearance."""
    order: dict[str, None] = {}
    for trace in traces:
        for name in protocol_stages(trace) or []:
            order.setdefault(name)
    for trace in traces:
        for stage in trace.stages:
            order.setdefault(stage.stage)
        for step in trace.steps:  # a stage still running when a killed run's trace ends
            order.setdefault(step.stage)
    return list(order)


def _completed_every_stage(trace: Trace, expected: Sequence[str]) -> bool:
    """The run completed, and every stage of its protocol has a StageRecord."""
    if trace.run is None or trace.run.reason != "completed":
        return False
    ended = {stage.stage for stage in trace.stages}
    return set(protocol_stages(trace) or expected) <= ended


def summarize_traces(paths: Sequence[Path | str]) -> dict[str, Any]:
    """Read the traces and summarize them across seeds, as JSON-ready data (see the module's docstring).

    Per stage, ``reached`` counts the traces with any step in it; trials and steps add up a stage's
    entries in one trace (a stage gone back to is entered again); ``values`` of ``accuracy_last_20``
    follow ``seeds``, None where a seed has no judged trial in that stage.
    """
    traces: list[Trace] = []
    unreadable: list[dict[str, str]] = []
    for path in paths:
        try:
            traces.append(read_trace(path))
        except SkinnerlabError as error:
            unreadable.append({"path": str(path), "error": str(error)})
    summaries = [summary(trace) for trace in traces]
    order = _stage_order(traces)

    stages: list[dict[str, Any]] = []
    for name in order:
        trials: list[int | None] = []
        steps: list[int | None] = []
        last: list[float | None] = []
        reached = 0
        for trace, figures in zip(traces, summaries, strict=True):
            entries = [stage for stage in figures["stages"] if stage["name"] == name]
            if not entries:
                trials.append(None)
                steps.append(None)
                last.append(None)
                continue
            reached += 1
            trials.append(sum(stage["trials"] for stage in entries))
            steps.append(sum(stage["steps"] for stage in entries))
            last.append(accuracy([trial for trial in trace.trials if trial.stage == name][-LAST_TRIALS:]))
        stages.append(
            {
                "name": name,
                "reached": reached,
                "trials": _spread(trials),
                "steps": _spread(steps),
                "accuracy_last_20": {**_spread(last), "values": last},
            }
        )

    totals = [figures["predictors_created"]["total"] for figures in summaries]
    counts = [Counter(figures["predictors_created"]["by_consequent"]) for figures in summaries]
    consequents: dict[str, None] = {}
    for count in counts:
        consequents.update(dict.fromkeys(count))
    by_consequent = {name: _spread([count[name] for count in counts])["median"] for name in consequents}

    protocols = list(dict.fromkeys(str(figures["protocol"]) for figures in summaries if figures["protocol"]))
    warnings = [{"path": str(trace.path), "warning": warning} for trace in traces for warning in trace.warnings]
    return {
        "protocol": ", ".join(protocols) if protocols else None,
        "seeds": [figures["seed"] for figures in summaries],
        "traces": len(traces),
        "completed_every_stage": sum(_completed_every_stage(trace, order) for trace in traces),
        "stages": stages,
        "predictors_created": {"total": _spread(totals), "by_consequent": by_consequent},
        "runs": [
            {"path": str(trace.path), "seed": figures["seed"], "reason": trace.run.reason if trace.run else None}
            for trace, figures in zip(traces, summaries, strict=True)
        ],
        "unreadable": unreadable,
        "warnings": warnings,
    }


def _number(value: Number | None, digits: int = 0) -> str:
    """A count (or a median, which may fall between two counts), or an accuracy to ``digits`` decimals."""
    if value is None:
        return "-"
    if digits:
        return f"{value:.{digits}f}"
    return str(value) if isinstance(value, int) or not float(value).is_integer() else str(int(value))


def _range(spread: dict[str, Any], digits: int = 0) -> str:
    """``min-max``, or ``-`` when there are no values."""
    if spread.get("min") is None:
        return "-"
    return f"{_number(spread['min'], digits)}-{_number(spread['max'], digits)}"


def summary_table_across(data: dict[str, Any]) -> str:
    """The summary across seeds as plain aligned text: a line on the runs, a row per stage, predictors."""
    seeds = ", ".join("?" if seed is None else str(seed) for seed in data.get("seeds", []))
    traces = data.get("traces", 0)
    identity = [
        f"protocol {data.get('protocol') or '?'}",
        f"traces {traces}",
        f"seeds {seeds or '-'}",
        f"completed every stage {data.get('completed_every_stage', 0)}/{traces}",
    ]
    lines = ["   ".join(identity)]
    header = ["stage", "reached", "trials", "range", "steps", "range", f"last {LAST_TRIALS}", "range"]
    rows = []
    for stage in data.get("stages", []):
        last = stage["accuracy_last_20"]
        rows.append(
            [
                str(stage["name"]),
                str(stage.get("reached", "")),
                _number(stage["trials"]["median"]),
                _range(stage["trials"]),
                _number(stage["steps"]["median"]),
                _range(stage["steps"]),
                _number(last["median"], 3),
                _range(last, 3),
            ]
        )
    if rows:
        widths = [max(len(row[column]) for row in [header, *rows]) for column in range(len(header))]
        for row in [header, *rows]:
            cells = [row[0].ljust(widths[0])]
            for column in range(1, len(row)):
                align = str.ljust if header[column] == "range" else str.rjust
                cells.append(align(row[column], widths[column]))
            lines.append("  ".join(cells).rstrip())
    else:
        lines.append("(no stages)")
    created = data.get("predictors_created", {})
    total = created.get("total", {})
    if total.get("median") is not None:
        by_consequent = ", ".join(
            f"{name} {_number(count)}" for name, count in created.get("by_consequent", {}).items()
        )
        lines.append(f"predictors created: median {_number(total['median'])} (range {_range(total)})")
        if by_consequent:
            lines.append(f"  median by consequent: {by_consequent}")
    for item in data.get("unreadable", []):
        error = item["error"] if item["path"] in item["error"] else f"{item['path']}: {item['error']}"
        lines.append(f"unreadable: {error}")
    return "\n".join(lines)
