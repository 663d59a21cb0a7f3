"""Action selection (§2.5): find predictors the subject can satisfy by acting now, best reinforcer first.

A predictor applies when every term holds, or can be made to hold, with one action now; a goal of
the chain is preferred by its level (water before the pump before the light, §2.5). Terms are
aligned at an evaluation time ``T+d`` for ``d = 0 .. lookahead``: with ``d = 1`` the action taken
now fills a ``:prev`` slot, and with ``d = 2`` one further ``GOTO`` may be planned, as the shuttling
of Figure 5 (steps 2981-2982) requires (docs/model.md R12). Terms about steps after now are
checked against working memory at decision time (a state true now is taken to persist), except the
subject's place, which follows its moves. ``CAN`` goals are pursued only when a predictor of
another goal is blocked because its action is not available here (§2.5): the request is
marked ``[req by N]``.
"""

from __future__ import annotations

from collections.abc import Collection, Iterable, KeysView
from dataclasses import dataclass
from typing import NamedTuple

from skinnerlab.language.conjunction import Conjunction
from skinnerlab.language.predicate import Predicate
from skinnerlab.language.term import TemporalTag
from skinnerlab.subjects.skinnerbot.working_memory import WorkingMemory

__all__ = ["Candidate", "Moment", "Planner", "Rule", "all_in"]

_ACTION, _PLACE, _SENSE = 0, 1, 2
_OFFSET = {TemporalTag.NOW: 0, TemporalTag.PREV: -1, TemporalTag.FUT: 1}
_STAY = Predicate("STAY", "here")  # placeholder: any action that does not move the subject
_FREE = Predicate("FREE", "any")  # placeholder: no action needed, the terms hold whatever it does


@dataclass(eq=False, slots=True)
class Rule:
    """What selection needs of a predictor: its id, goal, level, merit and conjunction."""

    id: int
    goal: Predicate
    level: int
    merit: float
    conjunction: Conjunction


class Candidate(NamedTuple):
    """An action a predictor asks for, with what ranks it."""

    action: Predicate
    rule: Rule
    level: int
    requested_by: Rule | None
    ahead: int


def all_in(items: tuple[Predicate, ...], within: Collection[Predicate]) -> bool:
    """Whether each of ``items`` (a predictor's prerequisites, one or two) is in ``within`` (a
    plain loop over a tuple: compiled, all() over a generator would make a generator object each
    call)."""
    for item in items:  # noqa: SIM110
        if item not in within:
            return False
    return True


class Moment:
    """What planning reads of the present step, gathered once per step (a plain class: compiled,
    its fields are read at C speed in the per-predictor loop)."""

    __slots__ = ("ages", "available", "here", "now", "remembered")

    def __init__(
        self,
        now: frozenset[Predicate],
        ages: dict[Predicate, list[int]],
        remembered: KeysView[Predicate],
        here: str,
        available: frozenset[Predicate],
    ) -> None:
        self.now = now  # true at the present step
        self.ages = ages  # each remembered predicate's ages, youngest first
        self.remembered = remembered  # every predicate with a retrievable age: the keys of ``ages``
        self.here = here  # the subject's place
        self.available = available  # the actions it can take now

    @classmethod
    def of(cls, memory: WorkingMemory, here: str, available: frozenset[Predicate]) -> Moment:
        return cls(memory.at(0), memory.index(), memory.remembered_now(), here, available)


class Planner:
    """Decides, for one predictor and the present step, which action (if any) it asks for."""

    def __init__(self, actions: Iterable[Predicate], lookahead: int, move: str = "GOTO", place: str = "AT") -> None:
        self.actions = frozenset(actions)
        self.lookahead = lookahead
        self.move = move
        self.place = place
        self._compiled: dict[Conjunction, tuple[tuple[Predicate, int | None, int], ...]] = {}
        self._prerequisites: dict[Conjunction, tuple[frozenset[Predicate], frozenset[Predicate]]] = {}
        self._reach: dict[Conjunction, int] = {}  # the largest alignment d at which it can hold

    def _terms(self, conjunction: Conjunction) -> tuple[tuple[Predicate, int | None, int], ...]:
        compiled = self._compiled.get(conjunction)
        if compiled is None:
            self._compile(conjunction)
            compiled = self._compiled[conjunction]
        return compiled

    def _compile(self, conjunction: Conjunction) -> None:
        # each term as (predicate, step offset of its tag or None for :past, kind)
        compiled = self._compiled[conjunction] = tuple(
            (
                term.predicate,
                _OFFSET.get(term.tag),
                _ACTION
                if term.predicate in self.actions or term.predicate.name == self.move
                else _PLACE
                if term.predicate.name == self.place
                else _SENSE,
            )
            for term in conjunction.terms
        )
        limits = [
            _latest(kind, predicate.name == self.move) - offset
            for predicate, offset, kind in compiled
            if offset is not None
        ]
        self._reach[conjunction] = min([self.lookahead, *limits])
        # a stimulus at :now or :fut must be true now, at any alignment (in look-ahead the present is
        # assumed to persist); one at :prev or :past must be in memory now, at some age
        self._prerequisites[conjunction] = (
            frozenset(p for p, offset, kind in compiled if kind == _SENSE and offset is not None and offset >= 0),
            frozenset(p for p, offset, kind in compiled if kind == _SENSE and (offset is None or offset < 0)),
        )

    def reach(self, conjunction: Conjunction) -> int:
        """The largest alignment ``d``, up to the look-ahead, at which every term of the predictor
        can still hold (below 0: none); planning stops there."""
        self._terms(conjunction)
        return self._reach[conjunction]

    def prerequisites(self, conjunction: Conjunction) -> tuple[frozenset[Predicate], frozenset[Predicate]]:
        """The stimuli a predictor needs true now, and those it needs remembered (at any age),
        whatever the plan: a quick test that rejects most predictors before planning."""
        self._terms(conjunction)
        return self._prerequisites[conjunction]

    def plan(
        self, conjunction: Conjunction, memory: WorkingMemory, here: str, available: frozenset[Predicate]
    ) -> tuple[Predicate | None, Predicate | None, int]:
        """``(action, blocked, d)``: the available action the predictor asks for at the smallest
        alignment ``d``, or else the unavailable action that blocks it (an impasse), or neither.

        A predictor that already holds without any action asks for nothing.
        """
        return self.plan_at(conjunction, Moment.of(memory, here, available))

    def plan_at(self, conjunction: Conjunction, moment: Moment) -> tuple[Predicate | None, Predicate | None, int]:
        """:meth:`plan` at a moment gathered once for the step's predictors."""
        needed, recalled = self.prerequisites(conjunction)
        if not needed <= moment.now or not moment.remembered >= recalled:  # the view's own test, not reflected
            return None, None, 0
        return self.plan_checked(conjunction, moment)

    def plan_checked(self, conjunction: Conjunction, moment: Moment) -> tuple[Predicate | None, Predicate | None, int]:
        """:meth:`plan_at` for a predictor whose :meth:`prerequisites` the caller has checked already."""
        now, index, here, available = moment.now, moment.ages, moment.here, moment.available
        terms = self._terms(conjunction)
        blocked: Predicate | None = None
        for d in range(self._reach[conjunction] + 1):
            action = self._solve(terms, d, index, now, here)
            if action is None:
                continue
            if action is _FREE:
                if d == 0:
                    return None, None, 0  # satisfied already: it fires whatever the subject does
                continue
            if action is _STAY:
                stay = Predicate(self.move, here)
                if stay in available:
                    return stay, None, d
                still = next((a for a in sorted(available) if a.name != self.move), None)
                if still is not None:
                    return still, None, d
                continue
            if action in available:
                return action, None, d
            if blocked is None:
                blocked = action
        return None, blocked, 0

    def _solve(
        self,
        terms: tuple[tuple[Predicate, int | None, int], ...],
        d: int,
        index: dict[Predicate, list[int]],
        now: frozenset[Predicate],
        here: str,
    ) -> Predicate | None:
        """The action now that makes every term hold at ``T+d``: ``_STAY`` if it must not move,
        ``_FREE`` if no action is needed, None if none will do. ``index`` is working memory's
        ages of each remembered predicate, youngest first."""
        act_now: Predicate | None = None
        act_next: Predicate | None = None
        place_next: str | None = None
        place_after: str | None = None
        for predicate, offset, kind in terms:
            if offset is None:  # :past
                # true at some step before T+d: remembered, or made true now (action) or at T+1 (place)
                since = 1 if kind == _ACTION or d == 0 else 0
                ages = index.get(predicate)
                if ages and ages[-1] >= since:  # its oldest remembered age is late enough
                    continue
                if kind == _ACTION and d >= 1:
                    if act_now is not None and act_now is not predicate:
                        return None
                    act_now = predicate
                elif kind == _PLACE and d >= 2:
                    if place_next is not None and place_next != predicate.argument:
                        return None
                    place_next = str(predicate.argument)
                else:
                    return None
                continue
            j = d + offset
            if j < 0:
                if -j not in index.get(predicate, ()):
                    return None
            elif j == 0:
                if kind == _ACTION:
                    if act_now is not None and act_now is not predicate:
                        return None
                    act_now = predicate
                elif predicate not in now:
                    return None
            elif j == 1:
                if kind == _ACTION:
                    if predicate.name != self.move or (act_next is not None and act_next is not predicate):
                        return None
                    act_next = predicate
                elif kind == _PLACE:
                    if place_next is not None and place_next != predicate.argument:
                        return None
                    place_next = str(predicate.argument)
                elif predicate not in now:
                    return None
            elif j == 2 and kind == _PLACE:
                if place_after is not None and place_after != predicate.argument:
                    return None
                place_after = str(predicate.argument)
            elif j == 2 and kind == _SENSE and predicate in now:
                continue
            else:
                return None
        if act_next is not None and place_after is not None and act_next.argument != place_after:
            return None
        if place_next is not None:
            if act_now is None:
                act_now = _STAY if place_next == here else Predicate(self.move, place_next)
            elif act_now.name == self.move:
                if act_now.argument != place_next:
                    return None
            elif place_next != here:
                return None
        if act_now is None:
            # Only a later move is needed: make it now and stay, which keeps the plan (a rat that
            # hears the pump goes to the dispenser at once).
            if d == 1 and act_next is not None:
                return act_next
            if d == 1 and place_after is not None:
                return _STAY if place_after == here else Predicate(self.move, place_after)
            if act_next is not None or place_after is not None:
                return None  # only moves two steps on would be needed: nothing to do now
            return _FREE
        return act_now


def _latest(kind: int, move: bool) -> int:
    """The latest step after now (``j = d + offset``) at which :meth:`Planner._solve` can make a
    term of this kind hold: an action only now (a move also at the next step), a place or a
    stimulus up to two steps on. A term with tag offset ``o`` thus caps the alignment at
    ``d <= latest - o``; beyond that, solving is futile."""
    if kind == _ACTION:
        return 1 if move else 0
    return 2
