"""Working memory: time-labelled predicates that fade, and the temporal predicates derived from it
(§2.2, Tables 1 and 2).

Each step's sensory and action predicates are kept with their time. A predicate stays retrievable
while its age since it was *last* true is within its kind's persistence (AT and GOTO 2 steps, SEE
and HEAR 6, PRESS 8; model-spec.md Amb-1: the only reading that fits Figure 5). The learner reads
it two ways: retrospectively, which terms held at the previous step ``t = T−1`` (``:fut`` meaning
true now, ``:prev`` at ``T−2``, ``:past`` at some earlier step still remembered; Amb-2), and for
action selection, which terms hold or can be made to hold a step or two ahead.
"""

from __future__ import annotations

from collections import deque
from collections.abc import Iterable, KeysView, Mapping

from skinnerlab.language.predicate import Predicate
from skinnerlab.language.term import TemporalTag, Term

__all__ = ["WorkingMemory"]


_NOW, _PREV, _PAST, _FUT = TemporalTag.NOW, TemporalTag.PREV, TemporalTag.PAST, TemporalTag.FUT


class WorkingMemory:
    """The last few steps of what the subject perceived and did, with per-kind persistence."""

    def __init__(self, persistence: Mapping[str, int], default_persistence: int) -> None:
        self.persistence = dict(persistence)
        self.default_persistence = default_persistence
        self.depth = max([default_persistence, *self.persistence.values(), 2]) + 3
        # history[0] is the present step; each entry is the set of predicates true at that step.
        self.history: deque[frozenset[Predicate]] = deque(maxlen=self.depth)
        self.actions: deque[Predicate | None] = deque(maxlen=self.depth)
        self._keep: dict[Predicate, int] = {}
        self._terms: dict[Predicate, tuple[Term, Term, Term, Term]] = {}
        self._ages: dict[Predicate, tuple[int, ...]] | None = None  # rebuilt after each change

    def keep(self, predicate: Predicate) -> int:
        """How many steps ``predicate`` stays retrievable after it was last true."""
        steps = self._keep.get(predicate)
        if steps is None:
            steps = self._keep[predicate] = self.persistence.get(predicate.name, self.default_persistence)
        return steps

    def terms(self, predicate: Predicate) -> tuple[Term, Term, Term, Term]:
        """The predicate's four temporal terms (now, prev, past, fut), made once."""
        found = self._terms.get(predicate)
        if found is None:
            found = self._terms[predicate] = (
                Term(predicate, _NOW),
                Term(predicate, _PREV),
                Term(predicate, _PAST),
                Term(predicate, _FUT),
            )
        return found

    # -- recording ------------------------------------------------------------------------------

    def perceive(self, predicates: Iterable[Predicate]) -> None:
        """Start a new step with what is true now (sensory and internal predicates)."""
        self.history.appendleft(frozenset(predicates))
        self.actions.appendleft(None)
        self._ages = None

    def note(self, predicate: Predicate) -> None:
        """Add a predicate to the present step (an internal one, once it is known)."""
        self.history[0] = self.history[0] | {predicate}
        self._ages = None

    def act(self, action: Predicate | None) -> None:
        """Record the action taken at the present step."""
        self.actions[0] = action
        if action is not None:
            self.history[0] = self.history[0] | {action}
            self._ages = None

    # -- reading --------------------------------------------------------------------------------

    def at(self, age: int) -> frozenset[Predicate]:
        """What was true ``age`` steps ago (empty beyond memory)."""
        return self.history[age] if age < len(self.history) else frozenset()

    def _index(self) -> dict[Predicate, tuple[int, ...]]:
        """Each remembered predicate's ages, youngest first; built once per change of the memory."""
        ages = self._ages
        if ages is None:
            found: dict[Predicate, list[int]] = {}
            keep = self.keep
            for age, predicates in enumerate(self.history):
                for item in predicates:
                    if age <= keep(item):
                        found.setdefault(item, []).append(age)
            ages = self._ages = {item: tuple(values) for item, values in found.items()}
        return ages

    def ages(self, predicate: Predicate) -> tuple[int, ...]:
        """The ages, youngest first, at which ``predicate`` was true and is still remembered."""
        return self._index().get(predicate, ())

    def remembered_now(self) -> KeysView[Predicate]:
        """Every predicate with a retrievable age."""
        return self._index().keys()

    def age_of(self, predicate: Predicate, *, since: int = 0) -> int | None:
        """The age of the latest step, at ``since`` steps ago or earlier, at which ``predicate`` was
        true and is still retrievable; None if there is none."""
        for age in self.ages(predicate):
            if age >= since:
                return age
        return None

    def retrievable(self, predicate: Predicate, age: int) -> bool:
        """Whether ``predicate`` was true exactly ``age`` steps ago and is still remembered."""
        return age in self.ages(predicate)

    def retrospective_terms(self, location: str = "AT") -> set[Term]:
        """The terms that held at the previous step ``t = T−1``, seen from now (Amb-2).

        ``p`` (now) if p was true at T−1, ``p:prev`` if at T−2, ``p:past`` if at T−2 or earlier
        and still remembered, and ``AT(x):fut`` if AT(x) is true now (``:fut`` only for AT, whose
        future the subject controls).
        """
        history = self.history
        if len(history) < 2:
            return set()
        found: set[Term] = set()
        for predicate in history[1]:
            if self.keep(predicate) >= 1:
                found.add(self.terms(predicate)[0])
        if len(history) > 2:
            for predicate in history[2]:
                if self.keep(predicate) >= 2:
                    terms = self.terms(predicate)
                    found.add(terms[1])
                    found.add(terms[2])
            for age in range(3, len(history)):
                for predicate in history[age]:
                    if age <= self.keep(predicate):
                        found.add(self.terms(predicate)[2])
        for predicate in history[0]:
            if predicate.name == location:
                found.add(self.terms(predicate)[3])
        return found
