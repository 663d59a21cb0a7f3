"""``skinnerlab predictor ...``: work with predictors written in the paper's notation."""

from __future__ import annotations

from typing import Annotated

import typer

from skinnerlab.cli.app import app

predictor_app = typer.Typer(
    help="Format and check predictors such as 'RECEIVE(water) ← HEAR(pump) & GOTO(dispenser)'.",
    no_args_is_help=True,
)
app.add_typer(predictor_app, name="predictor")


@predictor_app.command("fmt")
def fmt(
    texts: Annotated[
        list[str] | None,
        typer.Argument(
            help="Predictors to format. With none, read one per line from stdin "
            "(blank lines and '#' comment lines are skipped).",
            show_default=False,
        ),
    ] = None,
    ascii: Annotated[bool, typer.Option("--ascii", help="Print the arrow as '<-' instead of '←'.")] = False,
) -> None:
    """Print each predictor in canonical form; exit 1 if any does not parse."""
    from skinnerlab.cli.notation import format_texts
    from skinnerlab.language import parse_predictor  # lark loads only when a predictor is parsed
    from skinnerlab.language.limits import MAX_TEXT_LENGTH

    def shown(text: str) -> str:
        return parse_predictor(text).text(ascii=ascii)

    if format_texts(texts, shown, limit=MAX_TEXT_LENGTH, numbered=True):
        raise typer.Exit(1)
