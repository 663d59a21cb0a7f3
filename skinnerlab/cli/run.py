"""``skinnerlab run PROTOCOL``: run a protocol, show progress and each stage's figures, keep the trace."""

from __future__ import annotations

import sys
from pathlib import Path
from typing import TYPE_CHECKING, Annotated

import typer

from skinnerlab.cli.app import OverridesOption, ProtocolArgument, SubjectOption, app, progress_bar, reports_errors

if TYPE_CHECKING:  # the library is imported inside the command: `skinnerlab --help` needs none of it
    from rich.table import Table

    from skinnerlab.records import Record
    from skinnerlab.run import RunResult


def _fraction(value: float | None) -> str:
    return "—" if value is None else f"{value:.2f}"


def stage_table(result: RunResult) -> Table:
    """The per-stage table printed at the end of a run; correct and incorrect count the scored trials, and
    a ``corrections`` column counts the correction trials (§4.1, not scored) when a stage had any."""
    from rich.table import Table

    table = Table(title=f"{result.protocol} · seed {result.seed} · {result.subject}", title_justify="left")
    corrections = any(s.record.corrections for s in result.stages)  # a column only where there are some
    columns = ["stage", "trials", "steps", "reinforcers", "correct", "incorrect"]
    columns += ["corrections"] if corrections else []
    for column in (*columns, "accuracy", "ended by"):
        table.add_column(column, justify="left" if column in ("stage", "ended by") else "right")
    learning = any(s.predictors_created or s.predictors_deleted for s in result.stages)
    if learning:
        table.add_column("predictors +/−", justify="right")
    for stage in result.stages:
        record = stage.record
        row = [
            record.stage,
            str(record.trials),
            str(record.steps),
            str(record.reinforcers),
            str(record.correct),
            str(record.incorrect),
            *([str(record.corrections)] if corrections else []),
            _fraction(stage.accuracy),
            record.reason,
        ]
        if learning:
            row.append(f"+{stage.predictors_created} −{stage.predictors_deleted}")
        table.add_row(*row)
    return table


@app.command()
@reports_errors
def run(
    protocol: ProtocolArgument,
    seed: Annotated[
        int | None, typer.Option(min=0, help="The seed of every random choice (default: the protocol's).")
    ] = None,
    subject: SubjectOption = None,
    out: Annotated[
        Path | None, typer.Option("--out", "-o", help="The trace file (default: runs/<protocol>-seed<seed>.mcap).")
    ] = None,
    overrides: OverridesOption = None,
    max_steps: Annotated[
        int | None,
        typer.Option(min=1, help="End the run after this many steps (replaces the protocol's max_steps)."),
    ] = None,
    force: Annotated[
        bool, typer.Option("--force", help="Replace an existing trace file (only a skinnerlab trace is ever replaced).")
    ] = False,
    trainer_script: Annotated[
        Path | None,
        typer.Option(
            "--trainer-script",
            metavar="FILE",
            help="Replay a person's actions (skinnerlab train): 'STEP: ACTION' lines (reinforce, set DEVICE STATE, "
            "next-stage, quit; each after its step), or a trace, replayed with its seed unless --seed is given.",
        ),
    ] = None,
) -> None:
    """Run PROTOCOL with its subject, write an MCAP trace, and print each stage's figures."""
    from rich.console import Console

    from skinnerlab.protocol import load_protocol
    from skinnerlab.records import StageRecord, TrialRecord
    from skinnerlab.run import run_protocol

    loaded = load_protocol(protocol)
    planned = sum(stage.trials or 0 for stage in loaded.protocol.stages)
    with progress_bar() as bar:
        task = bar.add_task(f"{loaded.protocol.stages[0].name}", total=planned or None)

        def advance(record: Record) -> None:
            if isinstance(record, TrialRecord):
                bar.update(task, advance=1, description=record.stage)
            elif isinstance(record, StageRecord):
                bar.update(task, description=f"{record.stage} done")

        result = run_protocol(
            loaded,
            seed=seed,
            subject=subject,
            overrides=overrides or (),
            out=out,
            force=force,
            max_steps=max_steps,
            progress=advance,
            trainer_script=trainer_script,
        )
    Console(width=max(140, Console().width)).print(stage_table(result))
    if result.reason == "max_steps":
        limit = "--max-steps" if max_steps is not None else "the protocol's max_steps"
        print(f"stopped after {result.steps} steps ({limit}) before the last stage ended", file=sys.stderr)
    elif result.quit:
        print(f"the trainer quit after {result.steps} steps", file=sys.stderr)
    elif result.reason == "interrupted":
        print(f"interrupted after {result.steps} steps; the trace holds every step so far", file=sys.stderr)
    elif result.reason == "script":
        print(f"the script ran out after {result.steps} steps", file=sys.stderr)
    if result.trainer_left:
        print(f"warning: {result.trainer_left} of the trainer's actions came after the run ended", file=sys.stderr)
    if result.trace is not None:
        print(f"trace: {result.trace}   (view it: skinnerlab trace view {result.trace})")
    if result.reason == "interrupted" and not result.quit:
        raise typer.Exit(130)
