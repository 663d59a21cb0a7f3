"""The one error hierarchy of skinnerlab.

Every error a user can cause (a bad predictor, a malformed protocol, a damaged trace, a wrong
command-line value) is a :class:`SkinnerlabError`. The command line turns it into a message on
stderr and a non-zero exit code, never a traceback (as ``gymnasium/error.py`` does for its users).
"""

from __future__ import annotations

from collections.abc import Iterable
from difflib import get_close_matches
from typing import NamedTuple

__all__ = [
    "PredictorSyntaxError",
    "Problem",
    "ProtocolError",
    "SkinnerlabError",
    "TraceError",
    "did_you_mean",
]


#: The most characters of a text an error quotes around its caret (a hostile text may be megabytes long).
_CONTEXT_WIDTH = 80


class SkinnerlabError(Exception):
    """Root of every error skinnerlab raises on purpose; ``exit_code`` is what the CLI exits with."""

    exit_code: int = 1


class PredictorSyntaxError(SkinnerlabError, ValueError):
    """A predictor (or predicate, term, conjunction) that does not parse.

    ``line`` and ``column`` are 1-based and point at the fault; ``message`` says in words what
    was expected there. ``str()`` gives the position, the message, the text and a caret.
    """

    def __init__(self, message: str, text: str, line: int, column: int) -> None:
        self.message = message
        self.text = text
        self.line = line
        self.column = column
        super().__init__(str(self))

    def __str__(self) -> str:
        return f"{self.line}:{self.column}: {self.message}\n{self.context()}"

    def context(self) -> str:
        """The offending line of the text with a caret under the fault (at most ~80 characters of it)."""
        lines = self.text.splitlines() or [""]
        source = lines[min(self.line, len(lines)) - 1]
        caret = self.column - 1
        if len(source) > _CONTEXT_WIDTH:  # a long line: show the window around the fault
            start = max(0, min(caret - _CONTEXT_WIDTH // 2, len(source) - _CONTEXT_WIDTH))
            head, tail = ("..." if start else ""), ("..." if start + _CONTEXT_WIDTH < len(source) else "")
            source = head + source[start : start + _CONTEXT_WIDTH] + tail
            caret += len(head) - start
        return f"  {source}\n  {' ' * caret}^"

    def __reduce__(self):  # keep the exception picklable for worker processes
        return (type(self), (self.message, self.text, self.line, self.column))


class Problem(NamedTuple):
    """One located fault in a file: ``FILE:LINE:COL: message`` (line and column 1-based).

    ``line`` 0 means the fault has no line: a ``--set`` value, or a file that cannot be read.
    """

    file: str
    line: int
    column: int
    message: str

    def __str__(self) -> str:
        if self.line <= 0:  # not in a file: a command-line value, or the file as a whole
            return f"{self.file}: {self.message}"
        return f"{self.file}:{self.line}:{self.column}: {self.message}"


class ProtocolError(SkinnerlabError):
    """A protocol file that is not valid YAML, does not fit the schema or fails its checks.

    Holds every problem found (not just the first), each located in the file.
    """

    def __init__(self, problems: Iterable[Problem]) -> None:
        self.problems = list(problems)
        super().__init__(str(self))

    def __str__(self) -> str:
        return "\n".join(map(str, self.problems))

    def __reduce__(self):
        return (type(self), (self.problems,))


class TraceError(SkinnerlabError):
    """A trace file that cannot be read: not an MCAP file, not a skinnerlab trace, or damaged."""


def did_you_mean(name: str, candidates: Iterable[str]) -> str:
    """A ``"; did you mean 'x'?"`` suffix for a misspelt ``name``, or ``""`` when nothing is close."""
    choices = sorted(set(candidates))
    matches = get_close_matches(name, choices, n=1, cutoff=0.6)
    if not matches:
        folded = {c.lower(): c for c in choices}
        matches = [folded[name.lower()]] if name.lower() in folded else []
    return f"; did you mean '{matches[0]}'?" if matches else ""
