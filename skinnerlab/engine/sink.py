"""Where the engine sends its records: a list in tests, an MCAP trace in real runs."""

from __future__ import annotations

from typing import Protocol, TypeVar, runtime_checkable

from skinnerlab.records import Record

__all__ = ["ListSink", "NullSink", "RecordSink"]

R = TypeVar("R", bound=Record)


@runtime_checkable
class RecordSink(Protocol):
    """Anything with ``write(record)``."""

    def write(self, record: Record) -> None:
        """Take one record."""


class ListSink:
    """Keeps every record in memory (tests, notebooks)."""

    def __init__(self) -> None:
        self.records: list[Record] = []

    def write(self, record: Record) -> None:
        self.records.append(record)

    def of(self, kind: type[R]) -> list[R]:
        """The records of one kind, in order."""
        return [r for r in self.records if isinstance(r, kind)]


class NullSink:
    """Drops every record (benchmarks of the engine alone)."""

    def write(self, record: Record) -> None:
        pass
