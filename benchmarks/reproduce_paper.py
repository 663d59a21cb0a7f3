"""Experiment: the paper's DMTS figures (§4.1) beside the measured ones over 20 seeds, with the default
preset and with ``preset: paper`` (every literal reading, docs/model.md), as ``docs/reproduction.md``
with its plots in ``docs/img/``.

    python benchmarks/reproduce_paper.py --force         # seeds 1..20, all cores, traces written afresh
    python benchmarks/reproduce_paper.py --seeds 1..5 --jobs 2 --out runs/reproduction

It runs ``skinnerlab batch protocols/dmts.yaml`` once per preset (into ``OUT/default`` and ``OUT/paper``;
without ``--force`` finished traces are reused, so rerun with it after the learner changes), summarises
them, checks each seed's final predictors against Figure 4's ten (exactly, or with extra terms, GOTO(x)
standing for AT(x):fut), and draws, from the default preset's traces, the learning curve, a cumulative
record, the live predictors and Figure 2. Accuracy is judged on scored trials (correction trials, which
offer only the correct switch, left out).
"""

from __future__ import annotations

import argparse
import statistics
from collections import Counter
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

from skinnerlab.batch import parse_seeds, run_batch
from skinnerlab.language import parse_predictor
from skinnerlab.language.predictor import Predictor
from skinnerlab.language.term import TemporalTag, Term
from skinnerlab.paper import FIGURE_4
from skinnerlab.plots import cumulative_record, learning_curve, live_predictors, merit_demerit
from skinnerlab.trace import Trace, predictors_alive, read_trace
from skinnerlab.trace.across import summarize_traces

PAPER_STAGES = {"magazine": 10, "switch-press": 20, "light-poke": 20, "delayed-match": 120}


def _forms(term: Term) -> set[Term]:
    """A term and its equivalents: GOTO(x) at t and AT(x):fut both say the subject is at x next."""
    predicate = term.predicate
    if predicate.name == "GOTO" and term.tag is TemporalTag.NOW:
        return {term, Term(type(predicate)("AT", predicate.argument), TemporalTag.FUT)}
    if predicate.name == "AT" and term.tag is TemporalTag.FUT:
        return {term, Term(type(predicate)("GOTO", predicate.argument), TemporalTag.NOW)}
    return {term}


def matches(rule: Predictor, learnt: Predictor) -> str | None:
    """'exact', 'with extra terms', or None: how a learnt predictor stands for a Figure 4 rule."""
    if learnt.consequent != rule.consequent:
        return None
    terms = learnt.antecedent.term_set
    if not all(_forms(term) & terms for term in rule.antecedent):
        return None
    return "exact" if len(terms) == len(rule.antecedent) else "with extra terms"


PRESETS = {"default": (), "paper": ("subject.preset=paper",)}
"""The presets compared, and the ``--set`` overrides that select each."""


@dataclass
class Measured:
    """One preset's figures over the seeds: the across-seeds summary, the SEE(switch) shares and Figure 4."""

    seeds: int
    completed: int
    stages: dict[str, dict[str, Any]]
    created: dict[str, Any]
    shares: list[float]
    accuracies: list[float]
    figure4: dict[str, Counter[str]] = field(default_factory=dict)


def measure(traces: dict[int, Trace], paths: list[Path]) -> Measured:
    """The figures of one preset's traces."""
    data = summarize_traces(paths)
    figure4: dict[str, Counter[str]] = {text: Counter() for text in FIGURE_4}
    shares = []
    for trace in traces.values():
        alive = [parse_predictor(p.text) for p in predictors_alive(trace)]
        for text in FIGURE_4:
            rule = parse_predictor(text)
            found = {matches(rule, learnt) for learnt in alive} - {None}
            figure4[text]["exact" if "exact" in found else found.pop() if found else "missing"] += 1
        created = Counter(p.consequent for p in trace.predictors if p.event == "created")
        total = sum(created.values())
        shares.append((created["SEE(switch1)"] + created["SEE(switch2)"]) / total if total else 0.0)
    stages = {stage["name"]: stage for stage in data["stages"]}
    final = stages.get("delayed-match", {}).get("accuracy_last_20", {}).get("values", [])
    return Measured(
        data["traces"],
        data["completed_every_stage"],
        stages,
        data["predictors_created"]["total"],
        shares,
        [a for a in final if a is not None],
        figure4,
    )


def _spread(figures: dict[str, Any]) -> str:
    return f"{figures.get('median')} ({figures.get('min')}–{figures.get('max')})"


def _accuracy(measured: Measured) -> str:
    values = measured.accuracies
    if not values:
        return "—"
    passed = sum(a >= 0.8 for a in values)
    return f"median {statistics.median(values):.2f}, {passed} of {len(values)} seeds ≥ 0.8"


def document(measured: dict[str, Measured], command: str, out: str, first: int) -> str:
    """docs/reproduction.md's text."""
    default, paper = measured["default"], measured["paper"]
    lines = [
        "# Reproducing Touretzky & Saksida (1997), §4.1: the DMTS task in four stages",
        "",
        f"Made by `{command}` (traces in `{out}/default/` and `{out}/paper/`).",
        f"{default.seeds} seeds per preset; every stage completed by {default.completed} with the default preset "
        f"and {paper.completed} with `preset: paper` (every literal reading of the paper; see "
        "[the departures](model.md#departures)).",
        "Accuracy is judged on scored trials: a correction trial offers only the correct switch, so it is left out.",
        "",
        "| | paper (a typical run) | default preset: median (range) | `preset: paper`: median (range) |",
        "|---|---|---|---|",
    ]
    for name, trials in PAPER_STAGES.items():
        cells = [_spread(m.stages.get(name, {}).get("trials", {})) for m in (default, paper)]
        lines.append(f"| trials in stage '{name}' | {trials} | {cells[0]} | {cells[1]} |")
    lines += [
        f"| predictors created | about 300 | {_spread(default.created)} | {_spread(paper.created)} |",
        "| share for SEE(switch1), SEE(switch2) | nearly 200 of 300 (≈ 2/3) | "
        f"{statistics.median(default.shares):.0%} | {statistics.median(paper.shares):.0%} |",
        f"| last-20 accuracy of the final stage | trial 170 correct | {_accuracy(default)} | {_accuracy(paper)} |",
        "",
        "## Figure 4's ten predictors in the final predictor sets",
        "",
        'Counted over the seeds: learnt exactly, learnt with extra terms (the paper: "a set of predictors',
        'equivalent to this optimal set, but with some extraneous terms and redundant predictors"), or missing;',
        "default preset / `preset: paper`.",
        "",
        "| Figure 4 | exact | with extra terms | missing |",
        "|---|---|---|---|",
    ]
    for text in FIGURE_4:
        cells = [
            f"{default.figure4[text][kind]} / {paper.figure4[text][kind]}"
            for kind in ("exact", "with extra terms", "missing")
        ]
        lines.append(f"| `{text}` | {' | '.join(cells)} |")
    lines += [
        "",
        "## Plots (default preset)",
        "",
        "![learning curve](img/learning-curve.png)",
        "",
        f"![cumulative record of seed {first}](img/cumulative-record.png)",
        "",
        f"![live predictors of seed {first}](img/live-predictors.png)",
        "",
        "![Figure 2: merit and demerit](img/merit-demerit.png)",
        "",
    ]
    return "\n".join(lines)


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("--seeds", default="1..20")
    parser.add_argument("--jobs", type=int, default=None)
    parser.add_argument("--out", default="runs/reproduction")
    parser.add_argument("--doc", default="docs/reproduction.md")
    parser.add_argument("--force", action="store_true", help="write every trace afresh (after the learner changed)")
    args = parser.parse_args()
    doc = Path(args.doc)
    images = doc.parent / "img"
    images.mkdir(parents=True, exist_ok=True)

    measured: dict[str, Measured] = {}
    plotted: dict[int, Trace] = {}
    for preset, overrides in PRESETS.items():
        batch = run_batch(
            "protocols/dmts.yaml",
            parse_seeds(args.seeds),
            jobs=args.jobs,
            overrides=overrides,
            out=Path(args.out) / preset,
            force=args.force,
        )
        traces = {seed: read_trace(path) for seed, path in batch.traces.items()}
        measured[preset] = measure(traces, list(batch.traces.values()))
        if preset == "default":
            plotted = traces

    first = min(plotted)
    learning_curve(list(plotted.values()), images / "learning-curve.png", force=True)  # replaces only its own plots
    cumulative_record(plotted[first], images / "cumulative-record.png", response="PRESS(switch1)", force=True)
    live_predictors(plotted[first], images / "live-predictors.png", force=True)
    merit_demerit(images / "merit-demerit.png", force=True)
    command = f"python benchmarks/reproduce_paper.py --seeds {args.seeds} --force"
    doc.write_text(document(measured, command, args.out, first), encoding="utf-8")
    print(f"wrote {doc} and {images}/")


if __name__ == "__main__":
    main()
