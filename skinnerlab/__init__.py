"""skinnerlab: declarative operant-conditioning experiments in silico.

Implements the skinnerbot of Touretzky & Saksida, "Operant Conditioning in Skinnerbots"
(Adaptive Behavior 5(3/4), 1997), with Skinner boxes and staged protocols written as YAML.

The front door: ``from skinnerlab import run_protocol, read_trace, summary`` (see ``__all__``,
grouped as running, protocols, traces, the predictor language and errors). Each name is imported
from its module on first use (a module ``__getattr__``), so ``import skinnerlab`` and
``skinnerlab.__version__`` cost nothing and the command line starts fast.

Words with one meaning: ``load_*``, ``read_*`` and ``open_*`` take a path and read the file
(``load_protocol``, ``read_trace``, ``open_trace``); ``parse_*`` takes text (``parse_protocol``,
``parse_predictor``, ``parse_override``).
"""

from __future__ import annotations

import importlib
from typing import TYPE_CHECKING, Any

__version__ = "0.1.0"

#: Where each public name lives, by group; ``from skinnerlab import run_protocol`` imports it from there.
_GROUPS: dict[str, dict[str, str]] = {
    "running": {"run_protocol": "skinnerlab.run", "simulate": "skinnerlab.engine"},
    "protocols": {"load_protocol": "skinnerlab.protocol", "LoadedProtocol": "skinnerlab.protocol"},
    "traces": dict.fromkeys(("read_trace", "open_trace", "summary"), "skinnerlab.trace"),
    "language": dict.fromkeys(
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
            "parse_schedule",
        ),
        "skinnerlab.language",
    ),
    "errors": dict.fromkeys(
        (
            "SkinnerlabError",
            "NotationError",
            "PredictorSyntaxError",
            "ExpressionSyntaxError",
            "ScheduleSyntaxError",
            "ProtocolError",
            "TraceError",
        ),
        "skinnerlab.errors",
    ),
}
_LAZY = {name: module for group in _GROUPS.values() for name, module in group.items()}

__all__ = [  # noqa: RUF022 -- grouped as in _GROUPS, not sorted
    "__version__",
    # running
    "run_protocol",
    "simulate",
    # protocols
    "LoadedProtocol",
    "load_protocol",
    # traces
    "open_trace",
    "read_trace",
    "summary",
    # the predictor language: values and parsers
    "Conjunction",
    "Predicate",
    "Predictor",
    "TemporalTag",
    "Term",
    "parse_conjunction",
    "parse_predicate",
    "parse_predictor",
    "parse_term",
    # schedules of reinforcement (Ferster-Skinner notation)
    "parse_schedule",
    # errors
    "ExpressionSyntaxError",
    "NotationError",
    "PredictorSyntaxError",
    "ProtocolError",
    "ScheduleSyntaxError",
    "SkinnerlabError",
    "TraceError",
]

if TYPE_CHECKING:
    from skinnerlab.engine import simulate
    from skinnerlab.errors import (
        ExpressionSyntaxError,
        NotationError,
        PredictorSyntaxError,
        ProtocolError,
        ScheduleSyntaxError,
        SkinnerlabError,
        TraceError,
    )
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
    from skinnerlab.language.schedule_grammar import parse_schedule
    from skinnerlab.protocol import LoadedProtocol, load_protocol
    from skinnerlab.run import run_protocol
    from skinnerlab.trace import open_trace, read_trace, summary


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
