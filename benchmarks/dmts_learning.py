"""Experiment: the skinnerbot learning the four DMTS stages, seed by seed (issue "The skinnerbot").

    python benchmarks/dmts_learning.py --seeds 10                 # seeds 0..9
    python benchmarks/dmts_learning.py --seeds 20 --start 10 --jobs 2 --set subject.max_terms=2

For each seed: trials and steps per stage, accuracy over the last 20 scored trials of the
final stage (correction trials, which offer only the correct switch, left out),
predictors created (total, and for SEE(switch1)/SEE(switch2)), resets, and with --final the
predictors alive at the end. The last lines give the pass count (last-20 accuracy ≥ 0.8) and the
mean, beside the paper's figures (§4.1: 170 trials = 10 + 20 + 20 + 120; about 300 predictors,
nearly 200 of them for SEE(switch1)/SEE(switch2)).
"""

from __future__ import annotations

import argparse
import statistics
import time
from collections import Counter
from concurrent.futures import ProcessPoolExecutor
from dataclasses import dataclass, field

from skinnerlab.engine import ListSink, simulate
from skinnerlab.protocol import load_protocol
from skinnerlab.records import PredictorRecord, ReinforcerRecord, RunRecord, StageRecord, TrialRecord


@dataclass
class SeedResult:
    seed: int
    stages: list[tuple[str, int, int]]
    accuracy: float
    created: Counter = field(default_factory=Counter)
    resets: int = 0
    final: list[str] = field(default_factory=list)
    seconds: float = 0.0
    steps: int = 0


def run_seed(args: tuple[int, str, tuple[str, ...]]) -> SeedResult:
    seed, path, overrides = args
    protocol = load_protocol(path, overrides).protocol
    sink = ListSink()
    start = time.perf_counter()
    ending = simulate(protocol, sink, seed=seed)
    seconds = time.perf_counter() - start
    final_stage = protocol.stages[-1].name
    outcomes = [t.outcome for t in sink.of(TrialRecord) if t.stage == final_stage and not t.correction][-20:]
    judged = outcomes.count("correct") + outcomes.count("incorrect")
    end = sink.of(RunRecord)[-1].t
    predictors = sink.of(PredictorRecord)
    return SeedResult(
        seed,
        [(s.stage, s.trials, s.steps) for s in sink.of(StageRecord)],
        outcomes.count("correct") / judged if judged else 0.0,
        Counter(p.consequent for p in predictors if p.event == "created"),
        sum(1 for r in sink.of(ReinforcerRecord) if r.event == "reset"),
        sorted(
            f"{p.id}: {p.text}  [{p.successes}/{p.applications}]"
            for p in predictors
            if p.event == "snapshot" and p.t == end
        ),
        seconds,
        ending.steps,
    )


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("--protocol", default="protocols/dmts.yaml")
    parser.add_argument("--seeds", type=int, default=10)
    parser.add_argument("--start", type=int, default=0)
    parser.add_argument("--jobs", type=int, default=1)
    parser.add_argument("--set", dest="overrides", action="append", default=[], metavar="KEY=VALUE")
    parser.add_argument("--final", action="store_true", help="print each seed's final predictors")
    args = parser.parse_args()
    work = [(seed, args.protocol, tuple(args.overrides)) for seed in range(args.start, args.start + args.seeds)]
    with ProcessPoolExecutor(args.jobs) as pool:
        results = list(pool.map(run_seed, work)) if args.jobs > 1 else [run_seed(w) for w in work]
    for result in results:
        switches = result.created["SEE(switch1)"] + result.created["SEE(switch2)"]
        trials = " + ".join(str(trials) for _, trials, _ in result.stages)
        print(
            f"seed {result.seed:3}: trials {trials} = {sum(t for _, t, _ in result.stages)}, "
            f"steps {result.steps}, last-20 accuracy {result.accuracy:.2f}, "
            f"predictors created {sum(result.created.values())} ({switches} for SEE(switch1/2)), "
            f"resets {result.resets}, final predictors {len(result.final)}, "
            f"{result.steps / result.seconds:,.0f} steps/s"
        )
        if args.final:
            for line in result.final:
                print(f"      {line}")
    accuracies = [r.accuracy for r in results]
    created = [sum(r.created.values()) for r in results]
    print(f"pass (last-20 accuracy >= 0.8): {sum(a >= 0.8 for a in accuracies)} of {len(results)}")
    print(f"mean last-20 accuracy: {statistics.fmean(accuracies):.3f}")
    print(f"predictors created: median {statistics.median(created):.0f} (paper: about 300)")


if __name__ == "__main__":
    main()
