"""A reinforcer the learner knows: primary, or acquired (conditioned) (§2.3-§2.5).

Each keeps the two tables of §2.3 — for every conjunction, how often it was satisfied since the
reinforcer was acquired (read from the global counts minus a baseline taken at acquisition or at
the last reset), and how often the reinforcer followed on the next step — plus its predictors and
its place in the chain (level 0 is primary; each link back adds one). The counts are arrays by
the registry's conjunction numbers (:mod:`.conjunctions`); a number past an array's end reads 0.
"""

from __future__ import annotations

from array import array
from dataclasses import dataclass, field
from typing import TYPE_CHECKING, Literal

from skinnerlab.language.conjunction import Conjunction
from skinnerlab.language.predicate import Predicate
from skinnerlab.language.term import Term
from skinnerlab.subjects.skinnerbot.conjunctions import NULL, ConjunctionRegistry, Counts, reach
from skinnerlab.subjects.skinnerbot.merit import merit
from skinnerlab.subjects.skinnerbot.tables import COUNT, count_rewarded, table_numbers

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
    #: the global counts when it started counting, by number (acquisition, reset; R7 for a larger one)
    baseline_counts: array[int] = field(default_factory=lambda: array(COUNT))
    #: how often it followed each conjunction, by number
    reward_counts: array[int] = field(default_factory=lambda: array(COUNT))
    larger: set[Conjunction] = field(default_factory=set)  # its conjunctions of two or more terms
    #: non-zero at the number of each of them, and of the null conjunction (0), in every table
    own: bytearray = field(default_factory=lambda: bytearray(b"\x01"))
    numbers: dict[Conjunction, int] = field(default_factory=dict)  # the registry's, once it counts
    excluded_kept: tuple[int, ...] = ()  # the numbers of its excluded terms' singles (excluded_numbers)
    excluded_looked_up: int = -1  # how many singles the registry kept when they were last looked up
    #: the terms each conjunction of its table was joined with by growth: those joins are in the
    #: table for good (a table only grows), so growth need not look them up again
    extended: dict[Conjunction, set[Term]] = field(default_factory=dict)
    predictors: list[LivePredictor] = field(default_factory=list)
    deleted: dict[Conjunction, int] = field(default_factory=dict)  # conjunction → step its predictor went
    false_alarm_since_reward: bool = False
    resets: int = 0
    received_count: int = 0

    def start_counting(self, registry: ConjunctionRegistry) -> None:
        """Counts from now on: take the current global counts as the baseline (acquisition, reset)."""
        self.numbers = registry.numbers
        self.baseline_counts = registry.counts[:]
        self.reward_counts = array(COUNT)

    @property
    def baseline(self) -> Counts:
        """The baseline, by conjunction (0 for one kept since)."""
        return Counts(self.numbers, self.baseline_counts)

    @property
    def rewarded(self) -> Counts:
        """How often the reinforcer followed each conjunction, by conjunction."""
        return Counts(self.numbers, self.reward_counts)

    def samples(self, registry: ConjunctionRegistry, conjunction: Conjunction) -> int:
        """How often ``conjunction`` was satisfied since this reinforcer was acquired or reset."""
        number = registry.numbers.get(conjunction)
        if number is None:
            return 0
        baseline = self.baseline_counts
        return registry.counts[number] - (baseline[number] if number < len(baseline) else 0)

    def merit_of(self, registry: ConjunctionRegistry, conjunction: Conjunction) -> float:
        """The conjunction's merit as a predictor of this reinforcer."""
        number = registry.numbers.get(conjunction)
        rewards = self.reward_counts
        rewarded = rewards[number] if number is not None and number < len(rewards) else 0
        return merit(rewarded, self.samples(registry, conjunction))

    def holds_in_table(self, conjunction: Conjunction) -> bool:
        """Whether the conjunction belongs to this reinforcer's table."""
        if conjunction is NULL or len(conjunction) == 1:
            return not (conjunction.term_set & self.excluded)
        return conjunction in self.larger

    def in_table(self, registry: ConjunctionRegistry, singles: int) -> bytes:
        """The numbers of the conjunctions of this reinforcer's table satisfied at the registry's
        last count (of which ``singles`` were one-term ones), in order, after the null
        conjunction's (uint32s: the registry keeps each conjunction at its number)."""
        return table_numbers(registry.satisfied, singles, self.excluded_numbers(registry), self.own)

    def add_larger(self, registry: ConjunctionRegistry, conjunction: Conjunction) -> bool:
        """Start counting a larger conjunction for this reinforcer, from zero (docs/model.md R7)."""
        if len(conjunction) < 2 or conjunction in self.larger:
            return False
        registry.add(conjunction)
        self.larger.add(conjunction)
        number = registry.numbers[conjunction]
        reach(self.own, number + 1)
        reach(self.baseline_counts, number + 1)
        self.own[number] = 1
        self.baseline_counts[number] = registry.counts[number]
        return True

    def count_reward(self, registry: ConjunctionRegistry, singles: int) -> None:
        """The reinforcer followed the conjunctions of the registry's last count, of which
        ``singles`` were one-term ones: count it for those of its table (§2.3)."""
        self.received_count += 1
        reach(self.reward_counts, len(registry.counts))
        count_rewarded(self.reward_counts, registry.satisfied, singles, self.excluded_numbers(registry), self.own)

    def excluded_numbers(self, registry: ConjunctionRegistry) -> tuple[int, ...]:
        """The numbers of the one-term conjunctions of its excluded terms, those kept so far
        (looked up again only while some are not kept and the registry has kept more singles
        since: a number never changes, and a CAN goal's own terms may never be kept)."""
        found = self.excluded_kept
        if len(found) < len(self.excluded) and registry.single_count() != self.excluded_looked_up:
            self.excluded_looked_up = registry.single_count()
            singles = registry.single_of
            found = self.excluded_kept = tuple(
                registry.numbers[c] for c in map(singles, self.excluded) if c is not None
            )
        return found
