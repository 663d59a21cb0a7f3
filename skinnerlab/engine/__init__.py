"""The engine: runs any protocol with any subject, step by step (stepped from outside, or to the end by
:func:`simulate`), emitting typed records."""

from skinnerlab.engine.engine import (
    Engine,
    RunEnding,
    StepOutcome,
    SubjectError,
    generator,
    simulate,
    subject_context,
)
from skinnerlab.engine.sink import ListSink, NullSink, RecordSink

__all__ = [
    "Engine",
    "ListSink",
    "NullSink",
    "RecordSink",
    "RunEnding",
    "StepOutcome",
    "SubjectError",
    "generator",
    "simulate",
    "subject_context",
]
