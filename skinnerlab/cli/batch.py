"""``skinnerlab batch PROTOCOL --seeds 1..20``: run many seeds in parallel, resumably, then summarize them."""

from __future__ import annotations

import importlib
import sys
from collections.abc import Callable
from pathlib import Path
from typing import TYPE_CHECKING, Annotated, Any

import typer

from skinnerlab.cli.app import OverridesOption, ProtocolArgument, SubjectOption, app, progress_bar, reports_errors

if TYPE_CHECKING:  # the library is imported inside the command: `skinnerlab --help` needs none of it
    from rich.table import Table

    from skinnerlab.batch import BatchResult, Status


def _across() -> tuple[Callable[[list[Path]], Any], Callable[[Any], str]] | None:
    """``summarize_traces`` and ``summary_table_across`` from skinnerlab.trace, when this version has them."""
    try:
        module = importlib.import_module("skinnerlab.trace.across")
    except ImportError:
        return None
    summarize = getattr(module, "summarize_traces", None)
    table = getattr(module, "summary_table_across", None)
    return (summarize, table) if callable(summarize) and callable(table) else None


def _last_accuracy(path: Path) -> str:
    """Accuracy over the last scored trials of the stage the run ended in, from the trace's TrialRecords."""
    from skinnerlab.trace import read_trace
    from skinnerlab.trace.tables import LAST_TRIALS, accuracy

    trials = read_trace(path).trials
    if not trials:
        return "—"
    final = trials[-1].stage
    value = accuracy([trial for trial in trials if trial.stage == final and not trial.correction][-LAST_TRIALS:])
    return "—" if value is None else f"{value:.2f} {final}"


def seed_table(result: BatchResult) -> Table:
    """A row per seed: status, why it ended, steps, trials per stage, and the last stage's last-20 accuracy."""
    from rich.table import Table

    from skinnerlab.trace.tables import LAST_TRIALS

    stages: list[str] = []
    for settled in result.outcomes.values():
        for stage in settled.figures.stages if settled.figures is not None else ():
            if stage.record.stage not in stages:
                stages.append(stage.record.stage)
    table = Table(title=f"{result.protocol} · {result.subject} · {result.directory}", title_justify="left")
    for column in ("seed", "status", "ended", "steps", *stages, f"last {LAST_TRIALS}"):
        table.add_column(column, justify="left" if column in ("status", "ended", f"last {LAST_TRIALS}") else "right")
    for seed in result.seeds:
        outcome = result.outcomes.get(seed)
        if outcome is None or outcome.figures is None:
            status = outcome.status if outcome is not None else "not run"
            table.add_row(str(seed), status, *[""] * (len(stages) + 3))
            continue
        trials = {name: 0 for name in stages}
        for stage in outcome.figures.stages:
            trials[stage.record.stage] += stage.record.trials
        table.add_row(
            str(seed),
            outcome.status,
            outcome.figures.reason,
            str(outcome.figures.steps),
            *(str(trials[name]) for name in stages),
            _last_accuracy(outcome.trace),
        )
    return table


@app.command()
@reports_errors
def batch(
    protocol: ProtocolArgument,
    seeds: Annotated[
        str, typer.Option(help="The seeds: 1..20, 3, 1,4,7 or 1..5,9 (ranges include both ends).", show_default=False)
    ],
    jobs: Annotated[
        int | None, typer.Option("--jobs", "-j", min=1, help="Seeds run at once (default: every core).")
    ] = None,
    subject: SubjectOption = None,
    overrides: OverridesOption = None,
    out: Annotated[
        Path | None,
        typer.Option("--out", "-o", help="The directory of the traces (default: runs/<protocol>[-<subject>]/)."),
    ] = None,
    max_steps: Annotated[
        int | None,
        typer.Option(min=1, help="End each run after this many steps (replaces the protocol's max_steps)."),
    ] = None,
    force: Annotated[
        bool,
        typer.Option("--force", help="Re-run seeds whose trace is already complete (only traces are ever replaced)."),
    ] = False,
) -> None:
    """Run PROTOCOL once per seed in parallel, one trace per seed; run it again to resume an interrupted batch."""
    from rich.console import Console

    from skinnerlab.batch import parse_seeds, run_batch

    chosen = parse_seeds(seeds)
    with progress_bar() as bar:
        task = bar.add_task("seeds", total=len(chosen))
        counts: dict[Status, int] = {"done": 0, "skipped": 0, "failed": 0}

        def advance(seed: int, status: Status) -> None:
            counts[status] += 1
            shown = ", ".join(f"{count} {name}" for name, count in counts.items() if count)
            bar.update(task, advance=1, description=f"seeds ({shown})")

        result = run_batch(
            protocol,
            chosen,
            jobs=jobs,
            subject=subject,
            overrides=overrides or (),
            out=out,
            force=force,
            max_steps=max_steps,
            progress=advance,
        )
    for seed in result.failed:
        print(f"seed {seed} failed: {result.outcomes[seed].error}", file=sys.stderr)
    if result.skipped:
        listed = ", ".join(map(str, result.skipped))
        print(f"skipped {len(result.skipped)} seeds with a complete trace already ({listed})", file=sys.stderr)
    across = _across()
    traces = list(result.traces.values())
    if across is not None and traces:
        summarize, table = across
        print(table(summarize(traces)))
    else:
        Console(width=max(140, Console().width)).print(seed_table(result))
    print(
        f"traces: {result.directory}   ({len(result.done)} run, {len(result.skipped)} skipped,"
        f" {len(result.failed)} failed of {len(result.seeds)} seeds)"
    )
    if result.failed:
        raise typer.Exit(1)
