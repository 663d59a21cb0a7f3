"""Start-up (issue 10, item 14): ``--help`` and ``--version`` build the command tree without the library.

Structural, not timed: a fresh interpreter imports the CLI and answers ``--version``/``--help``,
then reports which modules it loaded; none of the heavy ones may be among them.
"""

from __future__ import annotations

import json
import subprocess
import sys

import pytest

HEAVY = (
    "mcap",
    "pydantic",
    "lark",
    "matplotlib",
    "yaml",
    "numpy",
    "zstandard",
    "orjson",
    "skinnerlab.protocol",
    "skinnerlab.engine",
    "skinnerlab.batch",
    "skinnerlab.run",
    "skinnerlab.trace",
    "skinnerlab.language",
)
"""Modules the command tree must not import: parsing, models, tracing, plotting."""

PROBE = """
import contextlib, io, json, sys
import typer.main
from skinnerlab.cli import app
typer.main.get_command(app)  # the whole command tree, with every option of every command
for arguments in {arguments!r}:
    with contextlib.redirect_stdout(io.StringIO()), contextlib.suppress(SystemExit):
        app(arguments, prog_name="skinnerlab")
print(json.dumps(sorted(sys.modules)))
"""


TYPER_OWN = ("pydantic", "pydantic_core")
"""typer 0.29 itself coerces a subcommand's parameters through pydantic TypeAdapters when it runs one."""


def _heavy(loaded: list[str], allowed: tuple[str, ...] = ()) -> list[str]:
    """The modules of ``HEAVY`` (and their submodules) among ``loaded``, except those of ``allowed``."""

    def within(name: str, roots: tuple[str, ...]) -> bool:
        return any(name == root or name.startswith(root + ".") for root in roots)

    return sorted(name for name in loaded if within(name, HEAVY) and not within(name, allowed))


@pytest.mark.parametrize(
    "arguments",
    [[], ["--version"], ["--help"], ["run", "--help"], ["plot", "merit", "--help"], ["schedule", "fmt", "--help"]],
)
def test_the_command_tree_imports_nothing_heavy(arguments: list[str]) -> None:
    probe = PROBE.format(arguments=[arguments] if arguments else [])
    done = subprocess.run([sys.executable, "-c", probe], capture_output=True, text=True, check=True)
    subcommand = len(arguments) > 1
    assert _heavy(json.loads(done.stdout), TYPER_OWN if subcommand else ()) == []


def test_import_skinnerlab_is_cheap_and_names_load_on_use() -> None:
    probe = (
        "import json, sys, skinnerlab; v = skinnerlab.__version__; before = sorted(sys.modules);"
        "from skinnerlab import parse_predictor; text = parse_predictor('RECEIVE(water) <- GOTO(dispenser)').text();"
        "print(json.dumps([v, before, text]))"
    )
    done = subprocess.run([sys.executable, "-c", probe], capture_output=True, text=True, check=True)
    version, before, text = json.loads(done.stdout)
    assert version and not [name for name in before if name.startswith(("lark", "pydantic", "skinnerlab.language"))]
    assert text == "RECEIVE(water) ← GOTO(dispenser)"
