"""The skinnerbot: the learning model of Touretzky & Saksida (1997), §2.2-§2.6, §3.1, §4.1.

Each step it perceives, updates working memory and, for every reinforcer it knows, the counts of
the conjunctions that held at the previous step and whether the reinforcer followed (§2.3). When a
reinforcer arrives it may delete predictors that a better one displaces (§2.6), create new ones
from the best-scoring conjunctions if the reward was unexpected or a false alarm came first, and
grow the conjunctions that reward count and reward rate single out. A stimulus in a good
predictor's antecedent becomes a conditioned reinforcer (§2.4); an action it could not take
makes a CAN goal (§2.4-§2.5). When its established predictors for a reinforcer turn unreliable,
it resets that reinforcer's tables (§2.1.2, §3.1). Then it acts on the best predictor it can
satisfy (§2.5), or at random when clueless.

``Skinnerbot(..., fixed=[...])`` is the ``predictors`` subject: the same working memory and action
selection with a fixed predictor set and no learning.
"""

from __future__ import annotations

import random
from collections.abc import Iterable, Mapping, Sequence

from skinnerlab.language.conjunction import Conjunction
from skinnerlab.language.predicate import Predicate
from skinnerlab.language.predictor import Predictor
from skinnerlab.language.term import TemporalTag, Term
from skinnerlab.parameters import PredictorsParameters, SkinnerbotParameters
from skinnerlab.records import PredictorRecord, Record, ReinforcerRecord
from skinnerlab.subjects.skinnerbot.conjunctions import NULL, ConjunctionRegistry
from skinnerlab.subjects.skinnerbot.merit import demerit, merit
from skinnerlab.subjects.skinnerbot.predictor import LivePredictor
from skinnerlab.subjects.skinnerbot.reinforcer import ReinforcerState
from skinnerlab.subjects.skinnerbot.selection import Moment, Planner
from skinnerlab.subjects.skinnerbot.working_memory import WorkingMemory
from skinnerlab.subjects.subject import Decision, Observation, Subject, SubjectContext

__all__ = ["NOT_REINFORCED", "Skinnerbot"]

#: True when no reinforcer is in working memory: it marks the start of a trial (§3.1).
NOT_REINFORCED = Predicate("NOT", "reinforced")
CAN = "CAN"
PLACE = "AT"
MOVE = "GOTO"
_INTERNAL = (CAN, "NOT")


class Skinnerbot(Subject):
    """The learning skinnerbot (or, with ``fixed``, a fixed predictor set acting the same way)."""

    kind = "skinnerbot"

    def __init__(
        self,
        context: SubjectContext,
        rng: random.Random,
        parameters: SkinnerbotParameters | PredictorsParameters | None = None,
        *,
        fixed: Sequence[Predictor] | None = None,
        levels: Mapping[Predicate, int] | None = None,
    ) -> None:
        super().__init__(context, rng)
        if parameters is None:
            parameters = SkinnerbotParameters() if fixed is None else PredictorsParameters()
        if fixed is None and isinstance(parameters, PredictorsParameters):
            fixed = parameters.predictors
        self.parameters = parameters
        self.learning = fixed is None
        if not self.learning:
            self.kind = "predictors"
        self.memory = WorkingMemory(parameters.persistence, parameters.default_persistence)
        self.registry = ConjunctionRegistry()
        self.actions = frozenset(context.actions)
        self.planner = Planner(self.actions, parameters.lookahead, MOVE, PLACE)
        self.reinforcers: dict[Predicate, ReinforcerState] = {}
        self.by_conjunction: dict[Conjunction, list[LivePredictor]] = {}
        self.next_id = 1
        self._events: list[Record] = []
        self._t = 0
        window = getattr(parameters, "nonstationarity", None)
        self._window = window.window if window is not None else 10
        self._request_discount: float = getattr(parameters, "request_discount", 1.0)
        self._only_primary = getattr(parameters, "reinforced_by", "acquired") == "primary"
        self._while_present = getattr(parameters, "stimulus_counting", "onset") == "presence"
        self._can_goals: dict[Predicate, Predicate] = {}  # action → CAN(action)
        self._instrumental_terms: dict[Conjunction, frozenset[Term]] = {}
        self._stimuli: dict[Conjunction, tuple[Predicate, ...]] = {}  # the stimuli in its terms, in order
        for predicate in sorted(context.primary_reinforcers):
            self._acquire(predicate, 0, "primary", 0, reason="primary")
        if fixed is not None:
            self._install(fixed, levels or {})

    # -- the fixed set --------------------------------------------------------------------------

    def _install(self, predictors: Sequence[Predictor], levels: Mapping[Predicate, int]) -> None:
        """Take a fixed predictor set; each consequent's level comes from ``levels`` or the chain."""
        chain = dict(levels) or self._chain_levels(predictors)
        for predictor in predictors:
            goal = predictor.consequent
            if goal not in self.reinforcers:
                kind = "can" if goal.name == CAN else "stimulus"
                self._acquire(goal, chain.get(goal, 99), kind, 0, reason="fixed", record=False)
            self._new_predictor(self.reinforcers[goal], predictor.antecedent, 0, predictor.identifier, record=False)
        for goal, level in chain.items():
            if goal not in self.reinforcers:
                self._acquire(goal, level, "can" if goal.name == CAN else "stimulus", 0, "fixed", record=False)

    def _chain_levels(self, predictors: Sequence[Predictor]) -> dict[Predicate, int]:
        """Levels by the chain: a primary reinforcer is 0; a stimulus in a predictor of a level-L
        goal, or the CAN goal of an action there, is at most L + 1 (A20)."""
        levels = {predicate: 0 for predicate in self.reinforcers}
        changed = True
        while changed:
            changed = False
            for predictor in predictors:
                level = levels.get(predictor.consequent)
                if level is None:
                    continue
                for term in predictor.antecedent:
                    predicate = term.predicate
                    if predicate.name in (PLACE, *_INTERNAL):
                        continue
                    goal = (
                        Predicate(CAN, predicate)
                        if predicate in self.actions and predicate.name != MOVE
                        else None
                        if predicate in self.actions
                        else predicate
                    )
                    if goal is not None and levels.get(goal, 10**6) > level + 1:
                        levels[goal] = level + 1
                        changed = True
        return levels

    # -- bookkeeping ----------------------------------------------------------------------------

    def _acquire(
        self, predicate: Predicate, level: int, kind: str, t: int, reason: str, *, record: bool = True
    ) -> ReinforcerState:
        own = frozenset({Term(predicate, TemporalTag.NOW), Term(predicate, TemporalTag.FUT)})
        state = ReinforcerState(predicate, level, kind, t, own)  # type: ignore[arg-type]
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
        ident = identifier if identifier is not None else self.next_id
        self.next_id = max(self.next_id, ident) + 1
        predictor = LivePredictor(ident, reinforcer, conjunction, t, self._window)
        predictor.prerequisites = self.planner.prerequisites(conjunction)
        reinforcer.predictors.append(predictor)
        self.by_conjunction.setdefault(conjunction, []).append(predictor)
        if record:
            self._events.append(predictor.record(t, "created", reason))
        return predictor

    def _delete(self, predictor: LivePredictor, t: int, reason: str) -> None:
        if not predictor.alive:
            return
        predictor.alive = False
        predictor.reinforcer.predictors.remove(predictor)
        if not reason.startswith("rule 1"):  # displaced by a better one: proposing it again is churn
            predictor.reinforcer.deleted[predictor.conjunction] = t
        sharing = self.by_conjunction[predictor.conjunction]
        sharing.remove(predictor)
        if not sharing:
            del self.by_conjunction[predictor.conjunction]
        self._events.append(predictor.record(t, "deleted", reason))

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

    # -- one step -------------------------------------------------------------------------------

    def act(self, observation: Observation) -> Decision:
        t = observation.t
        self._t = t
        memory = self.memory
        available = frozenset(observation.available)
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
        """No reinforcer (CAN goals aside; or, by choice, no primary one) is in working memory (Amb-4)."""
        only_primary = self._only_primary
        remembered = self.memory.index()
        for state in self.reinforcers.values():
            if state.kind == "can" or (only_primary and state.kind != "primary"):
                continue
            if state.predicate in remembered:
                return False
        return True

    def _received(self, state: ReinforcerState, observation: Observation) -> bool:
        """Whether the reinforcer arrived now: primary ones when delivered, stimuli at onset (or
        while present, by choice), CAN goals while the action is available (§12b)."""
        predicate = state.predicate
        if state.kind == "primary":
            return predicate in observation.reinforcers
        now = self.memory.at(0)
        if predicate not in now:
            return False
        if state.kind == "can" or self._while_present:
            return True
        return predicate not in self.memory.at(1)

    def _count(self, t: int, observation: Observation) -> None:
        """Update the tables and the predictors' counts for the step that just ended (§2.3, §2.6)."""
        terms = {term for term in self.memory.retrospective_terms(PLACE) if term.predicate.name != CAN}
        singles, larger = self.registry.count(terms)
        satisfied = [NULL, *singles, *larger]
        received = [s for s in self.reinforcers.values() if self._received(s, observation)]
        got = {state.predicate for state in received}
        for state in received:
            state.received_count += 1
            rewarded, excluded, own = state.rewarded, state.excluded, state.larger
            rewarded[NULL] += 1
            rewarded.update(filter(excluded.isdisjoint, singles))  # counted in C
            rewarded.update(filter(own.__contains__, larger))
        successes: dict[Predicate, list[LivePredictor]] = {}
        by_conjunction = self.by_conjunction
        for conjunction in [*filter(by_conjunction.__contains__, satisfied)]:
            for predictor in tuple(by_conjunction.get(conjunction, ())):
                self._apply(predictor, predictor.reinforcer.predicate in got, t, successes)
        if not self.learning:
            return
        for state in received:
            if state.predicate in self.reinforcers:
                self._rewarded(state, successes.get(state.predicate, []), singles, larger, t)

    def _apply(
        self, predictor: LivePredictor, success: bool, t: int, successes: dict[Predicate, list[LivePredictor]]
    ) -> None:
        """A predictor's antecedent held: count it, and judge a false alarm (deletion rule 1)."""
        predictor.applications += 1
        predictor.recent.append(success)
        state = predictor.reinforcer
        if success:
            predictor.successes += 1
            successes.setdefault(state.predicate, []).append(predictor)
        else:
            state.false_alarm_since_reward = True
        if not self.learning:
            return
        parameters: SkinnerbotParameters = self.parameters  # type: ignore[assignment]
        if not success:
            if predictor.demerit < parameters.deletion.false_alarm_demerit:
                self._delete(predictor, t, "rule 1: false alarm with demerit below the minimum")
                return
            self._watch(predictor, t)

    def _watch(self, predictor: LivePredictor, t: int) -> None:
        """The nonstationarity detector (§2.1.2, Amb-11): a predictor that was established before
        its recent window (enough applications, high merit) and whose window is now confidently
        worse (the window's demerit below that long-run merit) resets its reinforcer's tables."""
        settings = self.parameters.nonstationarity  # type: ignore[union-attr]
        recent = predictor.recent
        if not settings.enabled or len(recent) < settings.window:
            return
        earlier = predictor.applications - len(recent)
        if earlier < settings.established_applications:
            return
        long_run = merit(predictor.successes - sum(recent), earlier)
        if long_run >= settings.established_merit and demerit(sum(recent), len(recent)) < long_run:
            self._reset(predictor.reinforcer, t, f"predictor {predictor.id} turned unreliable")

    def _reset(self, state: ReinforcerState, t: int, reason: str) -> None:
        settings = self.parameters.nonstationarity  # type: ignore[union-attr]
        if settings.max_resets is not None and state.resets >= settings.max_resets:
            return
        state.resets += 1
        state.deleted.clear()  # the contingencies changed: old rules may be worth trying again
        if settings.clears == "tables-and-predictors":
            state.start_counting(self.registry)
        for predictor in state.predictors:
            if settings.scope == "failing" and predictor.recent and all(predictor.recent):
                continue
            predictor.applications = predictor.successes = 0
            predictor.recent.clear()
        self._events.append(
            ReinforcerRecord.model_construct(
                t=t, event="reset", reinforcer=str(state.predicate), level=state.level, reason=reason
            )
        )

    def _rewarded(
        self,
        state: ReinforcerState,
        successful: list[LivePredictor],
        singles: list[Conjunction],
        larger: list[Conjunction],
        t: int,
    ) -> None:
        """The reinforcer just arrived: deletion rules 2 and 3, creation, conjunction growth,
        and acquisition of conditioned reinforcers (§2.3, §2.4, §2.6)."""
        parameters: SkinnerbotParameters = self.parameters  # type: ignore[assignment]
        rules = parameters.deletion
        if len(successful) > 1:
            # the best merit among the others: the top one's for all but the top one itself (who can
            # never be displaced: its demerit is at least its merit)
            ranked = sorted(successful, key=lambda p: p.merit, reverse=True)
            top, second = ranked[0], ranked[1].merit
            for predictor in list(successful):
                others = second if predictor is top else top.merit
                if (
                    predictor.alive
                    and predictor.applications >= rules.displace_min_applications
                    and predictor.demerit < others
                ):
                    self._delete(predictor, t, "rule 2: displaced by a better predictor")
        for predictor in list(successful):
            # Rule 3 needs confidence that the two are equivalent: enough trials of both (§2.6).
            if not predictor.alive or predictor.applications < rules.subset_min_applications:
                continue
            instrumental = self._instrumental(predictor.conjunction)
            for other in state.predictors:
                if (
                    other is not predictor
                    and other.conjunction.is_strict_subset_of(predictor.conjunction)
                    # a rule without the action cannot stand in for one that says what to do (§2.3)
                    and instrumental <= other.conjunction.term_set
                    and other.applications >= rules.subset_min_applications
                    and other.merit >= predictor.merit - rules.subset_merit_tolerance
                ):
                    self._delete(predictor, t, f"rule 3: predictor {other.id} does as well with fewer terms")
                    break
        unexpected = not successful
        triggered = unexpected or state.false_alarm_since_reward
        if triggered or parameters.grow_on == "every-reward":
            table = state.in_table(singles, larger)
            if triggered:
                # The set of predictors is incomplete or wrong: look for better ones (§2.6).
                self._create(state, table, t, "unexpected reward" if unexpected else "after a false alarm")
            self._grow(state, table)
        state.false_alarm_since_reward = False
        for predictor in successful:
            if predictor.alive and predictor.merit >= parameters.acquisition_merit:
                self._acquire_from(predictor, t)

    def _instrumental(self, conjunction: Conjunction) -> frozenset[Term]:
        """The terms an action makes true: actions, and places at ``:fut`` (GOTO(x) makes AT(x):fut)."""
        found = self._instrumental_terms.get(conjunction)
        if found is None:
            found = self._instrumental_terms[conjunction] = frozenset(
                term
                for term in conjunction.terms
                if term.predicate in self.actions
                or term.predicate.name == MOVE
                or (term.predicate.name == PLACE and term.tag is TemporalTag.FUT)
            )
        return found

    def _create(self, state: ReinforcerState, table: list[Conjunction], t: int, reason: str) -> None:
        """New predictors from the best-scoring conjunctions that predicted this reward (§2.6);
        ``table`` is the satisfied conjunctions of the reinforcer's table."""
        taken = {p.conjunction for p in state.predictors}
        cooldown = self.parameters.deletion.cooldown  # type: ignore[union-attr]
        deleted = state.deleted if cooldown else {}
        counts, baseline, rewarded = self.registry.satisfied_count, state.baseline, state.rewarded
        scored = []
        for c in table:
            if c is NULL or c in taken or (c in deleted and t - deleted[c] < cooldown):
                continue  # a predictor already, or displaced too recently to be proposed again
            r = rewarded.get(c, 0)  # merit is 0 for a conjunction never rewarded
            scored.append((merit(r, counts[c] - baseline.get(c, 0)) if r else 0.0, c))
        if not scored:
            return
        top = max(score for score, _ in scored)
        tied = [c for score, c in scored if score >= top - 1e-12]
        fewest = min(len(c) for c in tied)
        tied = sorted((c for c in tied if len(c) == fewest), key=str)
        picks = self.parameters.picks_on_tie  # type: ignore[union-attr]
        for conjunction in self.rng.sample(tied, min(picks, len(tied))):
            self._new_predictor(state, conjunction, t, reason=reason)

    def _grow(self, state: ReinforcerState, table: list[Conjunction]) -> None:
        """Combine the best conjunctions that held with the best single terms that held (§2.3, Amb-7).

        "Best" is a reward rate or a reward count at least ``best_sd`` standard deviations above
        the mean over the reinforcer's table (population SD; conjunctions never satisfied since
        the reinforcer's acquisition or reset have rate 0, Amb-6). It runs only when the reward
        calls for new predictors, as creation does. ``table`` is the satisfied conjunctions of
        the reinforcer's table.
        """
        registry = self.registry
        parameters: SkinnerbotParameters = self.parameters  # type: ignore[assignment]
        counts, baseline, rewarded = registry.satisfied_count, state.baseline, state.rewarded
        singles_table = list(filter(state.excluded.isdisjoint, registry.singles()))
        # The population statistics of rates and reward counts: over the single terms alone (the
        # best predicates) and over the whole table (the best conjunctions).
        sums = _sums(singles_table, counts, baseline, rewarded)
        whole = [a + b for a, b in zip(sums, _sums([NULL, *state.larger], counts, baseline, rewarded), strict=True)]
        size = len(singles_table) + 1 + len(state.larger)
        rate_bar, reward_bar = _bars(whole, size, parameters.best_sd)

        def is_best(c: Conjunction, bars: tuple[float, float]) -> bool:
            n = counts[c] - baseline.get(c, 0)
            r = rewarded.get(c, 0)
            return (r / n if n > 0 else 0.0) >= bars[0] or r >= bars[1]

        held = [c for c in table if is_best(c, (rate_bar, reward_bar))]
        if parameters.best_pools in ("separate", "predicates") and singles_table:
            single_bars = _bars(sums, len(singles_table), parameters.best_sd)
            singles = [c.terms[0] for c in table if len(c) == 1 and is_best(c, single_bars)]
            if parameters.best_pools == "predicates":
                # a best predicate joins with every temporal term of it that held (PRESS(x) and PRESS(x):past)
                chosen = {term.predicate for term in singles}
                singles = [c.terms[0] for c in table if len(c) == 1 and c.terms[0].predicate in chosen]
        else:
            singles = [c.terms[0] for c in held if len(c) == 1]
        own, extensions, max_terms = state.larger, registry.extensions, parameters.max_terms
        for conjunction in held:
            if conjunction is NULL or len(conjunction) >= max_terms:
                continue  # the null conjunction joined with a term is that term, already kept
            for larger in extensions(conjunction, singles):
                if larger not in own:
                    state.add_larger(registry, larger)

    def _acquire_from(self, predictor: LivePredictor, t: int) -> None:
        """Stimuli in a good predictor's antecedent become conditioned reinforcers (§2.4, Amb-10),
        one level below the goal; a known one moves up when this chain is shorter (A20)."""
        level = predictor.reinforcer.level + 1
        stimuli = self._stimuli.get(predictor.conjunction)
        if stimuli is None:
            stimuli = self._stimuli[predictor.conjunction] = tuple(
                term.predicate
                for term in predictor.conjunction
                if not (term.predicate.name in (PLACE, MOVE, *_INTERNAL) or term.predicate in self.actions)
            )
        for predicate in stimuli:
            known = self.reinforcers.get(predicate)
            if known is None:
                self._acquire(predicate, level, "stimulus", t, f"in predictor {predictor.id}")
            elif known.level > level:
                known.level = level  # a shorter chain to a primary reinforcer has been found

    # -- acting ---------------------------------------------------------------------------------

    def _select(self, available: frozenset[Predicate], here: str, internal: tuple[Predicate, ...]) -> Decision:
        """The action of the best predictor that can be satisfied now, or a random one (§2.5)."""
        if not available:
            return Decision(None, internal=internal)
        exploration = self.parameters.exploration
        if exploration > 0 and self.rng.random() < exploration:
            return Decision(self._any_of(available), internal=internal)
        chosen = self._best(available, here)
        if chosen is None:
            return Decision(self._any_of(available), internal=internal)
        action, predictor, requester = chosen
        return Decision(action, predictor.id, requester.id if requester is not None else None, internal=internal)

    def _any_of(self, available: frozenset[Predicate]) -> Predicate:
        """An action at random (exploring, or clueless), drawn in a fixed order for reproducibility."""
        options = sorted(available)
        return options[self.rng.randrange(len(options))]

    def _best(
        self, available: frozenset[Predicate], here: str
    ) -> tuple[Predicate, LivePredictor, LivePredictor | None] | None:
        """The action of the best applicable predictor: the most basic goal first (A23); within a
        goal's level, the most reliable predictor (a requested CAN goal ranks by its requester's
        merit times its own, discounted, A22), then a direct action before a requested one, then
        the least look-ahead."""
        plan = self.planner.plan_checked
        moment = Moment.of(self.memory, here, available)
        now, remembered = moment.now, moment.remembered
        self._helper_plans: dict[Predicate, list[tuple[LivePredictor, Predicate, int]]] = {}
        goals: dict[int, list[ReinforcerState]] = {}
        for state in self.reinforcers.values():
            if state.kind != "can" and state.predictors:
                goals.setdefault(state.level, []).append(state)
        for level in sorted(goals):
            # (-merit, requested?, look-ahead, -helper merit, id, action, predictor, requester)
            candidates: list[tuple] = []
            for state in goals[level]:
                for predictor in state.predictors:
                    needed, recalled = predictor.prerequisites
                    if not needed <= now or not recalled <= remembered:
                        continue  # a stimulus it needs is absent: no plan can satisfy it
                    action, block, ahead = plan(predictor.conjunction, moment)
                    if action is not None:
                        rank = -predictor.merit
                        candidates.append((rank, 0, ahead, rank, predictor.id, action, predictor, None))
                    elif block is not None:
                        candidates.extend(self._requests(predictor, block, level, moment))
            if candidates:
                candidates.sort(key=lambda c: c[:5])
                first = candidates[0][:4]
                tied = [c for c in candidates if c[:4] == first]
                chosen = tied[0] if len(tied) == 1 else tied[self.rng.randrange(len(tied))]
                return chosen[5], chosen[6], chosen[7]
        return None

    def _requests(self, requester: LivePredictor, action: Predicate, level: int, moment: Moment) -> list[tuple]:
        """A blocked predictor requests the CAN goal of its missing action (§2.4-§2.5): the goal's
        applicable predictors, ranked by the chain's merit. An unknown goal is acquired."""
        if action not in self.actions:
            return []  # an impasse is an action the subject has but cannot take here (§2.4)
        goal = self._can_goals.get(action)
        if goal is None:
            goal = self._can_goals[action] = Predicate(CAN, action)
        helpers = self.reinforcers.get(goal)
        if helpers is None:
            if not self.learning:
                return []
            helpers = self._acquire(goal, level + 1, "can", self._t, f"impasse of predictor {requester.id}")
        elif self.learning and helpers.level > level + 1:
            helpers.level = level + 1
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


def _sums(
    conjunctions: Iterable[Conjunction],
    counts: Mapping[Conjunction, int],
    baseline: Mapping[Conjunction, int],
    rewarded: Mapping[Conjunction, int],
) -> list[float]:
    """Sums of reward rate, its square, reward count and its square over ``conjunctions``."""
    rates = squares = 0.0
    total = total_squares = 0
    since, reward_count = baseline.get, rewarded.get
    for c in conjunctions:
        r = reward_count(c, 0)
        if r:  # a conjunction never rewarded adds nothing; one rewarded has been satisfied (n >= r > 0)
            rate = r / (counts[c] - since(c, 0))
            rates += rate
            squares += rate * rate
            total += r
            total_squares += r * r
    return [rates, squares, float(total), float(total_squares)]


def _bars(sums: list[float], size: int, sds: float) -> tuple[float, float]:
    """``mean + sds·SD`` of the rates and of the reward counts, from their sums and sums of squares."""
    bars = []
    for total, squares in ((sums[0], sums[1]), (sums[2], sums[3])):
        mean = total / size
        variance = max(0.0, squares / size - mean * mean)
        bars.append(mean + sds * variance**0.5)
    return bars[0], bars[1]


def levels_from_text(levels: Mapping[str, int] | Iterable[tuple[str, int]]) -> dict[Predicate, int]:
    """Levels given as predicate text (``{"SEE(light)": 4}``) as predicates."""
    from skinnerlab.language.grammar import parse_predicate

    items = levels.items() if isinstance(levels, Mapping) else levels
    return {parse_predicate(text): level for text, level in items}
