"""Acquired reinforcers (§2.4, A20, Amb-10): the chain that leads back to a primary reinforcer.

A stimulus in the antecedent of a good predictor (merit at least ``acquisition_merit``, that has
just succeeded) becomes a conditioned reinforcer one level below the predictor's goal; a known one
moves up when a shorter chain appears. An action a predictor needs but cannot take here (an
impasse) makes the CAN goal of that action, one level below the blocked predictor's goal. Level 0
is primary. A fixed predictor set takes its levels from the same chain (:func:`chain_levels`).
"""

from __future__ import annotations

from collections.abc import Sequence

from skinnerlab.language.conjunction import Conjunction
from skinnerlab.language.predicate import Predicate
from skinnerlab.language.predictor import Predictor
from skinnerlab.subjects.skinnerbot.acting import CAN, INTERNAL, MOVE, PLACE
from skinnerlab.subjects.skinnerbot.predictor import LivePredictor
from skinnerlab.subjects.skinnerbot.reinforcer import ReinforcerState

__all__ = ["chain_levels", "conditioned", "stimuli_in"]


def stimuli_in(conjunction: Conjunction, actions: frozenset[Predicate]) -> tuple[Predicate, ...]:
    """The predicates of ``conjunction`` that may become conditioned reinforcers, in order: not
    places, moves, actions or the subject's own predicates (Amb-10)."""
    return tuple(
        term.predicate
        for term in conjunction
        if not (term.predicate.name in (PLACE, MOVE, *INTERNAL) or term.predicate in actions)
    )


def conditioned(
    predictor: LivePredictor, stimuli: Sequence[Predicate], reinforcers: dict[Predicate, ReinforcerState]
) -> list[Predicate]:
    """The stimuli of a good predictor (``stimuli``, from :func:`stimuli_in`) that become
    conditioned reinforcers one level below its goal; known ones at a higher level move up to it
    (a shorter chain to a primary reinforcer has been found)."""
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
    (A20)."""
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
                if predicate.name in (PLACE, *INTERNAL):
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
