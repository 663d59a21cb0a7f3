"""A reinforcer the learner knows: primary, or acquired (conditioned) (§2.3-§2.5).

Each keeps the two tables of §2.3 — for every conjunction, how often it was satisfied since the
reinforcer was acquired (read from the global counts minus a baseline taken at acquisition or at
the last reset), and how often the reinforcer followed on the next step — plus its predictors and
its place in the chain (level 0 is primary; each link back adds one).
"""

from __future__ import annotations

from collections import Counter
from collections.abc import Iterable
from dataclasses import dataclass, field
from typing import TYPE_CHECKING, Literal

from skinnerlab.language.conjunction import Conjunction
from skinnerlab.language.predicate import Predicate
from skinnerlab.language.term import Term
from skinnerlab.subjects.skinnerbot.conjunctions import NULL, ConjunctionRegistry
from skinnerlab.subjects.skinnerbot.merit import merit

if TYPE_CHECKING:
    # A live predictor points back at its reinforcer (predictor.py imports this module at run
    # time), and a reinforcer lists its predictors: the part and its owner, one concept in two
    # modules. The list needs the predictor's type only, so the import is for the type checker and
    # closes no import cycle at run time.
    from skinnerlab.subjects.skinnerbot.predictor import LivePredictor

__all__ = ["Kind", "ReinforcerState"]

#: A primary reinforcer, a conditioned (acquired) stimulus, or the CAN goal of an action (§2.4).
Kind = Literal["primary", "stimulus", "can"]


@dataclass(eq=False, slots=True)
class ReinforcerState:
    """What the learner knows about one reinforcer."""

    predicate: Predicate
    level: int
    kind: Kind
    acquired: int
    excluded: frozenset[Term]  # its own :now and :fut terms never explain it
    baseline: dict[Conjunction, int] = field(default_factory=dict)
    rewarded: Counter[Conjunction] = field(default_factory=Counter)
    larger: set[Conjunction] = field(default_factory=set)  # its conjunctions of two or more terms
    predictors: list[LivePredictor] = field(default_factory=list)
    deleted: dict[Conjunction, int] = field(default_factory=dict)  # conjunction → step its predictor went
    false_alarm_since_reward: bool = False
    resets: int = 0
    received_count: int = 0

    def start_counting(self, registry: ConjunctionRegistry) -> None:
        """Counts from now on: take the current global counts as the baseline (acquisition, reset)."""
        self.baseline = dict(registry.satisfied_count)
        self.rewarded = Counter()

    def samples(self, registry: ConjunctionRegistry, conjunction: Conjunction) -> int:
        """How often ``conjunction`` was satisfied since this reinforcer was acquired or reset."""
        return registry.satisfied_count.get(conjunction, 0) - self.baseline.get(conjunction, 0)

    def merit_of(self, registry: ConjunctionRegistry, conjunction: Conjunction) -> float:
        """The conjunction's merit as a predictor of this reinforcer."""
        return merit(self.rewarded.get(conjunction, 0), self.samples(registry, conjunction))

    def holds_in_table(self, conjunction: Conjunction) -> bool:
        """Whether the conjunction belongs to this reinforcer's table."""
        if conjunction is NULL or len(conjunction) == 1:
            return not (conjunction.term_set & self.excluded)
        return conjunction in self.larger

    def in_table(self, singles: Iterable[Conjunction], larger: Iterable[Conjunction]) -> list[Conjunction]:
        """The satisfied conjunctions (one-term and larger ones) of this reinforcer's table, in
        order, after the null conjunction."""
        return [NULL, *filter(self.excluded.isdisjoint, singles), *filter(self.larger.__contains__, larger)]

    def add_larger(self, registry: ConjunctionRegistry, conjunction: Conjunction) -> bool:
        """Start counting a larger conjunction for this reinforcer, from zero (docs/model.md R7)."""
        if len(conjunction) < 2 or conjunction in self.larger:
            return False
        registry.add(conjunction)
        self.larger.add(conjunction)
        self.baseline[conjunction] = registry.satisfied_count[conjunction]
        return True
