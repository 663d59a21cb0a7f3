"""The engine: runs any protocol with any subject, step by step, emitting typed records."""

from skinnerlab.engine.engine import RunEnding, SubjectError, generator, simulate, subject_context
from skinnerlab.engine.sink import ListSink, NullSink, RecordSink

__all__ = [
    "ListSink",
    "NullSink",
    "RecordSink",
    "RunEnding",
    "SubjectError",
    "generator",
    "simulate",
    "subject_context",
]
