"""The trace package's public names load on first use, each from its module."""

from __future__ import annotations

import subprocess
import sys

import pytest

import skinnerlab.trace as trace


@pytest.mark.parametrize("name", trace.__all__)
def test_every_public_name_resolves(name: str) -> None:
    assert getattr(trace, name) is not None


def test_an_unknown_name_is_an_attribute_error() -> None:
    with pytest.raises(AttributeError, match="no attribute 'figure7'"):
        trace.figure7  # noqa: B018


def test_reading_tables_does_not_load_the_summaries_across_seeds() -> None:
    probe = (
        "import sys; from skinnerlab.trace import figure5, with_trace; print('skinnerlab.trace.across' in sys.modules)"
    )
    done = subprocess.run([sys.executable, "-c", probe], capture_output=True, text=True, check=True)
    assert done.stdout.strip() == "False"
