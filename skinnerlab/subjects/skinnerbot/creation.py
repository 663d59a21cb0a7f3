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
from skinnerlab.subjects.skinnerbot.conjunctions import ConjunctionRegistry
from skinnerlab.subjects.skinnerbot.reinforcer import ReinforcerState
from skinnerlab.subjects.skinnerbot.tables import merits, top_candidates

__all__ = ["chosen"]


def chosen(
    state: ReinforcerState,
    table: bytes,
    registry: ConjunctionRegistry,
    t: int,
    *,
    cooldown: int,
    picks: int,
    rng: random.Random,
    min_merit: float = 0.0,
) -> list[Conjunction]:
    """The conjunctions to make predictors of ``state``'s reinforcer at step ``t``; ``table`` is
    the numbers of the satisfied conjunctions of its table (uint32s, the null conjunction's first)."""
    scores = merits(table, registry.counts, state.baseline_counts, state.reward_counts)
    taken = {p.conjunction for p in state.predictors}
    deleted = state.deleted if cooldown else {}
    # The top merit among the candidates, and those tied at it (none below creation_min_merit,
    # §2.6 has no floor): the table's conjunctions but the null one (the first), those that are
    # its predictors already and those displaced too recently to be proposed again.
    _, tied = top_candidates(table, scores, registry.kept, taken, deleted, t, cooldown, min_merit)
    if not tied:
        return []  # no candidate, or none good enough
    fewest = min(len(c) for c in tied)
    tied = sorted((c for c in tied if len(c) == fewest), key=str)
    return rng.sample(tied, min(picks, len(tied)))
