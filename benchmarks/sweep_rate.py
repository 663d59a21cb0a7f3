"""Benchmark: what a sweep on Dask costs beyond its runs, and how it scales from 1 worker to 2 (not a test:
machines are noisy).

    python benchmarks/sweep_rate.py                  # 40 magazine runs (seeds 1..40), 1 and 2 workers
    python benchmarks/sweep_rate.py --runs 80

Three measurements, each into a fresh temporary directory (nothing is skipped):

- the runs alone: ``run_protocol`` of each seed in this process, one after another (the work itself);
- overhead per run: the same runs as a sweep on an already started ``LocalCluster`` of 1 worker process
  whose worker has imported skinnerlab (``run_sweep(..., scheduler=ADDRESS)``), minus the runs alone,
  divided by the runs; and the same against the time each run took in its worker (``RunOutcome.seconds``),
  which a busy machine slows alike. It is what the sweep
  adds to each run: sending the task, the summary read from its trace, the result sent back, the table
  written. The goal is at most 50 ms;
- speed-up: the sweep on ``--cluster local:1`` and on ``--cluster local:2`` as a user runs it (the
  cluster's start included), and on already started clusters of 1 and 2 workers (start excluded). The
  goal is at least 1.7x on a machine with two free cores;
- what two cores give this work without any Dask: the same runs split between two spawned processes
  running at once (each after its imports, as the runs alone), against the runs alone. Two busy cores
  share caches, memory and, on a virtual machine, a host: the sweep's speed-up cannot exceed this.
"""

from __future__ import annotations

import argparse
import importlib
import multiprocessing
import os
import tempfile
import time
from collections.abc import Callable
from pathlib import Path
from typing import Any

from skinnerlab.run import run_protocol
from skinnerlab.sweep import dask_client, run_sweep
from skinnerlab.sweep_grid import SweepSpec, parse_grid

ROOT = Path(__file__).resolve().parents[1]
MAGAZINE = ROOT / "protocols" / "magazine.yaml"
KEY = "subject.exploration=0.1"
"""One grid point: the runs differ only by seed (a sweep of seeds, so the work is the same as the runs alone)."""


def timed(work: Callable[[Path], object]) -> float:
    """Seconds of ``work(directory)`` on a fresh temporary directory."""
    with tempfile.TemporaryDirectory() as folder:
        start = time.perf_counter()
        work(Path(folder))
        return time.perf_counter() - start


def sweep(spec: SweepSpec, in_workers: list[float] | None = None, **backend: object) -> Callable[[Path], object]:
    """A sweep to time; ``in_workers`` gets the seconds each run took in its worker."""

    def work(directory: Path) -> None:
        result = run_sweep(MAGAZINE, spec, directory / "sweep", **backend)  # type: ignore[arg-type]
        if result.failed:
            raise SystemExit(f"runs failed: {[result.outcomes[r].error for r in result.failed]}")
        if in_workers is not None:
            in_workers.extend(outcome.seconds for outcome in result.outcomes.values())

    return work


def _half(seeds: tuple[int, ...], folder: str, start: Any) -> None:
    """One of two processes of :func:`two_processes`: wait for the other, then run its seeds."""
    start.wait()
    for seed in seeds:
        run_protocol(MAGAZINE, seed=seed, overrides=[KEY], out=Path(folder) / f"{seed}.mcap")


def two_processes(seeds: tuple[int, ...]) -> float:
    """Seconds of the runs split between two spawned processes at once, from both ready to both done."""
    context = multiprocessing.get_context("spawn")
    start = context.Barrier(3)
    with tempfile.TemporaryDirectory() as folder:
        halves = [context.Process(target=_half, args=(seeds[i::2], folder, start)) for i in (0, 1)]
        for process in halves:
            process.start()
        start.wait()  # both have imported skinnerlab (the main module), as this process had for the runs alone
        began = time.perf_counter()
        for process in halves:
            process.join()
        return time.perf_counter() - began


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("--runs", type=int, default=40, help="magazine runs, seeds 1..N (default 40)")
    args = parser.parse_args()
    seeds = tuple(range(1, args.runs + 1))
    spec = SweepSpec((parse_grid(KEY),), seeds)
    print(f"{MAGAZINE.name} · {args.runs} runs · {os.cpu_count()} cores")

    def alone(directory: Path) -> None:
        for seed in seeds:
            run_protocol(MAGAZINE, seed=seed, overrides=[KEY], out=directory / f"{seed}.mcap")

    runs = timed(alone)
    print(f"the runs alone, in this process:  {runs:6.2f} s  ({runs / args.runs * 1000:.0f} ms per run)")
    started: dict[int, float] = {}
    in_worker: list[float] = []
    for workers in (1, 2):
        with dask_client(workers=workers) as client:
            client.run(importlib.import_module, "skinnerlab.sweep")  # each worker's one-off imports, not per run
            timing = in_worker if workers == 1 else None
            started[workers] = timed(sweep(spec, timing, scheduler=client.scheduler.address))
    overhead = (started[1] - runs) / args.runs
    measured_inside = (started[1] - sum(in_worker)) / args.runs
    print(
        f"sweep on a started 1-worker LocalCluster: {started[1]:6.2f} s;"
        f" overhead {overhead * 1000:.0f} ms per run beyond the runs alone (goal <= 50 ms)"
    )
    print(
        f"  against each run's own time in its worker ({sum(in_worker):.2f} s in all):"
        f" {measured_inside * 1000:.0f} ms per run"
    )
    print(
        f"sweep on a started 2-worker LocalCluster: {started[2]:6.2f} s;"
        f" speed-up {started[1] / started[2]:.2f}x (start excluded; goal >= 1.7x)"
    )
    cold = {workers: timed(sweep(spec, cluster=f"local:{workers}")) for workers in (1, 2)}
    print(
        f"--cluster local:1: {cold[1]:6.2f} s   --cluster local:2: {cold[2]:6.2f} s;"
        f" speed-up {cold[1] / cold[2]:.2f}x (each cluster's start included)"
    )
    pair = two_processes(seeds)
    print(
        f"the runs in two processes at once, no Dask: {pair:6.2f} s; {runs / pair:.2f}x the runs alone"
        " (what two cores give this work)"
    )


if __name__ == "__main__":
    main()
