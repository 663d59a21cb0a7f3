"""``skinnerlab trace ...``: look into a run's MCAP trace as the paper's tables and a summary."""

from __future__ import annotations

import json
import sys
from pathlib import Path
from typing import Annotated

import typer

from skinnerlab.cli.app import app, reports_errors
from skinnerlab.errors import TraceError
from skinnerlab.trace import Trace, figure5, figure6, predictors_table, read_trace, summary, summary_table
from skinnerlab.trace.across import expand_runs, summarize_traces, summary_table_across

trace_app = typer.Typer(
    help="Inspect the MCAP trace of a run: steps and predictors as in the paper's Figures 4-6, and a summary.",
    no_args_is_help=True,
)
app.add_typer(trace_app, name="trace")

RUNS = Path("runs")
"""Where ``trace view`` looks for the newest trace when given none."""


def _newest_run() -> Path:
    """The most recently modified ``runs/*.mcap`` under the current directory."""
    candidates = [path for path in RUNS.glob("*.mcap") if path.is_file()] if RUNS.is_dir() else []
    if not candidates:
        raise TraceError(f"no trace given and no {RUNS}/*.mcap here; name a trace file")
    return max(candidates, key=lambda path: (path.stat().st_mtime_ns, path.name))


def _parse_steps(text: str) -> tuple[int, int]:
    """``A:B`` as an inclusive pair of steps, or a BadParameter (exit 2) saying what is expected."""
    first, colon, last = text.partition(":")
    try:
        if not colon:
            raise ValueError
        bounds = int(first), int(last)
    except ValueError:
        raise typer.BadParameter(
            f"expected FIRST:LAST, two step numbers such as 2981:2990, not {text!r}", param_hint="'--steps'"
        ) from None
    if bounds[0] < 0 or bounds[0] > bounds[1]:
        raise typer.BadParameter(f"expected 0 <= FIRST <= LAST, not {text!r}", param_hint="'--steps'")
    return bounds


def _load(path: Path) -> Trace:
    """Read the trace and print its warnings (a truncated file, say) on stderr."""
    trace = read_trace(path)
    for warning in trace.warnings:
        print(f"warning: {path}: {warning}", file=sys.stderr)
    return trace


@trace_app.command("view")
@reports_errors
def view(
    path: Annotated[
        Path | None,
        typer.Argument(metavar="RUN.mcap", help="The trace; by default the newest runs/*.mcap.", show_default=False),
    ] = None,
    trial: Annotated[
        int | None, typer.Option("--trial", metavar="N", help="Show trial N (default: the last trial).")
    ] = None,
    steps: Annotated[
        str | None, typer.Option("--steps", metavar="A:B", help="Show steps A to B inclusive instead of a trial.")
    ] = None,
) -> None:
    """Print a trial step by step (Figure 5), then the predictors it applied (Figure 6)."""
    if trial is not None and steps is not None:
        raise typer.BadParameter("give --trial or --steps, not both", param_hint="'--trial' / '--steps'")
    bounds = _parse_steps(steps) if steps is not None else None
    trace = _load(path if path is not None else _newest_run())
    print(figure5(trace, trial=trial, steps=bounds))
    print()
    print(figure6(trace, trial=trial, steps=bounds))


@trace_app.command("predictors")
@reports_errors
def predictors(
    path: Annotated[Path, typer.Argument(metavar="RUN.mcap", help="The trace.", show_default=False)],
    at: Annotated[
        int | None, typer.Option("--at", metavar="STEP", help="As they were at this step (default: the end).")
    ] = None,
) -> None:
    """Print the predictors alive at the end (or at --at STEP), grouped by consequent (Figure 4)."""
    print(predictors_table(_load(path), at=at))


@trace_app.command("summary")
@reports_errors
def summary_command(
    path: Annotated[
        Path,
        typer.Argument(
            metavar="RUN.mcap|DIR", help="The trace, or a directory: all its *.mcap, across seeds.", show_default=False
        ),
    ],
    as_json: Annotated[bool, typer.Option("--json", help="Print the summary as JSON.")] = False,
) -> None:
    """Print a run's figures per stage (trials, steps, reinforcers, outcomes, accuracy), or a DIR's across seeds."""
    if path.is_dir():
        data = summarize_traces(expand_runs([path]))
        for item in data["warnings"]:
            print(f"warning: {item['path']}: {item['warning']}", file=sys.stderr)
        if not data["traces"]:
            raise TraceError(f"no trace in {path} could be read: {data['unreadable'][0]['error']}")
        print(json.dumps(data, indent=2) if as_json else summary_table_across(data))
        return
    figures = summary(_load(path))
    print(json.dumps(figures, indent=2) if as_json else summary_table(figures))
