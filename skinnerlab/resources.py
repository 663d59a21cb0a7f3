"""Where the package's data files (Lark grammars, JSON Schemas) are found.

The files live at the top of the repository (``grammars/``, ``schemas/``) for people to read; the
wheel carries them inside the package as ``skinnerlab/grammars`` and ``skinnerlab/schemas``
(see ``pyproject.toml``). An editable install or a plain source checkout has them only at the top
of the repository, so that is the one fallback.
"""

from __future__ import annotations

from functools import cache
from pathlib import Path

__all__ = ["grammar_path", "schema_path"]

_PACKAGE = Path(__file__).resolve().parent


@cache
def _directory(kind: str) -> Path:
    for candidate in (_PACKAGE / kind, _PACKAGE.parent / kind):
        if candidate.is_dir():
            return candidate
    raise FileNotFoundError(f"skinnerlab's {kind} directory is missing from the installation ({_PACKAGE})")


def grammar_path(name: str) -> Path:
    """The path of grammar file ``name`` (e.g. ``"predictor.lark"``)."""
    return _directory("grammars") / name


def schema_path(name: str) -> Path:
    """The path of JSON Schema file ``name`` (e.g. ``"protocol.schema.json"``)."""
    return _directory("schemas") / name
