"""Experiment: the skinnerbot beside the baseline learners (``skinnerlab compare``) on five protocols, as the
measured tables of ``docs/baselines.md`` (between its ``<!-- measured:begin -->`` and ``<!-- measured:end -->``
markers), and how many steps the history-window Q-learner needs to reach the skinnerbot's DMTS accuracy.

    python benchmarks/baselines.py                  # seeds 1..20, 2 jobs; rewrites the doc's measured part
    python benchmarks/baselines.py --check          # exit 1 when the doc's measured part is stale
    python benchmarks/baselines.py --seeds 1..3 --protocols dmts toysort --doc /tmp/b.md   # a quick look

Each protocol is ``run_compare(protocols/NAME.yaml, SUBJECTS, seeds, jobs=...)`` (the same runs as ``skinnerlab
compare protocols/NAME.yaml --subjects ... --seeds ...``); its traces stay in ``--out`` (default
``runs/baselines/``), so a second run, and ``--check`` after a run, only reads them. The budget figure: the
skinnerbot's median steps on dmts.yaml times ``--budget`` (10) is the step limit of a run of the history-window
Q-learner (``--learner``) on dmts.yaml with the final stage's trial count raised so that only the step limit ends
it; per seed, the first step at which its accuracy over its last 20 delayed-match trials reaches the skinnerbot's
median last-20 accuracy there, if it does.
"""

from __future__ import annotations

import argparse
import statistics
import sys
from collections.abc import Sequence
from pathlib import Path

from measured_block import write_or_check

from skinnerlab.batch import parse_seeds
from skinnerlab.compare import (
    CompareResult,
    SpecFigures,
    check_spec,
    compare_table,
    parse_spec,
    parse_specs,
    run_compare,
    stage_table,
)
from skinnerlab.errors import SkinnerlabError
from skinnerlab.protocol import load_protocol
from skinnerlab.trace import read_trace
from skinnerlab.trace.tables import LAST_TRIALS, accuracy

ROOT = Path(__file__).resolve().parents[1]
PROTOCOLS = ("dmts", "barpress", "toysort", "fr", "chained-schedule")
SUBJECTS = "skinnerbot,qlearning,qlearning:history=3,sarsa,actor-critic,random"
LEARNER = "qlearning:history=3"
FINAL_TRIALS = 100_000
"""The delayed-match stage's trial count in the budget run: more than any budget holds, so the step limit ends it."""


def markdown(header: Sequence[str], rows: Sequence[Sequence[str]]) -> str:
    """A GitHub table: the first column left-aligned, the others right."""
    lines = ["| " + " | ".join(header) + " |", "|" + "|".join([":---", *["---:"] * (len(header) - 1)]) + "|"]
    lines.extend("| " + " | ".join(cell.replace("|", "\\|") for cell in row) + " |" for row in rows)
    return "\n".join(lines)


def section(result: CompareResult, command: str) -> str:
    """One protocol's measured part: the command, the row per subject and the stage table."""
    return "\n\n".join(
        [
            f"### {result.protocol}",
            f"`{command}`",
            markdown(*compare_table(result)),
            "Trials / steps from the start of the run to each stage's end (median over the seeds that completed it):",
            markdown(*stage_table(result)),
        ]
    )


def reached_at(path: Path, stage: str, target: float) -> int | None:
    """The first step at which the accuracy over the last 20 scored trials of ``stage`` reaches ``target``, or None."""
    trials = [trial for trial in read_trace(path).trials if trial.stage == stage and not trial.correction]
    for end in range(LAST_TRIALS, len(trials) + 1):
        value = accuracy(trials[end - LAST_TRIALS : end])
        if value is not None and value >= target:
            return trials[end - 1].t
    return None


def budget_section(
    dmts: CompareResult, learner: str, budget: int, seeds: list[int], jobs: int, out: Path
) -> tuple[str, str]:
    """The history-window learner on dmts.yaml within ``budget`` times the skinnerbot's steps: the text, the command."""
    bot = next((subject for subject in dmts.subjects if subject.spec.kind == "skinnerbot"), None)
    if bot is None or bot.steps is None or bot.final_accuracy is None:
        return "The budget figure needs the skinnerbot among the subjects, with judged delayed-match trials.", ""
    final = dmts.stages[-1]
    limit = int(budget * bot.steps)
    target = bot.final_accuracy
    override = f"stages.{final}.trials={FINAL_TRIALS}"
    result = run_compare(
        ROOT / "protocols" / "dmts.yaml",
        [learner],
        seeds,
        jobs=jobs,
        overrides=[override],
        out=out / "dmts-budget",
        max_steps=limit,
    )
    subject = result.subjects[0]
    batch = result.batches[0]
    found = {seed: reached_at(path, final, target) for seed, path in batch.traces.items()}
    hits = sorted(step for step in found.values() if step is not None)
    command = (
        f"skinnerlab compare protocols/dmts.yaml --subjects {learner} --seeds {seeds_text(seeds)}"
        f" --set {override} --max-steps {limit}"
    )
    rows = [
        ["skinnerbot's median steps (whole run)", f"{bot.steps:g}"],
        [f"skinnerbot's median {final} accuracy, last {LAST_TRIALS}", f"{target:.2f}"],
        [f"budget ({budget}x its steps)", f"{limit}"],
        [f"seeds of {learner} that reach it within the budget", f"{len(hits)} of {len(subject.seeds)}"],
        ["steps to reach it (median of those that do)", f"{statistics.median(hits):g}" if hits else "never"],
        ["steps to reach it (fastest - slowest)", f"{hits[0]} - {hits[-1]}" if hits else "-"],
        [f"{learner}'s {final} accuracy over its last {LAST_TRIALS} at the budget (median)", _accuracy(subject)],
    ]
    text = "\n\n".join(["### The budget: " + learner + " on dmts", f"`{command}`", markdown(["", ""], rows)])
    return text, command


def _accuracy(subject: SpecFigures) -> str:
    value = subject.final_accuracy
    return "-" if value is None else f"{value:.2f}"


def seeds_text(seeds: list[int]) -> str:
    """Seeds as ``--seeds`` takes them: ``1..20`` for a run of consecutive seeds."""
    if len(seeds) > 2 and seeds == list(range(seeds[0], seeds[-1] + 1)):
        return f"{seeds[0]}..{seeds[-1]}"
    return ",".join(map(str, seeds))


def measured(args: argparse.Namespace) -> str:
    """Every measured section, in the order of ``--protocols``."""
    seeds = parse_seeds(args.seeds)
    specs = parse_specs(args.subjects)
    parts = [
        f"Seeds {seeds_text(seeds)}; every figure is the median over seeds (in brackets: how many seeds it is"
        " over, when not all). Made by `python benchmarks/baselines.py`."
    ]
    if "dmts" in args.protocols and args.budget:  # a misspelt learner fails now, not after hours of runs
        check_spec(load_protocol(ROOT / "protocols" / "dmts.yaml"), parse_spec(args.learner))
    results: dict[str, CompareResult] = {}
    for name in args.protocols:
        path = ROOT / "protocols" / f"{name}.yaml"
        limit = [] if args.max_steps is None else ["--max-steps", str(args.max_steps)]
        words = ["skinnerlab compare", f"protocols/{name}.yaml", "--subjects", args.subjects]
        command = " ".join([*words, "--seeds", seeds_text(seeds), *limit])
        result = run_compare(path, specs, seeds, jobs=args.jobs, out=args.out / name, max_steps=args.max_steps)
        for subject in result.subjects:
            for seed, error in subject.failed.items():
                print(f"{name}: {subject.spec} seed {seed} failed: {error}", file=sys.stderr)
        results[name] = result
        parts.append(section(result, command))
        print(f"{name}: done", file=sys.stderr)
    if "dmts" in results and args.budget:
        text, _ = budget_section(results["dmts"], args.learner, args.budget, seeds, args.jobs, args.out)
        parts.append(text)
    return "\n\n".join(parts) + "\n"


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("--protocols", nargs="+", default=list(PROTOCOLS), help="names in protocols/")
    parser.add_argument("--subjects", default=SUBJECTS, help="subject specs, as skinnerlab compare takes them")
    parser.add_argument("--seeds", default="1..20")
    parser.add_argument("--jobs", type=int, default=2)
    parser.add_argument("--max-steps", type=int, default=None, help="bound each run (a reduced setting)")
    parser.add_argument("--learner", default=LEARNER, help="the learner of the budget figure")
    parser.add_argument("--budget", type=int, default=10, help="its step limit in skinnerbot runs (0: skip it)")
    parser.add_argument("--out", type=Path, default=Path("runs") / "baselines", help="where the traces stay")
    parser.add_argument("--doc", type=Path, default=ROOT / "docs" / "baselines.md")
    parser.add_argument("--check", action="store_true", help="exit 1 when the doc's measured part is stale")
    args = parser.parse_args()
    missing = [name for name in args.protocols if not (ROOT / "protocols" / f"{name}.yaml").exists()]
    if missing:
        raise SystemExit("no such protocol: " + ", ".join(missing))
    try:
        text = measured(args)
    except SkinnerlabError as error:
        raise SystemExit(f"error: {error}") from None
    write_or_check(args.doc, text, check=args.check)


if __name__ == "__main__":
    main()
