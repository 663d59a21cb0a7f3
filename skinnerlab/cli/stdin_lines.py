"""Reading texts of a notation (predictors, schedules) one per line from stdin, in bounded memory.

``skinnerlab predictor fmt`` and ``schedule fmt`` read stdin when given no text. A line is read up to
the languages' length limit and no further, so a file without line breaks costs bounded memory: an
over-long line is reported and the rest of it skipped, and reading goes on; and reading stops after
:data:`MAX_STDIN_CHARACTERS`, so ``< /dev/zero`` ends at once instead of running forever.
"""

from __future__ import annotations

from collections.abc import Iterator
from typing import TextIO

__all__ = ["MAX_STDIN_CHARACTERS", "TOO_LONG", "TOO_MUCH", "notation_lines"]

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
