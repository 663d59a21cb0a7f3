"""Running a protocol: the Python API under ``skinnerlab run``, for scripts and notebooks.

``run_protocol("protocols/dmts.yaml", seed=3)`` loads and checks the protocol, runs it with its
subject (or another), writes a self-describing MCAP trace (the protocol file and the resolved
settings attached, seed, subject and versions as metadata), and returns each stage's figures.
This is the layer that does the I/O around the pure engine.

The trace is written as ``NAME.partial`` beside its target and renamed over it when the run has
ended (a Ctrl-C ends a run too, keeping every step so far), so a run that fails leaves an older
trace as it was. An existing target is replaced only with ``force`` and only if it is a
skinnerlab trace; never the protocol file itself. The trace records the protocol by file name
and SHA-256 of its text, not by the path it was given, so the same protocol text and seed give
the same bytes from any directory.
"""

from __future__ import annotations

import contextlib
import functools
import hashlib
import json
import os
import platform
from collections.abc import Callable, Iterable
from dataclasses import dataclass, field
from importlib.metadata import PackageNotFoundError, version
from pathlib import Path
from typing import TYPE_CHECKING

from skinnerlab.engine import ListSink, NullSink, RecordSink, simulate
from skinnerlab.engine.manual import ManualTrainer, Replay, check_trainer_action, parse_trainer_script
from skinnerlab.errors import SkinnerlabError, TraceError, TrainerError, did_you_mean
from skinnerlab.language.limits import MAX_INTEGER, shown_number
from skinnerlab.language.schedule import ONE_SECOND, to_nanoseconds
from skinnerlab.outputs import check_output, clear_partial, partial_path
from skinnerlab.protocol import LoadedProtocol, Override, load_protocol, parse_override
from skinnerlab.protocol.model import Box, Protocol
from skinnerlab.records import PredictorRecord, Record, StageRecord, StepRecord, TrainerRecord
from skinnerlab.subjects import SUBJECT_KINDS, UnavailableSubjectError
from skinnerlab.trace.layout import MAGIC as MCAP_MAGIC
from skinnerlab.trace.ownership import TRACE_FORMAT, is_skinnerlab_trace, written_by_skinnerlab

if TYPE_CHECKING:
    from skinnerlab.trace import TraceWriter

__all__ = [
    "TRACE_FORMAT",
    "LiveRun",
    "RunResult",
    "StageFigures",
    "applied_max_steps",
    "default_trace_path",
    "load_trainer_script",
    "run_protocol",
    "trace_metadata",
]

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
    quit: bool = False  # a replayed trainer quit (reason "interrupted", but no Ctrl-C)
    trainer_left: int = 0  # a replayed trainer's actions after the run had ended, not applied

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
    """The versions a trace records (a copy: the caller may change it)."""
    return dict(_installed_versions())


@functools.cache
def _installed_versions() -> dict[str, str]:
    """Python's and the packages' versions, looked up once per process: ``importlib.metadata`` searches
    every path entry for each package on each call: about 10 ms a trace, 5 % of a magazine run."""
    found = {"python": platform.python_version()}
    for package in ("skinnerlab", "mcap", "lark", "pydantic", "typer", "pyyaml"):
        try:
            found[package] = version(package)
        except PackageNotFoundError:
            found[package] = "unknown"
    return found


def applied_max_steps(protocol: Protocol, max_steps: int | None) -> int | None:
    """The step limit a run applies: the caller's ``max_steps`` when given (even above the
    protocol's: it is the user's explicit request), else the protocol's ``max_steps`` (a default)."""
    if max_steps is None:
        return protocol.max_steps
    if isinstance(max_steps, bool) or not isinstance(max_steps, int) or max_steps < 1:
        raise SkinnerlabError(f"max_steps is a whole number ≥ 1, not {max_steps!r}")
    return max_steps


def trace_metadata(loaded: LoadedProtocol, seed: int, max_steps: int | None) -> dict[str, dict[str, str]]:
    """The metadata records of a trace: the run's settings and the package versions.

    No clock time and no directory: the protocol is named by its file name and the SHA-256 of its
    text, so the same protocol and seed give a byte-identical file wherever it was run from.
    ``max_steps`` is the caller's request; the record holds the limit that applied.
    """
    protocol = loaded.protocol
    devices = {name: device.initial_state for name, device in protocol.box.devices.items()}
    limit = applied_max_steps(protocol, max_steps)
    return {
        "run": {
            "format": TRACE_FORMAT,
            "protocol": protocol.name,
            "title": protocol.title,
            "protocol_file": Path(loaded.filename).name,
            "protocol_sha256": hashlib.sha256(loaded.text.encode("utf-8")).hexdigest(),
            "seed": str(seed),
            "subject": protocol.subject.kind,
            "parameters": protocol.subject.model_dump_json(),
            "overrides": json.dumps([str(o) for o in loaded.overrides]),
            "max_steps": "" if limit is None else str(limit),
            "clock": "virtual: one step is one second of log time"
            if protocol.step == ONE_SECOND
            else f"virtual: one step is {protocol.step} of log time",
            "devices_initial": json.dumps(devices),
            # only for another step than 1s, so that the traces of protocols that do not say stay as they were
            **({} if protocol.step == ONE_SECOND else {"step_ns": str(to_nanoseconds(protocol.step))}),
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
    keep_interrupted: bool = True,
    trainer_script: str | Path | None = None,
) -> RunResult:
    """Run a protocol file (or an already loaded protocol) and write its trace.

    ``subject`` replaces the protocol's subject by kind (``random``, ``script``, ``skinnerbot``, ``qlearning``,
    ``sarsa``, ``actor-critic``, ``predictors``) before ``overrides`` (``"subject.exploration=0.2"``) are
    applied. ``max_steps`` replaces the protocol's own limit, up or down. The trace goes to ``out``, or
    ``runs/<protocol>-seed<seed>.mcap``: written as ``NAME.partial`` and renamed when the run ends,
    so a run that raises leaves no trace and any older one untouched. An existing file is
    replaced only with ``force`` and only if it is a skinnerlab trace (never the protocol file).
    A run ended by Ctrl-C keeps its trace of the steps so far, unless ``keep_interrupted`` is
    false (a batch runs that seed again instead). ``trainer_script`` replays a person's actions
    (``skinnerlab train``): a file of ``step: action`` lines (:mod:`skinnerlab.engine.manual`) or a
    trace, whose ``/trainer`` records are replayed with its seed unless ``seed`` is given; the same
    protocol, seed and actions give the same trace, byte for byte.
    """
    extra: list[Override] = [_subject_override(subject)] if subject is not None else []
    extra.extend(parse_override(o) if isinstance(o, str) else o for o in overrides)
    if isinstance(protocol, LoadedProtocol):
        loaded = protocol
        if extra:
            from skinnerlab.protocol import parse_protocol

            loaded = parse_protocol(loaded.text, loaded.filename, (*loaded.overrides, *extra))
    else:
        loaded = load_protocol(protocol, extra)
    model = loaded.protocol
    replay: Replay | None = None
    if trainer_script is not None:
        actions, recorded_seed = load_trainer_script(trainer_script, model.box)
        replay = Replay(actions)
        seed = recorded_seed if seed is None and recorded_seed is not None else seed
    seed = model.seed if seed is None else seed
    if isinstance(seed, bool) or not isinstance(seed, int) or not 0 <= seed <= MAX_INTEGER:
        shown = shown_number(str(seed)) if isinstance(seed, int) else repr(seed)
        raise SkinnerlabError(f"a seed is a whole number from 0 to {MAX_INTEGER:,}, not {shown}")
    limit = applied_max_steps(model, max_steps)
    records = ListSink() if keep_records else None
    path: Path | None = None
    if trace:
        path = Path(out) if out is not None else default_trace_path(model, seed, subject is not None, Path(runs))
        inputs = [(Path(loaded.filename), "the protocol file")]
        if trainer_script is not None:
            inputs.append((Path(trainer_script), "the trainer script"))
        partial, writer = _open_trace(loaded, seed, max_steps, path, force, inputs)
        try:
            with writer:
                tally = _Tally(_Both(writer, records) if records is not None else writer, progress)
                ending = simulate(model, tally, seed=seed, max_steps=limit, between=replay)
        except BaseException:
            _discard(partial)
            raise
        if ending.reason == "interrupted" and not keep_interrupted:
            _discard(partial)
        else:
            _commit(partial, path, force)
    else:
        tally = _Tally(records if records is not None else NullSink(), progress)
        ending = simulate(model, tally, seed=seed, max_steps=limit, between=replay)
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
        quit=replay is not None and replay.applied > 0 and replay.records[replay.applied - 1].action == "quit",
        trainer_left=len(replay.left) if replay is not None else 0,
    )


def _open_trace(
    loaded: LoadedProtocol,
    seed: int,
    max_steps: int | None,
    path: Path,
    force: bool,
    inputs: list[tuple[Path, str]],
) -> tuple[Path, TraceWriter]:
    """Check that ``path`` may be written, and open its partial trace with the run's metadata and attachments."""
    from skinnerlab.trace import TraceWriter  # the only layer that knows MCAP

    check_output(path, force=force, what="a trace", ours=is_skinnerlab_trace, inputs=inputs, error=TraceError)
    partial = partial_path(path)
    try:
        # a partial is ours if skinnerlab's writer began it: a kill may cut it before the run's metadata is whole
        clear_partial(partial, written_by_skinnerlab, TraceError)
    except OSError as error:
        raise TraceError(f"cannot write {partial}: {error.strerror or error}") from None
    attachments = [
        ("protocol.yaml", "application/yaml", loaded.text.encode("utf-8")),
        ("protocol.resolved.json", "application/json", loaded.protocol.model_dump_json(indent=2).encode("utf-8")),
    ]
    writer = TraceWriter(
        partial,
        metadata=trace_metadata(loaded, seed, max_steps),
        attachments=attachments,
        ns_per_step=to_nanoseconds(loaded.protocol.step),
    )
    return partial, writer


MAX_SCRIPT_BYTES = 16 * 1024 * 1024
"""The largest trainer script read (a text file of ``step: action`` lines; a trace may be larger)."""


def load_trainer_script(path: str | Path, box: Box) -> tuple[list[TrainerRecord], int | None]:
    """A person's actions to replay, checked against ``box``, and the seed of the run they were recorded in.

    ``path`` is a trainer script (``step: action`` lines, :mod:`skinnerlab.engine.manual`) or a trace,
    whose ``/trainer`` records are the actions and whose ``run`` metadata gives the seed (None for a script).
    """
    path = Path(path)
    try:
        with path.open("rb") as stream:
            head = stream.read(len(MCAP_MAGIC))
            size = os.fstat(stream.fileno()).st_size
    except OSError as error:
        raise TrainerError(f"cannot read the trainer script {path}: {error.strerror or error}") from None
    if head == MCAP_MAGIC:
        from skinnerlab.trace import read_trace  # the only layer that knows MCAP

        trace = read_trace(path)
        for record in trace.trainer:
            fault = check_trainer_action(record.action, record.arguments, box)
            if fault is not None:
                raise TrainerError(f"{path}: the trainer's action at step {record.t}: {fault[1]}")
        seed = trace.run_metadata.get("seed", "")
        return list(trace.trainer), int(seed) if seed.isascii() and seed.isdigit() else None
    if size > MAX_SCRIPT_BYTES:
        raise TrainerError(f"{path} is {size:,} bytes; a trainer script is at most {MAX_SCRIPT_BYTES:,}")
    try:
        text = path.read_text(encoding="utf-8")
    except UnicodeDecodeError as error:
        raise TrainerError(f"{path} is not UTF-8 text (byte {error.start}): not a trainer script") from None
    except OSError as error:
        raise TrainerError(f"cannot read the trainer script {path}: {error.strerror or error}") from None
    return parse_trainer_script(text, str(path), box), None


class LiveRun:
    """A run stepped from outside, by a person (``skinnerlab train``), whose trace is written as
    :func:`run_protocol` writes one: the same metadata and attachments, ``NAME.partial`` renamed when
    the run is closed, no file replaced that skinnerlab did not write. So a session replayed with
    ``run_protocol(..., trainer_script=its_trace)`` gives the same bytes.

    ``engine`` is the run (reset, at step 0), ``hands`` a person's actions on it, ``sink`` where its
    records go (give ``watch`` to see each record too: the app's panels). Call :meth:`close` when done.
    """

    def __init__(
        self,
        protocol: str | Path | LoadedProtocol,
        *,
        seed: int | None = None,
        out: str | Path | None = None,
        force: bool = False,
        runs: str | Path = DEFAULT_RUNS,
        watch: Callable[[Record], None] | None = None,
    ) -> None:
        from skinnerlab.engine import Engine

        loaded = protocol if isinstance(protocol, LoadedProtocol) else load_protocol(protocol)
        model = loaded.protocol
        seed = model.seed if seed is None else seed
        if isinstance(seed, bool) or not isinstance(seed, int) or not 0 <= seed <= MAX_INTEGER:
            raise SkinnerlabError(f"a seed is a whole number from 0 to {MAX_INTEGER:,}, not {seed!r}")
        self.loaded, self.seed, self._force = loaded, seed, force
        self.path = Path(out) if out is not None else default_trace_path(model, seed, False, Path(runs))
        self._partial, self._writer = _open_trace(
            loaded, seed, None, self.path, force, [(Path(loaded.filename), "the protocol file")]
        )
        self.sink: RecordSink = self._writer if watch is None else _Watched(self._writer, watch)
        try:
            self.engine = Engine(model, self.sink, seed=seed, max_steps=model.max_steps)
            self.engine.reset()
        except BaseException:
            self._writer.close()
            _discard(self._partial)
            raise
        self.hands = ManualTrainer(self.engine)
        self.closed = False

    def close(self) -> Path:
        """End the run if it has not ended (as a quit: its trace is complete), finish the trace and rename
        it to :attr:`path`; calling it again does nothing."""
        if not self.closed:
            self.closed = True
            try:
                if not self.engine.done:
                    self.engine.end()
            finally:
                self._writer.close()
            _commit(self._partial, self.path, self._force)
        return self.path

    def discard(self) -> None:
        """Drop the trace (the session failed): the partial file is removed, any older trace left as it was."""
        if not self.closed:
            self.closed = True
            self._writer.close()
            _discard(self._partial)


class _Watched:
    """Writes every record to the trace, then shows it to ``watch``."""

    def __init__(self, inner: RecordSink, watch: Callable[[Record], None]) -> None:
        self.inner, self.watch = inner, watch

    def write(self, record: Record) -> None:
        self.inner.write(record)
        self.watch(record)


def _discard(partial: Path) -> None:
    """Remove a run's partial trace (the run failed or is not to be kept)."""
    with contextlib.suppress(OSError):
        partial.unlink(missing_ok=True)


def _commit(partial: Path, path: Path, force: bool) -> None:
    """Rename the finished partial trace over ``path``, checking again what is there now (the run took time)."""
    try:
        check_output(path, force=force, what="a trace", ours=is_skinnerlab_trace, error=TraceError)
        os.replace(partial, path)
    except TraceError as error:
        raise TraceError(f"{error} (it appeared during the run; this run's trace is kept as {partial})") from None
    except OSError as error:
        raise TraceError(f"cannot rename {partial} to {path}: {error.strerror or error}") from None


class _Both:
    """Writes every record to two sinks."""

    def __init__(self, first: RecordSink, second: RecordSink) -> None:
        self.first, self.second = first, second

    def write(self, record: Record) -> None:
        self.first.write(record)
        self.second.write(record)
