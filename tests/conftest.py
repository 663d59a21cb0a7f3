"""Shared pytest fixtures: a fixed terminal width and a typer CliRunner; hypothesis without deadlines; the
benchmark scripts importable, as they import their siblings when run (``from departures import ...``)."""

from __future__ import annotations

import sys
from pathlib import Path

import pytest
from hypothesis import settings
from typer.testing import CliRunner

# Speed is measured by benchmarks, never by timed tests: a per-example deadline fails a property test
# when the shared 2-core machine is busy, so no property test has one (a test's own settings still win).
settings.register_profile("skinnerlab", deadline=None)
settings.load_profile("skinnerlab")

BENCHMARKS = str(Path(__file__).resolve().parents[1] / "benchmarks")
if BENCHMARKS not in sys.path:
    sys.path.append(BENCHMARKS)  # appended: nothing there may shadow the package or the standard library


@pytest.fixture(autouse=True)
def _wide_terminal(monkeypatch: pytest.MonkeyPatch) -> None:
    """Pin the terminal width so rich/typer output does not wrap differently on each machine."""
    monkeypatch.setenv("COLUMNS", "200")
    monkeypatch.setenv("TERMINAL_WIDTH", "200")


@pytest.fixture
def runner() -> CliRunner:
    """A CliRunner for invoking ``skinnerlab.cli.app`` in-process (stdout and stderr kept apart)."""
    return CliRunner()
