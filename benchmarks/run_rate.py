"""Benchmark: simulation steps per second, with the trace on and off (not a test: machines are noisy).

    python benchmarks/run_rate.py                          # dmts.yaml, random subject (engine alone)
    python benchmarks/run_rate.py --subject skinnerbot     # the learner
    python benchmarks/run_rate.py --subject qlearning      # a tabular baseline (also sarsa, actor-critic)
    python benchmarks/run_rate.py --subject predictors --set "subject.predictors=[...]"
    python benchmarks/run_rate.py --versus random          # the learner beside the random subject, interleaved
    python benchmarks/run_rate.py --subject skinnerbot --long 5000   # µs a step along a long run (issue 14)
    python benchmarks/run_rate.py --seeds 3 --repeat 5 --write docs/model.md   # its report into the doc's Speed

The protocol is loaded once; each seed's whole run is timed ``--repeat`` times with the trace off
and on in turn, and its fastest time of each kept (the least disturbed by other work on a shared
machine, as ``timeit`` does); the median over seeds is reported, with what the trace adds (the
median over every pair of runs, one with the trace and one without back to back, of their ratio:
the fastest times of the two can come from different spells of a shared machine) and the time of
one whole run from the protocol file (loading included).
Targets: the engine ≥ 20,000 steps/s with the trace on (random subject); the learner ≥ 5,000
steps/s on dmts.yaml, a whole run well under a second.

``--versus KIND`` times the skinnerbot and KIND seed by seed, a run of each in turn (trace off), so
that a busy machine slows both alike, and prints their ratio (issue 14's goal: the skinnerbot at least 0.3× the
random subject). ``--long TRIALS`` runs seed 0 with the final stage's trials raised to TRIALS
(``--set stages.delayed-match.trials=TRIALS``, 5000 is about 136,000 steps), the trace off, and
prints the µs a step in windows of the run, and the ratio of its last 20,000 steps to steps
5,000-25,000 (issue 14's goal: at most 1.3, a cost flat over long runs). ``--parts`` says where
the learner's step goes: µs a step in each of its main parts (each timed from outside, which adds
a little to each), over the seeds' whole runs.

It first says which of the learner's modules run compiled (setup.py): all of them after
``pip install .`` where a C compiler is, only the table passes after ``pip install -e .`` (an
editable install; ``--parts`` needs one, since compiled calls cannot be timed from outside).
``SKINNERLAB_PURE_PYTHON=1 python benchmarks/run_rate.py ...`` times the Python table passes instead
of the compiled ones (docs/model.md, "Speed").
"""

from __future__ import annotations

import argparse
import math
import os
import platform
import statistics
import sys
import tempfile
import time
from collections.abc import Callable
from pathlib import Path

from measured_block import write_or_check

from skinnerlab.engine import Engine, NullSink
from skinnerlab.protocol import LoadedProtocol, load_protocol
from skinnerlab.run import run_protocol
from skinnerlab.subjects.skinnerbot import compiled_modules, tables
from skinnerlab.trace import layout


def seconds_per_step(
    loaded: LoadedProtocol, seeds: int, repeat: int, max_steps: int
) -> tuple[dict[bool, list[float]], list[float]]:
    """For each seed, the fastest of ``repeat`` whole runs with the trace off and with it on, in
    seconds per step; and each pair's ratio, on over off. A pair is a run of each back to back, in
    turns (off then on, then on then off), so that a shared machine's slow spells (they last
    seconds, and can slow a run by half) and its drift fall on both runs of a pair alike."""
    fastest: dict[bool, list[float]] = {False: [], True: []}
    ratios: list[float] = []
    with tempfile.TemporaryDirectory() as folder:
        for seed in range(seeds):
            best = {False: math.inf, True: math.inf}
            for turn in range(repeat):
                pair = {}
                for trace in (False, True) if turn % 2 == 0 else (True, False):
                    pair[trace] = one_run(loaded, seed, max_steps, Path(folder) if trace else None)
                    best[trace] = min(best[trace], pair[trace])
                ratios.append(pair[True] / pair[False])
            for trace in (False, True):
                fastest[trace].append(best[trace])
    return fastest, ratios


def whole_run(protocol: str, overrides: list[str], max_steps: int) -> tuple[float, int]:
    """Seconds and steps of one run of seed 0 from the protocol file, loading included, trace off."""
    start = time.perf_counter()
    result = run_protocol(load_protocol(protocol, overrides), seed=0, trace=False, max_steps=max_steps)
    return time.perf_counter() - start, result.steps


def versus(protocol: str, overrides: list[str], other: str, seeds: int, repeat: int, max_steps: int) -> None:
    """The skinnerbot's and ``other``'s steps/s, seed by seed, a run of each in turn (trace off), and their ratio."""
    bot = load_protocol(protocol, [*overrides, "subject={kind: skinnerbot}"])
    rival = load_protocol(protocol, [*overrides, f"subject={{kind: {other}}}"])
    ratios = []
    for seed in range(seeds):
        # one run of each in turn, the fastest of each kept: a shared machine's slow spells, which
        # last a few seconds, then fall on both alike rather than on one subject's runs
        ours = theirs = math.inf
        for _ in range(repeat):
            ours = min(ours, one_run(bot, seed, max_steps))
            theirs = min(theirs, one_run(rival, seed, max_steps))
        ratios.append(theirs / ours)
        print(f"seed {seed}: skinnerbot {1 / ours:,.0f} steps/s, {other} {1 / theirs:,.0f} steps/s")
    print(f"skinnerbot / {other}: {statistics.median(ratios):.3f} (median of {seeds} seeds; goal >= 0.3 for random)")


def one_run(loaded: LoadedProtocol, seed: int, max_steps: int, folder: Path | None = None) -> float:
    """Seconds a step of one whole run of ``seed``: the trace written to a new file in ``folder``
    (as a batch writes each run's), removed after the timing, or off. Written over the last run's
    file instead, the time would include the file system's removal of that file (about a
    millisecond here), a cost of the benchmark's repeats, not of the trace."""
    out = folder / "run.mcap" if folder is not None else None
    start = time.perf_counter()
    result = run_protocol(loaded, seed=seed, trace=out is not None, out=out, max_steps=max_steps)
    seconds = time.perf_counter() - start
    if out is not None:
        out.unlink()
    return seconds / result.steps


#: The learner's main parts, as (module, owner, attribute): the function a part's time is spent in.
PARTS = {
    "counting the step (registry)": ("conjunctions", "ConjunctionRegistry", "count"),
    "counting rewards in tables": ("skinnerbot", "Skinnerbot", "_tabulate"),
    "growth": ("skinnerbot", None, "grow"),
    "creation": ("creation", None, "chosen"),
    "after a reward, in all": ("skinnerbot", "Skinnerbot", "_reinforced"),
    "selection": ("acting", "Acting", "_select"),
    "the whole step": ("acting", "Acting", "act"),
}


def parts(protocol: str, overrides: list[str], seeds: int, max_steps: int) -> None:
    """µs a step in each of :data:`PARTS`, over whole runs of ``seeds`` seeds (trace off)."""
    import importlib

    if set(compiled_modules()) > {"_tables"}:
        # compiled calls go straight from one function to the next: nothing to wrap from outside
        raise SystemExit("--parts times the learner's Python: run it from an editable install (pip install -e .)")
    spent = dict.fromkeys(PARTS, 0)

    def timing(part: str, function: Callable[..., object]) -> Callable[..., object]:
        def timed(*args: object, **kwargs: object) -> object:
            start = time.perf_counter_ns()
            try:
                return function(*args, **kwargs)
            finally:
                spent[part] += time.perf_counter_ns() - start

        return timed

    for part, (module_name, owner, name) in PARTS.items():
        module = importlib.import_module(f"skinnerlab.subjects.skinnerbot.{module_name}")
        holder = getattr(module, owner) if owner else module
        setattr(holder, name, timing(part, getattr(holder, name)))
    loaded = load_protocol(protocol, [*overrides, "subject={kind: skinnerbot}"])
    start, steps = time.perf_counter_ns(), 0
    for seed in range(seeds):
        steps += run_protocol(loaded, seed=seed, trace=False, max_steps=max_steps).steps
    whole = time.perf_counter_ns() - start
    print(f"{protocol} · skinnerbot · {steps:,} steps over {seeds} seeds: {whole / steps / 1000:.0f} µs a step in all")
    for part, nanoseconds in spent.items():
        print(f"  {part:30s} {nanoseconds / steps / 1000:6.1f} µs a step")


WINDOW = 1_000
"""Steps per timed window of a long run."""


def long_run(protocol: str, overrides: list[str], trials: int) -> None:
    """µs a step along one long run of seed 0 (trace off), timed in windows of ``WINDOW`` steps."""
    loaded = load_protocol(protocol, [*overrides, f"stages.delayed-match.trials={trials}"])
    engine = Engine(loaded.protocol, NullSink(), seed=0, max_steps=10_000_000)
    engine.reset()
    windows: list[float] = []
    start = time.perf_counter()
    while not engine.done:
        engine.step()
        if engine.t % WINDOW == 0:
            now = time.perf_counter()
            windows.append((now - start) / WINDOW)
            start = now
    steps = engine.t
    for at in (1_000, 10_000, 40_000, 80_000, steps // WINDOW * WINDOW):
        if 0 < at <= len(windows) * WINDOW:
            print(f"steps {at - WINDOW:,}-{at:,}: {windows[at // WINDOW - 1] * 1e6:.0f} µs a step")
    early = windows[5:25]
    late = windows[-20:]
    if len(windows) >= 45:
        ratio = statistics.fmean(late) / statistics.fmean(early)
        print(
            f"{steps:,} steps; last 20,000: {statistics.fmean(late) * 1e6:.0f} µs a step, steps 5,000-25,000: "
            f"{statistics.fmean(early) * 1e6:.0f} µs; ratio {ratio:.2f} (goal <= 1.3)"
        )


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("--protocol", default="protocols/dmts.yaml")
    parser.add_argument("--subject", default="random", help="a subject kind, or 'protocol' for the protocol's own")
    parser.add_argument("--set", dest="overrides", action="append", default=[])
    parser.add_argument("--seeds", type=int, default=3)
    parser.add_argument("--repeat", type=int, default=3, help="runs per seed; the fastest is kept")
    parser.add_argument("--max-steps", type=int, default=50_000)
    parser.add_argument("--versus", metavar="KIND", help="time the skinnerbot beside this subject, in turn")
    parser.add_argument("--long", metavar="TRIALS", type=int, help="µs a step along a run of this many final trials")
    parser.add_argument("--parts", action="store_true", help="µs a step in each main part of the learner's step")
    parser.add_argument(
        "--write", metavar="DOC", help="write the report between DOC's measured markers (docs/model.md, Speed)"
    )
    args = parser.parse_args()
    compiled = ", ".join(compiled_modules()) or "none"
    stream = "C" if layout.COMPILED else "Python"
    print(
        f"compiled modules of the learner: {compiled}{' (table passes in Python)' if not tables.COMPILED else ''};"
        f" the trace's chunk streams: {stream}"
    )
    if args.parts:
        parts(args.protocol, list(args.overrides), args.seeds, args.max_steps)
        return
    if args.versus:
        versus(args.protocol, list(args.overrides), args.versus, args.seeds, args.repeat, args.max_steps)
        return
    if args.long:
        long_run(args.protocol, [f"subject={{kind: {args.subject}}}", *args.overrides], args.long)
        return
    overrides = list(args.overrides)
    if args.subject != "protocol":
        overrides.insert(0, f"subject={{kind: {args.subject}}}")
    loaded = load_protocol(args.protocol, overrides)
    fastest, ratios = seconds_per_step(loaded, args.seeds, args.repeat, args.max_steps)
    lines = []
    for trace in (False, True):
        step = statistics.median(fastest[trace])
        lines.append(
            f"{args.protocol} · {args.subject} · trace {'on ' if trace else 'off'}: "
            f"{1 / step:,.0f} steps/s ({step * 1e6:.1f} µs a step; median of {args.seeds} seeds, "
            f"fastest of {args.repeat} runs each)"
        )
    extra = statistics.median(ratios) - 1
    share = statistics.median(1 / ratio for ratio in ratios)
    lines.append(
        f"trace on costs +{extra:.1%} over trace off, trace on {share:.2f}x its steps/s (median of {len(ratios)}"
        " pairs of runs, one of each back to back)"
    )
    seconds, steps = whole_run(args.protocol, overrides, args.max_steps)
    lines.append(
        f"one whole run from the file (seed 0, loading included, trace off): {seconds:.2f} s for {steps:,} steps"
    )
    print("\n".join(lines))
    if args.write:
        command = " ".join(["python benchmarks/run_rate.py", *sys.argv[1:]])
        machine = f"{os.cpu_count()} CPUs, {platform.python_implementation()} {platform.python_version()}"
        report = "\n".join(f"    {line}" for line in lines)
        where = f"on the machine that last wrote this ({machine}; seconds on a shared machine vary)"
        text = f"`{command}`, {where}:\n\n{report}\n"
        write_or_check(Path(args.write), text, check=False)


if __name__ == "__main__":
    main()
