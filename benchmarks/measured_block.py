"""The measured part of a document: the text between two markers that a benchmark writes (``--write``) and
compares (``--check``), so that a document's numbers are always a script's output (docs/*.md)."""

from __future__ import annotations

import sys
from pathlib import Path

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


def write_or_check(path: Path, text: str, *, check: bool, also: str = "", begin: str = BEGIN, end: str = END) -> None:
    """``--check``: say whether ``path``'s measured part is ``text`` and exit 1 when it is stale; otherwise
    write it (``also`` names what else the script wrote, for the message)."""
    doc = path.read_text(encoding="utf-8")
    if check:
        stale = is_stale(doc, text, begin, end)
        print(f"{path}: the measured part is {'stale' if stale else 'up to date'}")
        sys.exit(1 if stale else 0)
    path.write_text(with_measured(doc, text, begin, end), encoding="utf-8")
    print(f"wrote the measured part of {path}{also}")
