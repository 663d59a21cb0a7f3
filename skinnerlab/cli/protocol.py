"""``skinnerlab validate`` and ``skinnerlab schema``: check protocol files, print their schema."""

from __future__ import annotations

import json
import stat
import sys
from pathlib import Path
from typing import Annotated

import typer

from skinnerlab.cli.app import app, reports_errors
from skinnerlab.errors import SkinnerlabError

# The protocol layer (pydantic, lark, PyYAML) is imported inside the commands: `skinnerlab --help` needs none.

SCHEMA_SIZE_LIMIT = 4 * 1024 * 1024
"""A file larger than this (bytes) is never taken for a schema skinnerlab wrote (the schema is ~40 kB)."""


def is_protocol_schema(path: Path) -> bool:
    """Whether ``path`` is a protocol JSON Schema as ``skinnerlab schema`` writes it (read only if small)."""
    try:
        found = path.stat()
        if not stat.S_ISREG(found.st_mode) or found.st_size > SCHEMA_SIZE_LIMIT:
            return False
        data = json.loads(path.read_bytes())
    except (OSError, ValueError, RecursionError):  # RecursionError: JSON nested too deep to be a schema
        return False
    return (
        isinstance(data, dict)
        and str(data.get("$schema", "")).startswith("https://json-schema.org/")
        and data.get("title") == "Protocol"
        and isinstance(data.get("$defs"), dict)
        and {"Box", "Stage"} <= data["$defs"].keys()
    )


@app.command()
def validate(
    files: Annotated[list[Path], typer.Argument(help="Protocol files to check.", show_default=False)],
    overrides: Annotated[
        list[str] | None,
        typer.Option("--set", metavar="KEY=VALUE", help="Override a value first, e.g. subject.exploration=0.2."),
    ] = None,
) -> None:
    """Check protocol files: one line per valid file, FILE:LINE:COL: message per problem; exit 1 if any."""
    from skinnerlab.errors import ProtocolError
    from skinnerlab.protocol import load_protocol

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
    force: Annotated[
        bool, typer.Option("--force", help="Replace an existing schema file that skinnerlab wrote.")
    ] = False,
) -> None:
    """Print the JSON Schema of protocol files (for editors: yaml-language-server)."""
    from skinnerlab.outputs import check_output, write_replacing
    from skinnerlab.protocol import protocol_schema_text

    if out is not None:  # before the schema is built: a refused --out costs nothing
        check_output(out, force=force, what="a protocol schema", ours=is_protocol_schema)
    text = protocol_schema_text()
    if out is None:
        sys.stdout.write(text)
        return
    if not out.parent.is_dir():
        raise SkinnerlabError(f"cannot write {out}: {out.parent} is not a directory")
    write_replacing(out, lambda partial: partial.write_text(text, encoding="utf-8"), ours=is_protocol_schema)
