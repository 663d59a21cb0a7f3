"""``skinnerlab schedule ...``: work with schedules of reinforcement in Ferster and Skinner's notation."""

from __future__ import annotations

import sys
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
    from skinnerlab.cli.stdin_lines import MAX_STDIN_CHARACTERS, TOO_LONG, TOO_MUCH, notation_lines
    from skinnerlab.errors import ScheduleSyntaxError
    from skinnerlab.language.limits import MAX_TEXT_LENGTH
    from skinnerlab.language.schedule_grammar import parse_schedule  # lark loads only when a schedule is parsed

    sources = (
        ((f"argument {index}", 0, text) for index, text in enumerate(texts, start=1))
        if texts
        else (("<stdin>", number - 1, text) for number, text in notation_lines(sys.stdin, MAX_TEXT_LENGTH))
    )
    failures = 0
    for where, lines_before, text in sources:
        if text is TOO_LONG:
            failures += 1
            print(
                f"{where}:{lines_before + 1}: the line is longer than {MAX_TEXT_LENGTH:,} characters; skipped",
                file=sys.stderr,
            )
            continue
        if text is TOO_MUCH:
            failures += 1
            print(f"{where}: more than {MAX_STDIN_CHARACTERS:,} characters; the rest is not read", file=sys.stderr)
            break
        assert isinstance(text, str)
        try:
            schedule = parse_schedule(text)
        except ScheduleSyntaxError as error:
            failures += 1
            line = error.line + lines_before
            print(f"{where}:{line}:{error.column}: {error.message}\n{error.context()}", file=sys.stderr)
            continue
        print(schedule)
    if failures:
        raise typer.Exit(1)
