"""``skinnerlab predictor ...``: work with predictors written in the paper's notation."""

from __future__ import annotations

import sys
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
    from skinnerlab.cli.stdin_lines import MAX_STDIN_CHARACTERS, TOO_LONG, TOO_MUCH, notation_lines
    from skinnerlab.errors import PredictorSyntaxError
    from skinnerlab.language import parse_predictor  # lark loads only when a predictor is parsed
    from skinnerlab.language.limits import MAX_TEXT_LENGTH

    sources = (
        ((f"argument {index}", text) for index, text in enumerate(texts, start=1))
        if texts
        else ((f"<stdin>:{number}", text) for number, text in notation_lines(sys.stdin, MAX_TEXT_LENGTH, numbered=True))
    )
    failures = 0
    for source, text in sources:
        if text is TOO_LONG:
            failures += 1
            print(f"{source}: the line is longer than {MAX_TEXT_LENGTH:,} characters; skipped", file=sys.stderr)
            continue
        if text is TOO_MUCH:
            failures += 1
            print(f"<stdin>: more than {MAX_STDIN_CHARACTERS:,} characters; the rest is not read", file=sys.stderr)
            break
        assert isinstance(text, str)
        try:
            predictor = parse_predictor(text)
        except PredictorSyntaxError as error:
            failures += 1
            line = error.line + (int(source.rsplit(":", 1)[1]) - 1 if source.startswith("<stdin>") else 0)
            where = "<stdin>" if source.startswith("<stdin>") else source
            print(f"{where}:{line}:{error.column}: {error.message}\n{error.context()}", file=sys.stderr)
            continue
        print(predictor.text(ascii=ascii))
    if failures:
        raise typer.Exit(1)
