"""``skinnerlab schedule ...``: work with schedules of reinforcement in Ferster and Skinner's notation."""

from __future__ import annotations

from typing import Annotated

import typer

from skinnerlab.cli.app import app

schedule_app = typer.Typer(
    help="Format and check schedules of reinforcement such as 'FR5', 'FI 30-s LH10' or 'Conc(VI30s, VI60s, COD=2s)'.",
    no_args_is_help=True,
)
app.add_typer(schedule_app, name="schedule")


@schedule_app.command("fmt")
def fmt(
    texts: Annotated[
        list[str] | None,
        typer.Argument(
            help="Schedules to format. With none, read one per line from stdin "
            "(blank lines and '#' comment lines are skipped).",
            show_default=False,
        ),
    ] = None,
) -> None:
    """Print each schedule in canonical form, one a line; exit 1 if any does not parse."""
    from skinnerlab.cli.notation import format_texts
    from skinnerlab.language.limits import MAX_TEXT_LENGTH
    from skinnerlab.language.schedule_grammar import parse_schedule  # lark loads only when a schedule is parsed

    if format_texts(texts, lambda text: str(parse_schedule(text)), limit=MAX_TEXT_LENGTH):
        raise typer.Exit(1)
