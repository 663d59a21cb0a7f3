"""Running many seeds of one protocol: the Python API under ``skinnerlab batch``.

``run_batch("protocols/dmts.yaml", parse_seeds("1..20"), jobs=2)`` checks the protocol once, then
runs each seed in a worker process (``run_protocol``, so each trace is byte-identical to a single
run's), one trace per seed in ``runs/<protocol>[-<subject>]/seed<N>.mcap``. A seed that fails is
recorded and the others go on; a seed whose trace is already complete is skipped, so a batch that
was interrupted or killed resumes where it stopped when run again. A file in a seed's place that is
not a skinnerlab trace (a directory, a link, anyone's other file) fails that seed and is left as
it is, with or without ``force``.

Workers are spawned (not forked), so a script that calls ``run_batch`` with more than one job
needs the usual ``if __name__ == "__main__":`` guard around it.
"""

from __future__ import annotations

import contextlib
import copy
import functools
import multiprocessing
import os
import signal
import threading
import traceback
from collections.abc import Callable, Iterable, Iterator, Sequence
from concurrent.futures import Future, ProcessPoolExecutor, as_completed
from dataclasses import dataclass, field
from pathlib import Path
from types import FrameType
from typing import Literal

from skinnerlab.errors import BatchError, BatchInterruptedError, SeedError, SkinnerlabError, TraceError
from skinnerlab.language.limits import check_integer
from skinnerlab.outputs import PARTIAL_SUFFIX, check_output
from skinnerlab.protocol import LoadedProtocol, Override, load_protocol, parse_override, parse_protocol
from skinnerlab.run import (
    DEFAULT_RUNS,
    StageFigures,
    _subject_override,
    applied_max_steps,
    run_protocol,
    trace_metadata,
)
from skinnerlab.trace import Trace, read_trace
from skinnerlab.trace.ownership import is_skinnerlab_trace

__all__ = [
    "BatchError",
    "BatchInterruptedError",
    "BatchResult",
    "SeedFigures",
    "SeedOutcome",
    "Status",
    "default_batch_dir",
    "parse_seeds",
    "run_batch",
    "run_seed",
    "seed_figures",
    "trace_name",
]

Status = Literal["done", "skipped", "failed"]
"""What became of a seed: run now, found complete from an earlier batch, or failed."""

SEEDS_FORM = "expected seeds such as 1..20, 3, 1,4,7 or 1..5,9 (ranges A..B include both ends, A <= B)"
"""What ``parse_seeds`` accepts, quoted in its errors."""

MAX_SEEDS = 100_000
"""The most seeds one batch takes (a grid of settings over seeds is a sweep's job)."""


@dataclass(frozen=True, slots=True)
class SeedFigures:
    """One seed's run in figures: why it ended, its steps, and each stage's figures (picklable)."""

    seed: int
    reason: str
    steps: int
    stages: tuple[StageFigures, ...]


@dataclass(frozen=True, slots=True)
class SeedOutcome:
    """What became of one seed: its status, trace, figures (done or skipped) or error (failed)."""

    seed: int
    status: Status
    trace: Path
    figures: SeedFigures | None = None
    error: str | None = None


@dataclass(slots=True)
class BatchResult:
    """A batch's seeds in the order given, each with its outcome; seeds not reached have none."""

    protocol: str
    subject: str
    directory: Path
    seeds: list[int]
    outcomes: dict[int, SeedOutcome] = field(default_factory=dict)

    def _with(self, status: Status) -> list[int]:
        return [seed for seed in self.seeds if seed in self.outcomes and self.outcomes[seed].status == status]

    @property
    def done(self) -> list[int]:
        """Seeds run by this batch."""
        return self._with("done")

    @property
    def skipped(self) -> list[int]:
        """Seeds whose complete trace an earlier batch had left."""
        return self._with("skipped")

    @property
    def failed(self) -> list[int]:
        """Seeds whose run failed (see ``outcomes[seed].error``)."""
        return self._with("failed")

    @property
    def traces(self) -> dict[int, Path]:
        """The complete trace of each seed done or skipped, in seed order."""
        return {
            seed: self.outcomes[seed].trace
            for seed in self.seeds
            if seed in self.outcomes and self.outcomes[seed].status != "failed"
        }

    @property
    def ok(self) -> bool:
        """Every seed has a complete trace."""
        return len(self.traces) == len(self.seeds)


def parse_seeds(text: str) -> list[int]:
    """Seeds from ``1..20``, ``3``, ``1,4,7`` or ``1..5,9``, in the order given, each once."""
    seeds: dict[int, None] = {}
    parts = [part.strip() for part in text.split(",")]
    if not text.strip() or any(not part for part in parts):
        raise BatchError(f"no seeds in {text!r}: {SEEDS_FORM}")
    for part in parts:
        first, dots, last = part.partition("..")
        bounds = (first.strip(), last.strip()) if dots else (part,)
        if not all(bound.isascii() and bound.isdigit() for bound in bounds):  # no signs: seeds count from 0
            raise BatchError(f"bad seeds {_shown(part)!r} in {_shown(text)!r}: {SEEDS_FORM}")
        try:
            low, high = (check_integer(bound, "the seed") for bound in (bounds[0], bounds[-1]))
        except ValueError as error:
            raise BatchError(f"{error} (in {_shown(part)!r})") from None
        if low > high:
            raise BatchError(f"the range {part!r} is empty (it runs backwards): {SEEDS_FORM}")
        if high - low + 1 > MAX_SEEDS - len(seeds):
            raise BatchError(f"{_shown(text)!r} names more than {MAX_SEEDS:,} seeds, more than one batch runs")
        seeds.update(dict.fromkeys(range(low, high + 1)))
    return list(seeds)


def _shown(text: str) -> str:
    """Text as an error quotes it: shortened when it is very long."""
    return text if len(text) <= 60 else f"{text[:40]}...{text[-12:]}"


def trace_name(seed: int) -> str:
    """The file name of a seed's trace in the batch directory: ``seed<N>.mcap``."""
    return f"seed{seed}.mcap"


def default_batch_dir(protocol: str, subject: str | None = None, runs: Path = DEFAULT_RUNS) -> Path:
    """``runs/<protocol>/``, or ``runs/<protocol>-<subject>/`` when the subject was replaced."""
    return runs / (f"{protocol}-{subject}" if subject is not None else protocol)


def _extra_overrides(subject: str | None, overrides: Iterable[str | Override]) -> tuple[Override, ...]:
    """``--subject`` and ``--set`` as overrides, in the order ``run_protocol`` applies them."""
    extra = [_subject_override(subject)] if subject is not None else []
    extra.extend(parse_override(o) if isinstance(o, str) else o for o in overrides)
    return tuple(extra)


def seed_figures(trace: Trace) -> SeedFigures:
    """A complete trace's figures, the same as its run returned (predictors counted per stage alike)."""
    if trace.run is None:
        raise TraceError(f"{trace.path} has no end-of-run record")
    stage_at = {step.t: step.stage for step in trace.steps}  # a step's predictor events follow its StepRecord
    created: dict[str, int] = {}
    deleted: dict[str, int] = {}
    for record in trace.predictors:
        tally = created if record.event == "created" else deleted if record.event == "deleted" else None
        if tally is not None:
            stage = stage_at.get(record.t, "")
            tally[stage] = tally.get(stage, 0) + 1
    stages = tuple(
        StageFigures(record, created.get(record.stage, 0), deleted.get(record.stage, 0)) for record in trace.stages
    )
    seed = int(trace.run_metadata.get("seed", "-1"))
    return SeedFigures(seed, trace.run.reason, trace.run.steps, stages)


def run_seed(
    text: str,
    filename: str,
    seed: int,
    subject: str | None,
    overrides: tuple[str, ...],
    out: str,
    max_steps: int | None,
) -> SeedFigures:
    """Run one seed (the worker of a batch): its trace is written as ``out.partial`` and renamed to
    ``out`` when finished, replacing only an older trace (``run_protocol`` does both).

    Takes only plain values, so it runs in a spawned process; Ctrl-C ends the run, leaves no
    partial file and raises KeyboardInterrupt.
    """
    loaded = copy.deepcopy(_parsed(text, filename, subject, overrides))  # a run never sees what another changed
    result = run_protocol(loaded, seed=seed, out=out, force=True, max_steps=max_steps, keep_interrupted=False)
    if result.reason == "interrupted":  # the engine ends the run on Ctrl-C; the batch must stop too
        raise KeyboardInterrupt
    return SeedFigures(seed, result.reason, result.steps, tuple(result.stages))


@functools.lru_cache(maxsize=16)
def _parsed(text: str, filename: str, subject: str | None, overrides: tuple[str, ...]) -> LoadedProtocol:
    """The protocol of a run, parsed and checked once per process for each text and overrides: the seeds of
    a batch, or of a sweep's grid point, share it. Parsing took 20 ms of a magazine run's 0.2 s (DMTS: 56 ms)
    and a deep copy takes 1 ms (3 ms). A protocol that fails raises each time (no failure is kept)."""
    return parse_protocol(text, filename, _extra_overrides(subject, overrides))


def _discard(partial: Path) -> None:
    """Remove a partial trace, if there is one (a directory or a file that cannot go is left alone)."""
    with contextlib.suppress(OSError):
        partial.unlink(missing_ok=True)


_SeedArguments = tuple[str, str, int, str | None, tuple[str, ...], str, int | None]
"""The arguments of :func:`run_seed`, in order: plain values, so they pass to a spawned worker."""


def _run_seed_reporting(*arguments: *_SeedArguments) -> SeedFigures:
    """``run_seed``, with any failure turned into a SeedError that says what went wrong in one line."""
    try:
        return run_seed(*arguments)
    except SkinnerlabError as error:
        raise SeedError(str(error)) from None
    except Exception as error:  # a bug: name it and where it happened, so it can be reported
        frames = traceback.extract_tb(error.__traceback__)
        where = f" (at {Path(frames[-1].filename).name}:{frames[-1].lineno})" if frames else ""
        raise SeedError(f"unexpected {type(error).__name__}: {error}{where}") from None


@contextlib.contextmanager
def _noticing_interrupts() -> Iterator[Callable[[], bool]]:
    """Note any Ctrl-C while seeds run in this process, even one that a run swallowed or turned into
    another error, so the batch stops instead of recording a failed seed and going on."""
    seen = False

    def handler(signum: int, frame: FrameType | None) -> None:
        nonlocal seen
        seen = True
        raise KeyboardInterrupt

    main = threading.current_thread() is threading.main_thread()
    if not main or signal.getsignal(signal.SIGINT) is not signal.default_int_handler:
        yield lambda: False  # not ours to change: someone else handles SIGINT here
        return
    previous = signal.signal(signal.SIGINT, handler)
    try:
        yield lambda: seen
    finally:
        signal.signal(signal.SIGINT, previous)


def _ignore_interrupts() -> None:
    """Workers ignore Ctrl-C: the parent stops them, so none dies with a traceback of its own."""
    signal.signal(signal.SIGINT, signal.SIG_IGN)


def _refusal(path: Path, loaded: LoadedProtocol) -> str | None:
    """Why a seed's trace cannot go to ``path`` (something not a trace of ours is there), or None."""
    try:
        inputs = [(Path(loaded.filename), "the protocol file")]
        check_output(path, force=True, what="a trace", ours=is_skinnerlab_trace, inputs=inputs, error=TraceError)
    except TraceError as error:
        return str(error)
    return None


def _existing(
    path: Path, loaded: LoadedProtocol, seed: int, max_steps: int | None
) -> tuple[Literal["run", "skip", "stale", "refuse"], SeedFigures | str | None]:
    """Whether a seed's trace from an earlier batch is complete (skip it), to be re-run, from other
    settings, or whether what is in its place is not a trace of ours (refuse: it is never replaced)."""
    refusal = _refusal(path, loaded)
    if refusal is not None:
        return "refuse", refusal
    if not path.exists():
        return "run", None
    try:
        trace = read_trace(path)
    except TraceError:
        return "run", None  # ours, but too damaged to read: run it again
    if not trace.complete or trace.run is None or trace.run.reason == "interrupted":
        return "run", None  # cut short by a killed or interrupted run
    expected = trace_metadata(loaded, seed, max_steps)["run"]
    found = trace.run_metadata
    differ = [key for key in expected if key != "protocol_file" and found.get(key) != expected[key]]
    if trace.attachments.get("protocol.yaml") != loaded.text.encode("utf-8"):
        differ.insert(0, "protocol text")
    if differ:
        verb = "differs" if len(differ) == 1 else "differ"
        return "stale", (
            f"{path} is from a run with other settings (its {', '.join(differ)} {verb}); "
            "pass --force to replace it, or choose another --out"
        )
    return "skip", seed_figures(trace)


def run_batch(
    protocol: str | Path,
    seeds: Sequence[int],
    *,
    jobs: int | None = None,
    subject: str | None = None,
    overrides: Iterable[str] = (),
    out: str | Path | None = None,
    force: bool = False,
    max_steps: int | None = None,
    progress: Callable[[int, Status], None] | None = None,
) -> BatchResult:
    """Run ``protocol`` once per seed, ``jobs`` at a time (default: every core), one trace per seed.

    The protocol is loaded and checked here first (a ProtocolError before anything runs). A seed
    with a complete trace in the directory is skipped unless ``force``; a failed seed is recorded
    with its message while the others go on. ``progress(seed, status)`` is called as each seed ends.
    Ctrl-C stops the batch with BatchInterruptedError, keeping every finished trace.
    """
    seeds = list(dict.fromkeys(seeds))
    if jobs is not None and jobs < 1:
        raise BatchError(f"--jobs must be at least 1, not {jobs}")
    if any(seed < 0 for seed in seeds):
        raise BatchError(f"seeds are counted from 0, not {min(seeds)}")
    base = load_protocol(protocol)
    override_texts = tuple(overrides)  # plain text, to pass to the workers
    loaded = parse_protocol(base.text, base.filename, _extra_overrides(subject, override_texts))
    model = loaded.protocol
    applied_max_steps(model, max_steps)  # a bad limit fails before anything is made
    directory = Path(out) if out is not None else default_batch_dir(model.name, subject)
    try:
        directory.mkdir(parents=True, exist_ok=True)
    except FileExistsError:
        raise BatchError(f"{directory} is a file, not a directory for the traces; choose another --out") from None
    except OSError as error:
        raise BatchError(f"cannot make the directory {directory}: {error.strerror or error}") from None
    if not os.access(directory, os.W_OK | os.X_OK):
        raise BatchError(f"cannot write the traces in {directory}: permission denied; choose another --out")
    result = BatchResult(model.name, model.subject.kind, directory, seeds)

    def settle(outcome: SeedOutcome) -> None:
        result.outcomes[outcome.seed] = outcome
        if progress is not None:
            progress(outcome.seed, outcome.status)

    def finish(seed: int, work: Callable[[], SeedFigures], interrupted: Callable[[], bool] = lambda: False) -> None:
        path = directory / trace_name(seed)
        try:
            figures = work()
        except SeedError as error:
            if interrupted():  # a Ctrl-C that surfaced as another error is still a Ctrl-C
                raise KeyboardInterrupt from None
            settle(SeedOutcome(seed, "failed", path, error=str(error)))
        else:
            settle(SeedOutcome(seed, "done", path, figures))
        if interrupted():
            raise KeyboardInterrupt

    try:
        todo: list[int] = []
        for seed in seeds:
            path = directory / trace_name(seed)
            found: SeedFigures | str | None
            if force:  # every seed runs again, but a file that is not a trace of ours is still refused
                refusal = _refusal(path, loaded)
                verdict, found = ("run", None) if refusal is None else ("refuse", refusal)
            else:
                verdict, found = _existing(path, loaded, seed, max_steps)
            if verdict == "skip":
                assert isinstance(found, SeedFigures)
                settle(SeedOutcome(seed, "skipped", path, found))
            elif verdict in ("stale", "refuse"):
                settle(SeedOutcome(seed, "failed", path, error=str(found)))
            else:
                todo.append(seed)

        def arguments(seed: int) -> _SeedArguments:
            out = str(directory / trace_name(seed))
            return (base.text, base.filename, seed, subject, override_texts, out, max_steps)

        workers = min(jobs or os.cpu_count() or 1, len(todo))
        if workers <= 1:  # in this process: fast to start, and a debugger sees everything
            with _noticing_interrupts() as interrupted:
                for seed in todo:
                    finish(seed, functools.partial(_run_seed_reporting, *arguments(seed)), interrupted)
        elif todo:
            _run_in_pool(todo, workers, arguments, finish)
    except KeyboardInterrupt:
        for seed in seeds:
            if seed not in result.outcomes:
                _discard(directory / (trace_name(seed) + PARTIAL_SUFFIX))
        finished = len(result.traces)
        raise BatchInterruptedError(
            f"interrupted after {finished} of {len(seeds)} seeds; run the same command again to resume", result
        ) from None
    return result


def _run_in_pool(
    todo: list[int],
    workers: int,
    arguments: Callable[[int], _SeedArguments],
    finish: Callable[[int, Callable[[], SeedFigures]], None],
) -> None:
    """Run the seeds in spawned worker processes, settling each as it ends; on Ctrl-C stop the workers."""
    pool = ProcessPoolExecutor(
        max_workers=workers, mp_context=multiprocessing.get_context("spawn"), initializer=_ignore_interrupts
    )
    futures: dict[Future[SeedFigures], int] = {}
    settled: set[Future[SeedFigures]] = set()
    try:
        for seed in todo:
            futures[pool.submit(_run_seed_reporting, *arguments(seed))] = seed
        for future in as_completed(futures):
            settled.add(future)
            finish(futures[future], functools.partial(_result, future))
    except KeyboardInterrupt:
        for future in futures:
            future.cancel()
        _terminate_workers(pool)
        pool.shutdown(wait=True, cancel_futures=True)
        for future, seed in futures.items():  # seeds that finished while the interrupt came keep their traces
            if future not in settled and future.done() and not future.cancelled() and future.exception() is None:
                with contextlib.suppress(KeyboardInterrupt):  # a second Ctrl-C must not lose them
                    finish(seed, future.result)
        raise
    pool.shutdown(wait=True)


def _result(future: Future[SeedFigures]) -> SeedFigures:
    """A future's figures; a worker that died (killed, out of memory) becomes a SeedError."""
    try:
        return future.result()
    except SeedError:
        raise
    except Exception as error:
        raise SeedError(f"the worker process failed: {type(error).__name__}: {error}") from None


def _terminate_workers(pool: ProcessPoolExecutor) -> None:
    """Stop the pool's worker processes mid-run (the executor has no public way to before Python 3.14)."""
    processes = getattr(pool, "_processes", None) or {}
    for process in list(processes.values()):
        if process.is_alive():
            process.terminate()
