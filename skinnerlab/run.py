"""Running a protocol: the Python API under ``skinnerlab run``, for scripts and notebooks.

``run_protocol("protocols/dmts.yaml", seed=3)`` loads and checks the protocol, runs it with its
subject (or another), writes a self-describing MCAP trace (the protocol file and the resolved
settings attached, seed, subject and versions as metadata), and returns each stage's figures.
This is the layer that does the I/O around the pure engine.
"""

from __future__ import annotations

import json
import platform
from collections.abc import Callable, Iterable
from dataclasses import dataclass, field
from importlib.metadata import PackageNotFoundError, version
from pathlib import Path

from skinnerlab.engine import ListSink, NullSink, RecordSink, simulate
from skinnerlab.errors import SkinnerlabError, did_you_mean
from skinnerlab.protocol import LoadedProtocol, Override, load_protocol, parse_override
from skinnerlab.protocol.model import Protocol
from skinnerlab.records import PredictorRecord, Record, StageRecord, StepRecord
from skinnerlab.subjects import SUBJECT_KINDS, UnavailableSubjectError

__all__ = ["TRACE_FORMAT", "RunResult", "StageFigures", "default_trace_path", "run_protocol", "trace_metadata"]

TRACE_FORMAT = "skinnerlab-trace/1"
DEFAULT_RUNS = Path("runs")


@dataclass(frozen=True, slots=True)
class StageFigures:
    """One stage's figures: the StageRecord's, and what a learning subject did in it."""

    record: StageRecord
    predictors_created: int = 0
    predictors_deleted: int = 0

    @property
    def accuracy(self) -> float | None:
        judged = self.record.correct + self.record.incorrect
        return self.record.correct / judged if judged else None


@dataclass(slots=True)
class RunResult:
    """What a run did: why it ended, its stages' figures, and where its trace is."""

    protocol: str
    seed: int
    subject: str
    reason: str
    steps: int
    stages: list[StageFigures] = field(default_factory=list)
    trace: Path | None = None
    records: list[Record] | None = None  # every record, when asked for with keep_records=True

    @property
    def completed(self) -> bool:
        return self.reason == "completed"


class _Tally:
    """A sink that counts predictor events per stage and passes every record on."""

    def __init__(self, inner: RecordSink, progress: Callable[[Record], None] | None) -> None:
        self.inner = inner
        self.progress = progress
        self.stage = ""
        self.created: dict[str, int] = {}
        self.deleted: dict[str, int] = {}

    def write(self, record: Record) -> None:
        if isinstance(record, StepRecord):
            self.stage = record.stage
        elif isinstance(record, PredictorRecord):
            if record.event == "created":
                self.created[self.stage] = self.created.get(self.stage, 0) + 1
            elif record.event == "deleted":
                self.deleted[self.stage] = self.deleted.get(self.stage, 0) + 1
        self.inner.write(record)
        if self.progress is not None:
            self.progress(record)


def _versions() -> dict[str, str]:
    found = {"python": platform.python_version()}
    for package in ("skinnerlab", "mcap", "lark", "pydantic", "typer", "pyyaml"):
        try:
            found[package] = version(package)
        except PackageNotFoundError:
            found[package] = "unknown"
    return found


def trace_metadata(loaded: LoadedProtocol, seed: int, max_steps: int | None) -> dict[str, dict[str, str]]:
    """The metadata records of a trace: the run's settings and the package versions (no clock time,
    so the same protocol and seed give a byte-identical file)."""
    protocol = loaded.protocol
    devices = {name: device.initial_state for name, device in protocol.box.devices.items()}
    return {
        "run": {
            "format": TRACE_FORMAT,
            "protocol": protocol.name,
            "title": protocol.title,
            "protocol_file": loaded.filename,
            "seed": str(seed),
            "subject": protocol.subject.kind,
            "parameters": protocol.subject.model_dump_json(),
            "overrides": json.dumps([str(o) for o in loaded.overrides]),
            "max_steps": "" if max_steps is None else str(max_steps),
            "clock": "virtual: one step is one second of log time",
            "devices_initial": json.dumps(devices),
        },
        "versions": _versions(),
    }


def default_trace_path(protocol: Protocol, seed: int, subject_changed: bool, runs: Path = DEFAULT_RUNS) -> Path:
    """``runs/<protocol>-seed<seed>.mcap`` (with the subject's kind when it is not the protocol's)."""
    subject = f"-{protocol.subject.kind}" if subject_changed else ""
    return runs / f"{protocol.name}{subject}-seed{seed}.mcap"


def _subject_override(kind: str) -> Override:
    if kind not in SUBJECT_KINDS:
        raise UnavailableSubjectError(f"unknown subject '{kind}'" + did_you_mean(kind, SUBJECT_KINDS))
    return Override(("subject",), {"kind": kind}, f"--subject {kind}")


def run_protocol(
    protocol: str | Path | LoadedProtocol,
    *,
    seed: int | None = None,
    subject: str | None = None,
    overrides: Iterable[str | Override] = (),
    out: str | Path | None = None,
    trace: bool = True,
    force: bool = False,
    max_steps: int | None = None,
    runs: str | Path = DEFAULT_RUNS,
    progress: Callable[[Record], None] | None = None,
    keep_records: bool = False,
) -> RunResult:
    """Run a protocol file (or an already loaded protocol) and write its trace.

    ``subject`` replaces the protocol's subject by kind (``random``, ``script``, ``skinnerbot``,
    ``predictors``) before ``overrides`` (``"subject.exploration=0.2"``) are applied. The trace goes
    to ``out``, or ``runs/<protocol>-seed<seed>.mcap``; an existing file is kept unless ``force``.
    """
    extra: list[Override] = [_subject_override(subject)] if subject is not None else []
    extra.extend(parse_override(o) if isinstance(o, str) else o for o in overrides)
    if isinstance(protocol, LoadedProtocol):
        loaded = protocol
        if extra:
            from skinnerlab.protocol import read_protocol

            loaded = read_protocol(loaded.text, loaded.filename, (*loaded.overrides, *extra))
    else:
        loaded = load_protocol(protocol, extra)
    model = loaded.protocol
    seed = model.seed if seed is None else seed
    if not isinstance(seed, int) or seed < 0:
        raise SkinnerlabError(f"a seed is a whole number ≥ 0, not {seed!r}")
    records = ListSink() if keep_records else None
    path: Path | None = None
    if trace:
        from skinnerlab.trace import TraceWriter  # the only layer that knows MCAP

        path = Path(out) if out is not None else default_trace_path(model, seed, subject is not None, Path(runs))
        attachments = [
            ("protocol.yaml", "application/yaml", loaded.text.encode("utf-8")),
            ("protocol.resolved.json", "application/json", model.model_dump_json(indent=2).encode("utf-8")),
        ]
        writer = TraceWriter(
            path, metadata=trace_metadata(loaded, seed, max_steps), attachments=attachments, overwrite=force
        )
        with writer:
            tally = _Tally(_Both(writer, records) if records is not None else writer, progress)
            ending = simulate(model, tally, seed=seed, max_steps=max_steps)
    else:
        tally = _Tally(records if records is not None else NullSink(), progress)
        ending = simulate(model, tally, seed=seed, max_steps=max_steps)
    stages = [
        StageFigures(record, tally.created.get(record.stage, 0), tally.deleted.get(record.stage, 0))
        for record in ending.stages
    ]
    return RunResult(
        model.name,
        seed,
        model.subject.kind,
        ending.reason,
        ending.steps,
        stages,
        path,
        records.records if records is not None else None,
    )


class _Both:
    """Writes every record to two sinks."""

    def __init__(self, first: RecordSink, second: RecordSink) -> None:
        self.first, self.second = first, second

    def write(self, record: Record) -> None:
        self.first.write(record)
        self.second.write(record)
