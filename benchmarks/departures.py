"""Experiment: each departure from the paper, measured against the paper's reading (issue 13 §1; docs/model.md,
"Departures from the paper").

    python benchmarks/departures.py --write docs/model.md             # DMTS seeds 100..139, others 100..109, 2 jobs
    python benchmarks/departures.py --check docs/model.md             # exit 1 when the doc's table is stale
    python benchmarks/departures.py --seeds 100..102 --other-seeds 100..102     # a reduced setting
    python benchmarks/departures.py --variants default preset=paper picks_on_tie

The variants: ``default`` (today's readings); for each entry of ``PAPER_PRESET`` (``skinnerlab/parameters.py``)
the default with that one reading set to the paper's (``--set subject.KEY=VALUE``); ``preset=paper``, every
literal reading at once; then the readings that make or break learning and the numbers the paper does not give,
each moved from its default (``sensitivity_variants``; DMTS's inter-trial interval shortened to 3-6 steps on DMTS
only). Each variant runs ``protocols/dmts.yaml`` on ``--seeds`` and ``barpress.yaml`` and
``toysort.yaml`` on ``--other-seeds``; a run's accuracy is the last-20 accuracy of its final stage (correct /
(correct + incorrect) over its last 20 scored trials, correction trials left out; 0 when none was judged, as
``benchmarks/dmts_learning.py``). The
table gives, per variant, the DMTS seeds reaching last-20 accuracy >= 0.8, the median DMTS accuracy, the mean
accuracy over the whole final stage, the median scored trials until the last-20 accuracy first reached 0.8 (how
fast it learnt), the median predictors created and conjunctions kept in a DMTS run (the economy, and the cost
of a step), and the median final accuracy of each other protocol: paste it into docs/model.md. Runs are
independent and deterministic per seed, so ``--jobs`` only changes the time taken.
"""

from __future__ import annotations

import argparse
import json
import statistics
import sys
import time
from collections.abc import Iterable, Sequence
from concurrent.futures import ProcessPoolExecutor
from dataclasses import dataclass
from pathlib import Path
from typing import Any

from measured_block import is_stale, with_measured

from skinnerlab.batch import parse_seeds
from skinnerlab.engine import Engine, ListSink
from skinnerlab.parameters import PAPER_PRESET, SkinnerbotParameters, dotted, value_at
from skinnerlab.protocol import load_protocol
from skinnerlab.records import PredictorRecord, TrialRecord
from skinnerlab.trace.tables import LAST_TRIALS

ROOT = Path(__file__).resolve().parents[1]
DMTS = "dmts"
OTHERS = ("barpress", "toysort")
PASS = 0.8
"""A DMTS run passes at this last-20 accuracy of its final stage (§4.1; as docs/model.md)."""


@dataclass(frozen=True)
class Variant:
    """A named set of ``--set`` overrides (of the subject, or of DMTS's stages with ``dmts_only``)."""

    name: str
    overrides: tuple[str, ...]
    dmts_only: bool = False


@dataclass(frozen=True)
class Figures:
    """One run's result: its last-20 accuracy of the final stage, the predictors it created, its accuracy over
    the whole final stage, and the scored trials of the final stage until its last-20 accuracy first reached
    ``PASS`` (None if it never did)."""

    variant: str
    protocol: str
    seed: int
    accuracy: float
    created: int
    stage_accuracy: float = 0.0
    to_pass: int | None = None
    conjunctions: int = 0  # the conjunctions the learner keeps at the end (its tables' size: the cost of a step)


def scored_figures(outcomes: Sequence[str | None]) -> tuple[float, float, int | None]:
    """Of a final stage's scored trials' outcomes: the last-20 accuracy, the whole stage's, and the trials until
    the last-20 accuracy first reached ``PASS`` (judged from the 20th trial on; None if never)."""

    def ratio(window: Sequence[str | None]) -> float:
        judged = window.count("correct") + window.count("incorrect")
        return window.count("correct") / judged if judged else 0.0

    to_pass = next(
        (end for end in range(LAST_TRIALS, len(outcomes) + 1) if ratio(outcomes[end - LAST_TRIALS : end]) >= PASS),
        None,
    )
    return ratio(outcomes[-LAST_TRIALS:]), ratio(outcomes), to_pass


def yaml_value(value: object) -> str:
    """A value as ``--set`` parses it (a YAML value): strings bare, the rest as JSON (null, false, 2)."""
    return value if isinstance(value, str) else json.dumps(value)


#: The stages of dmts.yaml with an inter-trial interval (R18).
DMTS_TRIAL_STAGES = ("switch-press", "light-poke", "delayed-match")


#: For each reading of ``PAPER_PRESET``, skinnerlab's alternative (docs/model.md R7, R11, R20-R22): the value
#: the default had before issue 13 measured them. The variants flip each one away from today's default.
ALTERNATIVES: dict[str, Any] = {
    "picks_on_tie": 1,
    "best_pools": "predicates",
    "grow_on": "trigger",
    "deletion.cooldown": 300,
    "deletion.subset_keeps_instrumental": True,
    "nonstationarity.max_resets": 1,
}


def paper_variants() -> list[Variant]:
    """``default``; for each reading of ``PAPER_PRESET``, the default with that one reading flipped (to the
    paper's if the default departs from it, else to skinnerlab's alternative); and ``preset=paper``."""
    flipped = []
    default = SkinnerbotParameters()
    for key, value in dotted(PAPER_PRESET).items():
        other = ALTERNATIVES[key] if value_at(default, key) == value else value
        flipped.append(Variant(f"{key}={yaml_value(other)}", (f"subject.{key}={yaml_value(other)}",)))
    return [Variant("default", ()), *flipped, Variant("preset=paper", ("subject.preset=paper",))]


def sensitivity_variants() -> list[Variant]:
    """The readings that make or break learning, and the numbers the paper does not give (docs/model.md R3, R5,
    R11, R13, R18, R23), each moved from the default: PRESS persistence halved, stimuli counted while present,
    conjunctions of at most two terms, a reset of the predictors' counts only, no reset, exploration halved
    and doubled, and DMTS's inter-trial interval shortened."""
    shorter = "uniform(3, 6)"
    return [
        Variant("persistence.PRESS=4", ("subject.persistence.PRESS=4",)),
        Variant("stimulus_counting=presence", ("subject.stimulus_counting=presence",)),
        Variant("max_terms=2", ("subject.max_terms=2",)),
        Variant("nonstationarity.clears=predictors", ("subject.nonstationarity.clears=predictors",)),
        Variant("nonstationarity.enabled=false", ("subject.nonstationarity.enabled=false",)),
        Variant("exploration=0.05", ("subject.exploration=0.05",)),
        Variant("exploration=0.2", ("subject.exploration=0.2",)),
        Variant(
            f"inter_trial={shorter}",
            tuple(f"stages.{stage}.trial.inter_trial={shorter}" for stage in DMTS_TRIAL_STAGES),
            dmts_only=True,
        ),
    ]


def variants() -> list[Variant]:
    """Every variant, in table order: the paper's readings, then the sensitivity to the unstated numbers."""
    return [*paper_variants(), *sensitivity_variants()]


def chosen_variants(names: Sequence[str] | None) -> list[Variant]:
    """The variants named (a variant's full name, or its parameter alone: ``picks_on_tie``), in table order."""
    every = variants()
    if not names:
        return every
    wanted = set(names)
    picked = [v for v in every if v.name in wanted or v.name.partition("=")[0] in wanted]
    known = {v.name for v in every} | {v.name.partition("=")[0] for v in every}
    unknown = sorted(wanted - known)
    if unknown:
        raise SystemExit(f"unknown variants {unknown}; known: {[v.name for v in every]}")
    return picked


def run_one(job: tuple[str, tuple[str, ...], str, int]) -> Figures:
    """Run ``protocols/PROTOCOL.yaml`` with the variant's overrides on one seed."""
    variant, overrides, protocol_name, seed = job
    protocol = load_protocol(ROOT / "protocols" / f"{protocol_name}.yaml", overrides).protocol
    sink = ListSink()
    engine = Engine(protocol, sink, seed=seed)
    engine.reset()
    engine.run()
    registry = getattr(engine.subject, "registry", None)
    final = protocol.stages[-1].name
    outcomes = [t.outcome for t in sink.of(TrialRecord) if t.stage == final and not t.correction]
    last, whole, to_pass = scored_figures(outcomes)
    created = sum(1 for p in sink.of(PredictorRecord) if p.event == "created")
    return Figures(variant, protocol_name, seed, last, created, whole, to_pass, len(registry) if registry else 0)


def jobs_for(
    chosen: Iterable[Variant], seeds: Sequence[int], other_seeds: Sequence[int]
) -> list[tuple[str, tuple[str, ...], str, int]]:
    """Every run: each variant on DMTS over ``seeds`` and on the other protocols over ``other_seeds``."""
    out = []
    for variant in chosen:
        out += [(variant.name, variant.overrides, DMTS, seed) for seed in seeds]
        if not variant.dmts_only:
            out += [(variant.name, variant.overrides, other, seed) for other in OTHERS for seed in other_seeds]
    return out


def _median(values: Sequence[float], digits: int) -> str:
    return f"{statistics.median(values):.{digits}f}" if values else "—"


def _trials_to_pass(runs: Sequence[Figures]) -> str:
    """The median scored trials to ``PASS``, a seed that never passed counting as more than any that did
    (so the median is '>N' when half or more never passed)."""
    if not runs:
        return "—"
    reached = sorted(f.to_pass for f in runs if f.to_pass is not None)
    never = len(runs) - len(reached)
    ordered: list[int | None] = [*reached, *([None] * never)]
    middle = ordered[(len(ordered) - 1) // 2 : len(ordered) // 2 + 1]
    if any(value is None for value in middle):
        return f">{max(reached)}" if reached else "never"
    return f"{statistics.median(v for v in middle if v is not None):.0f}"


def table(chosen: Sequence[Variant], figures: Iterable[Figures]) -> str:
    """The markdown table: a row per variant, in ``chosen``'s order; a cell with no runs is '—'."""
    by: dict[tuple[str, str], list[Figures]] = {}
    for figure in figures:
        by.setdefault((figure.variant, figure.protocol), []).append(figure)
    header = [
        "Variant",
        f"DMTS seeds ≥ {PASS}",
        "DMTS median last-20",
        "DMTS mean final-stage accuracy",
        f"DMTS median trials to {PASS}",
        "DMTS median created",
        "DMTS median conjunctions",
        *(f"{other} median last-20" for other in OTHERS),
    ]
    rows = []
    for variant in chosen:
        dmts = sorted(by.get((variant.name, DMTS), []), key=lambda f: f.seed)
        passed = sum(1 for f in dmts if f.accuracy >= PASS)
        row = [
            f"`{variant.name}`",
            f"{passed}/{len(dmts)}" if dmts else "—",
            _median([f.accuracy for f in dmts], 3),
            f"{statistics.fmean(f.stage_accuracy for f in dmts):.3f}" if dmts else "—",
            _trials_to_pass(dmts),
            _median([f.created for f in dmts], 0),
            _median([f.conjunctions for f in dmts], 0),
        ]
        row += [_median([f.accuracy for f in by.get((variant.name, other), [])], 3) for other in OTHERS]
        rows.append(row)
    lines = ["| " + " | ".join(header) + " |", "|" + "|".join([":---", *["---:"] * (len(header) - 1)]) + "|"]
    lines += ["| " + " | ".join(row) + " |" for row in rows]
    return "\n".join(lines)


def seeds_text(seeds: Sequence[int]) -> str:
    """``100..119`` for a run of consecutive seeds, else the list."""
    if seeds and list(seeds) == list(range(seeds[0], seeds[0] + len(seeds))):
        return f"{seeds[0]}..{seeds[-1]}"
    return ",".join(map(str, seeds))


BEGIN, END = "<!-- departures:begin -->", "<!-- departures:end -->"
"""The markers of docs/model.md's measured block, which ``--write`` replaces and ``--check`` compares."""


def measured_text(command: str, chosen: Sequence[Variant], figures: Iterable[Figures]) -> str:
    """The measured block's text: the command that made it, then the table (no timings: it must be
    reproducible)."""
    return f"`{command}`:\n\n{table(chosen, figures)}\n"


def main(argv: Sequence[str] | None = None) -> None:
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("--seeds", default="100..139", help="DMTS seeds (e.g. 100..139 or 1,5,9)")
    parser.add_argument("--other-seeds", default="100..109", help="barpress and toysort seeds")
    parser.add_argument("--jobs", type=int, default=2)
    parser.add_argument("--variants", nargs="*", help="a subset of the variants, by name or parameter")
    parser.add_argument("--write", type=Path, help="replace the measured block of this document (docs/model.md)")
    parser.add_argument("--check", type=Path, help="exit 1 when this document's measured block is not today's")
    args = parser.parse_args(argv)
    seeds, other_seeds = parse_seeds(args.seeds), parse_seeds(args.other_seeds)
    chosen = chosen_variants(args.variants)
    work = jobs_for(chosen, seeds, other_seeds)
    start = time.perf_counter()
    with ProcessPoolExecutor(max_workers=args.jobs) as pool:
        figures = list(pool.map(run_one, work, chunksize=1))
    seconds = time.perf_counter() - start
    command = f"python benchmarks/departures.py --seeds {seeds_text(seeds)} --other-seeds {seeds_text(other_seeds)}"
    print(f"`{command}` ({len(work)} runs, {seconds:.0f} s on {args.jobs} processes):\n")
    print(table(chosen, figures))
    sys.stdout.flush()
    measured = measured_text(command, chosen, figures)
    if args.write is not None:
        doc = args.write.read_text(encoding="utf-8")
        args.write.write_text(with_measured(doc, measured, BEGIN, END), encoding="utf-8")
        print(f"wrote the measured block of {args.write}")
    if args.check is not None:
        if is_stale(args.check.read_text(encoding="utf-8"), measured, BEGIN, END):
            raise SystemExit(f"{args.check}: the measured block is stale; rerun with --write {args.check}")
        print(f"{args.check}: the measured block is up to date")


if __name__ == "__main__":
    main()
