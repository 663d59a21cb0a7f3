"""MCAP traces of runs: the only code in skinnerlab that knows MCAP.

:class:`TraceWriter` stores the engine's records (one JSON topic and schema per record type);
:func:`read_trace` reads them back, tolerating truncated files; the table functions turn a trace
into the paper's Figures 4-6 and a per-stage summary.
"""

from __future__ import annotations

from skinnerlab.trace.across import summarize_traces, summary_table_across
from skinnerlab.trace.reader import Trace, iter_records, read_trace
from skinnerlab.trace.tables import figure5, figure6, predictors_alive, predictors_table, summary, summary_table
from skinnerlab.trace.writer import TraceWriter

__all__ = [
    "Trace",
    "TraceWriter",
    "figure5",
    "figure6",
    "iter_records",
    "predictors_alive",
    "predictors_table",
    "read_trace",
    "summarize_traces",
    "summary",
    "summary_table",
    "summary_table_across",
]
