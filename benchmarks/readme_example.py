"""Rewrite README.md's "What a run looks like" from a real run: `skinnerlab run protocols/dmts.yaml`, then `trace view`.

The block between ``<!-- run-example -->`` and ``<!-- /run-example -->`` is the commands' real output
(seed 0, in a temporary directory), so it changes only when behaviour does; tests/test_readme.py
fails when it is stale. Run it after any change that changes what the learner does:

    .venv/bin/python benchmarks/readme_example.py
"""

from __future__ import annotations

import os
import re
import tempfile
from pathlib import Path

from typer.testing import CliRunner

from skinnerlab.cli import app

README = Path(__file__).resolve().parents[1] / "README.md"
DMTS = README.parent / "protocols" / "dmts.yaml"
BLOCK = re.compile(r"(<!-- run-example -->\n)(.*?)(<!-- /run-example -->)", re.DOTALL)
SHOWN_STEPS = 8
"""How many of the last trial's steps the example shows (the whole of Figure 6 follows)."""


def example() -> str:
    """The example's text: both commands and their output, the view cut to the last steps."""
    runner = CliRunner()
    previous = Path.cwd()
    with tempfile.TemporaryDirectory() as folder:
        os.chdir(folder)
        try:
            (Path(folder) / "protocols").mkdir()
            (Path(folder) / "protocols" / "dmts.yaml").write_bytes(DMTS.read_bytes())
            environment = {"COLUMNS": "110", "TERMINAL_WIDTH": "110"}
            ran = runner.invoke(app, ["run", "protocols/dmts.yaml"], env=environment)
            viewed = runner.invoke(app, ["trace", "view"], env=environment)
        finally:
            os.chdir(previous)
    if ran.exit_code or viewed.exit_code:
        raise SystemExit(f"the example failed: {ran.stderr}{viewed.stderr}")
    figure5, _, figure6 = viewed.stdout.rstrip("\n").partition("\n\n")
    lines = figure5.split("\n")
    starts = [index for index, line in enumerate(lines) if re.match(r"\d+: ", line)]
    shown = lines[starts[-SHOWN_STEPS] :] if len(starts) > SHOWN_STEPS else lines
    table = "\n".join(line.rstrip() for line in ran.stdout.rstrip("\n").split("\n"))
    return (
        "```\n$ skinnerlab run protocols/dmts.yaml\n"
        + table
        + "\n\n$ skinnerlab trace view        # the newest trace in runs/, its last trial as Figure 5, then Figure 6\n"
        + ("...\n" if len(starts) > SHOWN_STEPS else "")
        + "\n".join(shown)
        + "\n\n"
        + figure6
        + "\n```\n"
    )


def main() -> None:
    text = README.read_text(encoding="utf-8")
    if not BLOCK.search(text):
        raise SystemExit("README.md has no <!-- run-example --> block")
    README.write_text(BLOCK.sub(lambda match: match[1] + example() + match[3], text), encoding="utf-8")
    print(f"rewrote the example in {README}")


if __name__ == "__main__":
    main()
