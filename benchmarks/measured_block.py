"""The measured part of a document: the text between two markers that a benchmark writes (``--write``) and
compares (``--check``), so that a document's numbers are always a script's output (docs/*.md)."""

from __future__ import annotations

BEGIN, END = "<!-- measured:begin -->", "<!-- measured:end -->"


def with_measured(doc: str, text: str, begin: str = BEGIN, end: str = END) -> str:
    """``doc`` with the text between its markers replaced by ``text``; SystemExit when a marker is missing."""
    start, stop = doc.find(begin), doc.find(end)
    if start < 0 or stop < start:
        raise SystemExit(f"the document needs the markers {begin} and {end}, in that order")
    return doc[: start + len(begin)] + "\n" + text + doc[stop:]


def is_stale(doc: str, text: str, begin: str = BEGIN, end: str = END) -> bool:
    """Whether the document's measured part differs from ``text``."""
    return with_measured(doc, text, begin, end) != doc
