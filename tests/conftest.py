"""Shared pytest fixtures: a fixed terminal width and a typer CliRunner."""

from __future__ import annotations

import pytest
from typer.testing import CliRunner


@pytest.fixture(autouse=True)
def _wide_terminal(monkeypatch: pytest.MonkeyPatch) -> None:
    """Pin the terminal width so rich/typer output does not wrap differently on each machine."""
    monkeypatch.setenv("COLUMNS", "200")
    monkeypatch.setenv("TERMINAL_WIDTH", "200")


@pytest.fixture
def runner() -> CliRunner:
    """A CliRunner for invoking ``skinnerlab.cli.app`` in-process (stdout and stderr kept apart)."""
    return CliRunner()
