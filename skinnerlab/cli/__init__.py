"""The ``skinnerlab`` command line: thin typer commands over the library."""

from skinnerlab.cli import batch as _batch  # noqa: F401
from skinnerlab.cli import compare as _compare  # noqa: F401
from skinnerlab.cli import plot as _plot  # noqa: F401
from skinnerlab.cli import predictor as _predictor  # noqa: F401  (registers its commands)
from skinnerlab.cli import protocol as _protocol  # noqa: F401
from skinnerlab.cli import run as _run  # noqa: F401
from skinnerlab.cli import schedule as _schedule  # noqa: F401
from skinnerlab.cli import sweep as _sweep  # noqa: F401
from skinnerlab.cli import trace as _trace  # noqa: F401
from skinnerlab.cli import train as _train  # noqa: F401
from skinnerlab.cli.app import app

__all__ = ["app", "main"]


def main() -> None:
    """Entry point of the ``skinnerlab`` console script."""
    app()
