"""Acquired reinforcers (§2.4; docs/model.md R10, R24): the chain that leads back to a primary reinforcer.

A stimulus in the antecedent of a good predictor (merit at least ``acquisition_merit``, that has
just succeeded) becomes a conditioned reinforcer one level below the predictor's goal; a known one
moves up when a shorter chain appears. An action a predictor needs but cannot take here (an
impasse) makes the CAN goal of that action, one level below the blocked predictor's goal. Level 0
is primary. A fixed predictor set takes its levels from the same chain (:func:`chain_levels`).
"""

from __future__ import annotations

from collections.abc import Mapping, Sequence

from skinnerlab.language.conjunction import Conjunction
from skinnerlab.language.predicate import Predicate
from skinnerlab.language.predictor import Predictor
from skinnerlab.subjects.skinnerbot.acting import CAN, INTERNAL, MOVE, PLACE
from skinnerlab.subjects.skinnerbot.predictor import LivePredictor
from skinnerlab.subjects.skinnerbot.reinforcer import ReinforcerState

__all__ = ["Conditioning", "chain_levels"]

#: The names of predicates that are never stimuli: places, moves and the subject's own (R10).
_NOT_STIMULI = frozenset((PLACE, MOVE, *INTERNAL))
#: The names of predicates that name no goal in a fixed set's chain: places and the subject's own.
_NO_GOAL = frozenset((PLACE, *INTERNAL))


class Conditioning:
    """Which stimuli of a good predictor become conditioned reinforcers, for a subject whose own
    actions are ``actions`` (docs/model.md R10: not places, moves, actions or its own predicates)."""

    def __init__(self, actions: frozenset[Predicate]) -> None:
        self.actions = actions
        self._stimuli: dict[Conjunction, tuple[Predicate, ...]] = {}  # the stimuli in its terms, in order

    def stimuli(self, conjunction: Conjunction) -> tuple[Predicate, ...]:
        """The predicates of ``conjunction`` that may become conditioned reinforcers, in order."""
        found = self._stimuli.get(conjunction)
        if found is None:
            found = self._stimuli[conjunction] = tuple(
                term.predicate
                for term in conjunction
                if not (term.predicate.name in _NOT_STIMULI or term.predicate in self.actions)
            )
        return found

    def acquired(self, predictor: LivePredictor, reinforcers: Mapping[Predicate, ReinforcerState]) -> list[Predicate]:
        """The stimuli of ``predictor`` (good, and just successful) that become reinforcers one level
        below its goal; known ones at a higher level move up to it (a shorter chain to a primary
        reinforcer has been found, §2.4)."""
        stimuli = self._stimuli.get(predictor.conjunction)
        if stimuli is None:
            stimuli = self.stimuli(predictor.conjunction)
        level = predictor.reinforcer.level + 1
        new: list[Predicate] = []
        for predicate in stimuli:
            known = reinforcers.get(predicate)
            if known is None:
                if predicate not in new:
                    new.append(predicate)
            elif known.level > level:
                known.level = level
        return new


def chain_levels(
    predictors: Sequence[Predictor], known: dict[Predicate, int], actions: frozenset[Predicate]
) -> dict[Predicate, int]:
    """Levels by the chain for a fixed set: ``known`` (the primary reinforcers at 0) and a
    stimulus in a predictor of a level-L goal, or the CAN goal of an action there, at most L + 1
    (§2.4)."""
    levels = dict(known)
    changed = True
    while changed:
        changed = False
        for predictor in predictors:
            level = levels.get(predictor.consequent)
            if level is None:
                continue
            for term in predictor.antecedent:
                predicate = term.predicate
                if predicate.name in _NO_GOAL:
                    continue
                goal = (
                    Predicate(CAN, predicate)
                    if predicate in actions and predicate.name != MOVE
                    else None
                    if predicate in actions
                    else predicate
                )
                if goal is not None and levels.get(goal, 10**6) > level + 1:
                    levels[goal] = level + 1
                    changed = True
    return levels
