"""The random subject: a uniformly random available action every step (a baseline, and the
engine's load for benchmarks)."""

from __future__ import annotations

import random

from skinnerlab.language.predicate import Predicate
from skinnerlab.subjects.subject import Decision, Observation, Subject, SubjectContext

__all__ = ["RandomSubject"]

_IDLE = Decision(None, chosen="idle")


class RandomSubject(Subject):
    """Acts uniformly at random among the available actions; always clueless (no predictor), by design: ``random``."""

    kind = "random"

    def __init__(self, context: SubjectContext, rng: random.Random) -> None:
        super().__init__(context, rng)
        self._decisions: dict[Predicate, Decision] = {}  # a decision is immutable: one made for each action

    def act(self, observation: Observation) -> Decision:
        available = observation.available
        if not available:
            return _IDLE
        action = self.rng.choice(available)  # the draw randrange(len(available)) makes, without its checks
        decision = self._decisions.get(action)
        if decision is None:
            decision = self._decisions[action] = Decision(action, chosen="random")
        return decision
