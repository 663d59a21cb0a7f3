"""Plots of runs as PNG or SVG: learning curves, cumulative records, IRT distributions, live predictors,
the paper's Figure 2, and a sweep's medians per grid point.

Pure functions of traces (or of nothing but numbers, for Figure 2) and a target file, whose
suffix picks the format. They draw on a bare :class:`matplotlib.figure.Figure` with the Agg
canvas, never pyplot's global state, so they work headless, in threads and inside notebooks
without changing the backend. Each returns the figure it saved, for tests and restyling.

Every image is marked as skinnerlab's (PNG text ``Software: skinnerlab <version>``, the SVG's
creator in its metadata), so an existing plot is recognised from its first bytes: such a plot is
redrawn freely, any other existing file needs ``force``, and one of the plot's own input traces, a
link or a directory is refused. The image is written beside its target as ``NAME.partial`` and
renamed when whole.
"""

from __future__ import annotations

import json
import re
import stat
import statistics
import struct
from collections import Counter
from collections.abc import Iterable, Mapping, Sequence
from dataclasses import dataclass
from pathlib import Path

from matplotlib import rc_context
from matplotlib.axes import Axes
from matplotlib.backends.backend_agg import FigureCanvasAgg
from matplotlib.figure import Figure
from matplotlib.path import Path as Path_
from matplotlib.transforms import blended_transform_factory

from skinnerlab import __version__
from skinnerlab.errors import SkinnerlabError, TraceError, did_you_mean
from skinnerlab.outputs import check_output, write_replacing
from skinnerlab.records import TrialRecord
from skinnerlab.subjects.skinnerbot.merit import demerit, merit
from skinnerlab.trace.analyses import response_steps
from skinnerlab.trace.reader import Trace
from skinnerlab.trace.tables import accuracy

__all__ = [
    "FORMATS",
    "PLOT_PREFIX_LIMIT",
    "SOFTWARE_PREFIX",
    "check_plot_target",
    "compare_learning_curves",
    "cumulative_record",
    "default_response",
    "irt_histogram",
    "irts",
    "is_skinnerlab_plot",
    "learning_curve",
    "live_predictors",
    "merit_demerit",
    "merit_demerit_curves",
    "plot_format",
    "sweep_plot",
]

FORMATS = {".png": "png", ".svg": "svg"}
"""The file suffixes the plots can be written as, and matplotlib's name for each format."""

SOFTWARE_PREFIX = "skinnerlab "
"""How the software named in every plot's metadata begins: ``skinnerlab <version>``."""

PLOT_PREFIX_LIMIT = 64 * 1024
"""At most this many bytes from the start of a file are read to tell whether it is a plot of ours."""

_PNG_SIGNATURE = b"\x89PNG\r\n\x1a\n"
_PNG_CHUNK = struct.Struct(">I4s")
_SVG_CREATOR = re.compile(r"<dc:creator>\s*<cc:Agent>\s*<dc:title>" + re.escape(SOFTWARE_PREFIX))

_SEEDS = "#6a8fbf"
_MEDIAN = "#143d73"
_REINFORCER = "#c0392b"
_STAGE = "#888888"
_COMPONENTS = ("#dbe8f5", "#f5e6d3", "#dff0d8", "#efe0f2", "#f9f3c9")
_BLACKOUT = "#bbbbbb"
_PIP = Path_([(0.0, 0.0), (0.45, -1.0)], [Path_.MOVETO, Path_.LINETO])
"""A reinforcer's mark on a cumulative record: a short stroke down and to the right, as the pen deflects."""


def plot_format(path: Path | str) -> str:
    """The output format named by the file's suffix, or a SkinnerlabError for a suffix we cannot write."""
    path = Path(path)
    found = FORMATS.get(path.suffix.lower())
    if found is None:
        raise SkinnerlabError(f"cannot write a plot as {path.name!r}: give a file ending in {' or '.join(FORMATS)}")
    return found


def _figure(width: float = 8.0, height: float = 4.5) -> tuple[Figure, Axes]:
    """A new figure with one set of axes on the Agg canvas (no pyplot, no global state)."""
    figure = Figure(figsize=(width, height), layout="constrained")
    FigureCanvasAgg(figure)
    axes = figure.add_subplot()
    axes.grid(True, color="#e4e4e4", linewidth=0.6)
    axes.set_axisbelow(True)
    return figure, axes


def is_skinnerlab_plot(path: Path | str) -> bool:
    """Whether ``path`` is a PNG or SVG file this module drew, told from its first bytes (at most
    :data:`PLOT_PREFIX_LIMIT`); a FIFO or device is never opened."""
    path = Path(path)
    try:
        if not stat.S_ISREG(path.stat().st_mode):
            return False
        with path.open("rb") as stream:
            head = stream.read(PLOT_PREFIX_LIMIT)
    except OSError:
        return False
    if head.startswith(_PNG_SIGNATURE):
        return _png_software(head).startswith(SOFTWARE_PREFIX)
    if head.startswith(b"<?xml"):
        metadata = head.split(b"</metadata>", 1)[0].decode("utf-8", errors="replace")
        return "<svg" in metadata and _SVG_CREATOR.search(metadata) is not None
    return False


def _png_software(head: bytes) -> str:
    """The ``Software`` text of a PNG, from the chunks before its image data in ``head`` ("" if none)."""
    offset = len(_PNG_SIGNATURE)
    while offset + _PNG_CHUNK.size <= len(head):
        length, kind = _PNG_CHUNK.unpack_from(head, offset)
        body = head[offset + _PNG_CHUNK.size : offset + _PNG_CHUNK.size + length]
        if kind == b"IDAT" or len(body) < length:
            break
        if kind == b"tEXt":
            keyword, _, text = body.partition(b"\x00")
            if keyword == b"Software":
                return text.decode("latin-1")
        offset += _PNG_CHUNK.size + length + 4  # the chunk's CRC
    return ""


def check_plot_target(path: Path | str, *, force: bool = False, inputs: Iterable[Path] = ()) -> Path:
    """Refuse a plot file before anything is drawn: a suffix we cannot write, one of the ``inputs``
    (the traces plotted), or an existing file that is not a plot of ours, without ``force``."""
    path = Path(path)
    plot_format(path)
    check_output(
        path,
        force=force,
        what="a plot",
        ours=is_skinnerlab_plot,
        inputs=[(p, "an input trace") for p in inputs],
        lenient=True,
    )
    return path


def _save(figure: Figure, path: Path, *, force: bool, inputs: Iterable[Path] = ()) -> Figure:
    """Write the figure to ``path`` (parent directories made), in the format of its suffix, marked as ours."""
    check_plot_target(path, force=force, inputs=inputs)  # again: drawing took time
    kind = plot_format(path)
    software = f"{SOFTWARE_PREFIX}{__version__}"
    # no clock time: the same trace gives the same file; the software marks the file as ours
    metadata = {"Date": None, "Creator": software} if kind == "svg" else {"Software": software}

    def draw(partial: Path) -> None:
        with rc_context({"svg.hashsalt": "skinnerlab"}):
            figure.savefig(partial, format=kind, dpi=150, metadata=metadata)

    try:
        path.parent.mkdir(parents=True, exist_ok=True)
    except OSError as error:
        raise SkinnerlabError(f"cannot write {path}: {error.strerror or error}") from None
    write_replacing(path, draw, ours=is_skinnerlab_plot)
    return figure


def _paths(traces: Sequence[Trace]) -> list[Path]:
    """The files the traces were read from: a plot never goes over one of them."""
    return [trace.path for trace in traces]


def _who(trace: Trace) -> str:
    """``dmts seed 3`` for a title, from the trace's metadata (or its file name)."""
    run = trace.run_metadata
    protocol = run.get("protocol") or trace.path.stem
    seed = run.get("seed")
    return f"{protocol} seed {seed}" if seed else protocol


def _mark_stages(axes: Axes, starts: Sequence[tuple[float, str]], end: float, *, lines: bool = True) -> None:
    """Dotted vertical lines where stages begin (unless not ``lines``), each stage's name above the axes at its
    start; ``end`` is where the last stage ends (0: the end of the axes' x range)."""
    if not starts:
        return
    on_top = blended_transform_factory(axes.transData, axes.transAxes)
    low = starts[0][0]
    end = end or max(start for start, _ in starts) + 1
    spans = [(starts[n + 1][0] if n + 1 < len(starts) else end) - start for n, (start, _) in enumerate(starts)]
    narrow = any(span < 0.15 * (end - low) for span in spans)  # names would overlap if written flat
    for number, (start, name) in enumerate(starts):
        if number and lines:
            axes.axvline(start, color=_STAGE, linestyle=":", linewidth=1.0, zorder=1)
        axes.text(
            start,
            1.015,
            f" {name}",
            transform=on_top,
            ha="left",
            va="bottom",
            fontsize=8,
            color="#444444",
            rotation=45 if narrow else 0,
            rotation_mode="anchor",
        )


def _stage_starts_in_steps(trace: Trace) -> list[tuple[float, str]]:
    """Where each stage (each entry into one) began, in steps: the first step of each run of steps."""
    starts: list[tuple[float, str]] = []
    previous = None
    for step in trace.steps:
        if step.stage != previous:
            starts.append((step.t, step.stage))
            previous = step.stage
    return starts


def _segments(trials: Sequence[TrialRecord]) -> list[list[TrialRecord]]:
    """The trials cut where the stage changes, so no block of trials straddles two stages."""
    segments: list[list[TrialRecord]] = []
    for trial in trials:
        if segments and segments[-1][-1].stage == trial.stage:
            segments[-1].append(trial)
        else:
            segments.append([trial])
    return segments


def _protocols(traces: Sequence[Trace]) -> str:
    """The protocols of these traces for a title (normally just one)."""
    names = dict.fromkeys(trace.run_metadata.get("protocol") or trace.path.stem for trace in traces)
    return ", ".join(names)


@dataclass(slots=True)
class _Curves:
    """Accuracy per block of trials of some seeds: each seed's line, the median line and the stage boundaries."""

    seeds: list[tuple[str, list[float], list[float]]]
    """Per seed with trials: its name, and its blocks' x and accuracy (NaN breaks between stages)."""
    median_x: list[float]
    median_y: list[float]
    boundaries: list[tuple[float, str]]
    """Where each stage begins (the median over seeds, in trials) and its name."""
    last_trial: int


def _learning_curves(traces: Sequence[Trace], block: int) -> _Curves:
    """The blocks of a learning curve: counted within each stage; the median across seeds block by block."""
    if block < 1:
        raise SkinnerlabError(f"a block must hold at least one trial, not {block}")
    points: dict[tuple[int, str, int], list[tuple[float, float]]] = {}
    starts: dict[tuple[int, str], list[float]] = {}
    curves = _Curves([], [], [], [], 0)
    for trace in traces:
        if not trace.trials:
            continue
        xs: list[float] = []
        ys: list[float] = []
        for number, segment in enumerate(_segments(trace.trials)):
            starts.setdefault((number, segment[0].stage), []).append(segment[0].trial - 0.5)
            for k in range(0, len(segment), block):
                chunk = segment[k : k + block]
                x = (chunk[0].trial + chunk[-1].trial) / 2
                value = accuracy(chunk)
                xs.append(x)
                ys.append(float("nan") if value is None else value)
                if value is not None:
                    points.setdefault((number, segment[0].stage, k), []).append((x, value))
            xs.append(float("nan"))  # a break in the line between stages
            ys.append(float("nan"))
        curves.last_trial = max(curves.last_trial, trace.trials[-1].trial)
        curves.seeds.append((str(trace.run_metadata.get("seed") or trace.path.stem), xs, ys))

    previous_segment = None
    for (number, _, _), found in sorted(points.items()):
        if previous_segment is not None and number != previous_segment:
            curves.median_x.append(float("nan"))
            curves.median_y.append(float("nan"))
        previous_segment = number
        curves.median_x.append(statistics.median(x for x, _ in found))
        curves.median_y.append(statistics.median(y for _, y in found))
    curves.boundaries = [(statistics.median(xs), name) for (_, name), xs in sorted(starts.items())]
    return curves


def _accuracy_axes(axes: Axes, block: int) -> None:
    """The y axis and the x label of a learning curve."""
    axes.set_ylim(-0.03, 1.05)
    axes.set_xlabel("trial")
    axes.set_ylabel(f"accuracy per block of {block} trials\n(correct / (correct + incorrect))")


def learning_curve(traces: Sequence[Trace], path: Path | str, *, block: int = 10, force: bool = False) -> Figure:
    """Accuracy per block of trials, a thin line per seed and the median bold, stages marked (learning at a glance).

    Blocks are counted within each stage, and the median is taken across seeds block by block; a
    block with no correct or incorrect trial (only omissions) leaves a gap.
    """
    path = check_plot_target(path, force=force, inputs=_paths(traces))
    if block < 1:
        raise SkinnerlabError(f"a block must hold at least one trial, not {block}")
    if not any(trace.trials for trace in traces):
        raise TraceError("no trials to plot: " + (", ".join(str(t.path) for t in traces) or "no traces given"))

    figure, axes = _figure()
    curves = _learning_curves(traces, block)
    for drawn, (seed, xs, ys) in enumerate(curves.seeds):
        label = f"each seed (n = {len(curves.seeds)})" if not drawn else None
        axes.plot(
            xs, ys, color=_SEEDS, linewidth=0.9, marker="o", markersize=2.5, alpha=0.6, label=label, gid=f"seed {seed}"
        )
    axes.plot(
        curves.median_x, curves.median_y, color=_MEDIAN, linewidth=2.4, marker="o", markersize=3.5, label="median"
    )
    axes.set_xlim(0.5, curves.last_trial + 0.5)
    _mark_stages(axes, curves.boundaries, curves.last_trial + 0.5)
    _accuracy_axes(axes, block)
    figure.suptitle(f"{_protocols(traces)}: learning curve")
    axes.legend(loc="lower right", fontsize=8, framealpha=0.9)
    return _save(figure, path, force=force, inputs=_paths(traces))


def compare_learning_curves(
    groups: Mapping[str, Sequence[Trace]], path: Path | str, *, block: int = 10, force: bool = False
) -> Figure:
    """Several subjects' learning curves on one figure: per subject the median over its seeds of the accuracy
    per block of trials, one colour each, and where its stages begin as dotted lines in its colour (the
    stages named once, at the first subject's boundaries; ``skinnerlab compare --plot``)."""
    inputs = [trace.path for traces in groups.values() for trace in traces]
    path = check_plot_target(path, force=force, inputs=inputs)
    if block < 1:
        raise SkinnerlabError(f"a block must hold at least one trial, not {block}")
    if not any(trace.trials for traces in groups.values() for trace in traces):
        raise TraceError("no trials to plot: " + (", ".join(map(str, inputs)) or "no traces given"))

    figure, axes = _figure(9.0, 4.8)
    last_trial = 0
    named = False
    for number, (name, traces) in enumerate(groups.items()):
        colour = f"C{number % 10}"
        curves = _learning_curves(traces, block)
        if not curves.seeds:
            continue
        last_trial = max(last_trial, curves.last_trial)
        label = f"{name} (median of {len(curves.seeds)} seed{'s' * (len(curves.seeds) != 1)})"
        axes.plot(curves.median_x, curves.median_y, color=colour, linewidth=1.8, marker="o", markersize=2.5,
                  label=label, gid=f"subject {name}")  # fmt: skip
        for start, _ in curves.boundaries[1:]:
            axes.axvline(start, color=colour, linestyle=":", linewidth=1.0, zorder=1)
        if not named:
            _mark_stages(axes, [(start, stage) for start, stage in curves.boundaries], 0.0, lines=False)
            named = True
    axes.set_xlim(0.5, last_trial + 0.5)
    _accuracy_axes(axes, block)
    figure.suptitle(f"{_protocols([t for traces in groups.values() for t in traces])}: learning curves by subject")
    axes.legend(loc="upper left", bbox_to_anchor=(1.01, 1.0), fontsize=8, title="subject", title_fontsize=8)
    return _save(figure, path, force=force, inputs=inputs)


def _primary_reinforcers(trace: Trace) -> set[str] | None:
    """The box's primary reinforcers, from the resolved protocol attached to the trace (None: unknown)."""
    resolved = trace.attachments.get("protocol.resolved.json")
    if resolved is None:
        return None
    try:
        reinforcers = json.loads(resolved)["box"]["reinforcers"]
        return {name for name, spec in reinforcers.items() if spec.get("primary", True)}
    except (ValueError, KeyError, TypeError, AttributeError):
        return None


def default_response(trace: Trace) -> str:
    """The response a cumulative record counts by default: the most frequent action that is not a GOTO."""
    actions = Counter(step.action for step in trace.steps if step.action is not None)
    if not actions:
        raise TraceError(f"{trace.path} has no actions to count")
    others = Counter({action: count for action, count in actions.items() if not action.startswith("GOTO(")})
    return (others or actions).most_common(1)[0][0]


def cumulative_record(trace: Trace, path: Path | str, *, response: str | None = None, force: bool = False) -> Figure:
    """Responses over time as a cumulative recorder draws them, a pip on the curve at each primary reinforcer.

    ``response`` is the action to count (its text, e.g. ``PRESS(bar)``); by default the most
    frequent action other than GOTO. Stage boundaries are marked.
    """
    path = check_plot_target(path, force=force, inputs=[trace.path])
    if not trace.steps:
        raise TraceError(f"{trace.path} has no steps")
    if response is None:
        response = default_response(trace)
    else:
        known = {action for step in trace.steps for action in (*step.available, step.action) if action}
        if response not in known:
            raise TraceError(f"{response} is never an action in {trace.path}" + did_you_mean(response, sorted(known)))
    primary = _primary_reinforcers(trace)
    times: list[int] = []
    counts: list[int] = []
    pips_t: list[int] = []
    pips_y: list[int] = []
    total = 0
    for step in trace.steps:
        total += step.action == response
        times.append(step.t)
        counts.append(total)
        if any(primary is None or name in primary for name in step.received):
            pips_t.append(step.t)
            pips_y.append(total)

    figure, axes = _figure()
    axes.step(times, counts, where="post", color="black", linewidth=1.1, label=f"cumulative {response}")
    reinforcers = sorted({name for step in trace.steps for name in step.received if primary is None or name in primary})
    axes.plot(
        pips_t,
        pips_y,
        linestyle="none",
        marker=_PIP,
        markersize=7,
        markeredgewidth=1.1,
        color=_REINFORCER,
        label=f"primary reinforcer ({', '.join(reinforcers) or 'none'})",
    )
    end = trace.steps[-1].t + 1
    axes.set_xlim(trace.steps[0].t, end)
    axes.set_ylim(0, max(total, 1) * 1.05)
    _mark_stages(axes, _stage_starts_in_steps(trace), end)
    _shade_components(axes, trace, end)
    axes.set_xlabel("time (steps)")
    axes.set_ylabel(f"cumulative {response} responses")
    figure.suptitle(f"{_who(trace)}: cumulative record")
    axes.legend(loc="upper left", fontsize=8, framealpha=0.9)
    return _save(figure, path, force=force, inputs=[trace.path])


def _shade_components(axes: Axes, trace: Trace, end: float) -> None:
    """Shade the span of each schedule component from the /component records (a Chain's links, a Mult's
    components; blackouts grey), one legend entry per component schedule, until the next record or stage end."""
    components = trace.components
    if not components:
        return
    stage_ends = sorted(stage.t + 1 for stage in trace.stages)
    labelled: set[str] = set()
    for number, record in enumerate(components):
        following = components[number + 1].t if number + 1 < len(components) else end
        stop = min([following, *(t for t in stage_ends if t > record.t)])
        blackout = record.component < 0
        colour = _BLACKOUT if blackout else _COMPONENTS[record.component % len(_COMPONENTS)]
        label = "blackout" if blackout else f"component {record.component}: {record.schedule}"
        axes.axvspan(
            record.t,
            stop,
            color=colour,
            alpha=0.6,
            linewidth=0,
            zorder=0,
            label=f"_{label}" if label in labelled else label,  # one legend entry each
        )
        labelled.add(label)


def irts(trace: Trace, *, stage: str | None = None) -> list[int]:
    """The inter-response times, in steps, within each stage entry (or only ``stage``'s), as the measures
    time them (:func:`skinnerlab.trace.analyses.response_steps`)."""
    return [irt for _, irt in response_steps(trace, stage=stage) if irt is not None]


def irt_histogram(
    trace: Trace, path: Path | str, *, stage: str | None = None, bins: int | None = None, force: bool = False
) -> Figure:
    """The distribution of inter-response times (a histogram, in steps), the median marked.

    ``stage`` picks one stage's responses (default: every stage's, each timed from its own first response);
    ``bins`` the number of bars (default: one per step up to the longest IRT, at most 60).
    """
    path = check_plot_target(path, force=force, inputs=[trace.path])
    if not trace.steps:
        raise TraceError(f"{trace.path} has no steps")
    if stage is not None:
        names = sorted({step.stage for step in trace.steps})
        if stage not in names:
            raise TraceError(f"no stage {stage!r} in {trace.path}" + did_you_mean(stage, names))
    values = irts(trace, stage=stage)
    if not values:
        where = f" in stage {stage}" if stage is not None else ""
        raise TraceError(f"{trace.path} has fewer than two responses{where}: no inter-response time to plot")
    longest = max(values)
    count = bins if bins is not None else min(longest, 60)
    figure, axes = _figure()
    axes.hist(values, bins=max(count, 1), range=(0.5, longest + 0.5), color=_SEEDS, edgecolor="white", label="IRTs")
    median = statistics.median(values)
    axes.axvline(median, color=_MEDIAN, linewidth=1.5, label=f"median {median:g} steps (n {len(values)})")
    axes.set_xlabel("inter-response time (steps)")
    axes.set_ylabel("responses")
    figure.suptitle(f"{_who(trace)}: inter-response times" + (f", stage {stage}" if stage else ""))
    axes.legend(loc="upper right", fontsize=8, framealpha=0.9)
    return _save(figure, path, force=force, inputs=[trace.path])


def live_predictors(trace: Trace, path: Path | str, *, force: bool = False) -> Figure:
    """The number of live predictors per consequent over time, from the created and deleted events."""
    path = check_plot_target(path, force=force, inputs=[trace.path])
    events = [record for record in trace.predictors if record.event in ("created", "deleted")]
    if not events:
        subject = trace.run_metadata.get("subject")
        why = f" (its subject, {subject}, makes none)" if subject else ""
        raise TraceError(f"{trace.path} has no predictor records{why}")
    end = max(trace.steps[-1].t + 1 if trace.steps else 0, events[-1].t + 1)
    alive: dict[str, set[int]] = {}
    series: dict[str, tuple[list[int], list[int]]] = {}
    for record in events:
        ids = alive.setdefault(record.consequent, set())
        xs, ys = series.setdefault(record.consequent, ([0], [0]))
        if record.event == "created":
            ids.add(record.id)
        else:
            ids.discard(record.id)
        xs.append(record.t)
        ys.append(len(ids))

    figure, axes = _figure(9.0, 4.8)
    colors = [f"C{number % 10}" for number in range(len(series))]
    for (consequent, (xs, ys)), color in zip(series.items(), colors, strict=True):
        axes.step([*xs, end], [*ys, ys[-1]], where="post", color=color, linewidth=1.3, label=consequent)
    axes.set_xlim(0, end)
    axes.set_ylim(bottom=0)
    _mark_stages(axes, _stage_starts_in_steps(trace), end)
    axes.set_xlabel("time (steps)")
    axes.set_ylabel("live predictors")
    total = sum(len(ids) for ids in alive.values())
    figure.suptitle(f"{_who(trace)}: live predictors per consequent ({total} at the end)")
    axes.legend(title="consequent", loc="upper left", bbox_to_anchor=(1.01, 1.0), fontsize=8, title_fontsize=8)
    return _save(figure, path, force=force, inputs=[trace.path])


def merit_demerit_curves(rate: float = 0.5, max_samples: int = 100) -> tuple[list[int], list[float], list[float]]:
    """For n = 1..max_samples and r = round(rate·n): n, merit M(r, n) and demerit D(r, n) (Figure 2's data)."""
    if not 0.0 <= rate <= 1.0:
        raise SkinnerlabError(f"a reward rate lies between 0 and 1, not {rate}")
    if max_samples < 1:
        raise SkinnerlabError(f"the number of samples must be at least 1, not {max_samples}")
    ns = list(range(1, max_samples + 1))
    rs = [round(rate * n) for n in ns]
    return ns, [merit(r, n) for r, n in zip(rs, ns, strict=True)], [demerit(r, n) for r, n in zip(rs, ns, strict=True)]


def merit_demerit(path: Path | str, *, rate: float = 0.5, max_samples: int = 100, force: bool = False) -> Figure:
    """The paper's Figure 2: merit and demerit, lower and upper bounds on the reward rate, close in on it as n grows."""
    path = check_plot_target(path, force=force)
    ns, merits, demerits = merit_demerit_curves(rate, max_samples)
    figure, axes = _figure()
    axes.fill_between(ns, merits, demerits, color="#dfe8f3", label="uncertainty (demerit − merit)")
    axes.plot(ns, demerits, color="#b03a2e", linewidth=1.8, label=r"demerit $D(r,n)=\min(1,\ r/n+(n-r)/0.7n^2)$")
    axes.plot(ns, merits, color=_MEDIAN, linewidth=1.8, label=r"merit $M(r,n)=r/n\cdot\max(0.2,\ 1-1.175/n)$")
    axes.axhline(rate, color="black", linestyle="--", linewidth=1.1, label=f"true reward rate {rate:g}")
    axes.set_xlim(0, max_samples)
    axes.set_ylim(0, 1.02)
    axes.set_xlabel("samples n (times the conjunction was true)")
    axes.set_ylabel("estimated reward rate")
    axes.set_title(f"Figure 2: merit and demerit converge on the true rate (r = round({rate:g}·n))")
    axes.legend(loc="upper right", fontsize=8, framealpha=0.95)
    return _save(figure, path, force=force)


def sweep_plot(
    rows: Sequence[dict[str, object]],
    keys: Sequence[str],
    path: Path | str,
    *,
    x: Sequence[str],
    y: str = "accuracy",
    stage: str | None = None,
    protocol: str = "",
    force: bool = False,
) -> Figure:
    """A sweep's figure: ``y``'s median per grid point over seeds against ``x`` with its quartile band
    (one line per combination of the other swept keys), or a heatmap of the medians for two ``x`` keys.

    ``rows`` and ``keys`` are a results table (``skinnerlab.sweep_results.read_results``); ``y`` is one of
    its METRICS (``accuracy``: the last-20 accuracy of the stage the run ended in) or a stage figure.
    """
    from skinnerlab.sweep_results import by_point, run_figures

    path = check_plot_target(path, force=force)
    if not 1 <= len(x) <= 2:
        raise SkinnerlabError(f"give one --x key (a curve) or two (a heatmap), not {len(x)}")
    for key in x:
        if key not in keys:
            raise SkinnerlabError(
                f"the sweep did not vary '{key}'" + did_you_mean(key, keys) + f" (it varied {list(keys)})"
            )
    runs = run_figures(rows, keys, stage)
    if not runs:
        raise SkinnerlabError("the sweep's results have no runs to plot")
    figure, axes = _figure()
    label = y if stage is None else f"{y} ({stage})"
    what = f"{protocol}: " if protocol else ""
    if len(x) == 2:
        spread = by_point(runs, x, y)
        columns = _ordered({point[0] for point, _, _ in spread})
        lines = _ordered({point[1] for point, _, _ in spread})
        grid = [[float("nan")] * len(columns) for _ in lines]
        for point, _, quartiles in spread:
            if quartiles is not None:
                grid[lines.index(point[1])][columns.index(point[0])] = quartiles[1]
        image = axes.imshow(grid, origin="lower", aspect="auto", cmap="viridis")
        axes.grid(False)
        axes.set_xticks(range(len(columns)), [str(v) for v in columns])
        axes.set_yticks(range(len(lines)), [str(v) for v in lines])
        for row_index, row in enumerate(grid):
            for column_index, value in enumerate(row):
                if value == value:  # not NaN
                    axes.text(column_index, row_index, _cell(value), ha="center", va="center", fontsize=7, color="w")
        figure.colorbar(image, ax=axes, label=f"median {label}")
        axes.set_xlabel(x[0])
        axes.set_ylabel(x[1])
        figure.suptitle(f"{what}median {label} per grid point")
    else:
        others = [key for key in keys if key != x[0]]
        groups: dict[tuple[object, ...], list[dict[str, object]]] = {}
        for run in runs:
            groups.setdefault(tuple(run[key] for key in others), []).append(run)
        if len(groups) > 12:
            raise SkinnerlabError(
                f"{len(groups)} combinations of the other swept keys ({', '.join(others)}): too many lines; "
                "plot a heatmap with two --x keys, or plot one --stage at a time"
            )
        numeric = all(isinstance(run[x[0]], int | float) and not isinstance(run[x[0]], bool) for run in runs)
        values = _ordered({run[x[0]] for run in runs})
        colours = ["#143d73", "#c0392b", "#27ae60", "#8e44ad", "#d35400", "#16a085", "#7f8c8d", "#2c3e50"]
        for index, (other, members) in enumerate(groups.items()):
            spread = by_point(members, [x[0]], y)
            spread.sort(key=lambda item: values.index(item[0][0]))
            drawn = [(point[0], q) for point, _, q in spread if q is not None]
            xs = [float(v) if numeric else values.index(v) for v, _ in drawn]
            colour = colours[index % len(colours)]
            name = ", ".join(f"{key} = {value}" for key, value in zip(others, other, strict=True)) or "median"
            axes.fill_between(xs, [q[0] for _, q in drawn], [q[2] for _, q in drawn], color=colour, alpha=0.18)
            axes.plot(xs, [q[1] for _, q in drawn], color=colour, marker="o", linewidth=2, label=name)
        if not numeric:
            axes.set_xticks(range(len(values)), [str(v) for v in values])
        axes.set_xlabel(x[0])
        axes.set_ylabel(f"{label} (median, quartiles shaded)")
        if y in ("accuracy", "accuracy_last_20"):
            axes.set_ylim(-0.02, 1.02)
        seeds = len({run["seed"] for run in runs})
        figure.suptitle(f"{what}{label} against {x[0]} ({seeds} seeds per point)")
        axes.legend(loc="best", fontsize=8, framealpha=0.9)
    return _save(figure, path, force=force)


def _cell(value: float) -> str:
    """A heatmap cell's median: whole numbers for counts, two decimals for fractions."""
    return f"{value:.0f}" if abs(value) >= 100 else f"{value:.2f}"


def _ordered(values: Iterable[object]) -> list[object]:
    """Grid values in order: numbers by size, anything else by its text."""
    found = list(values)
    if all(isinstance(v, int | float) and not isinstance(v, bool) for v in found):
        return sorted(found)  # type: ignore[type-var]
    return sorted(found, key=str)
