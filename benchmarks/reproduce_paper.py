"""Experiment: the paper's DMTS figures (§4.1) beside the measured ones over 20 seeds, as
``docs/reproduction.md`` with its plots in ``docs/img/``.

    python benchmarks/reproduce_paper.py                 # seeds 1..20, all cores; resumes
    python benchmarks/reproduce_paper.py --seeds 1..5 --jobs 2 --out runs/reproduction

It runs ``skinnerlab batch protocols/dmts.yaml`` (finished traces are reused), summarises them, checks
each seed's final predictors against Figure 4's ten (exactly, or with extra terms, GOTO(x) standing
for AT(x):fut), draws the learning curve, a cumulative record, the live predictors and Figure 2.
"""

from __future__ import annotations

import argparse
import statistics
from collections import Counter
from pathlib import Path

from skinnerlab.batch import parse_seeds, run_batch
from skinnerlab.language import parse_predictor
from skinnerlab.language.predictor import Predictor
from skinnerlab.language.term import TemporalTag, Term
from skinnerlab.paper import FIGURE_4
from skinnerlab.plots import cumulative_record, learning_curve, live_predictors, merit_demerit
from skinnerlab.trace import predictors_alive, read_trace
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


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("--seeds", default="1..20")
    parser.add_argument("--jobs", type=int, default=None)
    parser.add_argument("--out", default="runs/reproduction")
    parser.add_argument("--doc", default="docs/reproduction.md")
    args = parser.parse_args()
    doc = Path(args.doc)
    images = doc.parent / "img"
    images.mkdir(parents=True, exist_ok=True)

    batch = run_batch("protocols/dmts.yaml", parse_seeds(args.seeds), jobs=args.jobs, out=args.out)
    paths = list(batch.traces.values())
    data = summarize_traces(paths)
    traces = {seed: read_trace(path) for seed, path in batch.traces.items()}

    figure4 = {text: Counter() for text in FIGURE_4}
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

    first = min(traces)
    learning_curve(list(traces.values()), images / "learning-curve.png", force=True)  # replaces only its own plots
    cumulative_record(traces[first], images / "cumulative-record.png", response="PRESS(switch1)", force=True)
    live_predictors(traces[first], images / "live-predictors.png", force=True)
    merit_demerit(images / "merit-demerit.png", force=True)

    stages = {stage["name"]: stage for stage in data["stages"]}
    created = data["predictors_created"]["total"]
    accuracies = [a for a in stages["delayed-match"]["accuracy_last_20"]["values"] if a is not None]
    lines = [
        "# Reproducing Touretzky & Saksida (1997), §4.1: the DMTS task in four stages",
        "",
        f"Made by `python benchmarks/reproduce_paper.py --seeds {args.seeds}` (traces in `{args.out}/`).",
        f"{data['traces']} seeds; {data['completed_every_stage']} completed every stage.",
        "",
        "| | paper (a typical run) | measured: median (range) over the seeds |",
        "|---|---|---|",
    ]
    for name, trials in PAPER_STAGES.items():
        stage = stages.get(name, {})
        t = stage.get("trials", {})
        lines.append(f"| trials in stage '{name}' | {trials} | {t.get('median')} ({t.get('min')}–{t.get('max')}) |")
    lines += [
        f"| predictors created | about 300 | {created['median']} ({created['min']}–{created['max']}) |",
        f"| share for SEE(switch1), SEE(switch2) | nearly 200 of 300 (≈ 2/3) | {statistics.median(shares):.0%} |",
        f"| last-20 accuracy of the final stage | trial 170 correct | median {statistics.median(accuracies):.2f}, "
        f"{sum(a >= 0.8 for a in accuracies)} of {len(accuracies)} seeds ≥ 0.8 |",
        "",
        "## Figure 4's ten predictors in the final predictor sets",
        "",
        'Counted over the seeds: learnt exactly, learnt with extra terms (the paper: "a set of predictors',
        'equivalent to this optimal set, but with some extraneous terms and redundant predictors"), or missing.',
        "",
        "| Figure 4 | exact | with extra terms | missing |",
        "|---|---|---|---|",
    ]
    for text, counts in figure4.items():
        lines.append(f"| `{text}` | {counts['exact']} | {counts['with extra terms']} | {counts['missing']} |")
    lines += [
        "",
        "## Plots",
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
    doc.write_text("\n".join(lines), encoding="utf-8")
    print(f"wrote {doc} and {images}/")


if __name__ == "__main__":
    main()
