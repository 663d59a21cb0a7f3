"""``skinnerlab validate`` and ``skinnerlab schema``: check protocol files, print their schema."""

from __future__ import annotations

import sys
from pathlib import Path
from typing import Annotated

import typer

from skinnerlab.cli.app import app, reports_errors
from skinnerlab.errors import ProtocolError, SkinnerlabError
from skinnerlab.protocol import load_protocol, protocol_schema_text


@app.command()
def validate(
    files: Annotated[list[Path], typer.Argument(help="Protocol files to check.", show_default=False)],
    overrides: Annotated[
        list[str] | None,
        typer.Option("--set", metavar="KEY=VALUE", help="Override a value first, e.g. subject.exploration=0.2."),
    ] = None,
) -> None:
    """Check protocol files: one line per valid file, FILE:LINE:COL: message per problem; exit 1 if any."""
    invalid = 0
    for path in files:
        try:
            loaded = load_protocol(path, overrides or ())
        except ProtocolError as error:
            invalid += 1
            for problem in error.problems:
                print(problem, file=sys.stderr)
            continue
        protocol = loaded.protocol
        stages = len(protocol.stages)
        extent = []
        trials = sum(stage.trials or 0 for stage in protocol.stages)
        if trials:
            extent.append(f"up to {trials} trials")
        steps = sum(stage.steps or 0 for stage in protocol.stages if stage.trials is None)
        if steps:
            extent.append(f"{steps} free-operant steps")
        print(
            f"{path}: ok — {protocol.title or protocol.name}: {stages} stage{'s' * (stages != 1)}, "
            f"{', '.join(extent)}, subject {protocol.subject.kind}"
        )
    if invalid:
        raise typer.Exit(1)


@app.command()
@reports_errors
def schema(
    out: Annotated[Path | None, typer.Option("--out", "-o", help="Write to this file instead of stdout.")] = None,
) -> None:
    """Print the JSON Schema of protocol files (for editors: yaml-language-server)."""
    text = protocol_schema_text()
    if out is None:
        sys.stdout.write(text)
    else:
        try:
            out.write_text(text, encoding="utf-8")
        except OSError as error:
            raise SkinnerlabError(f"cannot write {out}: {error.strerror}") from None
