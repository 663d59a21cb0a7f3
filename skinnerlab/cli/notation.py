"""Formatting texts of a notation (predictors, schedules): ``predictor fmt`` and ``schedule fmt``.

Both print each text in canonical form and report each fault at its place; both read stdin, one
text per line, when given no text. A line is read up to
the languages' length limit and no further, so a file without line breaks costs bounded memory: an
over-long line is reported and the rest of it skipped, and reading goes on; and reading stops after
:data:`MAX_STDIN_CHARACTERS`, so ``< /dev/zero`` ends at once instead of running forever.
"""

from __future__ import annotations

import sys
from collections.abc import Callable, Iterator
from typing import TextIO

from skinnerlab.errors import NotationError

__all__ = ["MAX_STDIN_CHARACTERS", "TOO_LONG", "TOO_MUCH", "format_texts", "notation_lines"]

MAX_STDIN_CHARACTERS = 5 * 1024 * 1024
"""The most stdin that is read (as much as a protocol file may hold); past it, reading stops."""

TOO_LONG = object()
"""What :func:`notation_lines` yields in place of a line longer than the limit."""

TOO_MUCH = object()
"""What :func:`notation_lines` yields, last, when stdin holds more than :data:`MAX_STDIN_CHARACTERS`."""


def notation_lines(stream: TextIO, limit: int, *, numbered: bool = False) -> Iterator[tuple[int, str | object]]:
    """``(line number, text)`` for each line that is not blank or a ``#`` comment, or ``TOO_LONG``/``TOO_MUCH``.

    With ``numbered``, a line such as ``# 3: RECEIVE(water) ← HEAR(pump)`` is the paper's numbered
    listing of predictors (§2.3), not a comment: ``#`` followed by a number and ``:`` starts one.
    """
    number, read = 0, 0
    while True:
        line = stream.readline(limit + 2)  # the text, its line break, and one more: then it is too long
        read += len(line)
        if not line:
            return
        number += 1
        text = line.rstrip("\r\n")
        if len(text) > limit:
            while line and not line.endswith("\n") and read <= MAX_STDIN_CHARACTERS:  # skip the rest of the line
                line = stream.readline(limit + 2)
                read += len(line)
            yield number, TOO_LONG
        if read > MAX_STDIN_CHARACTERS:
            yield number, TOO_MUCH
            return
        if len(text) > limit:
            continue
        stripped = text.strip()
        if not stripped:
            continue
        listing = numbered and stripped[1:].lstrip().partition(":")[0].strip().isdigit()
        if stripped.startswith("#") and not listing:
            continue
        yield number, text


def format_texts(texts: list[str] | None, parse: Callable[[str], str], *, limit: int, numbered: bool = False) -> int:
    """Print ``parse(text)`` for each text (or each stdin line when there are none); the faults on stderr,
    as ``argument N:LINE:COL`` or ``<stdin>:LINE:COL`` with the caret. Returns how many failed."""
    sources: Iterator[tuple[str, int, str | object]] = (
        ((f"argument {index}", 0, text) for index, text in enumerate(texts, start=1))
        if texts
        else (("<stdin>", number - 1, text) for number, text in notation_lines(sys.stdin, limit, numbered=numbered))
    )
    failures = 0
    for where, lines_before, text in sources:
        if text is TOO_MUCH:
            print(f"{where}: more than {MAX_STDIN_CHARACTERS:,} characters; the rest is not read", file=sys.stderr)
            return failures + 1
        failures += 1
        if text is TOO_LONG:
            print(f"{where}:{lines_before + 1}: the line is longer than {limit:,} characters; skipped", file=sys.stderr)
            continue
        assert isinstance(text, str)
        try:
            shown = parse(text)
        except NotationError as error:
            print(
                f"{where}:{error.line + lines_before}:{error.column}: {error.message}\n{error.context()}",
                file=sys.stderr,
            )
            continue
        failures -= 1
        print(shown)
    return failures
