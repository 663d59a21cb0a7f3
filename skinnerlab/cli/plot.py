"""``skinnerlab plot ...``: draw runs as PNG or SVG (learning curve, cumulative record, live predictors, Figure 2)."""

from __future__ import annotations

import sys
from pathlib import Path
from typing import TYPE_CHECKING, Annotated

import typer

from skinnerlab.cli.app import app, reports_errors

if TYPE_CHECKING:
    from skinnerlab.trace import Trace

# The trace layer and matplotlib are imported inside the commands: `skinnerlab --help` needs neither.

plot_app = typer.Typer(
    help="Plot runs as PNG or SVG (from the --out suffix): learning curves, cumulative records, IRTs, predictors, "
    "Figure 2.",
    no_args_is_help=True,
)
app.add_typer(plot_app, name="plot")

Out = Annotated[
    Path,
    typer.Option("--out", "-o", metavar="FILE", help="The plot to write: a .png or .svg file.", show_default=False),
]
Run = Annotated[Path, typer.Argument(metavar="RUN.mcap", help="The trace.", show_default=False)]
Force = Annotated[
    bool,
    typer.Option(
        "--force",
        help="Replace an existing file that is not a plot skinnerlab drew.",
    ),
]


def _load(path: Path) -> Trace:
    """Read a trace, its warnings (a truncated file, say) on stderr."""
    from skinnerlab.trace import read_trace

    trace = read_trace(path)
    for warning in trace.warnings:
        print(f"warning: {path}: {warning}", file=sys.stderr)
    return trace


def _load_runs(runs: list[Path]) -> list[Trace]:
    """The traces named and in the directories named; in a directory an unreadable one is skipped, with a warning."""
    from skinnerlab.errors import TraceError
    from skinnerlab.trace.across import expand_runs

    traces = []
    for run in runs:
        if not run.is_dir():
            traces.append(_load(run))
            continue
        skipped: list[dict[str, str]] = []
        for path in expand_runs([run], skipped=skipped):
            try:
                traces.append(_load(path))
            except TraceError as error:
                print(f"warning: skipped {error}", file=sys.stderr)
        for item in skipped:  # a directory named like a trace, say
            print(f"warning: skipped {item['path']}: {item['reason']}", file=sys.stderr)
    if not traces:
        raise TraceError(f"no trace in {', '.join(map(str, runs))} could be read")
    return traces


def _wrote(out: Path) -> None:
    """Say where the plot went."""
    print(f"plot: {out}")


@plot_app.command("learning-curve")
@reports_errors
def learning_curve_command(
    runs: Annotated[
        list[Path],
        typer.Argument(metavar="RUNS...", help="Traces, or directories of *.mcap traces.", show_default=False),
    ],
    out: Out,
    block: Annotated[int, typer.Option("--block", metavar="N", min=1, help="Trials per block.")] = 10,
    protocol: Annotated[
        str | None,
        typer.Option(
            "--protocol",
            metavar="NAME",
            help="Plot only the traces of this protocol (needed when RUNS hold several).",
            show_default=False,
        ),
    ] = None,
    force: Force = False,
) -> None:
    """Accuracy per block of trials: one line per seed, the median bold, stage boundaries marked.

    Traces of several protocols are not drawn on one set of axes unless --protocol picks one.
    """
    from skinnerlab.plots import check_plot_target, learning_curve  # matplotlib loads only when plotting
    from skinnerlab.trace.across import choose_protocol, protocol_name

    check_plot_target(out, force=force, inputs=runs)  # a wrong or taken --out fails before any trace is read
    traces, others = choose_protocol(_load_runs(runs), protocol, protocol_name, doing="plot")
    if others:
        print(f"note: left out {len(others)} trace(s) of other protocols", file=sys.stderr)
    learning_curve(traces, out, block=block, force=force)
    _wrote(out)


@plot_app.command("cumulative")
@reports_errors
def cumulative_command(
    run: Run,
    out: Out,
    response: Annotated[
        str | None,
        typer.Option(
            "--response", metavar="ACTION", help="The action to count (default: the most frequent one not a GOTO)."
        ),
    ] = None,
    force: Force = False,
) -> None:
    """A cumulative record: responses over time, a mark at each primary reinforcer, as operant labs draw it;
    schedule components shaded."""
    from skinnerlab.plots import check_plot_target, cumulative_record

    check_plot_target(out, force=force, inputs=[run])
    cumulative_record(_load(run), out, response=response, force=force)
    _wrote(out)


@plot_app.command("irt")
@reports_errors
def irt_command(
    run: Run,
    out: Out,
    stage: Annotated[
        str | None,
        typer.Option("--stage", metavar="NAME", help="Only this stage's responses (default: every stage's)."),
    ] = None,
    bins: Annotated[
        int | None,
        typer.Option("--bins", metavar="N", min=1, help="Bars in the histogram (default: one per step, at most 60)."),
    ] = None,
    force: Force = False,
) -> None:
    """The distribution of inter-response times (responses: actions other than GOTO), the median marked."""
    from skinnerlab.plots import check_plot_target, irt_histogram

    check_plot_target(out, force=force, inputs=[run])
    irt_histogram(_load(run), out, stage=stage, bins=bins, force=force)
    _wrote(out)


@plot_app.command("predictors")
@reports_errors
def predictors_command(run: Run, out: Out, force: Force = False) -> None:
    """The number of live predictors per consequent over the run."""
    from skinnerlab.plots import check_plot_target, live_predictors

    check_plot_target(out, force=force, inputs=[run])
    live_predictors(_load(run), out, force=force)
    _wrote(out)


@plot_app.command("merit")
@reports_errors
def merit_command(
    out: Out,
    rate: Annotated[
        float, typer.Option("--rate", metavar="R", min=0.0, max=1.0, help="The true reward rate r/n.")
    ] = 0.5,
    samples: Annotated[int, typer.Option("--samples", metavar="N", min=1, help="Samples n up to N.")] = 100,
    force: Force = False,
) -> None:
    """The paper's Figure 2: merit and demerit converge on the true reward rate as samples grow."""
    from skinnerlab.plots import merit_demerit

    merit_demerit(out, rate=rate, max_samples=samples, force=force)
    _wrote(out)


@plot_app.command("sweep")
@reports_errors
def sweep_command(
    directory: Annotated[Path, typer.Argument(metavar="DIR", help="A sweep's --out directory.", show_default=False)],
    out: Out,
    x: Annotated[
        list[str],
        typer.Option("--x", metavar="KEY", help="A swept key for the x axis; give two for a heatmap."),
    ],
    y: Annotated[
        str,
        typer.Option(
            "--y", metavar="FIGURE", help="accuracy, trials, steps, reinforcers, predictors, or a stage figure."
        ),
    ] = "accuracy",
    stage: Annotated[
        str | None, typer.Option("--stage", metavar="NAME", help="That stage's figures (default: the whole run).")
    ] = None,
    force: Force = False,
) -> None:
    """A sweep's figure: median per grid point over seeds with quartile bands, or a heatmap for two keys."""
    from skinnerlab.plots import check_plot_target, sweep_plot
    from skinnerlab.sweep_results import read_results

    check_plot_target(out, force=force)
    rows, keys, protocol = read_results(directory)
    sweep_plot(rows, keys, out, x=x, y=y, stage=stage, protocol=protocol, force=force)
    _wrote(out)
