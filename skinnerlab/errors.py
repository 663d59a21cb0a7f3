"""The one error hierarchy of skinnerlab: every error it raises on purpose, under :class:`SkinnerlabError`.

Every error a user can cause (a bad predictor or expression, a malformed protocol, a subject that
cannot run, a damaged trace, a wrong command-line value) is a :class:`SkinnerlabError`, named by what
went wrong, as lark's ``exceptions.py`` and Gymnasium's ``error.py`` do. The command line turns one
into a message on stderr and its ``exit_code``, never a traceback. A programmer's misuse (a number
where a text belongs) stays a plain ``TypeError`` or ``ValueError``.

Each class is also importable from the module that raises it (``skinnerlab.batch.BatchError``, ...).
Every one pickles with its fields, so errors cross a batch's process pool intact.
"""

from __future__ import annotations

from collections.abc import Iterable
from difflib import get_close_matches
from typing import Any, NamedTuple

__all__ = [
    "BatchError",
    "BatchInterruptedError",
    "DamagedTraceError",
    "ExpressionSyntaxError",
    "MixedProtocolsError",
    "NotationError",
    "PredictorSyntaxError",
    "Problem",
    "ProtocolError",
    "ScheduleSyntaxError",
    "ScriptError",
    "SeedError",
    "SkinnerlabError",
    "SubjectError",
    "SweepError",
    "SweepInterruptedError",
    "TraceError",
    "TrainerError",
    "UnavailableSubjectError",
    "did_you_mean",
]


#: The most characters of a text an error quotes around its caret (a hostile text may be megabytes long).
_CONTEXT_WIDTH = 80


class SkinnerlabError(Exception):
    """Root of every error skinnerlab raises on purpose; ``exit_code`` is what the CLI exits with."""

    exit_code: int = 1


# --- texts in skinnerlab's notations ---------------------------------------------------------------


class NotationError(SkinnerlabError, ValueError):
    """Raised when a text in one of skinnerlab's notations (predictor, expression, schedule) does not parse.

    ``line`` and ``column`` are 1-based and point at the fault (lines end at ``\\n``); ``message``
    says in words what was expected there. ``str()`` gives the position, the message, the text and
    a caret. Catch this class for a fault in any notation, a subclass for one notation.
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
        lines = self.text.split("\n")  # as the parsers count lines, so the caret is on the fault's line
        source = lines[max(1, min(self.line, len(lines))) - 1]
        caret = self.column - 1
        if len(source) > _CONTEXT_WIDTH:  # a long line: show the window around the fault
            start = max(0, min(caret - _CONTEXT_WIDTH // 2, len(source) - _CONTEXT_WIDTH))
            head, tail = ("..." if start else ""), ("..." if start + _CONTEXT_WIDTH < len(source) else "")
            source = head + source[start : start + _CONTEXT_WIDTH] + tail
            caret += len(head) - start
        return f"  {source}\n  {' ' * caret}^"

    def __reduce__(self) -> tuple[Any, ...]:  # keep the exception picklable for worker processes
        return (type(self), (self.message, self.text, self.line, self.column))


class PredictorSyntaxError(NotationError):
    """Raised when a predictor (or a predicate, term or conjunction) does not parse (``predictor.lark``)."""


class ExpressionSyntaxError(NotationError):
    """Raised when a protocol expression (a condition, effect, duration, value rule or pattern) does not parse."""


class ScheduleSyntaxError(NotationError):
    """Raised when a schedule of reinforcement (``FR 5``, ``VI 30``, ...) does not parse."""


# --- protocols ----------------------------------------------------------------------------------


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

    def __reduce__(self) -> tuple[Any, ...]:
        return (type(self), (self.problems,))


# --- subjects and runs --------------------------------------------------------------------------


class UnavailableSubjectError(SkinnerlabError):
    """A subject kind that this version cannot run yet."""


class SubjectError(SkinnerlabError):
    """A subject chose an action that was not available."""


class ScriptError(SkinnerlabError):
    """A scripted action that is not available when its turn comes."""


class TrainerError(SkinnerlabError):
    """A person's action that cannot be done, or a trainer script's line that is wrong.

    No trainer reinforcer to deliver, no such device or state, the run over; a script's faults come as
    ``FILE:LINE:COL: ...``.
    """


# --- traces -------------------------------------------------------------------------------------


class TraceError(SkinnerlabError):
    """A trace file that cannot be read: not an MCAP file, not a skinnerlab trace, or damaged."""


class DamagedTraceError(TraceError):
    """Damage the lazy reader met after opening the file: read it with the tolerant reader instead."""


class MixedProtocolsError(TraceError):
    """The traces to summarize are of more than one protocol, and none was chosen."""


# --- batches ------------------------------------------------------------------------------------


class BatchError(SkinnerlabError):
    """A batch that cannot start: bad seeds, a bad job count, an output directory that is a file."""


class BatchInterruptedError(BatchError):
    """Ctrl-C during a batch; every finished trace is kept, so running it again resumes it.

    ``result`` is the :class:`skinnerlab.batch.BatchResult` so far (typed loosely here: this module is
    the bottom of the house and imports nothing of skinnerlab).
    """

    exit_code = 130

    def __init__(self, message: str, result: Any) -> None:
        super().__init__(message)
        self.result = result

    def __reduce__(self) -> tuple[Any, ...]:  # picklable like the other errors
        return (type(self), (str(self), self.result))


class SeedError(SkinnerlabError):
    """A seed's run failed; carries only a message, so it crosses process boundaries intact."""


# --- sweeps -------------------------------------------------------------------------------------


class SweepError(SkinnerlabError):
    """A sweep that cannot start: a bad grid or sweep file, a bad backend, an output directory that is a file."""


class SweepInterruptedError(SweepError):
    """Ctrl-C during a sweep; every finished run is kept and in the results, so running it again resumes it.

    ``result`` is the :class:`skinnerlab.sweep.SweepResult` so far (typed loosely, as for batches).
    """

    exit_code = 130

    def __init__(self, message: str, result: Any) -> None:
        super().__init__(message)
        self.result = result

    def __reduce__(self) -> tuple[Any, ...]:
        return (type(self), (str(self), self.result))


def did_you_mean(name: str, candidates: Iterable[str]) -> str:
    """A ``"; did you mean 'x'?"`` suffix for a misspelt ``name``, or ``""`` when nothing is close."""
    choices = sorted(set(candidates))
    matches = get_close_matches(name, choices, n=1, cutoff=0.6)
    if not matches:
        folded = {c.lower(): c for c in choices}
        matches = [folded[name.lower()]] if name.lower() in folded else []
    return f"; did you mean '{matches[0]}'?" if matches else ""
