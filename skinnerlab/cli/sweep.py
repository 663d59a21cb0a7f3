"""``skinnerlab sweep PROTOCOL --grid KEY=VALUES --seeds 1..20``: a grid of settings over seeds, on local
processes or Dask; ``skinnerlab sweep summary DIR``: the medians per grid point.

``sweep PROTOCOL ...`` is short for ``sweep run PROTOCOL ...``: the group runs ``run`` when its first
word is not one of its commands, so both spellings work and ``--help`` lists both commands.
"""

from __future__ import annotations

import sys
from pathlib import Path
from typing import TYPE_CHECKING, Annotated, Any

import typer
from typer.core import TyperGroup

from skinnerlab.cli.app import OverridesOption, ProtocolArgument, SubjectOption, app, progress_bar, reports_errors

if TYPE_CHECKING:
    from rich.table import Table

    from skinnerlab.sweep import RunOutcome


class _RunByDefault(TyperGroup):
    """A group whose first word, when it is not one of its commands (a protocol file), means ``run``."""

    def parse_args(self, ctx: Any, args: list[str]) -> list[str]:  # typer vendors click: its Context
        if args and args[0] not in self.commands and args[0] not in ("--help", "-h"):
            args = ["run", *args]
        return super().parse_args(ctx, args)


sweep_app = typer.Typer(
    cls=_RunByDefault,
    help="Sweep a grid of settings over seeds (sweep PROTOCOL ... is sweep run PROTOCOL ...), on local processes "
    "or a Dask cluster; summarise a sweep's results.",
    no_args_is_help=True,
)
app.add_typer(sweep_app, name="sweep")


@sweep_app.command("run")
@reports_errors
def run_command(
    protocol: ProtocolArgument,
    grid: Annotated[
        list[str] | None,
        typer.Option(
            "--grid",
            "-g",
            metavar="KEY=VALUES",
            help="A swept key and its values: subject.exploration=0.05,0.1,0.2 or a range "
            "subject.persistence.PRESS=4..12:2 (both ends included). Repeat for more keys.",
        ),
    ] = None,
    seeds: Annotated[
        str | None, typer.Option(help="The seeds of each grid point: 1..20, 3, 1,4,7 (default: the sweep file's).")
    ] = None,
    sample: Annotated[
        int | None,
        typer.Option("--random", min=1, metavar="N", help="Run N grid points drawn at random (reproducibly)."),
    ] = None,
    sweep_file: Annotated[
        Path | None,
        typer.Option("--file", "-f", metavar="SWEEP.yaml", help="A sweep file: grid, seeds, random, set, subject."),
    ] = None,
    subject: SubjectOption = None,
    overrides: OverridesOption = None,
    out: Annotated[
        Path | None,
        typer.Option("--out", "-o", help="The sweep's directory (default: runs/<protocol>-sweep/)."),
    ] = None,
    jobs: Annotated[
        int | None, typer.Option("--jobs", "-j", min=1, help="Local worker processes (default: every core).")
    ] = None,
    cluster: Annotated[
        str | None, typer.Option(metavar="local:N", help="Run on a new Dask LocalCluster of N worker processes.")
    ] = None,
    scheduler: Annotated[
        str | None, typer.Option(metavar="tcp://HOST:PORT", help="Run on the Dask cluster of this scheduler.")
    ] = None,
    ship_traces: Annotated[
        bool,
        typer.Option(
            "--ship-traces", help="Workers send the traces back to be written here (when DIR is not shared storage)."
        ),
    ] = False,
) -> None:
    """Run PROTOCOL at every grid point with every seed; one trace per run and DIR/results.parquet (and .csv)."""
    from skinnerlab.batch import parse_seeds
    from skinnerlab.errors import SweepError
    from skinnerlab.sweep import run_sweep
    from skinnerlab.sweep_grid import Dimension, SweepSpec, load_sweep_file, parse_grid

    located: dict[str, Any] = {}
    spec = SweepSpec((), ())
    if sweep_file is not None:
        spec, located = load_sweep_file(sweep_file)
    dimensions: tuple[Dimension, ...] = (*spec.grid, *(parse_grid(text) for text in grid or ()))
    if not dimensions:
        raise SweepError("nothing to sweep: give --grid KEY=VALUES (or a sweep file with --file)")
    chosen = tuple(parse_seeds(seeds)) if seeds is not None else spec.seeds
    if not chosen:
        raise SweepError("no seeds: give --seeds, e.g. --seeds 1..10")
    spec = SweepSpec(
        dimensions,
        chosen,
        sample if sample is not None else spec.random,
        (*spec.overrides, *(overrides or ())),
        subject if subject is not None else spec.subject,
    )
    directory = out if out is not None else _default_directory(protocol)
    with progress_bar() as bar:
        task = bar.add_task("runs", total=None)
        counts = {"done": 0, "skipped": 0, "failed": 0}

        def planned(runs: int) -> None:
            bar.update(task, total=runs)

        def advance(outcome: RunOutcome) -> None:
            counts[outcome.status] += 1
            if outcome.status == "failed" and bar.console.is_terminal:  # at once on a terminal; all again at the end
                bar.console.print(f"run {outcome.run_id} failed: {outcome.error}", highlight=False, markup=False)
            shown = ", ".join(f"{count} {name}" for name, count in counts.items() if count)
            bar.update(task, advance=1, description=f"runs ({shown})")

        result = run_sweep(
            protocol,
            spec,
            directory,
            jobs=jobs,
            cluster=cluster,
            scheduler=scheduler,
            ship_traces=ship_traces,
            located=located,
            progress=advance,
            planned=planned,
        )
    for rid in result.failed:
        print(f"run {rid} failed: {result.outcomes[rid].error}", file=sys.stderr)
    _print_summary(directory)
    print(
        f"results: {directory / 'results.parquet'}   ({len(result.done)} run, {len(result.skipped)} skipped,"
        f" {len(result.failed)} failed of {len(result.runs)} runs)"
    )
    if result.failed:
        raise typer.Exit(1)


def _default_directory(protocol: Path) -> Path:
    """``runs/<protocol>-sweep/``, by the protocol's name (its file's stem until it is loaded)."""
    from skinnerlab.protocol import load_protocol
    from skinnerlab.run import DEFAULT_RUNS

    return DEFAULT_RUNS / f"{load_protocol(protocol).protocol.name}-sweep"


def summary_table(directory: Path, stage: str | None = None) -> Table:
    """The medians per grid point of a sweep's runs, as a table."""
    from rich.table import Table

    from skinnerlab.sweep_results import METRICS, read_results, sweep_summary

    rows, keys, protocol = read_results(directory)
    points = sweep_summary(rows, keys, stage)
    where = f" · stage {stage}" if stage is not None else ""
    table = Table(title=f"{protocol} · {directory}{where} · medians over seeds", title_justify="left")
    for column in (*keys, "runs", "completed", *METRICS):
        table.add_column(column, justify="right")
    for point in points:
        table.add_row(
            *(str(point[key]) for key in keys),
            str(point["runs"]),
            str(point["completed"]),
            *(_shown(point[metric], 2 if metric == "accuracy" else 1) for metric in METRICS),
        )
    return table


def _shown(value: float | None, digits: int) -> str:
    return "—" if value is None else f"{value:.{digits}f}"


def _print_summary(directory: Path, stage: str | None = None) -> None:
    from rich.console import Console

    Console(width=max(140, Console().width)).print(summary_table(directory, stage))


@sweep_app.command("summary")
@reports_errors
def summary_command(
    directory: Annotated[Path, typer.Argument(metavar="DIR", help="A sweep's --out directory.", show_default=False)],
    stage: Annotated[
        str | None, typer.Option(help="The figures of this stage (default: the whole run; accuracy of its last).")
    ] = None,
) -> None:
    """Print the medians per grid point of a sweep in DIR: runs, completed, accuracy, trials, steps, ..."""
    _print_summary(directory, stage)
