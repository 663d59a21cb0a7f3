"""Predictors: rules that predict a reinforcer one step ahead (§2.3).

``RECEIVE(water) ← HEAR(pump) & GOTO(dispenser)`` says: when the antecedent conjunction holds
at ``t``, the consequent is expected at ``t+1``. A predictor may carry the reward rate it was
printed with (``[0.154]``, §2.3) and the identifier the learner gave it (``293:``, Figure 6):
a whole number from 0 to ``MAX_INTEGER`` (2**63 - 1, :mod:`.limits`).
"""

from __future__ import annotations

from dataclasses import dataclass

from skinnerlab.language.conjunction import Conjunction
from skinnerlab.language.limits import MAX_INTEGER
from skinnerlab.language.predicate import Predicate

__all__ = ["ARROW", "ASCII_ARROW", "Predictor"]

ARROW = "←"
ASCII_ARROW = "<-"


@dataclass(frozen=True, slots=True)
class Predictor:
    """An immutable predictor ``[identifier:] consequent ← antecedent [reward_rate]``."""

    consequent: Predicate
    antecedent: Conjunction
    reward_rate: float | None = None
    identifier: int | None = None

    def __post_init__(self) -> None:
        if not isinstance(self.consequent, Predicate):
            raise TypeError(f"a predictor's consequent is a Predicate, not {self.consequent!r}")
        if not isinstance(self.antecedent, Conjunction):
            raise TypeError(f"a predictor's antecedent is a Conjunction, not {self.antecedent!r}")
        if not self.antecedent.terms:
            raise ValueError("a predictor needs at least one term in its antecedent")
        if self.reward_rate is not None:
            object.__setattr__(self, "reward_rate", float(self.reward_rate))
        if self.reward_rate is not None and not 0.0 <= self.reward_rate <= 1.0:
            raise ValueError(f"reward rate {self.reward_rate} is outside 0..1")
        if self.identifier is not None and not 0 <= self.identifier <= MAX_INTEGER:
            what = "negative" if self.identifier < 0 else f"above the limit of {MAX_INTEGER:,}"
            raise ValueError(f"predictor identifier {self.identifier} is {what}")

    def text(self, *, ascii: bool = False) -> str:
        """The canonical text; ``ascii=True`` prints the arrow as ``<-``."""
        arrow = ASCII_ARROW if ascii else ARROW
        head = f"{self.identifier}: " if self.identifier is not None else ""
        tail = f" [{self.reward_rate!r}]" if self.reward_rate is not None else ""
        return f"{head}{self.consequent} {arrow} {self.antecedent}{tail}"

    def __str__(self) -> str:
        return self.text()

    def __hash__(self) -> int:
        # Not the dataclass hash: before Python 3.12 hash(None) is an address, which differs
        # between runs; -1 cannot be a rate or an identifier, so it stands in for None.
        rate = -1.0 if self.reward_rate is None else self.reward_rate
        identifier = -1 if self.identifier is None else self.identifier
        return hash((self.consequent, self.antecedent, rate, identifier))

    @property
    def rule(self) -> Predictor:
        """The predictor without its identifier and reward rate: what it says, not who it is."""
        if self.identifier is None and self.reward_rate is None:
            return self
        return Predictor(self.consequent, self.antecedent)
