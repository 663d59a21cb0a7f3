"""The acting half of the skinnerbot, shared by the learner and the fixed predictor set (§2.2, §2.5, §3.1).

Each step the subject perceives, adds its internal predicates (the CAN goals it can pursue now and
``NOT(reinforced)``), counts which of its predictors applied at the step that just ended and whether
their reinforcer followed (their merit, §2.6), and acts on the best predictor it can satisfy, the
most basic goal first, or at random when clueless (§2.5). What it learns from the count is left to
the hooks :meth:`Acting._tabulate`, :meth:`Acting._false_alarm`, :meth:`Acting._reinforced` and
:meth:`Acting._impasse`, which do nothing here: a fixed set learns nothing (:mod:`.fixed`); the
learner fills them in (:mod:`.skinnerbot`).
"""

from __future__ import annotations

import random
from typing import Generic, TypeVar

from mypy_extensions import mypyc_attr

from skinnerlab.language.conjunction import Conjunction
from skinnerlab.language.predicate import Predicate
from skinnerlab.language.term import TemporalTag, Term
from skinnerlab.parameters import PredictorsParameters, SkinnerbotParameters
from skinnerlab.records import PredictorRecord, Record, ReinforcerRecord
from skinnerlab.subjects.skinnerbot.conjunctions import ConjunctionRegistry
from skinnerlab.subjects.skinnerbot.predictor import LivePredictor
from skinnerlab.subjects.skinnerbot.reinforcer import Kind, ReinforcerState
from skinnerlab.subjects.skinnerbot.selection import Moment, Planner, all_in
from skinnerlab.subjects.skinnerbot.working_memory import WorkingMemory
from skinnerlab.subjects.subject import Decision, Observation, Subject, SubjectContext

__all__ = ["CAN", "INTERNAL", "MOVE", "NOT_REINFORCED", "PLACE", "Acting"]

#: True when no reinforcer is in working memory: it marks the start of a trial (§3.1).
NOT_REINFORCED = Predicate("NOT", "reinforced")
#: The CAN goal of an action, ``CAN(PRESS(bar))`` (§2.4).
CAN = "CAN"
#: The subject's place, ``AT(x)``, the one state whose future it controls.
PLACE = "AT"
#: A move, ``GOTO(x)``, which makes ``AT(x)`` true at the next step.
MOVE = "GOTO"
#: The names of the subject's own predicates, never stimuli.
INTERNAL = (CAN, "NOT")

#: The parameters of the subject: the learner's, or the fixed set's (the fields read here are in both).
P = TypeVar("P", bound=SkinnerbotParameters | PredictorsParameters)

#: A candidate action of selection, ranked by its first five fields: (-merit, requested?,
#: look-ahead, -helper merit, id, action, predictor, requester). A plain tuple: one is made per
#: applicable predictor per step.
_Candidate = tuple[float, int, int, float, int, Predicate, LivePredictor, LivePredictor | None]


def _best_ranked(candidates: list[_Candidate]) -> list[_Candidate]:
    """The candidates of the best rank (the first four fields, compared in turn as tuples are),
    by id: as a stable sort of them all by their five ranks would list them first."""
    tied = [candidates[0]]
    best = candidates[0]
    for candidate in candidates[1:]:
        # (-merit, requested?, look-ahead, -helper merit) against the best so far
        if candidate[0] != best[0]:
            better = candidate[0] < best[0]
        elif candidate[1] != best[1]:
            better = candidate[1] < best[1]
        elif candidate[2] != best[2]:
            better = candidate[2] < best[2]
        elif candidate[3] != best[3]:
            better = candidate[3] < best[3]
        else:
            tied.append(candidate)
            continue
        if better:
            tied, best = [candidate], candidate
    if len(tied) > 1:
        tied.sort(key=_identifier)
    return tied


def _identifier(candidate: _Candidate) -> int:
    """The id of a candidate's predictor, the last of its ranks."""
    return candidate[4]


@mypyc_attr(allow_interpreted_subclasses=True)  # compiled (setup.py), and open to subclasses in Python
class Acting(Subject, Generic[P]):
    """A subject that acts on its predictors: working memory, known reinforcers, selection (§2.5)."""

    # Readings that only the learner's parameters vary; a fixed set keeps these.
    #: A requested CAN goal ranks at the requester's merit times the helper's, times this (§2.5; docs/model.md R14).
    _request_discount: float = 1.0
    #: Only primary reinforcers in working memory make NOT(reinforced) false (docs/model.md R4).
    _only_primary: bool = False
    #: A stimulus reinforcer counts as received on every step it is present, not only at onset (docs/model.md R23).
    _while_present: bool = False
    #: The recent window of applications each predictor keeps (§2.1.2; docs/model.md R11).
    _window: int = 10

    def __init__(self, context: SubjectContext, rng: random.Random, parameters: P) -> None:
        super().__init__(context, rng)
        self.parameters: P = parameters
        self.memory = WorkingMemory(parameters.persistence, parameters.default_persistence)
        self.registry = ConjunctionRegistry()
        self.actions = frozenset(context.actions)
        self.planner = Planner(self.actions, parameters.lookahead, MOVE, PLACE)
        self.reinforcers: dict[Predicate, ReinforcerState] = {}
        self.by_conjunction: dict[Conjunction, list[LivePredictor]] = {}
        self.next_id = 1
        self._events: list[Record] = []
        self._t = 0
        self._can_goals: dict[Predicate, Predicate] = {}  # action → CAN(action)
        self._orders: dict[frozenset[Predicate], list[Predicate]] = {}  # available actions, sorted
        self._available: dict[tuple[Predicate, ...], frozenset[Predicate]] = {}  # the same, as a set
        # each CAN goal's applicable predictors this step, planned once however many request it
        self._helper_plans: dict[Predicate, list[tuple[LivePredictor, Predicate, int]]] = {}
        for predicate in sorted(context.primary_reinforcers):
            self._acquire(predicate, 0, "primary", 0, reason="primary")

    # -- what it knows ----------------------------------------------------------------------------

    def _acquire(
        self, predicate: Predicate, level: int, kind: Kind, t: int, reason: str, *, record: bool = True
    ) -> ReinforcerState:
        """Know ``predicate`` as a reinforcer from step ``t`` on, with its tables counting from now."""
        own = frozenset({Term(predicate, TemporalTag.NOW), Term(predicate, TemporalTag.FUT)})
        state = ReinforcerState(predicate, level, kind, t, own)
        state.start_counting(self.registry)
        self.reinforcers[predicate] = state
        if record and kind != "primary":
            self._events.append(
                ReinforcerRecord.model_construct(
                    t=t, event="acquired", reinforcer=str(predicate), level=level, reason=reason
                )
            )
        return state

    def _new_predictor(
        self,
        reinforcer: ReinforcerState,
        conjunction: Conjunction,
        t: int,
        identifier: int | None = None,
        reason: str = "",
        *,
        record: bool = True,
    ) -> LivePredictor:
        """A predictor ``reinforcer ← conjunction`` from step ``t`` on (the next free id by default)."""
        ident = identifier if identifier is not None else self.next_id
        self.next_id = max(self.next_id, ident) + 1
        predictor = LivePredictor(ident, reinforcer, conjunction, t, self._window)
        needed, recalled = self.planner.prerequisites(conjunction)
        predictor.prerequisites = tuple(needed), tuple(recalled)  # tested item by item each step (_best)
        reinforcer.predictors.append(predictor)
        self.by_conjunction.setdefault(conjunction, []).append(predictor)
        self.registry.watch(conjunction)
        if record:
            self._events.append(predictor.record(t, "created", reason))
        return predictor

    def events(self) -> list[Record]:
        events, self._events = self._events, []
        return events

    def snapshot(self, t: int) -> list[PredictorRecord]:
        return [
            predictor.record(t, "snapshot")
            for reinforcer in self.reinforcers.values()
            for predictor in reinforcer.predictors
        ]

    def predictors(self) -> list[LivePredictor]:
        """The live predictors, in order of creation."""
        found = [p for reinforcer in self.reinforcers.values() for p in reinforcer.predictors]
        return sorted(found, key=lambda p: p.id)

    # -- one step ---------------------------------------------------------------------------------

    def act(self, observation: Observation) -> Decision:
        t = observation.t
        self._t = t
        memory = self.memory
        available = self._available.get(observation.available)
        if available is None:  # made once for each tuple of actions the box offers
            available = self._available[observation.available] = frozenset(observation.available)
        internal = [
            state.predicate
            for state in self.reinforcers.values()
            if state.kind == "can" and state.predicate.argument in available
        ]
        internal.sort()
        memory.perceive((*observation.percepts, *internal))
        if self._not_reinforced():
            memory.note(NOT_REINFORCED)
            internal.append(NOT_REINFORCED)
        if len(memory.history) >= 2:
            self._count(t, observation)
        here = next((str(p.argument) for p in observation.percepts if p.name == PLACE), "")
        decision = self._select(available, here, tuple(internal))
        memory.act(decision.action)
        return decision

    def _not_reinforced(self) -> bool:
        """No reinforcer (CAN goals aside; or, by choice, no primary one) is in working memory (docs/model.md R4)."""
        only_primary = self._only_primary
        remembered = self.memory.index()
        for state in self.reinforcers.values():
            if state.kind == "can" or (only_primary and state.kind != "primary"):
                continue
            if state.predicate in remembered:
                return False
        return True

    def _received(self, observation: Observation) -> list[ReinforcerState]:
        """The reinforcers that arrived now, in the order they are known: primary ones when
        delivered, stimuli at onset (or while present, by choice), CAN goals while the action is
        available (docs/model.md R23)."""
        memory, delivered, while_present = self.memory, observation.reinforcers, self._while_present
        now, before = memory.at(0), memory.at(1)
        received = []
        for state in self.reinforcers.values():
            predicate, kind = state.predicate, state.kind
            if kind == "primary":
                if predicate in delivered:
                    received.append(state)
            elif predicate in now and (kind == "can" or while_present or predicate not in before):
                received.append(state)
        return received

    def _count(self, t: int, observation: Observation) -> None:
        """Count the step that just ended: the conjunctions that held, the reinforcers that
        followed, and each predictor that applied, a success or a false alarm (§2.3, §2.6)."""
        terms = self.memory.retrospective_terms(PLACE, leave_out=CAN)
        registry = self.registry
        singles = registry.count(terms)
        received = self._received(observation)
        got = {state.predicate for state in received}
        if received:
            self._tabulate(received, singles)
        successes: dict[Predicate, list[LivePredictor]] = {}
        by_conjunction = self.by_conjunction
        for conjunction in registry.watched_now():  # the satisfied conjunctions that predictors use
            for predictor in tuple(by_conjunction.get(conjunction, ())):
                # the predictor's antecedent held: count it (inline: this is the hot loop)
                state = predictor.reinforcer
                success = state.predicate in got
                predictor.applications += 1
                predictor.recent.append(success)
                if success:
                    predictor.successes += 1
                    successes.setdefault(state.predicate, []).append(predictor)
                else:
                    state.false_alarm_since_reward = True
                    self._false_alarm(predictor, t)
        if received:
            self._reinforced(received, successes, singles, t)

    # -- where learning hooks in (a fixed set learns nothing) -------------------------------------

    def _tabulate(self, received: list[ReinforcerState], singles: list[Conjunction]) -> None:
        """Count, in the tables of each reinforcer that arrived, the conjunctions that held (§2.3):
        ``singles`` are the one-term ones; the registry's last count numbers them all."""

    def _false_alarm(self, predictor: LivePredictor, t: int) -> None:
        """``predictor`` applied (counted already) and its reinforcer did not follow (§2.6, §2.1.2)."""

    def _reinforced(
        self,
        received: list[ReinforcerState],
        successes: dict[Predicate, list[LivePredictor]],
        singles: list[Conjunction],
        t: int,
    ) -> None:
        """The reinforcers that arrived, each with its predictors that foretold it (§2.3, §2.4, §2.6)."""

    def _impasse(
        self, goal: Predicate, known: ReinforcerState | None, level: int, requester: LivePredictor
    ) -> ReinforcerState | None:
        """The CAN goal ``goal`` a level-``level`` predictor requests: ``known`` (None if it is not
        a goal yet, or at a level above ``level + 1``), as it stands; the learner acquires it or
        moves it up (§2.4)."""
        return known

    # -- acting (§2.5) ----------------------------------------------------------------------------

    def _select(self, available: frozenset[Predicate], here: str, internal: tuple[Predicate, ...]) -> Decision:
        """The action of the best predictor that can be satisfied now, or a random one (§2.5), saying which:
        an exploration draw (``exploration``), no predictor it can satisfy (``clueless``), a predictor of the
        action's own goal (``predictor``) or of a CAN goal another predictor requested (``request``)."""
        # Decision's fields in order (action, predictor, requested_by, internal, stop, chosen):
        # passed by position, a NamedTuple is made a third faster than by keyword, once a step
        if not available:
            return Decision(None, None, None, internal, False, "idle")
        exploration = self.parameters.exploration
        if exploration > 0 and self.rng.random() < exploration:
            return Decision(self._any_of(available), None, None, internal, False, "exploration")
        chosen = self._best(available, here)
        if chosen is None:
            return Decision(self._any_of(available), None, None, internal, False, "clueless")
        action, predictor, requester = chosen
        if requester is None:
            return Decision(action, predictor.id, None, internal, False, "predictor")
        return Decision(action, predictor.id, requester.id, internal, False, "request")

    def _any_of(self, available: frozenset[Predicate]) -> Predicate:
        """An action at random (exploring, or clueless), drawn in a fixed order for reproducibility."""
        options = self._orders.get(available)
        if options is None:  # sorted once for each set of actions the box offers
            options = self._orders[available] = sorted(available)
        return options[self.rng.randrange(len(options))]

    def _best(
        self, available: frozenset[Predicate], here: str
    ) -> tuple[Predicate, LivePredictor, LivePredictor | None] | None:
        """The action of the best applicable predictor: the most basic goal first (§2.5; docs/model.md R14); within a
        goal's level, the most reliable predictor (a requested CAN goal ranks by its requester's
        merit times its own, discounted, R14), then a direct action before a requested one, then
        the least look-ahead."""
        planner = self.planner
        moment = Moment.of(self.memory, here, available)
        now, remembered = moment.now, moment.remembered
        self._helper_plans = {}
        goals: dict[int, list[ReinforcerState]] = {}
        for state in self.reinforcers.values():
            if state.kind != "can" and state.predictors:
                goals.setdefault(state.level, []).append(state)
        for level in sorted(goals):
            candidates: list[_Candidate] = []
            for state in goals[level]:
                for predictor in state.predictors:
                    needed, recalled = predictor.prerequisites
                    if not (all_in(needed, now) and all_in(recalled, remembered)):
                        continue  # a stimulus it needs is absent: no plan can satisfy it
                    action, block, ahead = planner.plan_checked(predictor.conjunction, moment)
                    if action is not None:
                        rank = -predictor.merit
                        candidates.append((rank, 0, ahead, rank, predictor.id, action, predictor, None))
                    elif block is not None:
                        candidates.extend(self._requests(predictor, block, level, moment))
            if candidates:
                tied = _best_ranked(candidates)
                chosen = tied[0] if len(tied) == 1 else tied[self.rng.randrange(len(tied))]
                return chosen[5], chosen[6], chosen[7]
        return None

    def _requests(self, requester: LivePredictor, action: Predicate, level: int, moment: Moment) -> list[_Candidate]:
        """A blocked predictor requests the CAN goal of its missing action (§2.4-§2.5): the goal's
        applicable predictors, ranked by the chain's merit."""
        if action not in self.actions:
            return []  # an impasse is an action the subject has but cannot take here (§2.4)
        goal = self._can_goals.get(action)
        if goal is None:
            goal = self._can_goals[action] = Predicate(CAN, action)
        helpers = self.reinforcers.get(goal)
        if helpers is None or helpers.level > level + 1:
            helpers = self._impasse(goal, helpers, level, requester)
            if helpers is None:
                return []
        plans = self._helper_plans.get(goal)
        if plans is None:  # planned once per step, however many predictors request the goal
            plans = self._helper_plans[goal] = []
            for helper in helpers.predictors:
                helped, _, ahead = self.planner.plan_at(helper.conjunction, moment)
                if helped is not None:
                    plans.append((helper, helped, ahead))
        discount = self._request_discount
        # the chain's worth: the requester's merit, times the helper's, discounted for the extra
        # step a request needs before the requester can act
        return [
            (-requester.merit * helper.merit * discount, 1, ahead, -helper.merit, helper.id, helped, helper, requester)
            for helper, helped, ahead in plans
        ]
