"""The three deletion rules (§2.6; docs/model.md R8): which predictors the learner gives up, and why.

1. After a false alarm, a predictor whose demerit is below a minimum goes: even its upper bound on
   the reward rate is poor.
2. When several predictors of a reinforcer succeed at once, one whose demerit is below the best
   merit among the others is displaced: even at best it is worse than a rival.
3. A predictor goes when a predictor of the same reinforcer with a strict subset of its terms does
   as well (within a tolerance), once both have been tried enough to be confident of it, and as
   long as the subset keeps its instrumental terms: a rule without the action cannot stand in for
   one that says what to do (§2.3; docs/model.md R22, a departure: ``subset_keeps_instrumental``
   false is §2.6's literal rule).

The rules decide; the subject deletes (:meth:`.skinnerbot.Skinnerbot._delete`). Rule 3 yields one
predictor at a time, so that each deletion is made before the next is judged (a predictor deleted
is no longer a subset that can stand in for another); rule 2's judgements are independent.
"""

from __future__ import annotations

from collections.abc import Iterator

from skinnerlab.language.conjunction import Conjunction
from skinnerlab.language.predicate import Predicate
from skinnerlab.language.term import TemporalTag, Term
from skinnerlab.parameters import Deletion
from skinnerlab.subjects.skinnerbot.acting import MOVE, PLACE
from skinnerlab.subjects.skinnerbot.predictor import LivePredictor
from skinnerlab.subjects.skinnerbot.reinforcer import ReinforcerState

__all__ = ["RULE_1", "RULE_2", "DeletionRules"]

#: The reasons recorded with a deletion (rule 3's names the predictor that does as well).
RULE_1 = "rule 1: false alarm with demerit below the minimum"
RULE_2 = "rule 2: displaced by a better predictor"


class DeletionRules:
    """The rules with their thresholds, for a subject with the actions ``actions``."""

    def __init__(self, rules: Deletion, actions: frozenset[Predicate]) -> None:
        self.rules = rules
        self.actions = actions
        self._instrumental_terms: dict[Conjunction, frozenset[Term]] = {}

    def false_alarm(self, predictor: LivePredictor) -> bool:
        """Rule 1: whether ``predictor``, which has just applied without its reinforcer, goes."""
        return predictor.demerit < self.rules.false_alarm_demerit

    def displaced(self, successful: list[LivePredictor]) -> list[LivePredictor]:
        """Rule 2: the predictors of one reinforcer, among ``successful`` (which all foretold it
        now), that a better one displaces (none goes unless two or more succeeded)."""
        if len(successful) < 2:
            return []
        # the best merit among the others: the top one's for all but the top one itself (who can
        # never be displaced: its demerit is at least its merit)
        ranked = sorted(successful, key=lambda p: p.merit, reverse=True)
        top, second = ranked[0], ranked[1].merit
        minimum = self.rules.displace_min_applications
        return [
            predictor
            for predictor in successful
            if predictor.alive
            and predictor.applications >= minimum
            and predictor.demerit < (second if predictor is top else top.merit)
        ]

    def subsumed(
        self, state: ReinforcerState, successful: list[LivePredictor]
    ) -> Iterator[tuple[LivePredictor, LivePredictor]]:
        """Rule 3: each predictor among ``successful`` that a strict-subset predictor of the same
        reinforcer does as well as, with that predictor."""
        rules = self.rules  # its thresholds read once: the loop below is over pairs of predictors
        minimum, tolerance, keeps_instrumental = (
            rules.subset_min_applications,
            rules.subset_merit_tolerance,
            rules.subset_keeps_instrumental,
        )
        for predictor in list(successful):
            # Rule 3 needs confidence that the two are equivalent: enough trials of both (§2.6).
            if not predictor.alive or predictor.applications < minimum:
                continue
            # a rule without the action cannot stand in for one that says what to do (§2.3,
            # docs/model.md R22); the literal rule 3 of §2.6 asks nothing of the subset's terms
            instrumental = self._instrumental(predictor.conjunction) if keeps_instrumental else frozenset()
            for other in state.predictors:
                if (
                    other is not predictor
                    # a conjunction is the frozenset of its terms: the operators run at C speed
                    and other.conjunction < predictor.conjunction
                    and instrumental <= other.conjunction
                    and other.applications >= minimum
                    and other.merit >= predictor.merit - tolerance
                ):
                    yield predictor, other
                    break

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
