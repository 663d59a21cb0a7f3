"""Several subjects on one protocol over the same seeds: the Python API under ``skinnerlab compare``.

``run_compare("protocols/dmts.yaml", parse_specs("skinnerbot,random"), parse_seeds("1..20"))`` runs each
subject spec as a batch (:func:`skinnerlab.batch.run_batch`, so each trace is a single run's, resumable,
failed seeds reported while the rest go on) into ``DIR/<spec's directory name>/seedN.mcap``, then puts
each subject's figures side by side: stages completed, trials and steps to each stage's end, the final
stage's accuracy over its last 20 trials, and primary reinforcers per 100 steps (medians over seeds).
This is how the paper's claim (§1, §2.1) that the skinnerbot learns what table-driven reinforcement
learning cannot is tested on any protocol.

A spec is a subject kind with optional parameters, ``qlearning:history=3,alpha=0.2``: the protocol's
subject is replaced by ``{kind: qlearning}`` and each parameter applied as ``--set subject.KEY=VALUE``
after it (and after the command's own ``--set`` overrides). Every spec is checked, by loading the
protocol with its overrides, before anything runs.
"""

from __future__ import annotations

import re
import statistics
import typing
from collections.abc import Callable, Iterable, Sequence
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

from skinnerlab.batch import BatchResult, SeedFigures, Status, run_batch
from skinnerlab.errors import BatchError, BatchInterruptedError, Problem, ProtocolError, did_you_mean
from skinnerlab.parameters import SubjectParameters
from skinnerlab.protocol import LoadedProtocol, load_protocol, parse_override, parse_protocol
from skinnerlab.run import DEFAULT_RUNS, _subject_override, applied_max_steps

__all__ = [
    "COMPLETED_ENDS",
    "LAST_TRIALS",
    "CompareResult",
    "SpecFigures",
    "SpecSeedFigures",
    "StageSpread",
    "SubjectSpec",
    "check_plottable",
    "check_spec",
    "compare_table",
    "default_compare_dir",
    "parse_spec",
    "parse_specs",
    "run_compare",
    "seed_comparison",
    "spec_figures",
    "stage_table",
]

LAST_TRIALS = 20
"""The final stage's accuracy is taken over this many of its last trials (as ``accuracy_last_20``)."""

COMPLETED_ENDS = frozenset({"trials", "criterion", "breakpoint", "steps"})
"""The ways a stage ends that count as completing it (not a regression, the step limit, Ctrl-C or a script's end)."""

_KIND = re.compile(r"[a-z][a-z0-9_-]*\Z")
_KEY = re.compile(r"[A-Za-z_][A-Za-z0-9_]*(\.[A-Za-z0-9_]+)*\Z")
_UNSAFE = re.compile(r"[^A-Za-z0-9._=+-]")
SPEC_FORM = "a subject spec is KIND or KIND:KEY=VALUE,KEY=VALUE (e.g. qlearning:history=3,alpha=0.2)"
"""What ``parse_spec`` accepts, quoted in its errors."""


@dataclass(frozen=True, slots=True)
class SubjectSpec:
    """A subject kind and the parameters set on it, in the order given (values as text, as ``--set`` takes them)."""

    kind: str
    parameters: tuple[tuple[str, str], ...] = ()

    def __str__(self) -> str:
        if not self.parameters:
            return self.kind
        return f"{self.kind}:" + ",".join(f"{key}={value}" for key, value in self.parameters)

    @property
    def overrides(self) -> tuple[str, ...]:
        """The parameters as ``--set`` overrides: ``subject.KEY=VALUE``."""
        return tuple(f"subject.{key}={value}" for key, value in self.parameters)

    @property
    def directory(self) -> str:
        """A directory name for the spec's traces: ``qlearning__history=3__alpha=0.2`` (unsafe characters ``_``)."""
        return "__".join([self.kind, *(_UNSAFE.sub("_", f"{key}={value}") for key, value in self.parameters)])


def parse_spec(text: str) -> SubjectSpec:
    """One spec from ``KIND`` or ``KIND:KEY=VALUE,...`` (the kind and keys checked for form, not yet for meaning)."""
    kind, colon, rest = text.strip().partition(":")
    kind = kind.strip()
    if not _KIND.match(kind):
        raise BatchError(f"bad subject {text.strip()!r}: {SPEC_FORM}")
    parameters: list[tuple[str, str]] = []
    if colon:
        if not rest.strip():
            raise BatchError(f"no parameters after ':' in {text.strip()!r}: {SPEC_FORM}")
        for part in rest.split(","):
            key, equals, value = part.partition("=")
            key, value = key.strip(), value.strip()
            if not equals or not _KEY.match(key) or not value:
                raise BatchError(f"bad parameter {part.strip()!r} in {text.strip()!r}: {SPEC_FORM}")
            if key in dict(parameters):
                raise BatchError(f"the parameter {key!r} is given twice in {text.strip()!r}")
            parameters.append((key, value))
    return SubjectSpec(kind, tuple(parameters))


def parse_specs(text: str) -> list[SubjectSpec]:
    """Specs from a comma-separated list, ``skinnerbot,qlearning:history=3,alpha=0.2,random``: a ``KEY=VALUE``
    after a spec with parameters is one more of them, anything else starts a new spec. Each spec once."""
    pieces: list[str] = []
    for part in text.split(","):
        if "=" in part and ":" not in part and pieces and ":" in pieces[-1]:
            pieces[-1] += "," + part
        elif "=" in part and ":" not in part:
            raise BatchError(f"the parameter {part.strip()!r} in {text!r} follows no subject: {SPEC_FORM}")
        else:
            pieces.append(part)
    if not text.strip() or any(not piece.strip() for piece in pieces):
        raise BatchError(f"no subjects in {text!r}: {SPEC_FORM}")
    specs = [parse_spec(piece) for piece in pieces]
    seen: dict[str, SubjectSpec] = {}
    for spec in specs:
        if spec.directory in seen:
            raise BatchError(f"the subjects {seen[spec.directory]} and {spec} would share a directory; give each once")
        seen[spec.directory] = spec
    return specs


def _parameter_names(kind: str) -> list[str] | None:
    """The parameters a subject kind takes, from the union of parameter models (None: not a known kind)."""
    union = typing.get_args(SubjectParameters)[0]
    for model in typing.get_args(union) or (union,):
        if kind in typing.get_args(model.model_fields["kind"].annotation):
            return [name for name in model.model_fields if name != "kind"]
    return None


def check_spec(base: LoadedProtocol, spec: SubjectSpec, overrides: Sequence[str] = ()) -> LoadedProtocol:
    """The protocol with the spec's subject, or a clear error (did-you-mean for a misspelt kind or parameter)."""
    _subject_override(spec.kind)  # an unknown kind, with did-you-mean
    names = _parameter_names(spec.kind)
    if names is not None:
        for key, _ in spec.parameters:
            if key.split(".")[0] not in names:
                message = f"the subject {spec.kind} has no parameter {key!r}" + did_you_mean(key.split(".")[0], names)
                raise ProtocolError([Problem(f"--subjects {spec}", 0, 0, message)])
    extra = [_subject_override(spec.kind), *(parse_override(o) for o in (*overrides, *spec.overrides))]
    return parse_protocol(base.text, base.filename, extra)


@dataclass(frozen=True, slots=True)
class SpecSeedFigures:
    """One seed of one subject in the figures compared (None where the run never got there)."""

    seed: int
    reason: str
    steps: int
    stages_completed: int
    trials_to_end: dict[str, int]
    """Per stage completed: the trials of the run from its start to that stage's first completion."""
    steps_to_end: dict[str, int]
    """Per stage completed: the steps of the run from its start to that stage's first completion."""
    final_accuracy: float | None
    """Accuracy over the last 20 scored trials of the protocol's final stage (None: no judged trial there)."""
    reinforcers_per_100: float
    """Primary reinforcers received per 100 steps of the run."""


def seed_comparison(figures: SeedFigures, final_accuracy: float | None) -> SpecSeedFigures:
    """A seed's figures for the comparison, from its stages' records and the final stage's last-20 accuracy."""
    trials = steps = reinforcers = 0
    trials_to_end: dict[str, int] = {}
    steps_to_end: dict[str, int] = {}
    for stage in figures.stages:
        record = stage.record
        trials += record.trials
        steps += record.steps
        reinforcers += record.reinforcers
        if record.reason in COMPLETED_ENDS and record.stage not in trials_to_end:
            trials_to_end[record.stage] = trials
            steps_to_end[record.stage] = steps
    per_100 = 100 * reinforcers / figures.steps if figures.steps else 0.0
    return SpecSeedFigures(
        figures.seed, figures.reason, figures.steps, len(trials_to_end), trials_to_end, steps_to_end,
        final_accuracy, per_100,
    )  # fmt: skip


def _median(values: Iterable[float | None]) -> float | None:
    """The median of the values that are not None (None when none are)."""
    known = [value for value in values if value is not None]
    return statistics.median(known) if known else None


@dataclass(frozen=True, slots=True)
class StageSpread:
    """A stage over one subject's seeds: how many completed it, and the median trials and steps to its end."""

    name: str
    completed: int
    trials: float | None
    steps: float | None


@dataclass(slots=True)
class SpecFigures:
    """One subject spec over its seeds: each seed's figures and their medians."""

    spec: SubjectSpec
    directory: Path
    seeds: list[SpecSeedFigures]
    failed: dict[int, str]
    stages: list[StageSpread]

    @property
    def stages_completed(self) -> float | None:
        """The median number of stages completed."""
        return _median(seed.stages_completed for seed in self.seeds)

    @property
    def final_accuracy(self) -> float | None:
        """The median last-20 accuracy of the final stage, over the seeds with judged trials there."""
        return _median(seed.final_accuracy for seed in self.seeds)

    @property
    def final_reached(self) -> int:
        """Seeds with a judged trial in the final stage (the median accuracy is theirs)."""
        return sum(seed.final_accuracy is not None for seed in self.seeds)

    @property
    def reinforcers_per_100(self) -> float | None:
        """The median primary reinforcers per 100 steps."""
        return _median(seed.reinforcers_per_100 for seed in self.seeds)

    @property
    def steps(self) -> float | None:
        """The median length of the runs in steps."""
        return _median(seed.steps for seed in self.seeds)

    def as_dict(self) -> dict[str, Any]:
        """JSON-ready figures."""
        return {
            "subject": str(self.spec),
            "kind": self.spec.kind,
            "parameters": dict(self.spec.parameters),
            "directory": str(self.directory),
            "seeds": [seed.seed for seed in self.seeds],
            "failed": {str(seed): error for seed, error in self.failed.items()},
            "stages_completed": self.stages_completed,
            "steps": self.steps,
            "final_accuracy_last_20": self.final_accuracy,
            "final_reached": self.final_reached,
            "reinforcers_per_100_steps": self.reinforcers_per_100,
            "stages": [
                {"name": s.name, "completed": s.completed, "trials_to_end": s.trials, "steps_to_end": s.steps}
                for s in self.stages
            ],
            "runs": [
                {
                    "seed": seed.seed,
                    "reason": seed.reason,
                    "steps": seed.steps,
                    "stages_completed": seed.stages_completed,
                    "trials_to_end": seed.trials_to_end,
                    "steps_to_end": seed.steps_to_end,
                    "final_accuracy_last_20": seed.final_accuracy,
                    "reinforcers_per_100_steps": seed.reinforcers_per_100,
                }
                for seed in self.seeds
            ],
        }


@dataclass(slots=True)
class CompareResult:
    """The subjects compared on one protocol, in the order given; each spec's batch is kept too."""

    protocol: str
    stages: list[str]
    seeds: list[int]
    directory: Path
    subjects: list[SpecFigures] = field(default_factory=list)
    batches: list[BatchResult] = field(default_factory=list)

    @property
    def ok(self) -> bool:
        """Every seed of every subject has a complete trace."""
        return all(batch.ok for batch in self.batches) and len(self.batches) == len(self.subjects)

    def as_dict(self) -> dict[str, Any]:
        """JSON-ready data: the protocol, its stages, the seeds and each subject's figures."""
        return {
            "protocol": self.protocol,
            "stages": self.stages,
            "final_stage": self.stages[-1] if self.stages else None,
            "seeds": self.seeds,
            "directory": str(self.directory),
            "subjects": [subject.as_dict() for subject in self.subjects],
        }


def _final_accuracy(path: Path, final: str) -> float | None:
    """Accuracy over the last 20 trials of stage ``final`` in a trace (read through its index)."""
    from skinnerlab.trace.indexed import with_trace
    from skinnerlab.trace.tables import accuracy, last_scored_trials

    value, _ = with_trace(path, lambda trace: accuracy(last_scored_trials(trace, final, LAST_TRIALS)))
    return value


def spec_figures(spec: SubjectSpec, batch: BatchResult, stages: Sequence[str]) -> SpecFigures:
    """A spec's figures from its batch: every seed with a complete trace, in seed order; failures by seed."""
    seeds: list[SpecSeedFigures] = []
    for seed, path in batch.traces.items():
        figures = batch.outcomes[seed].figures
        assert figures is not None  # done and skipped seeds carry their figures
        seeds.append(seed_comparison(figures, _final_accuracy(path, stages[-1]) if stages else None))
    spreads = [
        StageSpread(
            name,
            sum(name in seed.steps_to_end for seed in seeds),
            _median(seed.trials_to_end.get(name) for seed in seeds),
            _median(seed.steps_to_end.get(name) for seed in seeds),
        )
        for name in stages
    ]
    failed = {seed: batch.outcomes[seed].error or "failed" for seed in batch.failed}
    return SpecFigures(spec, batch.directory, seeds, failed, spreads)


def check_plottable(protocol: str | Path) -> None:
    """Refuse ``--plot`` before anything runs when no stage of the protocol has trials (no learning curve to draw)."""
    loaded = load_protocol(protocol)
    if not any(stage.trial is not None for stage in loaded.protocol.stages):
        raise BatchError(
            f"{loaded.protocol.name} has only free-operant stages, no trials: a learning curve needs trials;"
            " compare it without --plot (or draw a cumulative record of one trace with 'skinnerlab plot cumulative')"
        )


def default_compare_dir(protocol: str, runs: Path = DEFAULT_RUNS) -> Path:
    """``runs/compare-<protocol>/``: each subject's traces in a directory of its own under it."""
    return runs / f"compare-{protocol}"


def run_compare(
    protocol: str | Path,
    specs: Sequence[SubjectSpec | str],
    seeds: Sequence[int],
    *,
    jobs: int | None = None,
    overrides: Iterable[str] = (),
    out: str | Path | None = None,
    force: bool = False,
    max_steps: int | None = None,
    progress: Callable[[SubjectSpec, int, Status], None] | None = None,
) -> CompareResult:
    """Run each subject spec over the seeds (a batch each, ``jobs`` seeds at a time) and compare their figures.

    Every spec is checked first (an unknown kind or parameter is an error with did-you-mean before
    anything runs). The traces go to ``out/<spec.directory>/seedN.mcap`` (default
    ``runs/compare-<protocol>/``); complete ones are kept unless ``force``, so an interrupted compare
    resumes. Ctrl-C raises BatchInterruptedError whose ``result`` is the CompareResult so far.
    """
    chosen = [parse_spec(spec) if isinstance(spec, str) else spec for spec in specs]
    if not chosen:
        raise BatchError("no subjects to compare")
    names = [spec.directory for spec in chosen]
    if len(set(names)) < len(names):
        raise BatchError("a subject is given twice; give each once")
    user = tuple(overrides)
    base = load_protocol(protocol)
    checked = [check_spec(base, spec, user) for spec in chosen]
    model = checked[0].protocol
    for loaded in checked:
        applied_max_steps(loaded.protocol, max_steps)
    directory = Path(out) if out is not None else default_compare_dir(model.name)
    stages = [stage.name for stage in model.stages]
    result = CompareResult(model.name, stages, list(dict.fromkeys(seeds)), directory)
    for spec in chosen:

        def report(seed: int, status: Status, spec: SubjectSpec = spec) -> None:
            if progress is not None:
                progress(spec, seed, status)

        try:
            batch = run_batch(
                protocol,
                result.seeds,
                jobs=jobs,
                subject=spec.kind,
                overrides=(*user, *spec.overrides),
                out=directory / spec.directory,
                force=force,
                max_steps=max_steps,
                progress=report,
            )
        except BatchInterruptedError as error:
            result.batches.append(error.result)
            result.subjects.append(spec_figures(spec, error.result, stages))
            raise BatchInterruptedError(
                f"interrupted during {spec} ({error}); run the same command again to resume", result
            ) from None
        result.batches.append(batch)
        result.subjects.append(spec_figures(spec, batch, stages))
    return result


def _shown(value: float | None, digits: int = 0) -> str:
    """A median for a table: ``-`` for none, a count without ``.0``, an accuracy to ``digits`` decimals."""
    if value is None:
        return "-"
    if digits:
        return f"{value:.{digits}f}"
    return f"{value:g}" if not float(value).is_integer() else str(int(value))


def compare_table(result: CompareResult) -> tuple[list[str], list[list[str]]]:
    """A row per subject: seeds, stages completed, steps, the final stage's last-20 accuracy (with how many seeds
    had judged trials there, when not all), primary reinforcers per 100 steps; medians over seeds."""
    final = result.stages[-1] if result.stages else "final stage"
    header = ["subject", "seeds", "stages completed", "steps", f"{final} last {LAST_TRIALS}", "reinforcers/100 steps"]
    rows: list[list[str]] = []
    for subject in result.subjects:
        count = len(subject.seeds)
        failed = f" ({len(subject.failed)} failed)" if subject.failed else ""
        reached = f" ({subject.final_reached}/{count})" if subject.final_reached < count else ""
        rows.append(
            [
                str(subject.spec),
                f"{count}{failed}",
                f"{_shown(subject.stages_completed)}/{len(result.stages)}",
                _shown(subject.steps),
                _shown(subject.final_accuracy, 2) + reached,
                _shown(subject.reinforcers_per_100, 2),
            ]
        )
    return header, rows


def stage_table(result: CompareResult) -> tuple[list[str], list[list[str]]]:
    """A row per stage, a column per subject: the median trials and steps from the run's start to the stage's
    end (``trials / steps``), over the seeds that completed it (how many, when not all; ``-``: none did)."""
    header = ["stage", *(str(subject.spec) for subject in result.subjects)]
    rows: list[list[str]] = []
    for number, name in enumerate(result.stages):
        row = [name]
        for subject in result.subjects:
            stage = subject.stages[number]
            count = len(subject.seeds)
            if not stage.completed:
                row.append("-")
                continue
            some = f" ({stage.completed}/{count})" if stage.completed < count else ""
            row.append(f"{_shown(stage.trials)} / {_shown(stage.steps)}{some}")
        rows.append(row)
    return header, rows
