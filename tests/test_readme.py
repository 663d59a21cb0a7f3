"""README.md's example output is a real run's: regenerate it with benchmarks/readme_example.py when it is stale."""

from __future__ import annotations

import importlib.util
from pathlib import Path

SCRIPT = Path(__file__).resolve().parents[1] / "benchmarks" / "readme_example.py"


def test_the_readme_shows_what_the_commands_print_today() -> None:
    spec = importlib.util.spec_from_file_location("readme_example", SCRIPT)
    assert spec is not None and spec.loader is not None
    module = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(module)
    found = module.BLOCK.search(module.README.read_text(encoding="utf-8"))
    assert found is not None, "README.md has no <!-- run-example --> block"
    assert found[2] == module.example(), "README's example is stale: run python benchmarks/readme_example.py"
