"""Experiment: the schedule protocols run by the skinnerbot and by the random subject over seeds 0-9, as the
measured table of ``docs/schedules.md`` (between its ``<!-- measured:begin -->`` and ``<!-- measured:end -->``
markers), with one cumulative record per protocol in ``docs/img/``.

    python benchmarks/schedules.py                 # seeds 0..9, 2 processes; rewrites the table and plots
    python benchmarks/schedules.py --check         # exit 1 when the doc's table is stale (no plots)
    python benchmarks/schedules.py --seeds 3 --protocols fr vi --no-plots

Each run is ``run_protocol(path, seed=s, subject=None | "random", trace=False, keep_records=True)``; a stage's
figures are its ``/measures`` record (responses, reinforcers, reinforced, response_rate, post_reinforcement_pause,
run_rate, breakpoint, components), and for a stage with ``detection:`` its trial records give d' (Green & Swets
1966, the log-linear correction of Hautus 1995) by ``skinnerlab.trace.analyses.detection_table``. The generalised
matching law, log(B1/B2) = a log(R1/R2) + log b (Baum 1974), is fitted per seed across a protocol's stages with
two operanda, both responded on and both reinforced, by ``skinnerlab.trace.analyses.matching``. Every cell is the
median over seeds.
"""

from __future__ import annotations

import argparse
import math
import statistics
import sys
import tempfile
from collections.abc import Collection, Iterable, Mapping, Sequence
from concurrent.futures import ProcessPoolExecutor
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

from measured_block import is_stale, with_measured

from skinnerlab.trace.analyses import detection_table, matching

ROOT = Path(__file__).resolve().parents[1]
PROTOCOLS = (
    "fr",
    "vr",
    "fi",
    "vi",
    "drl",
    "progressive-ratio",
    "concurrent-vi",
    "chained-schedule",
    "multiple-schedule",
    "go-no-go",
)
SUBJECTS = ("own", "random")  # the protocol's own subject (the skinnerbot), then the random subject
DASH = "—"


# --- one run's figures ---------------------------------------------------------------------------------------------


@dataclass(frozen=True)
class StageFigures:
    """One stage (or one component of a stage's schedule) of one run: the measures the table reports."""

    response_rate: float | None = None
    post_reinforcement_pause: float | None = None
    irt_median: float | None = None
    run_rate: float | None = None
    reinforcers: int | None = None
    breakpoint: int | None = None
    responses: Mapping[str, int] = field(default_factory=dict)
    reinforced: Mapping[str, int] = field(default_factory=dict)
    d_prime: float | None = None
    quarter_life: float | None = None


@dataclass(frozen=True)
class RunFigures:
    """One run: its rows in stage order (a stage, then its components as ``stage [c0 VI30s]``) and its matching fit."""

    rows: dict[str, StageFigures]
    matching: tuple[float, float] | None  # (a, b), or None when fewer than two stages qualify


def stage_d_prime(trials: Iterable[Any], variable: str, signal: str) -> float | None:
    """The stage's d' by :func:`skinnerlab.trace.analyses.detection_table`; None without both signal and noise
    trials (the corrected d' of no trials is 0, which would read as a measured chance performance)."""
    found = detection_table(trials, variable, signal)
    if found["hit_rate"] is None or found["false_alarm_rate"] is None:
        return None
    return float(found["d_prime"])


def fitted(found: Mapping[str, Any] | None) -> tuple[float, float] | None:
    """``(a, b)`` of :func:`skinnerlab.trace.analyses.matching`'s fit, or None when it has none."""
    return None if found is None else (float(found["a"]), float(found["b"]))


def quarter_life(steps: Iterable[Any], operanda: Collection[str]) -> float | None:
    """The quarter-life of the stage's inter-reinforcement intervals (Herrnstein & Morse 1957): the fraction of an
    interval elapsed by the time a quarter of its responses were made, the intervals pooled.

    An interval runs from a step where a primary reinforcer was received to the next such step (the responses at
    ``start < t <= end`` are its own, at ``(t - start) / (end - start)``); responses before the stage's first
    reinforcer or after its last are not in an interval. Responding spread evenly gives 0.25; a pause followed by
    a steady run gives more, and the FI scallop (responding accelerating through the interval) more still, which is
    why the index is compared across schedules rather than read alone. None without a response in an interval."""
    positions: list[float] = []
    pending: list[int] = []
    start: int | None = None
    for step in steps:
        if getattr(step, "action", None) in operanda:
            pending.append(step.t)
        if getattr(step, "received", None):
            if start is not None and step.t > start:
                positions.extend((t - start) / (step.t - start) for t in pending)
            start, pending = step.t, []
    if not positions:
        return None
    positions.sort()
    return positions[max(0, math.ceil(len(positions) / 4) - 1)]


def _field(value: Any, name: str) -> Any:
    """A field of a measures entry, whether it is a mapping (JSON-like) or a record with attributes."""
    if value is None:
        return None
    return value.get(name) if isinstance(value, Mapping) else getattr(value, name, None)


def _component_label(stage: str, component: Any) -> str:
    """``stage [c0 VI30s]``, or ``stage [BO]`` for a blackout."""
    index = _field(component, "component")
    return f"{stage} [BO]" if index == -1 else f"{stage} [c{index} {_field(component, 'schedule')}]"


def summarise_run(records: Iterable[Any], detection: Mapping[str, tuple[str, str]] | None = None) -> RunFigures:
    """A run's figures from its records: each ``/measures`` record (by duck typing on the named fields), its
    components, d' from the ``/trial`` records of each stage in ``detection`` ({stage: (variable, signal)})."""
    detection = detection or {}
    measures: list[Any] = []
    quarter_lives: list[float | None] = []  # one per measures record, from the steps since the previous one
    steps: list[Any] = []
    trials: dict[str, list[Any]] = {}
    for record in records:
        topic = getattr(record, "topic", None)
        if topic == "/step":
            steps.append(record)
        elif topic == "/measures":
            measures.append(record)
            quarter_lives.append(quarter_life(steps, set(record.responses)) if record.responses else None)
            steps = []
        elif topic == "/trial":
            trials.setdefault(record.stage, []).append(record)
    rows: dict[str, StageFigures] = {}
    runs_of: dict[str, int] = {}
    for record, stage_quarter_life in zip(measures, quarter_lives, strict=True):
        runs_of[record.stage] = runs_of.get(record.stage, 0) + 1
        # a stage run again (after a regression) is a row of its own: 'bar-press #2'
        stage = record.stage if runs_of[record.stage] == 1 else f"{record.stage} #{runs_of[record.stage]}"
        dp = None
        if record.stage in detection:
            dp = stage_d_prime(trials.get(record.stage, ()), *detection[record.stage])
        figures = StageFigures(
            response_rate=record.response_rate,
            post_reinforcement_pause=record.post_reinforcement_pause,
            irt_median=_field(record.irt, "median"),
            run_rate=record.run_rate,
            reinforcers=record.reinforcers,
            breakpoint=record.breakpoint,
            responses=dict(record.responses),
            reinforced=dict(record.reinforced),
            d_prime=dp,
            quarter_life=stage_quarter_life,
        )
        rows[stage] = figures
        for component in record.components or ():
            rows[_component_label(stage, component)] = StageFigures(
                response_rate=_field(component, "response_rate"),
                post_reinforcement_pause=_field(component, "post_reinforcement_pause"),
                reinforcers=_field(component, "reinforcers"),
            )
    return RunFigures(rows, fitted(matching(measures)["fit"]))


# --- over seeds ----------------------------------------------------------------------------------------------------


def median(values: Iterable[float | int | None]) -> float | None:
    """The median of the values that are not None; None when there are none."""
    present = [value for value in values if value is not None]
    return statistics.median(present) if present else None


COLUMNS = (
    ("response rate", "response_rate"),
    ("PRP", "post_reinforcement_pause"),
    ("IRT median", "irt_median"),
    ("run rate", "run_rate"),
    ("reinforcers", "reinforcers"),
    ("breakpoint", "breakpoint"),
    ("d′", "d_prime"),
    ("quarter-life", "quarter_life"),
)


def _shown(value: float | None) -> str:
    """Three significant figures, or a whole number from 100 on."""
    if value is None:
        return DASH
    return f"{value:.0f}" if abs(value) >= 100 else f"{value:.3g}"


def _pair(own: float | None, random: float | None) -> str:
    if own is None and random is None:
        return DASH
    return f"{_shown(own)} / {_shown(random)}"


def table(
    runs: Mapping[str, Mapping[str, Sequence[RunFigures]]],
    schedules: Mapping[str, Mapping[str, str]] | None = None,
) -> str:
    """The measured table in Markdown: per protocol and row (stage or component), the median over seeds of each
    measure, skinnerbot / random; then the matching fit per protocol that has one.

    ``runs`` is {protocol: {"own" | "random": [RunFigures per seed]}}; ``schedules`` {protocol: {stage: text}}."""
    schedules = schedules or {}
    lines = [
        "Each cell: skinnerbot / random subject, the median over seeds. Rates are per 100 steps (response rate) and",
        "per step (run rate); PRP is the median post-reinforcement pause and IRT the median inter-response time,",
        "in steps; the quarter-life is the fraction of an inter-reinforcement interval elapsed when a quarter of its",
        "responses were made (Herrnstein & Morse 1957; 0.25 for responding spread evenly, more for a pause or a",
        "scallop).",
        "",
        "| protocol | stage | schedule | " + " | ".join(title for title, _ in COLUMNS) + " |",
        "|---|---|---|" + "---:|" * len(COLUMNS),
    ]
    fits: list[str] = []
    for protocol, by_subject in runs.items():
        order: list[str] = []
        for subject in SUBJECTS:
            for run in by_subject.get(subject, ()):
                order.extend(row for row in run.rows if row not in order)
        for row in order:
            cells = []
            for _, name in COLUMNS:
                per_subject = [
                    median(getattr(run.rows[row], name) for run in by_subject.get(subject, ()) if row in run.rows)
                    for subject in SUBJECTS
                ]
                cells.append(_pair(*per_subject))
            stage = row.split(" [", 1)[0]
            schedule = schedules.get(protocol, {}).get(row, schedules.get(protocol, {}).get(stage, ""))
            if " [" in row:
                schedule = ""
            lines.append(f"| {protocol} | {row} | {schedule} | " + " | ".join(cells) + " |")
        fitted = {
            subject: [run.matching for run in by_subject.get(subject, ()) if run.matching is not None]
            for subject in SUBJECTS
        }
        if any(fitted.values()):
            a = [median(fit[0] for fit in fitted[subject]) for subject in SUBJECTS]
            b = [median(fit[1] for fit in fitted[subject]) for subject in SUBJECTS]
            n = [len(fitted[subject]) for subject in SUBJECTS]
            fits.append(f"| {protocol} | {_pair(*a)} | {_pair(*b)} | {n[0]} / {n[1]} |")
    if fits:
        lines += [
            "",
            "The generalised matching law, log(B1/B2) = a·log(R1/R2) + log b (Baum 1974), fitted per seed across the",
            "stages with two operanda both responded on and reinforced; the median a and b over the seeds with a fit.",
            "",
            "| protocol | sensitivity a | bias b | seeds fitted |",
            "|---|---:|---:|---:|",
            *fits,
        ]
    return "\n".join(lines) + "\n"


# --- running ---------------------------------------------------------------------------------------------------------


def _detection(path: Path) -> dict[str, tuple[str, str]]:
    from skinnerlab.protocol import load_protocol

    stages = load_protocol(path).protocol.stages
    return {stage.name: (stage.detection.variable, stage.detection.signal) for stage in stages if stage.detection}


def stage_schedules(path: Path) -> dict[str, str]:
    """Each stage's schedule in canonical notation ('PRESS(lever): FR5'), 'trials' or 'free pumps'."""
    from skinnerlab.protocol import load_protocol

    found: dict[str, str] = {}
    for stage in load_protocol(path).protocol.stages:
        if stage.schedule is not None:
            text = ", ".join(f"{operandum}: {schedule}" for operandum, schedule in stage.schedule.operanda.items())
            if stage.schedule.changeover_delay is not None:
                text += f", COD {stage.schedule.changeover_delay}"
            found[stage.name] = f"`{text}`"
        elif stage.trial is not None:
            found[stage.name] = "trials"
        elif stage.free_reinforcement is not None:
            found[stage.name] = "free pumps"
    return found


def run_one(job: tuple[str, str, int, int | None]) -> tuple[str, str, int, RunFigures]:
    """One seed of one protocol with one subject: its figures (a worker's task)."""
    from skinnerlab.run import run_protocol

    file, subject, seed, max_steps = job
    path = Path(file)
    result = run_protocol(
        path,
        seed=seed,
        subject=None if subject == "own" else subject,
        trace=False,
        keep_records=True,
        max_steps=max_steps,
    )
    return path.stem, subject, seed, summarise_run(result.records or (), _detection(path))


def cumulative_plots(paths: Sequence[Path], images: Path) -> None:
    """One cumulative record per protocol, seed 0, the skinnerbot, as ``docs/img/schedule-<name>.png``."""
    from skinnerlab.plots import cumulative_record
    from skinnerlab.run import run_protocol
    from skinnerlab.trace import read_trace

    images.mkdir(parents=True, exist_ok=True)
    with tempfile.TemporaryDirectory() as folder:
        for path in paths:
            out = Path(folder) / f"{path.stem}.mcap"
            run_protocol(path, seed=0, out=out, force=True)
            cumulative_record(read_trace(out), images / f"schedule-{path.stem}.png", force=True)
            print(f"drew {images / f'schedule-{path.stem}.png'}", file=sys.stderr)


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("--protocols", nargs="+", default=list(PROTOCOLS), help="names in protocols/")
    parser.add_argument("--seeds", type=int, default=10, help="seeds 0..N-1")
    parser.add_argument("--processes", type=int, default=2)
    parser.add_argument("--max-steps", type=int, default=None, help="bound each run (a reduced setting)")
    parser.add_argument("--doc", type=Path, default=ROOT / "docs" / "schedules.md")
    parser.add_argument("--check", action="store_true", help="exit 1 when the doc's table is stale; draw nothing")
    parser.add_argument("--no-plots", action="store_true")
    args = parser.parse_args()
    paths = [ROOT / "protocols" / f"{name}.yaml" for name in args.protocols]
    missing = [path for path in paths if not path.exists()]
    if missing:
        raise SystemExit("no such protocol: " + ", ".join(str(path) for path in missing))
    jobs = [
        (str(path), subject, seed, args.max_steps)
        for path in paths
        for subject in SUBJECTS
        for seed in range(args.seeds)
    ]
    runs: dict[str, dict[str, list[RunFigures]]] = {path.stem: {subject: [] for subject in SUBJECTS} for path in paths}
    with ProcessPoolExecutor(max_workers=args.processes) as pool:
        for name, subject, _seed, figures in sorted(pool.map(run_one, jobs), key=lambda found: found[:3]):
            runs[name][subject].append(figures)
    measured = table(runs, {path.stem: stage_schedules(path) for path in paths})
    doc = args.doc.read_text(encoding="utf-8")
    if args.check:
        stale = is_stale(doc, measured)
        print(f"{args.doc}: the measured table is {'stale' if stale else 'up to date'}")
        sys.exit(1 if stale else 0)
    args.doc.write_text(with_measured(doc, measured), encoding="utf-8")
    print(f"wrote the measured table of {args.doc}")
    if not args.no_plots:
        cumulative_plots(paths, args.doc.parent / "img")


if __name__ == "__main__":
    main()
