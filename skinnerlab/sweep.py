"""Parameter sweeps: every point of a grid over seeds, on local processes or a Dask cluster.

``run_sweep("protocols/dmts.yaml", SweepSpec(grid, seeds))`` checks the protocol and every swept value
once, then runs each (grid point, seed) as one ``run_protocol`` (its settings are the protocol plus
its overrides, as ``run --set`` gives them), one trace per run in ``DIR/runs/<run id>.mcap``, and
writes one tidy table, ``DIR/results.parquet`` and ``DIR/results.csv``: a row per run x stage, every
swept key a column (:data:`FIGURES` lists the rest). This is the one module that imports dask.

Backends: ``jobs`` local processes (the default, as batch does), ``cluster="local:N"`` (a
``distributed.LocalCluster`` of N worker processes) or ``scheduler="tcp://HOST:PORT"`` (a running Dask
cluster). Workers write the traces into DIR, which must then be storage they share with this
machine; with ``ship_traces`` they write them to a temporary file and send the bytes back, and this
process writes them. A run whose complete trace is already in DIR is not run again (resume); a run
that fails is reported and the others go on; Ctrl-C keeps every finished run and its rows.
"""

from __future__ import annotations

import contextlib
import json
import multiprocessing
import os
import shutil
import signal
import tempfile
import threading
import time
from collections.abc import Callable, Iterator, Sequence
from concurrent.futures import Future, ProcessPoolExecutor, as_completed
from dataclasses import dataclass, field
from pathlib import Path
from typing import TYPE_CHECKING, Any, Literal

from skinnerlab.batch import (
    _discard,
    _extra_overrides,
    _ignore_interrupts,
    _noticing_interrupts,
    _run_seed_reporting,
    _terminate_workers,
    seed_figures,
)
from skinnerlab.errors import SkinnerlabError, SweepError, SweepInterruptedError, TraceError
from skinnerlab.outputs import PARTIAL_SUFFIX, check_output, write_replacing
from skinnerlab.protocol import load_protocol, parse_protocol
from skinnerlab.sweep_grid import SweepPlan, SweepSpec, check_dimensions, plan_sweep, point_overrides, run_id
from skinnerlab.sweep_results import (
    RESULTS_CSV,
    RESULTS_PARQUET,
    is_results_table,
    require_pyarrow,
    stage_rows,
    write_results,
)
from skinnerlab.trace.ownership import is_skinnerlab_trace, written_by_skinnerlab

if TYPE_CHECKING:
    from skinnerlab.errors import Problem
    from skinnerlab.trace import Trace

__all__ = [
    "LOCAL_CLUSTER_CONFIG",
    "RunOutcome",
    "RunTask",
    "SweepError",
    "SweepInterruptedError",
    "SweepResult",
    "dask_client",
    "perform_run",
    "run_sweep",
]

TRACES = "runs"
"""The sub-directory of DIR that holds one trace per run, named by its id."""

RunStatus = Literal["done", "skipped", "failed"]


@dataclass(frozen=True, slots=True)
class RunTask:
    """One run of a sweep, as plain values, so it pickles to any worker."""

    run_id: str
    text: str
    filename: str
    seed: int
    subject: str | None
    overrides: tuple[str, ...]
    out: str
    ship: bool = False


@dataclass(frozen=True, slots=True)
class RunOutcome:
    """What became of one run: its rows (done or skipped) or its error (failed); the trace's bytes if shipped."""

    run_id: str
    status: RunStatus
    rows: tuple[dict[str, Any], ...] = ()
    error: str | None = None
    trace: bytes | None = None
    seconds: float = 0.0
    """How long the run itself took in its worker (not in the table: it differs from machine to machine)."""


@dataclass(slots=True)
class SweepResult:
    """A sweep's runs in plan order, each with its outcome once settled, and where its files are."""

    protocol: str
    directory: Path
    keys: tuple[str, ...]
    runs: list[tuple[str, tuple[Any, ...], int]]
    """Each run's id, grid point and seed, in plan order."""
    outcomes: dict[str, RunOutcome] = field(default_factory=dict)

    def _with(self, status: RunStatus) -> list[str]:
        return [rid for rid, _, _ in self.runs if rid in self.outcomes and self.outcomes[rid].status == status]

    @property
    def done(self) -> list[str]:
        """Runs run by this sweep."""
        return self._with("done")

    @property
    def skipped(self) -> list[str]:
        """Runs whose complete trace an earlier sweep had left."""
        return self._with("skipped")

    @property
    def failed(self) -> list[str]:
        """Runs that failed (see ``outcomes[id].error``)."""
        return self._with("failed")

    @property
    def rows(self) -> list[dict[str, Any]]:
        """The results table's rows: each settled run's stages, in plan order, with its grid point and seed."""
        found = []
        for rid, point, seed in self.runs:
            outcome = self.outcomes.get(rid)
            if outcome is None or outcome.status == "failed":
                continue
            for row in outcome.rows:
                found.append({"run_id": rid, "seed": seed, **dict(zip(self.keys, point, strict=True)), **row})
        return found


def _trace_rows(trace: Trace) -> tuple[dict[str, Any], ...]:
    from skinnerlab.trace import summary

    return stage_rows(seed_figures(trace), summary(trace))


def perform_run(task: RunTask) -> RunOutcome:
    """Run one task (the worker of a sweep, on any backend): its trace, then its rows from the trace.

    A failed run comes back as an outcome with its error in one line, not an exception, so that a
    Dask cluster does not retry a run that would fail again; only a worker that dies is retried.
    """
    from skinnerlab.trace import open_trace, summary

    scratch = tempfile.mkdtemp(prefix="skinnerlab-sweep-") if task.ship else None
    out = os.path.join(scratch, Path(task.out).name) if scratch is not None else task.out
    start = time.perf_counter()
    try:
        figures = _run_seed_reporting(task.text, task.filename, task.seed, task.subject, task.overrides, out, None)
        seconds = time.perf_counter() - start
        rows = stage_rows(figures, summary(open_trace(out)))
        shipped = Path(out).read_bytes() if scratch is not None else None
    except SkinnerlabError as error:  # a SeedError from the run, or a trace that cannot be summarised
        return RunOutcome(task.run_id, "failed", error=str(error))
    finally:
        if scratch is not None:
            shutil.rmtree(scratch, ignore_errors=True)
    return RunOutcome(task.run_id, "done", rows, trace=shipped, seconds=seconds)


def _expected_overrides(subject: str | None, overrides: Sequence[str]) -> str:
    """The ``overrides`` metadata a run with these settings records (as run.trace_metadata writes it)."""
    return json.dumps([str(o) for o in _extra_overrides(subject, overrides)])


def _existing(path: Path, task: RunTask) -> RunOutcome | None:
    """A skipped outcome when ``path`` holds this run's complete trace, a failed one when something else is
    there that is not ours to replace, None when the run is to be run (nothing there, or cut short)."""
    import hashlib

    from skinnerlab.trace import read_trace

    try:
        check_output(path, force=True, what="a trace", ours=is_skinnerlab_trace, error=TraceError)
    except TraceError as error:
        return RunOutcome(task.run_id, "failed", error=str(error))
    if not path.exists():
        return None
    try:
        trace = read_trace(path)
    except TraceError:
        return None
    if not trace.complete or trace.run is None or trace.run.reason == "interrupted":
        return None
    found = trace.run_metadata
    expected = {
        "protocol_sha256": hashlib.sha256(task.text.encode("utf-8")).hexdigest(),
        "seed": str(task.seed),
        "overrides": _expected_overrides(task.subject, task.overrides),
    }
    differ = [key for key, value in expected.items() if found.get(key) != value]
    if differ:
        return RunOutcome(task.run_id, "failed", error=f"{path} is the trace of another run (its {', '.join(differ)})")
    return RunOutcome(task.run_id, "skipped", _trace_rows(trace))


def _directory(out: Path) -> None:
    if out.exists() and not out.is_dir():
        raise SweepError(f"{out} is a file, not a directory for the sweep; choose another --out")
    try:
        (out / TRACES).mkdir(parents=True, exist_ok=True)
    except FileExistsError:
        raise SweepError(f"{out} (or {out / TRACES}) is a file, not a directory; choose another --out") from None
    except OSError as error:
        raise SweepError(f"cannot make the directory {out / TRACES}: {error.strerror or error}") from None
    if not os.access(out / TRACES, os.W_OK | os.X_OK):
        raise SweepError(f"cannot write in {out / TRACES}: permission denied; choose another --out")


def run_sweep(
    protocol: str | Path,
    spec: SweepSpec,
    out: str | Path,
    *,
    jobs: int | None = None,
    cluster: str | None = None,
    scheduler: str | None = None,
    ship_traces: bool = False,
    located: dict[str, Problem] | None = None,
    progress: Callable[[RunOutcome], None] | None = None,
    planned: Callable[[int], None] | None = None,
) -> SweepResult:
    """Run every grid point of ``spec`` with every seed; write DIR/results.parquet and .csv; return the outcomes.

    The protocol and each swept value are checked first (a ProtocolError before anything runs).
    ``progress(outcome)`` is called as each run settles and ``planned(runs)`` once the plan is made.
    Ctrl-C raises SweepInterruptedError after writing the results of every run finished so far.
    """
    if sum(choice is not None for choice in (jobs, cluster, scheduler)) > 1:
        raise SweepError("choose one backend: --jobs N, --cluster local:N or --scheduler tcp://HOST:PORT")
    if jobs is not None and jobs < 1:
        raise SweepError(f"--jobs must be at least 1, not {jobs}")
    workers = _cluster_size(cluster) if cluster is not None else None
    require_pyarrow()
    base = load_protocol(protocol)
    fixed = tuple(spec.overrides)
    loaded = parse_protocol(base.text, base.filename, _extra_overrides(spec.subject, fixed))
    problems = check_dimensions(spec, base, located)
    if problems:
        from skinnerlab.errors import ProtocolError

        raise ProtocolError(problems)
    plan = plan_sweep(spec, loaded.protocol.seed)
    directory = Path(out)
    _directory(directory)
    for name in (RESULTS_PARQUET, RESULTS_CSV):  # refuse before any run, not after all of them
        check_output(directory / name, force=True, what="a results table", ours=is_results_table, error=SweepError)
    kind = loaded.protocol.subject.kind  # with --subject and the fixed overrides applied, as every run has it
    tasks = _tasks(plan, base.text, base.filename, spec.subject, kind, fixed, directory, ship_traces)
    result = SweepResult(loaded.protocol.name, directory, plan.keys, [(t.run_id, p, t.seed) for t, p in tasks])
    if planned is not None:
        planned(len(tasks))

    def settle(outcome: RunOutcome) -> None:
        if outcome.trace is not None:
            outcome = _store_shipped(outcome, directory)
        result.outcomes[outcome.run_id] = outcome
        if progress is not None:
            progress(outcome)

    try:
        todo: list[RunTask] = []
        seen: set[str] = set()
        for task, _ in tasks:
            if task.run_id in seen:
                continue
            seen.add(task.run_id)
            found = _existing(Path(task.out), task)
            if found is not None:
                settle(found)
            else:
                todo.append(task)
        if scheduler is not None or workers is not None:
            _run_on_dask(todo, settle, scheduler=scheduler, workers=workers)
        else:
            _run_locally(todo, min(jobs or os.cpu_count() or 1, max(len(todo), 1)), settle)
    except KeyboardInterrupt:
        for task, _ in tasks:
            if task.run_id not in result.outcomes:
                _discard(Path(task.out + PARTIAL_SUFFIX))
        write_results(result.directory, result.protocol, result.keys, result.rows)
        finished = len(result.done) + len(result.skipped)
        raise SweepInterruptedError(
            f"interrupted after {finished} of {len(result.runs)} runs; run the same command again to resume", result
        ) from None
    write_results(result.directory, result.protocol, result.keys, result.rows)
    return result


def _cluster_size(cluster: str) -> int:
    kind, _, count = cluster.partition(":")
    if kind != "local" or not count.isdigit() or not 1 <= int(count) <= 1024:
        raise SweepError(f"--cluster takes local:N (N worker processes on this machine), not {cluster!r}")
    return int(count)


def _tasks(
    plan: SweepPlan,
    text: str,
    filename: str,
    subject: str | None,
    kind: str,
    fixed: tuple[str, ...],
    directory: Path,
    ship: bool,
) -> list[tuple[RunTask, tuple[Any, ...]]]:
    """Each (point, seed) as a task, in plan order; the trace path is absolute, for workers elsewhere.
    ``kind`` is the runs' subject (a run's id names it)."""
    traces = (directory / TRACES).absolute()
    tasks = []
    for point in plan.points:
        overrides = (*fixed, *point_overrides(plan.keys, point))
        for seed in plan.seeds:
            rid = run_id(text, [str(o) for o in _extra_overrides(subject, overrides)], seed, kind)
            task = RunTask(rid, text, filename, seed, subject, overrides, str(traces / f"{rid}.mcap"), ship)
            tasks.append((task, point))
    return tasks


def _store_shipped(outcome: RunOutcome, directory: Path) -> RunOutcome:
    """Write a trace a worker sent back into DIR (as NAME.partial, renamed when whole)."""
    assert outcome.trace is not None
    path = directory / TRACES / f"{outcome.run_id}.mcap"
    data = outcome.trace
    try:
        check_output(path, force=True, what="a trace", ours=is_skinnerlab_trace, error=TraceError)
        write_replacing(path, lambda partial: partial.write_bytes(data), ours=written_by_skinnerlab, error=TraceError)
    except TraceError as error:
        return RunOutcome(outcome.run_id, "failed", error=str(error))
    return RunOutcome(outcome.run_id, outcome.status, outcome.rows, seconds=outcome.seconds)


def _run_locally(todo: list[RunTask], workers: int, settle: Callable[[RunOutcome], None]) -> None:
    """The tasks in this process (one job) or in spawned worker processes, as batch runs seeds."""
    if workers <= 1:
        with _noticing_interrupts() as interrupted:
            for task in todo:
                outcome = perform_run(task)
                if interrupted():
                    raise KeyboardInterrupt
                settle(outcome)
        return
    pool = ProcessPoolExecutor(
        max_workers=workers, mp_context=multiprocessing.get_context("spawn"), initializer=_ignore_interrupts
    )
    futures: dict[Future[RunOutcome], RunTask] = {pool.submit(perform_run, task): task for task in todo}
    settled: set[Future[RunOutcome]] = set()
    try:
        for future in as_completed(futures):
            settled.add(future)
            settle(_local_outcome(future, futures[future]))
    except KeyboardInterrupt:
        for future in futures:
            future.cancel()
        _terminate_workers(pool)
        pool.shutdown(wait=True, cancel_futures=True)
        for future, task in futures.items():  # runs that finished while the interrupt came keep their rows
            if future not in settled and future.done() and not future.cancelled() and future.exception() is None:
                with contextlib.suppress(KeyboardInterrupt):
                    settle(_local_outcome(future, task))
        raise
    pool.shutdown(wait=True)


def _local_outcome(future: Future[RunOutcome], task: RunTask) -> RunOutcome:
    try:
        return future.result()
    except Exception as error:  # the worker process died (killed, out of memory)
        return RunOutcome(task.run_id, "failed", error=f"the worker process failed: {type(error).__name__}: {error}")


LOCAL_CLUSTER_CONFIG: dict[str, object] = {
    # Each worker's statistical profiler walks its running task's stack every 10 ms, in its event loop,
    # for a dashboard that this cluster does not serve: 0.3-0.7 s of a worker's CPU per 20 magazine runs.
    "distributed.worker.profile.enabled": False,
    # Every server (the scheduler and the nannies in this process, each worker in its own) measures its
    # event loop's latency every 20 ms; once a second still reports a loop blocked for the 3 s limit.
    "distributed.admin.tick.interval": "1s",
}
"""Dask settings of the LocalCluster that ``--cluster local:N`` starts (a cluster at ``--scheduler`` keeps its own):
on a 2-core machine every CPU second the scheduler, the nannies and the workers' event loops spend is taken
from the runs. The nannies pass them on to the worker processes they start (and restart)."""


@contextlib.contextmanager
def dask_client(*, scheduler: str | None = None, workers: int | None = None) -> Iterator[Any]:
    """A Dask client of the scheduler at ``scheduler``, or of a new LocalCluster of ``workers`` processes."""
    try:
        import distributed
    except ImportError:
        raise SweepError(
            "the Dask backends need the sweep extra: pip install 'skinnerlab[sweep]' (or use --jobs N)"
        ) from None
    dask: Any = distributed  # distributed's functions carry no annotations
    if scheduler is not None:
        try:
            client = dask.Client(scheduler, timeout="10s")
        except (OSError, TimeoutError, ValueError) as error:
            raise SweepError(f"cannot reach the Dask scheduler at {scheduler}: {error}") from None
        try:
            yield client
        finally:
            client.close()
        return
    from dask import config as dask_config

    with _workers_ignore_interrupts(), dask_config.set(LOCAL_CLUSTER_CONFIG):
        cluster = dask.LocalCluster(
            n_workers=workers, threads_per_worker=1, processes=True, dashboard_address=None, silence_logs=40
        )
    try:
        with dask.Client(cluster) as client:
            yield client
    finally:
        cluster.close()


@contextlib.contextmanager
def _workers_ignore_interrupts() -> Iterator[None]:
    """Start processes that ignore Ctrl-C (a spawned process inherits SIGINT ignored, and Python then leaves
    it so): this process stops the sweep and its LocalCluster, so no worker dies with a traceback of its own."""
    if threading.current_thread() is not threading.main_thread():
        yield
        return
    previous = signal.signal(signal.SIGINT, signal.SIG_IGN)
    try:
        yield
    finally:
        signal.signal(signal.SIGINT, previous)


def _run_on_dask(
    todo: list[RunTask], settle: Callable[[RunOutcome], None], *, scheduler: str | None, workers: int | None
) -> None:
    """The tasks on a Dask cluster; a worker that dies has its run retried on another (the scheduler's own
    rescheduling, up to ``distributed.scheduler.allowed-failures`` times)."""
    if not todo:
        return
    import distributed

    dask_completed: Any = distributed.as_completed

    with dask_client(scheduler=scheduler, workers=workers) as client:
        futures = {
            client.submit(perform_run, task, key=f"skinnerlab-run-{task.run_id}", pure=False): task for task in todo
        }
        try:
            for future in dask_completed(list(futures)):
                task = futures[future]
                try:
                    outcome = future.result()
                except Exception as error:  # KilledWorker: it died on every worker it was tried on
                    outcome = RunOutcome(task.run_id, "failed", error=f"{type(error).__name__}: {error}")
                settle(outcome)
        except KeyboardInterrupt:
            client.cancel(list(futures))
            raise
