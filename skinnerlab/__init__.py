"""skinnerlab: declarative operant-conditioning experiments in silico.

Implements the skinnerbot of Touretzky & Saksida, "Operant Conditioning in Skinnerbots"
(Adaptive Behavior 5(3/4), 1997), with Skinner boxes and staged protocols written as YAML.

The names below are imported on first use (a module ``__getattr__``), so ``import skinnerlab``
and ``skinnerlab.__version__`` cost nothing and the command line starts fast.
"""

from __future__ import annotations

import importlib
from typing import TYPE_CHECKING, Any

__version__ = "0.1.0"

#: Where each public name lives; ``from skinnerlab import parse_predictor`` imports it from there.
_LAZY = {
    "PredictorSyntaxError": "skinnerlab.errors",
    "SkinnerlabError": "skinnerlab.errors",
    **dict.fromkeys(
        (
            "Conjunction",
            "Predicate",
            "Predictor",
            "TemporalTag",
            "Term",
            "parse_conjunction",
            "parse_predicate",
            "parse_predictor",
            "parse_term",
        ),
        "skinnerlab.language",
    ),
}

__all__ = [
    "Conjunction",
    "Predicate",
    "Predictor",
    "PredictorSyntaxError",
    "SkinnerlabError",
    "TemporalTag",
    "Term",
    "__version__",
    "parse_conjunction",
    "parse_predicate",
    "parse_predictor",
    "parse_term",
]

if TYPE_CHECKING:
    from skinnerlab.errors import PredictorSyntaxError, SkinnerlabError
    from skinnerlab.language import (
        Conjunction,
        Predicate,
        Predictor,
        TemporalTag,
        Term,
        parse_conjunction,
        parse_predicate,
        parse_predictor,
        parse_term,
    )


def __getattr__(name: str) -> Any:
    """Import a public name from its module on first use, and keep it here."""
    module = _LAZY.get(name)
    if module is None:
        raise AttributeError(f"module 'skinnerlab' has no attribute {name!r}")
    value = getattr(importlib.import_module(module), name)
    globals()[name] = value
    return value


def __dir__() -> list[str]:
    return sorted({*globals(), *__all__})
