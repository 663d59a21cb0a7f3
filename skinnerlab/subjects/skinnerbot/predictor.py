"""A live predictor of the learner: the rule, its counts since creation or the last reset, and
the recent window the nonstationarity detector watches (§2.1.2, §2.6)."""

from __future__ import annotations

import functools
from collections import deque
from dataclasses import dataclass, field
from typing import Literal

from skinnerlab.language.conjunction import Conjunction
from skinnerlab.language.predicate import Predicate
from skinnerlab.language.predictor import Predictor
from skinnerlab.records import PredictorRecord
from skinnerlab.subjects.skinnerbot.merit import demerit, merit
from skinnerlab.subjects.skinnerbot.reinforcer import ReinforcerState

__all__ = ["LivePredictor"]


@dataclass(eq=False, slots=True)
class LivePredictor:
    """One predictor in use: ``reinforcer ← conjunction``, with its own application counts (docs/model.md R9)."""

    id: int
    reinforcer: ReinforcerState
    conjunction: Conjunction
    created: int
    window_size: int = 10
    applications: int = 0
    successes: int = 0
    recent: deque[bool] = field(init=False)
    alive: bool = True
    # the stimuli it needs true now and remembered, whatever the plan (selection's quick test)
    prerequisites: tuple[tuple[Predicate, ...], tuple[Predicate, ...]] = ((), ())
    _text: str = field(default="", init=False, repr=False)  # the rule as printed, made at its first record

    def __post_init__(self) -> None:
        self.recent = deque(maxlen=self.window_size)

    @property
    def rule(self) -> Predictor:
        """The predictor in the paper's notation, with its identifier."""
        return Predictor(self.reinforcer.predicate, self.conjunction, identifier=self.id)

    @property
    def merit(self) -> float:
        return merit(self.successes, self.applications)

    @property
    def demerit(self) -> float:
        return demerit(self.successes, self.applications)

    def record(self, t: int, event: Literal["created", "deleted", "snapshot"], reason: str = "") -> PredictorRecord:
        """A trace record of this predictor now (validated: pydantic's validator, in Rust, makes a
        record faster than its ``model_construct``, in Python)."""
        text = self._text
        if not text:
            text = self._text = str(Predictor(self.reinforcer.predicate, self.conjunction))
        successes, applications = self.successes, self.applications
        rounded_merit, rounded_demerit = _rounded(successes, applications)
        return PredictorRecord(
            t=t,
            event=event,
            id=self.id,
            text=text,
            consequent=str(self.reinforcer.predicate),
            applications=applications,
            successes=successes,
            merit=rounded_merit,
            demerit=rounded_demerit,
            reason=reason,
        )


@functools.lru_cache(maxsize=4096)
def _rounded(successes: int, applications: int) -> tuple[float, float]:
    """Merit and demerit to six places, as records give them (``round`` to places is slow, and
    most records are of the same few counts: every new predictor's are 0 of 0)."""
    return round(merit(successes, applications), 6), round(demerit(successes, applications), 6)
