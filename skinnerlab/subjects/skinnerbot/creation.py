"""Creation of predictors (§2.6): when a reward was unexpected, or a false alarm came first.

The candidates are the conjunctions of the reinforcer's table that held at the step before the
reward, except those that are its predictors already and those whose predictor was displaced too
recently (the cooldown, docs/model.md R20). The ones of top merit, and among them those with the fewest terms,
are tied; ``picks_on_tie`` of them are chosen at random (§2.6 says two; the default is one). With
``creation_min_merit``, none is chosen unless the top merit reaches it (§2.6 has no floor).
"""

from __future__ import annotations

import random

from skinnerlab.language.conjunction import Conjunction
from skinnerlab.subjects.skinnerbot.conjunctions import NULL, ConjunctionRegistry
from skinnerlab.subjects.skinnerbot.reinforcer import ReinforcerState
from skinnerlab.subjects.skinnerbot.tables import merits

__all__ = ["chosen"]


def chosen(
    state: ReinforcerState,
    table: list[Conjunction],
    registry: ConjunctionRegistry,
    t: int,
    *,
    cooldown: int,
    picks: int,
    rng: random.Random,
    min_merit: float = 0.0,
) -> list[Conjunction]:
    """The conjunctions to make predictors of ``state``'s reinforcer at step ``t``; ``table`` is
    the satisfied conjunctions of its table."""
    taken = {p.conjunction for p in state.predictors}
    deleted = state.deleted if cooldown else {}
    candidates = [
        c
        for c in table
        # a predictor already, or displaced too recently to be proposed again
        if not (c is NULL or c in taken or (c in deleted and t - deleted[c] < cooldown))
    ]
    if not candidates:
        return []
    scores = merits(candidates, registry.numbers, registry.counts, state.baseline_counts, state.reward_counts)
    top = max(scores)
    if min_merit and top < min_merit:
        return []  # no candidate good enough (creation_min_merit; §2.6 has no floor)
    tied = [c for score, c in zip(scores, candidates, strict=True) if score >= top - 1e-12]
    fewest = min(len(c) for c in tied)
    tied = sorted((c for c in tied if len(c) == fewest), key=str)
    return rng.sample(tied, min(picks, len(tied)))
