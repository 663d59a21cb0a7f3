"""A stage's criterion in progress: when the stage has done its work (``criterion:``).

The keys other than ``breakpoint`` form a conjunction, met when all given hold: ``accuracy`` over
the last ``window`` scored trials and ``in_a_row`` (the last N scored trials all correct) are judged
after each scored trial and hold until the next (a correction trial, §4.1, is not scored: it offers
only the correct choice); ``reinforcers`` (primary reinforcers received in the stage) and
``response_rate`` (responses per 100 steps over the last W steps, once W steps have run) are judged
at every step, so they end free-operant stages too. ``breakpoint`` ends the stage by itself after N
steps in a row without a primary reinforcer (the progressive-ratio breakpoint, Richardson & Roberts
1996). The counters are cheap: an int per key, and a deque of the response steps in the rate window.
"""

from __future__ import annotations

from collections import deque
from typing import Literal

from skinnerlab.language.predicate import Predicate
from skinnerlab.protocol.model import GOTO, Box, Criterion

__all__ = ["CriterionRun", "accuracy", "responses_of"]


def accuracy(outcomes: list[str | None]) -> float | None:
    """Correct / (correct + incorrect); omissions do not count. None when nothing was judged."""
    correct = outcomes.count("correct")
    judged = correct + outcomes.count("incorrect")
    return correct / judged if judged else None


def responses_of(criterion: Criterion, box: Box) -> frozenset[Predicate]:
    """The actions a response rate counts: its ``of``, else every ground action of the box but GOTO."""
    rate = criterion.response_rate
    if rate is not None and rate.of is not None:
        return frozenset(rate.of)
    return frozenset(action for action in box.action_predicates() if action.name != GOTO)


class CriterionRun:
    """The running figures of one stage's criterion: fed each trial's outcome and each step."""

    __slots__ = (
        "_accuracy",
        "_at_least",
        "_conjunction",
        "_idle",
        "_in_a_row",
        "_per_step",
        "_rate_window",
        "_reinforcers",
        "_responses",
        "_run",
        "_steps",
        "_trials_hold",
        "_window",
        "breakpoint",
        "counted",
        "received",
    )

    def __init__(self, criterion: Criterion, box: Box) -> None:
        self._accuracy = criterion.accuracy
        self._window = criterion.window or 0
        self._in_a_row = criterion.in_a_row
        self._reinforcers = criterion.reinforcers
        rate = criterion.response_rate
        self._rate_window = rate.window if rate is not None else 0
        self._at_least = rate.at_least if rate is not None else 0.0
        self.counted: frozenset[Predicate] | None = responses_of(criterion, box) if rate is not None else None
        self.breakpoint = criterion.breakpoint
        self._conjunction = criterion.conjunction
        self._per_step = criterion.reinforcers is not None or rate is not None or criterion.breakpoint is not None
        # A conjunction without per-trial keys holds as far as trials go.
        self._trials_hold = not criterion.per_trial
        self._run = 0  # correct trials in a row, to the last
        self._idle = 0  # steps in a row without a primary reinforcer
        self._steps = 0
        self.received = 0
        self._responses: deque[int] = deque()

    @property
    def per_step(self) -> bool:
        """Whether anything of it is judged at every step (the trainer skips :meth:`count` otherwise)."""
        return self._per_step

    def after_trial(self, outcomes: list[str | None]) -> bool:
        """Judge the per-trial keys after a scored trial (``outcomes`` of the scored trials so far, the last
        just ended); whether the conjunction is met now."""
        outcome = outcomes[-1] if outcomes else None
        self._run = self._run + 1 if outcome == "correct" else 0
        hold = True
        if self._accuracy is not None:
            window = self._window
            recent = accuracy(outcomes[-window:]) if len(outcomes) >= window else None
            hold = recent is not None and recent >= self._accuracy
        if self._in_a_row is not None and self._run < self._in_a_row:
            hold = False
        self._trials_hold = hold
        return self._conjunction and hold and self._steps_hold()

    def count(self, t: int, action: Predicate | None, received: int) -> None:
        """Count step ``t``: its action, and the primary reinforcers received at it."""
        self._steps += 1
        self.received += received
        self._idle = 0 if received else self._idle + 1
        counted = self.counted
        if counted is not None:
            responses = self._responses
            if action is not None and action in counted:
                responses.append(t)
            while responses and responses[0] <= t - self._rate_window:
                responses.popleft()

    def judged(self) -> Literal["criterion", "breakpoint"] | None:
        """The reason the stage ends at the step last counted (``criterion``, ``breakpoint``), if it does."""
        if self._conjunction and self._trials_hold and self._steps_hold():
            return "criterion"
        if self.breakpoint is not None and self._idle >= self.breakpoint:
            return "breakpoint"
        return None

    def _steps_hold(self) -> bool:
        """Whether the per-step keys of the conjunction hold now."""
        if self._reinforcers is not None and self.received < self._reinforcers:
            return False
        if self.counted is not None:
            window = self._rate_window
            if self._steps < window or len(self._responses) * 100 < self._at_least * window:
                return False
        return True
