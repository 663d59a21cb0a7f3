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


def _stdin_lines() -> list[tuple[str, str]]:
    """``(source, text)`` per predictor line on stdin, skipping blank and ``#`` comment lines.

    A line such as ``# 3: RECEIVE(water) ← HEAR(pump)`` is the paper's numbered listing (§2.3),
    not a comment: ``#`` followed by a number and ``:`` starts a predictor.
    """
    lines = []
    for number, line in enumerate(sys.stdin.read().splitlines(), start=1):
        stripped = line.strip()
        if not stripped:
            continue
        if stripped.startswith("#") and not stripped[1:].lstrip().partition(":")[0].strip().isdigit():
            continue
        lines.append((f"<stdin>:{number}", line))
    return lines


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
    from skinnerlab.errors import PredictorSyntaxError
    from skinnerlab.language import parse_predictor  # lark loads only when a predictor is parsed

    sources = [(f"argument {index}", text) for index, text in enumerate(texts, start=1)] if texts else _stdin_lines()
    failures = 0
    for source, text in sources:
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
