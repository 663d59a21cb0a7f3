"""Working memory: time-labelled predicates that fade, and the temporal predicates derived from it
(§2.2, Tables 1 and 2).

Each step's sensory and action predicates are kept with their time. A predicate stays retrievable
while its age since it was *last* true is within its kind's persistence (AT and GOTO 2 steps, SEE
and HEAR 6, PRESS 8; docs/model.md R1: the only reading that fits Figure 5). The learner reads
it two ways: retrospectively, which terms held at the previous step ``t = T−1`` (``:fut`` meaning
true now, ``:prev`` at ``T−2``, ``:past`` at some earlier step still remembered; docs/model.md R2), and for
action selection, which terms hold or can be made to hold a step or two ahead.
"""

from __future__ import annotations

from collections import deque
from collections.abc import Iterable, KeysView, Mapping

from skinnerlab.language.predicate import Predicate
from skinnerlab.language.term import TemporalTag, Term

__all__ = ["WorkingMemory"]


_NOW, _PREV, _PAST, _FUT = TemporalTag.NOW, TemporalTag.PREV, TemporalTag.PAST, TemporalTag.FUT
_NO_TERMS: set[Term] = set()  # the terms of a name no fact has (never changed)


class _Fact:
    """A predicate with its name, its persistence and its four temporal terms (a plain class:
    compiled, its fields are read at C speed in the per-step loops)."""

    __slots__ = ("fut", "keep", "name", "now", "past", "predicate", "prev")

    def __init__(self, predicate: Predicate, keep: int) -> None:
        self.predicate = predicate
        self.name = predicate.name
        self.keep = keep
        self.now = Term(predicate, _NOW)
        self.prev = Term(predicate, _PREV)
        self.past = Term(predicate, _PAST)
        self.fut = Term(predicate, _FUT)


class WorkingMemory:
    """The last few steps of what the subject perceived and did, with per-kind persistence."""

    def __init__(self, persistence: Mapping[str, int], default_persistence: int) -> None:
        self.persistence = dict(persistence)
        self.default_persistence = default_persistence
        self.depth = max([default_persistence, *self.persistence.values(), 2]) + 3
        # history[0] is the present step; each entry is the set of predicates true at that step.
        self.history: deque[frozenset[Predicate]] = deque(maxlen=self.depth)
        self.actions: deque[Predicate | None] = deque(maxlen=self.depth)
        # each step's predicates again, as their facts, in the same order, the present first (the
        # per-step loops read these instead of looking each predicate up; a list, which compiled
        # code indexes at C speed, where a deque's items are looked up generically)
        self._steps: list[tuple[_Fact, ...]] = []
        self._facts: dict[Predicate, _Fact] = {}
        self._terms_named: dict[str, set[Term]] = {}  # the terms of every fact made, by predicate name
        self._ages: dict[Predicate, list[int]] | None = None  # rebuilt once per step
        self._oldest = 0  # the largest persistence of any fact made: no older step is remembered

    def _fact(self, predicate: Predicate) -> _Fact:
        """What working memory needs of a predicate, made once: its persistence and its terms."""
        fact = self._facts.get(predicate)
        if fact is None:
            keep = self.persistence.get(predicate.name, self.default_persistence)
            fact = self._facts[predicate] = _Fact(predicate, keep)
            self._oldest = max(self._oldest, keep)
            named = self._terms_named.setdefault(fact.name, set())
            named.update((fact.now, fact.prev, fact.past, fact.fut))
        return fact

    def keep(self, predicate: Predicate) -> int:
        """How many steps ``predicate`` stays retrievable after it was last true."""
        return self._fact(predicate).keep

    # -- recording ------------------------------------------------------------------------------

    def perceive(self, predicates: Iterable[Predicate]) -> None:
        """Start a new step with what is true now (sensory and internal predicates)."""
        present = frozenset(predicates)
        self.history.appendleft(present)
        steps = self._steps
        steps.insert(0, tuple([self._fact(predicate) for predicate in present]))
        if len(steps) > self.depth:
            steps.pop()
        self.actions.appendleft(None)
        self._ages = None

    def note(self, predicate: Predicate) -> None:
        """Add a predicate to the present step (an internal one, once it is known)."""
        self._add_now(predicate)

    def act(self, action: Predicate | None) -> None:
        """Record the action taken at the present step."""
        self.actions[0] = action
        if action is not None:
            self._add_now(action)

    def replace_action(self, action: Predicate) -> None:
        """Record ``action`` instead of the action already recorded at the present step."""
        previous = self.actions[0]
        if previous is not None:
            self._set_present(self.history[0] - {previous})
            self._ages = None
        self.act(action)

    def _add_now(self, predicate: Predicate) -> None:
        present = self.history[0]
        if predicate in present:
            return
        self._set_present(present | {predicate})
        ages = self._ages
        if ages is not None:  # age 0 is within every persistence: extend the index, do not rebuild it
            ages[predicate] = [0, *ages.get(predicate, ())]

    def _set_present(self, present: frozenset[Predicate]) -> None:
        self.history[0] = present
        self._steps[0] = tuple([self._fact(predicate) for predicate in present])  # in the new set's order

    # -- reading --------------------------------------------------------------------------------

    def at(self, age: int) -> frozenset[Predicate]:
        """What was true ``age`` steps ago (empty beyond memory)."""
        return self.history[age] if age < len(self.history) else frozenset()

    def index(self) -> dict[Predicate, list[int]]:
        """Each remembered predicate's ages, youngest first (read-only, lists and all): built once
        per step, the lookup table of action selection's per-predictor loop."""
        ages = self._ages
        if ages is None:
            ages = self._ages = {}
            steps = self._steps
            for age in range(min(len(steps), self._oldest + 1)):  # older steps hold nothing remembered
                for fact in steps[age]:
                    if age <= fact.keep:
                        found = ages.get(fact.predicate)
                        if found is None:
                            ages[fact.predicate] = [age]
                        else:
                            found.append(age)
        return ages

    def ages(self, predicate: Predicate) -> tuple[int, ...]:
        """The ages, youngest first, at which ``predicate`` was true and is still remembered."""
        return tuple(self.index().get(predicate, ()))

    def remembered_now(self) -> KeysView[Predicate]:
        """Every predicate with a retrievable age: a view of :meth:`index`'s keys (a set's tests, no set made)."""
        return self.index().keys()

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

    def retrospective_terms(self, location: str = "AT", leave_out: str = "") -> set[Term]:
        """The terms that held at the previous step ``t = T−1``, seen from now (docs/model.md R2).

        ``p`` (now) if p was true at T−1, ``p:prev`` if at T−2, ``p:past`` if at T−2 or earlier
        and still remembered, and ``AT(x):fut`` if AT(x) is true now (``:fut`` only for AT, whose
        future the subject controls). With ``leave_out``, the terms of predicates of that name are
        left out (the learner's own CAN goals), the others collected again in the order of the
        whole set, which is the order every later pass sees.
        """
        steps = self._steps
        if len(steps) < 2:
            return set()
        found: set[Term] = set()
        for fact in steps[1]:
            if fact.keep >= 1:
                found.add(fact.now)
        if len(steps) > 2:
            for fact in steps[2]:
                if fact.keep >= 2:
                    found.add(fact.prev)
                    found.add(fact.past)
            for age in range(3, min(len(steps), self._oldest + 1)):  # no fact is kept longer
                for fact in steps[age]:
                    if age <= fact.keep:
                        found.add(fact.past)
        for fact in steps[0]:
            if fact.name == location:
                found.add(fact.fut)
        if not leave_out:
            return found
        left_out = self._terms_named.get(leave_out) or _NO_TERMS
        return {term for term in found if term not in left_out}
