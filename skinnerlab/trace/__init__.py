"""MCAP traces of runs: the only code in skinnerlab that knows MCAP.

:class:`TraceWriter` stores the engine's records (one JSON topic and schema per record type, the
steps in chunks of their own); :func:`read_trace` reads a whole trace back, tolerating truncated
files; :func:`open_trace` opens one through its index and leaves the steps on disk until a range
of them is wanted (what the ``trace`` commands use, at any size); the table functions turn either
into the paper's Figures 4-6 and a per-stage summary.
"""

from __future__ import annotations

import importlib
from typing import TYPE_CHECKING, Any

if TYPE_CHECKING:
    from skinnerlab.trace.across import summarize_traces, summary_table_across
    from skinnerlab.trace.indexed import IndexedTrace, Steps, TraceLike, open_trace, with_trace
    from skinnerlab.trace.reader import Trace, iter_records, read_trace
    from skinnerlab.trace.tables import figure5, figure6, predictors_alive, predictors_table, summary, summary_table
    from skinnerlab.trace.writer import TraceWriter

_HOMES = {
    "summarize_traces": "across",
    "summary_table_across": "across",
    "IndexedTrace": "indexed",
    "Steps": "indexed",
    "TraceLike": "indexed",
    "open_trace": "indexed",
    "with_trace": "indexed",
    "Trace": "reader",
    "iter_records": "reader",
    "read_trace": "reader",
    "figure5": "tables",
    "figure6": "tables",
    "predictors_alive": "tables",
    "predictors_table": "tables",
    "summary": "tables",
    "summary_table": "tables",
    "TraceWriter": "writer",
}
"""The module each public name lives in: imported on first use, so a command loads only what it needs."""


def __getattr__(name: str) -> Any:
    home = _HOMES.get(name)
    if home is None:
        raise AttributeError(f"module 'skinnerlab.trace' has no attribute {name!r}")
    value = getattr(importlib.import_module(f"skinnerlab.trace.{home}"), name)
    globals()[name] = value
    return value


__all__ = [
    "IndexedTrace",
    "Steps",
    "Trace",
    "TraceLike",
    "TraceWriter",
    "figure5",
    "figure6",
    "iter_records",
    "open_trace",
    "predictors_alive",
    "predictors_table",
    "read_trace",
    "summarize_traces",
    "summary",
    "summary_table",
    "summary_table_across",
    "with_trace",
]
