"""The ``predictors`` subject: a fixed predictor set acting as the skinnerbot does, learning nothing.

It has the learner's working memory and action selection (:mod:`.acting`), so a set of rules in the
paper's notation (Figure 4, Figure 6) can be run as they stand; it counts each predictor's
applications and successes (their merit ranks them), but creates, deletes and acquires nothing.
Each consequent's level in the chain is given, or derived from the set (§2.4).
"""

from __future__ import annotations

import random
from collections.abc import Iterable, Mapping, Sequence

from mypy_extensions import mypyc_attr

from skinnerlab.language.predicate import Predicate
from skinnerlab.language.predictor import Predictor
from skinnerlab.parameters import PredictorsParameters
from skinnerlab.subjects.skinnerbot.acquisition import chain_levels
from skinnerlab.subjects.skinnerbot.acting import CAN, Acting
from skinnerlab.subjects.skinnerbot.reinforcer import Kind
from skinnerlab.subjects.subject import SubjectContext

__all__ = ["PredictorsSubject", "levels_from_text"]

#: The level of a consequent the chain does not reach.
_UNREACHED = 99


@mypyc_attr(allow_interpreted_subclasses=True)  # compiled (setup.py), and open to subclasses in Python
class PredictorsSubject(Acting[PredictorsParameters]):
    """A fixed predictor set (``parameters.predictors``) with the skinnerbot's action selection."""

    kind = "predictors"

    def __init__(
        self, context: SubjectContext, rng: random.Random, parameters: PredictorsParameters | None = None
    ) -> None:
        parameters = parameters if parameters is not None else PredictorsParameters()
        super().__init__(context, rng, parameters)
        self._install(parameters.predictors, levels_from_text(parameters.levels))

    def _install(self, predictors: Sequence[Predictor], levels: Mapping[Predicate, int]) -> None:
        """Take the fixed set; each consequent's level comes from ``levels`` or the chain."""
        chain = dict(levels) or chain_levels(predictors, {p: 0 for p in self.reinforcers}, self.actions)
        for predictor in predictors:
            goal = predictor.consequent
            if goal not in self.reinforcers:
                self._acquire(goal, chain.get(goal, _UNREACHED), _kind(goal), 0, reason="fixed", record=False)
            self._new_predictor(self.reinforcers[goal], predictor.antecedent, 0, predictor.identifier, record=False)
        for goal, level in chain.items():
            if goal not in self.reinforcers:
                self._acquire(goal, level, _kind(goal), 0, "fixed", record=False)


def _kind(goal: Predicate) -> Kind:
    return "can" if goal.name == CAN else "stimulus"


def levels_from_text(levels: Mapping[str, int] | Iterable[tuple[str, int]]) -> dict[Predicate, int]:
    """Levels given as predicate text (``{"SEE(light)": 4}``) as predicates."""
    from skinnerlab.language.grammar import parse_predicate

    items = levels.items() if isinstance(levels, Mapping) else levels
    return {parse_predicate(text): level for text, level in items}
