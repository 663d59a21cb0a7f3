"""Experiment: the worked example of ``docs/sweeps.md``, how sensitive DMTS learning is to the skinnerbot's
PRESS persistence and its exploration rate (a question §2.2 and §3 leave open: the paper gives one setting).

    python benchmarks/sweep_example.py               # the sweep on --cluster local:2; rewrites the doc and plots
    python benchmarks/sweep_example.py --check       # exit 1 when the doc's measured part is stale
    python benchmarks/sweep_example.py --seeds 1..3 --doc /tmp/s.md --img /tmp   # a quick look

The sweep is ``skinnerlab sweep protocols/dmts.yaml --grid subject.persistence.PRESS=2..12:2 --grid
subject.exploration=0,0.1,0.2 --seeds 1..10 --cluster local:2 --out runs/sweep-example`` (``run_sweep``
with the same grid); its traces stay in ``--out``, so a second run, and ``--check`` after a run, only
reads them. The doc's part between ``<!-- measured:begin -->`` and ``<!-- measured:end -->`` is made here
from the results table: the medians per grid point for the delayed-match stage, and per parameter the
spread of its medians. The plots are ``docs/img/sweep-dmts.png`` (last-20 accuracy against PRESS
persistence, a line per exploration rate) and ``docs/img/sweep-dmts-steps.png`` (a heatmap of the
steps the whole training took).
"""

from __future__ import annotations

import argparse
import sys
from pathlib import Path

from measured_block import write_or_check

from skinnerlab.batch import parse_seeds
from skinnerlab.errors import SkinnerlabError
from skinnerlab.plots import sweep_plot
from skinnerlab.sweep import run_sweep
from skinnerlab.sweep_grid import SweepSpec, parse_grid
from skinnerlab.sweep_results import by_point, read_results, run_figures

ROOT = Path(__file__).resolve().parents[1]
DMTS = ROOT / "protocols" / "dmts.yaml"
GRID = ("subject.persistence.PRESS=2..12:2", "subject.exploration=0,0.1,0.2")
STAGE = "delayed-match"


def _number(value: float | None, digits: int) -> str:
    return "—" if value is None else f"{value:.{digits}f}"


def measured(seeds_text: str, directory: Path) -> str:
    """The doc's measured part, from the sweep's results table."""
    rows, keys, _ = read_results(directory)
    press, exploration = keys
    staged = run_figures(rows, keys, STAGE)
    whole = run_figures(rows, keys)
    accuracy = by_point(staged, keys, "accuracy")
    steps = {point: spread for point, _, spread in by_point(whole, keys, "steps")}
    completed = {point: 0 for point, _, _ in accuracy}
    for run in whole:
        completed[(run[press], run[exploration])] += int(run["completed"])
    runs = {point: count for point, count, _ in by_point(whole, keys, "steps")}
    lines = [
        f"Seeds {seeds_text} at each of the {len(accuracy)} grid points ({len(whole)} runs). Made by"
        " `python benchmarks/sweep_example.py`; medians over seeds, quartiles in brackets.",
        "",
        f"| PRESS persistence | exploration | runs completed | last-20 accuracy, {STAGE} | steps of the whole run |",
        "|---:|---:|---:|---|---|",
    ]
    for point, _, spread in accuracy:
        q = steps[point]
        shown_accuracy = "—" if spread is None else f"{spread[1]:.2f} [{spread[0]:.2f}–{spread[2]:.2f}]"
        shown_steps = "—" if q is None else f"{q[1]:.0f} [{q[0]:.0f}–{q[2]:.0f}]"
        lines.append(
            f"| {point[0]} | {point[1]} | {completed[point]} of {runs[point]} | {shown_accuracy} | {shown_steps} |"
        )
    lines += ["", "Each parameter alone (all runs at each of its values, the other parameter pooled):", ""]
    lines += ["| parameter | value | median last-20 accuracy | median steps |", "|---|---:|---:|---:|"]
    spans: dict[str, tuple[float, float, float, float]] = {}
    for key in keys:
        by_accuracy = by_point(staged, [key], "accuracy")
        by_steps = {point: spread for point, _, spread in by_point(whole, [key], "steps")}
        medians, step_medians = [], []
        for point, _, spread in sorted(by_accuracy, key=lambda item: item[0]):
            q = by_steps[point]
            medians += [] if spread is None else [spread[1]]
            step_medians += [] if q is None else [q[1]]
            lines.append(
                f"| {key} | {point[0]} | {_number(None if spread is None else spread[1], 2)} |"
                f" {_number(None if q is None else q[1], 0)} |"
            )
        spans[key] = (min(medians), max(medians), min(step_medians), max(step_medians))
    lines.append("")
    for key, (low, high, fewest, most) in spans.items():
        lines.append(
            f"- Over its values, {key} moves the median last-20 accuracy from {low:.2f} to {high:.2f}"
            f" and the median steps from {fewest:.0f} to {most:.0f}."
        )
    most_sensitive = max(spans, key=lambda key: spans[key][1] - spans[key][0])
    lines.append(f"- DMTS accuracy is the more sensitive to {most_sensitive}.")
    return "\n".join(lines) + "\n"


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("--seeds", default="1..10")
    parser.add_argument("--cluster", default="local:2", help="the Dask backend (local:N)")
    parser.add_argument("--out", type=Path, default=Path("runs") / "sweep-example", help="where the traces stay")
    parser.add_argument("--doc", type=Path, default=ROOT / "docs" / "sweeps.md")
    parser.add_argument("--img", type=Path, default=ROOT / "docs" / "img", help="the plots' directory")
    parser.add_argument("--check", action="store_true", help="exit 1 when the doc's measured part is stale")
    args = parser.parse_args()
    try:
        seeds = tuple(parse_seeds(args.seeds))
        spec = SweepSpec(tuple(parse_grid(text) for text in GRID), seeds)
        result = run_sweep(DMTS, spec, args.out, cluster=args.cluster)
        for rid in result.failed:
            print(f"run {rid} failed: {result.outcomes[rid].error}", file=sys.stderr)
        text = measured(args.seeds, args.out)
        rows, keys, protocol = read_results(args.out)
        if not args.check:
            sweep_plot(rows, keys, args.img / "sweep-dmts.png", x=[keys[0]], stage=STAGE, protocol=protocol)
            sweep_plot(rows, keys, args.img / "sweep-dmts-steps.png", x=list(keys), y="steps", protocol=protocol)
    except SkinnerlabError as error:
        raise SystemExit(f"error: {error}") from None
    write_or_check(args.doc, text, check=args.check, also=f" and the plots in {args.img}")


if __name__ == "__main__":
    main()
