"""Benchmark: wall time of a batch of DMTS seeds with 1 job and with 2 (not a test: machines are noisy).

    python benchmarks/batch_rate.py                      # 20 seeds of dmts.yaml, the skinnerbot, 1 and 2 jobs
    python benchmarks/batch_rate.py --seeds 8            # fewer seeds, to save time
    python benchmarks/batch_rate.py --jobs 1 2 4 --subject random

Each measurement runs ``run_batch`` on seeds 0..N-1 into a fresh temporary directory (so nothing is
skipped) and reports its wall time, seconds per seed and the speed-up over the first job count.
With ``--jobs 1`` the seeds run in this process; with more, in spawned worker processes, so the
times include starting the workers. On a machine with two free cores the speed-up should be
close to 2 for full DMTS runs (about 1.5 s each); short runs are dominated by the workers' start.
"""

from __future__ import annotations

import argparse
import os
import tempfile
import time

from skinnerlab.batch import run_batch


def measure(
    protocol: str, seeds: list[int], jobs: int, subject: str | None, max_steps: int | None
) -> tuple[float, int]:
    """Wall time of one batch and the steps it simulated."""
    with tempfile.TemporaryDirectory() as folder:
        start = time.perf_counter()
        result = run_batch(protocol, seeds, jobs=jobs, subject=subject, out=folder, max_steps=max_steps)
        seconds = time.perf_counter() - start
    if result.failed:
        raise SystemExit(f"seeds failed: {', '.join(f'{s}: {result.outcomes[s].error}' for s in result.failed)}")
    steps = sum(outcome.figures.steps for outcome in result.outcomes.values() if outcome.figures is not None)
    return seconds, steps


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("--protocol", default="protocols/dmts.yaml")
    parser.add_argument("--seeds", type=int, default=20, help="run seeds 0..N-1 (default 20)")
    parser.add_argument("--jobs", type=int, nargs="+", default=[1, 2], help="job counts to compare (default 1 2)")
    parser.add_argument("--subject", default="skinnerbot", help="'protocol' for the protocol's own subject")
    parser.add_argument("--max-steps", type=int, default=None)
    args = parser.parse_args()
    subject = None if args.subject == "protocol" else args.subject
    seeds = list(range(args.seeds))
    print(f"{args.protocol} · {args.subject} · {args.seeds} seeds · {os.cpu_count()} cores")
    first: float | None = None
    for jobs in args.jobs:
        seconds, steps = measure(args.protocol, seeds, jobs, subject, args.max_steps)
        first = seconds if first is None else first
        print(
            f"jobs {jobs}: {seconds:6.2f} s wall, {seconds / len(seeds):.2f} s per seed, "
            f"{steps / seconds:,.0f} steps/s, speed-up {first / seconds:.2f}x"
        )


if __name__ == "__main__":
    main()
