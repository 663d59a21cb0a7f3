"""Summaries across seeds: many traces of one protocol in a few figures per stage.

``summarize_traces`` reads each trace through its index (one that cannot be read is listed, not
fatal) and gives, per stage in protocol order, the median and range of trials, steps and accuracy
over the last 20 trials, the predictors created, and how many seeds completed every stage;
``summary_table_across`` prints it as plain aligned text. The batch runner prints it at the end;
``trace summary DIR`` recomputes it from the traces on disk. Traces of several protocols are not
mixed: they are refused (:class:`MixedProtocolsError`) unless one protocol is chosen, and the
traces of the others are then listed as left out. Entries of a directory that are not files
(a directory named ``seed3.mcap``, a pipe) are listed as skipped, with why.
"""

from __future__ import annotations

import json
import stat
import statistics
from collections import Counter
from collections.abc import Callable, Iterable, Sequence
from dataclasses import dataclass
from pathlib import Path
from typing import TYPE_CHECKING, Any, TypeVar

from skinnerlab.errors import MixedProtocolsError, SkinnerlabError, TraceError, did_you_mean
from skinnerlab.trace.indexed import with_trace
from skinnerlab.trace.reader import file_kind
from skinnerlab.trace.tables import LAST_TRIALS, accuracy, last_scored_trials, summary

if TYPE_CHECKING:
    from skinnerlab.trace.indexed import TraceLike as Trace

__all__ = [
    "MixedProtocolsError",
    "choose_protocol",
    "expand_runs",
    "not_a_file",
    "protocol_name",
    "protocol_stages",
    "summarize_traces",
    "summary_table_across",
]

Number = int | float
T = TypeVar("T")
UNKNOWN_PROTOCOL = "?"
"""How a trace without a protocol name in its ``run`` metadata is counted and listed."""


def not_a_file(path: Path) -> str | None:
    """Why a directory entry named like a trace is not a trace file (a directory, a pipe...), or None."""
    try:
        mode = path.stat().st_mode
    except FileNotFoundError:
        return "a broken symbolic link" if path.is_symlink() else "no such file"
    except OSError as error:
        return f"cannot be read: {error.strerror or error}"
    if stat.S_ISREG(mode):
        return None
    if stat.S_ISDIR(mode):
        return "a directory, not a trace file"
    return f"{file_kind(mode)}, not a trace file"


def expand_runs(paths: Iterable[Path | str], *, skipped: list[dict[str, str]] | None = None) -> list[Path]:
    """Trace files named, with each directory replaced by its ``*.mcap`` files in sorted order.

    An entry of a directory that is no file (a directory named ``seed3.mcap``, say) is left out,
    and listed in ``skipped`` as ``{"path", "reason"}``.
    """
    found: list[Path] = []
    for path in map(Path, paths):
        if path.is_dir():
            inside = []
            passed = []
            for item in sorted(path.glob("*.mcap")):
                why = not_a_file(item)
                if why is None:
                    inside.append(item)
                else:
                    passed.append({"path": str(item), "reason": why})
            if skipped is not None:
                skipped.extend(passed)
            if not inside:
                others = "; ".join(f"skipped {item['path']}: {item['reason']}" for item in passed)
                raise TraceError(f"{path} holds no *.mcap traces" + (f" ({others})" if others else ""))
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


@dataclass
class _Seen:
    """What the summary across seeds keeps of one trace (not its steps, so memory stays small)."""

    path: Path
    figures: dict[str, Any]
    last: dict[str, float | None]
    """Per stage, the accuracy over its last 20 scored trials in the run (correction trials left out)."""
    protocol_stages: list[str] | None
    ended: set[str]
    reason: str | None
    warnings: list[str]

    @property
    def protocol(self) -> str:
        """The protocol's name from the run metadata, or ``?``."""
        return str(self.figures["protocol"] or UNKNOWN_PROTOCOL)


def _see(path: Path | str) -> _Seen:
    """Read one trace through its index and keep its summary and what the figures across seeds need."""

    def compute(trace: Trace) -> tuple[dict[str, Any], dict[str, float | None]]:
        figures = summary(trace)
        names = dict.fromkeys(stage["name"] for stage in figures["stages"])
        return figures, {name: accuracy(last_scored_trials(trace, name, LAST_TRIALS)) for name in names}

    (figures, last), trace = with_trace(path, compute)
    return _Seen(
        Path(path),
        figures,
        last,
        protocol_stages(trace),
        {stage.stage for stage in trace.stages},
        trace.run.reason if trace.run is not None else None,
        list(trace.warnings),
    )


def _stage_order(seen: Sequence[_Seen]) -> list[str]:
    """Stage names in protocol order: the attached protocol's, then any others in order of appearance."""
    order: dict[str, None] = {}
    for trace in seen:
        for name in trace.protocol_stages or []:
            order.setdefault(name)
    for trace in seen:  # stages ended, then a stage still running when a killed run's trace ends
        for stage in trace.figures["stages"]:
            order.setdefault(stage["name"])
    return list(order)


def _completed_every_stage(trace: _Seen, expected: Sequence[str]) -> bool:
    """The run completed, and every stage of its protocol has a StageRecord."""
    if trace.reason != "completed":
        return False
    return set(trace.protocol_stages or expected) <= trace.ended


def choose_protocol(
    items: Sequence[T], protocol: str | None, name_of: Callable[[T], str], doing: str = "summarize"
) -> tuple[list[T], list[T]]:
    """The items (traces) of one protocol and the others; a mixture of protocols needs ``protocol`` named.

    ``name_of`` gives an item's protocol name; ``doing`` words the refusal ("summarize", "plot").
    """
    counts = Counter(name_of(item) for item in items)
    if protocol is None:
        if len(counts) <= 1:
            return list(items), []
        listed = ", ".join(f"{name} ({count} trace{'s' * (count != 1)})" for name, count in sorted(counts.items()))
        raise MixedProtocolsError(
            f"the traces are of {len(counts)} protocols, {listed}; {doing} one at a time with --protocol NAME"
        )
    if protocol not in counts:
        found = ", ".join(sorted(counts)) or "none"
        raise TraceError(
            f"no trace of protocol '{protocol}' (the traces are of: {found})" + did_you_mean(protocol, counts)
        )
    return [item for item in items if name_of(item) == protocol], [item for item in items if name_of(item) != protocol]


def protocol_name(trace: Trace) -> str:
    """The protocol a trace is of, from its ``run`` metadata, or ``?``."""
    return trace.run_metadata.get("protocol") or UNKNOWN_PROTOCOL


def summarize_traces(
    paths: Sequence[Path | str], *, protocol: str | None = None, skipped: Sequence[dict[str, str]] = ()
) -> dict[str, Any]:
    """Read the traces and summarize them across seeds, as JSON-ready data (see the module's docstring).

    Per stage, ``reached`` counts the traces with any step in it; trials and steps add up a stage's
    entries in one trace (a stage gone back to is entered again); ``values`` of ``accuracy_last_20``
    follow ``seeds``, None where a seed has no judged trial in that stage. Traces of more than one
    protocol raise :class:`MixedProtocolsError` unless ``protocol`` names the one to summarize (the
    others are then listed under ``excluded``); ``skipped`` (from :func:`expand_runs`) is passed on.
    """
    seen: list[_Seen] = []
    unreadable: list[dict[str, str]] = []
    for path in paths:
        try:
            seen.append(_see(path))
        except SkinnerlabError as error:
            unreadable.append({"path": str(path), "error": str(error)})
    traces, others = choose_protocol(seen, protocol, lambda trace: trace.protocol)
    excluded = [{"path": str(trace.path), "protocol": trace.protocol} for trace in others]
    summaries = [trace.figures for trace in traces]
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
            last.append(trace.last[name])
        entry: dict[str, Any] = {
            "name": name,
            "reached": reached,
            "trials": _spread(trials),
            "steps": _spread(steps),
            "accuracy_last_20": {**_spread(last), "values": last},
        }
        measured = _measures_across(name, summaries)
        if measured:
            entry["measures"] = measured
        stages.append(entry)

    fits = [(figures.get("matching") or {}).get("fit") for figures in summaries]
    matching = {key: _spread([fit[key] if fit else None for fit in fits]) for key in ("a", "b")}
    totals = [figures["predictors_created"]["total"] for figures in summaries]
    counts = [Counter(figures["predictors_created"]["by_consequent"]) for figures in summaries]
    consequents: dict[str, None] = {}
    for count in counts:
        consequents.update(dict.fromkeys(count))
    by_consequent = {name: _spread([count[name] for count in counts])["median"] for name in consequents}

    protocols = list(dict.fromkeys(str(figures["protocol"]) for figures in summaries if figures["protocol"]))
    warnings = [{"path": str(trace.path), "warning": warning} for trace in traces for warning in trace.warnings]
    if protocol is not None and not protocols:
        protocols = [protocol]
    return {
        "protocol": ", ".join(protocols) if protocols else None,
        "seeds": [figures["seed"] for figures in summaries],
        "traces": len(traces),
        "completed_every_stage": sum(_completed_every_stage(trace, order) for trace in traces),
        "stages": stages,
        "predictors_created": {"total": _spread(totals), "by_consequent": by_consequent},
        **({"matching": matching} if any(fits) else {}),
        "runs": [
            {"path": str(trace.path), "seed": figures["seed"], "reason": trace.reason}
            for trace, figures in zip(traces, summaries, strict=True)
        ],
        "unreadable": unreadable,
        "excluded": excluded,
        "skipped": list(skipped),
        "warnings": warnings,
    }


#: The figures of a stage's schedule measures that the summary across seeds spreads (each seed's last
#: entry of the stage: a rate is the stage's, not a sum over its entries).
MEASURES_ACROSS = ("response_rate", "post_reinforcement_pause", "run_rate", "breakpoint")


def _measures_across(name: str, summaries: Sequence[dict[str, Any]]) -> dict[str, Any]:
    """The spread over seeds of stage ``name``'s response measures and d', those that any seed has."""
    found: dict[str, Any] = {}
    last_entries = [next((s for s in reversed(f["stages"]) if s["name"] == name), None) for f in summaries]
    for key in MEASURES_ACROSS:
        values = [((entry or {}).get("measures") or {}).get(key) for entry in last_entries]
        if any(value is not None for value in values):
            found[key] = _spread(values)
    primes = [((entry or {}).get("detection") or {}).get("d_prime") for entry in last_entries]
    if any(value is not None for value in primes):
        found["d_prime"] = _spread(primes)
    return found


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
    for stage in data.get("stages", []):
        measured = stage.get("measures") or {}
        # the measures of a free-operant session or a scored go/no-go stage (a trial stage's are in the JSON)
        if measured and ((stage.get("trials") or {}).get("median") == 0 or "d_prime" in measured):
            parts = [
                f"{key.replace('_', ' ')} {_number(spread['median'], 2)} ({_range(spread, 2)})"
                for key, spread in measured.items()
                if spread.get("median") is not None
            ]
            lines.append(f"{stage['name']}: median {'; '.join(parts)}")
    matching = data.get("matching") or {}
    if (matching.get("a") or {}).get("median") is not None:
        a, b = matching["a"], matching["b"]
        sensitivity = f"a {_number(a['median'], 3)} ({_range(a, 3)})"
        lines.append(f"matching: median {sensitivity}, b {_number(b['median'], 3)} ({_range(b, 3)})")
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
    excluded = Counter(item["protocol"] for item in data.get("excluded", []))
    if excluded:
        listed = ", ".join(f"{count} of {name}" for name, count in sorted(excluded.items()))
        lines.append(f"left out (other protocols): {listed}")
    for item in data.get("skipped", []):
        lines.append(f"skipped: {item['path']}: {item['reason']}")
    return "\n".join(lines)
