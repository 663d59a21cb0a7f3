"""The skinnerbot: the learning model of Touretzky & Saksida (1997), §2.2-§2.6, §3.1, §4.1.

It acts as :mod:`.acting` describes, and learns from each step's count. For every reinforcer it
knows it counts, in that reinforcer's tables, the conjunctions that held at the previous step and
whether the reinforcer followed (§2.3). After a false alarm it may delete the predictor (rule 1,
:mod:`.deletion`) or, when an established predictor has turned unreliable, reset the reinforcer's
tables (§2.1.2, :mod:`.nonstationarity`). When a reinforcer arrives it may delete predictors that a
better one displaces (rules 2 and 3), create new ones from the best-scoring conjunctions if the
reward was unexpected or a false alarm came first (§2.6, :mod:`.creation`), and grow the
conjunctions that reward count and reward rate single out (§2.3, :mod:`.growth`). A stimulus in a
good predictor's antecedent becomes a conditioned reinforcer; an action it could not take makes a
CAN goal (§2.4, :mod:`.acquisition`).
"""

from __future__ import annotations

import random

from mypy_extensions import mypyc_attr

from skinnerlab.language.conjunction import Conjunction
from skinnerlab.language.predicate import Predicate
from skinnerlab.parameters import SkinnerbotParameters
from skinnerlab.records import ReinforcerRecord
from skinnerlab.subjects.skinnerbot import creation, nonstationarity
from skinnerlab.subjects.skinnerbot.acquisition import Conditioning
from skinnerlab.subjects.skinnerbot.acting import NOT_REINFORCED, Acting
from skinnerlab.subjects.skinnerbot.deletion import RULE_1, RULE_2, DeletionRules
from skinnerlab.subjects.skinnerbot.growth import grow
from skinnerlab.subjects.skinnerbot.predictor import LivePredictor
from skinnerlab.subjects.skinnerbot.reinforcer import ReinforcerState
from skinnerlab.subjects.subject import SubjectContext

__all__ = ["NOT_REINFORCED", "Skinnerbot"]


@mypyc_attr(allow_interpreted_subclasses=True)  # a variant of the model may subclass it in Python
class Skinnerbot(Acting[SkinnerbotParameters]):
    """The learning skinnerbot."""

    kind = "skinnerbot"

    def __init__(
        self, context: SubjectContext, rng: random.Random, parameters: SkinnerbotParameters | None = None
    ) -> None:
        parameters = parameters if parameters is not None else SkinnerbotParameters()
        super().__init__(context, rng, parameters)
        self._window = parameters.nonstationarity.window
        self._request_discount = parameters.request_discount
        self._only_primary = parameters.reinforced_by == "primary"
        self._while_present = parameters.stimulus_counting == "presence"
        self._cool_rule_1 = parameters.deletion.cooldown_rule_1
        self.deletion = DeletionRules(parameters.deletion, self.actions)
        self.conditioning = Conditioning(self.actions)

    def _delete(self, predictor: LivePredictor, t: int, reason: str, *, cool_down: bool = True) -> None:
        """Give ``predictor`` up; unless ``cool_down`` is off, its conjunction is not proposed
        again for that reinforcer for a while (docs/model.md R20)."""
        if not predictor.alive:
            return
        predictor.alive = False
        predictor.reinforcer.predictors.remove(predictor)
        if cool_down:
            predictor.reinforcer.deleted[predictor.conjunction] = t
        sharing = self.by_conjunction[predictor.conjunction]
        sharing.remove(predictor)
        if not sharing:
            del self.by_conjunction[predictor.conjunction]
            self.registry.watch(predictor.conjunction, False)
        self._events.append(predictor.record(t, "deleted", reason))

    # -- counting (§2.3) --------------------------------------------------------------------------

    def _tabulate(self, received: list[ReinforcerState], singles: list[Conjunction]) -> None:
        registry, count = self.registry, len(singles)
        for state in received:
            state.count_reward(registry, count)

    # -- after a false alarm: deletion rule 1, the nonstationarity detector (§2.6, §2.1.2) --------

    def _false_alarm(self, predictor: LivePredictor, t: int) -> None:
        if self.deletion.false_alarm(predictor):
            # not a better rule's displacement: by default proposing it again is no churn (R20)
            self._delete(predictor, t, RULE_1, cool_down=self._cool_rule_1)
        elif nonstationarity.turned_unreliable(predictor, self.parameters.nonstationarity):
            self._reset(predictor.reinforcer, t, f"predictor {predictor.id} turned unreliable")

    def _reset(self, state: ReinforcerState, t: int, reason: str) -> None:
        if nonstationarity.reset(state, self.registry, self.parameters.nonstationarity):
            self._events.append(
                ReinforcerRecord.model_construct(
                    t=t, event="reset", reinforcer=str(state.predicate), level=state.level, reason=reason
                )
            )

    # -- after a reward: deletion rules 2 and 3, creation, growth, acquisition --------------------

    def _reinforced(
        self,
        received: list[ReinforcerState],
        successes: dict[Predicate, list[LivePredictor]],
        singles: list[Conjunction],
        t: int,
    ) -> None:
        for state in received:
            if state.predicate in self.reinforcers:
                self._rewarded(state, successes.get(state.predicate, []), singles, t)

    def _rewarded(
        self,
        state: ReinforcerState,
        successful: list[LivePredictor],
        singles: list[Conjunction],
        t: int,
    ) -> None:
        """The reinforcer just arrived: deletion rules 2 and 3, creation, conjunction growth,
        and acquisition of conditioned reinforcers (§2.3, §2.4, §2.6)."""
        parameters = self.parameters
        if successful:
            deletion = self.deletion
            if len(successful) > 1:
                for predictor in deletion.displaced(successful):
                    self._delete(predictor, t, RULE_2)
            for predictor, other in deletion.subsumed(state, successful):
                self._delete(predictor, t, f"rule 3: predictor {other.id} does as well with fewer terms")
        unexpected = not successful
        triggered = unexpected or state.false_alarm_since_reward
        if triggered or parameters.grow_on == "every-reward":
            table = state.in_table(self.registry, len(singles))
            if triggered:
                # The set of predictors is incomplete or wrong: look for better ones (§2.6).
                reason = "unexpected reward" if unexpected else "after a false alarm"
                for conjunction in creation.chosen(
                    state,
                    table,
                    self.registry,
                    t,
                    cooldown=parameters.deletion.cooldown,
                    picks=parameters.picks_on_tie,
                    rng=self.rng,
                    min_merit=parameters.creation_min_merit,
                ):
                    self._new_predictor(state, conjunction, t, reason=reason)
            grow(state, table, self.registry, parameters)
        state.false_alarm_since_reward = False
        for predictor in successful:
            if predictor.alive and predictor.merit >= parameters.acquisition_merit:
                # stimuli in a good predictor's antecedent become conditioned reinforcers (§2.4)
                level = predictor.reinforcer.level + 1
                for predicate in self.conditioning.acquired(predictor, self.reinforcers):
                    self._acquire(predicate, level, "stimulus", t, f"in predictor {predictor.id}")

    # -- the chain of reinforcers (§2.4) ----------------------------------------------------------

    def _impasse(
        self, goal: Predicate, known: ReinforcerState | None, level: int, requester: LivePredictor
    ) -> ReinforcerState | None:
        """An impasse: acquire the CAN goal one level below the blocked predictor's, or move it up."""
        if known is None:
            return self._acquire(goal, level + 1, "can", self._t, f"impasse of predictor {requester.id}")
        known.level = level + 1
        return known
