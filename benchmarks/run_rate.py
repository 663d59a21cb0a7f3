"""Benchmark: simulation steps per second, with the trace on and off (not a test: machines are noisy).

    python benchmarks/run_rate.py                          # dmts.yaml, random subject (engine alone)
    python benchmarks/run_rate.py --subject skinnerbot     # the learner
    python benchmarks/run_rate.py --subject predictors --set "subject.predictors=[...]"

Each measurement runs the protocol with a few seeds and reports the median steps/s. Targets: the
engine ≥ 20,000 steps/s with the trace on (random subject); the learner ≥ 5,000 steps/s.
"""

from __future__ import annotations

import argparse
import statistics
import tempfile
import time
from pathlib import Path

from skinnerlab.run import run_protocol


def measure(protocol: str, subject: str | None, overrides: list[str], trace: bool, seeds: int, max_steps: int) -> float:
    rates = []
    with tempfile.TemporaryDirectory() as folder:
        for seed in range(seeds):
            start = time.perf_counter()
            result = run_protocol(
                protocol,
                seed=seed,
                subject=subject,
                overrides=overrides,
                trace=trace,
                out=Path(folder) / f"run{seed}.mcap",
                max_steps=max_steps,
            )
            rates.append(result.steps / (time.perf_counter() - start))
    return statistics.median(rates)


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("--protocol", default="protocols/dmts.yaml")
    parser.add_argument("--subject", default="random")
    parser.add_argument("--set", dest="overrides", action="append", default=[])
    parser.add_argument("--seeds", type=int, default=3)
    parser.add_argument("--max-steps", type=int, default=50_000)
    args = parser.parse_args()
    subject = None if args.subject == "protocol" else args.subject
    for trace in (False, True):
        rate = measure(args.protocol, subject, args.overrides, trace, args.seeds, args.max_steps)
        print(f"{args.protocol} · {args.subject} · trace {'on ' if trace else 'off'}: {rate:,.0f} steps/s")


if __name__ == "__main__":
    main()
