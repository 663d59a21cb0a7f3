"""MCAP traces of runs: the only code in skinnerlab that knows MCAP.

:class:`TraceWriter` stores the engine's records (one JSON topic and schema per record type, the
steps in chunks of their own); :func:`read_trace` reads a whole trace back, tolerating truncated
files; :func:`open_trace` opens one through its index and leaves the steps on disk until a range
of them is wanted (what the ``trace`` commands use, at any size); the table functions turn either
into the paper's Figures 4-6 and a per-stage summary.
"""

from __future__ import annotations

from skinnerlab.trace.across import summarize_traces, summary_table_across
from skinnerlab.trace.indexed import IndexedTrace, Steps, TraceLike, open_trace, with_trace
from skinnerlab.trace.reader import Trace, iter_records, read_trace
from skinnerlab.trace.tables import figure5, figure6, predictors_alive, predictors_table, summary, summary_table
from skinnerlab.trace.writer import TraceWriter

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
