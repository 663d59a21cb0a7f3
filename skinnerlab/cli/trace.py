"""``skinnerlab trace ...``: look into a run's MCAP trace as the paper's tables and a summary.

The trace modules (mcap, pydantic) are imported inside the commands, so that ``skinnerlab --help``
and the other commands do not pay for them. Each command opens the trace through its index and
reads only what it prints, so it takes about as long on a run of a million steps as on a short one.
"""

from __future__ import annotations

import json
import sys
from collections.abc import Callable
from pathlib import Path
from typing import TYPE_CHECKING, Annotated, TypeVar

import typer

from skinnerlab.cli.app import app, reports_errors
from skinnerlab.errors import TraceError

if TYPE_CHECKING:
    from skinnerlab.trace import TraceLike

T = TypeVar("T")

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


def _compute(path: Path, compute: Callable[[TraceLike], T]) -> T:
    """``compute`` on the trace opened through its index (or read whole if damaged); its warnings
    (a truncated file, say) go to stderr."""
    from skinnerlab.trace import with_trace

    def report(warnings: list[str]) -> None:
        for warning in warnings:
            print(f"warning: {path}: {warning}", file=sys.stderr)

    return with_trace(path, compute, report=report)[0]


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
    from skinnerlab.trace import figure5, figure6

    bounds = _parse_steps(steps) if steps is not None else None

    def tables(trace: TraceLike) -> str:
        return figure5(trace, trial=trial, steps=bounds) + "\n\n" + figure6(trace, trial=trial, steps=bounds)

    print(_compute(path if path is not None else _newest_run(), tables))


@trace_app.command("predictors")
@reports_errors
def predictors(
    path: Annotated[Path, typer.Argument(metavar="RUN.mcap", help="The trace.", show_default=False)],
    at: Annotated[
        int | None, typer.Option("--at", metavar="STEP", help="As they were at this step (default: the end).")
    ] = None,
) -> None:
    """Print the predictors alive at the end (or at --at STEP), grouped by consequent (Figure 4)."""
    from skinnerlab.trace import predictors_table

    print(_compute(path, lambda trace: predictors_table(trace, at=at)))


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
    protocol: Annotated[
        str | None,
        typer.Option(
            "--protocol",
            metavar="NAME",
            help="Summarize only the traces of this protocol (needed when DIR holds several).",
            show_default=False,
        ),
    ] = None,
) -> None:
    """Print a run's figures per stage (trials, steps, reinforcers, outcomes, accuracy), or a DIR's across seeds.

    The first line names the protocol; a DIR holding traces of several protocols is refused unless
    --protocol picks one.
    """
    from skinnerlab.trace import summary, summary_table
    from skinnerlab.trace.across import expand_runs, summarize_traces, summary_table_across

    if path.is_dir():
        skipped: list[dict[str, str]] = []
        paths = expand_runs([path], skipped=skipped)
        for item in skipped:
            print(f"warning: skipped {item['path']}: {item['reason']}", file=sys.stderr)
        data = summarize_traces(paths, protocol=protocol, skipped=skipped)
        for item in data["warnings"]:
            print(f"warning: {item['path']}: {item['warning']}", file=sys.stderr)
        if data["excluded"]:
            left = ", ".join(f"{Path(item['path']).name} ({item['protocol']})" for item in data["excluded"])
            print(f"note: left out the traces of other protocols: {left}", file=sys.stderr)
        if not data["traces"]:
            raise TraceError(f"no trace in {path} could be read: {data['unreadable'][0]['error']}")
        print(json.dumps(data, indent=2) if as_json else summary_table_across(data))
        return
    figures = _compute(path, summary)
    if protocol is not None and figures["protocol"] != protocol:
        raise TraceError(f"{path} is a trace of protocol '{figures['protocol'] or '?'}', not '{protocol}'")
    print(json.dumps(figures, indent=2) if as_json else summary_table(figures))


@trace_app.command("export")
@reports_errors
def export_command(
    path: Annotated[Path, typer.Argument(metavar="RUN.mcap", help="The trace.", show_default=False)],
    kind: Annotated[
        str, typer.Option("--format", metavar="csv|parquet", help="CSV, or Parquet (needs pyarrow).")
    ] = "csv",
    out: Annotated[
        Path | None,
        typer.Option("--out", "-o", metavar="DIR", help="The directory of the tables (default: RUN.tables/)."),
    ] = None,
    force: Annotated[bool, typer.Option("--force", help="Replace an earlier export in DIR.")] = False,
) -> None:
    """Write the trace as tidy tables (steps, trials, stages, responses) for pandas and R."""
    from skinnerlab.errors import SkinnerlabError, did_you_mean
    from skinnerlab.trace.export import FORMATS, export_trace

    if kind not in FORMATS:
        raise SkinnerlabError(f"unknown format '{kind}'; expected csv or parquet" + did_you_mean(kind, FORMATS))
    directory = out if out is not None else path.with_name(path.stem + ".tables")
    written = _compute(path, lambda trace: export_trace(trace, directory, format=kind, force=force))
    print(f"tables: {directory}   ({', '.join(item.name for item in written[:-1])})")
