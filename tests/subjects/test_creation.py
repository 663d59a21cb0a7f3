"""Creation's choice of conjunctions (§2.6; docs/model.md R20): the candidates of top merit, fewest
terms first, passing over the reinforcer's predictors and those displaced within the cooldown."""

from __future__ import annotations

import random
from array import array

from hypothesis import given, settings
from hypothesis import strategies as st

from skinnerlab.language import parse_predicate, parse_term
from skinnerlab.language.conjunction import Conjunction
from skinnerlab.language.term import TemporalTag, Term
from skinnerlab.subjects.skinnerbot import creation
from skinnerlab.subjects.skinnerbot.conjunctions import NULL, ConjunctionRegistry
from skinnerlab.subjects.skinnerbot.predictor import LivePredictor
from skinnerlab.subjects.skinnerbot.reinforcer import ReinforcerState
from skinnerlab.subjects.skinnerbot.tables import NUMBER

WATER = parse_predicate("RECEIVE(water)")
TERMS = [parse_term(t) for t in ("SEE(light)", "PRESS(bar)", "HEAR(pump):past", "GOTO(a)", "AT(a):prev")]


def _reference(
    state: ReinforcerState,
    table: list[Conjunction],
    registry: ConjunctionRegistry,
    t: int,
    cooldown: int,
    picks: int,
    rng: random.Random,
    min_merit: float,
) -> list[Conjunction]:
    """§2.6 as written: filter the candidates, score them all, keep those tied at the top."""
    taken = {p.conjunction for p in state.predictors}
    deleted = state.deleted if cooldown else {}
    candidates = [c for c in table if not (c is NULL or c in taken or (c in deleted and t - deleted[c] < cooldown))]
    if not candidates:
        return []
    scores = [state.merit_of(registry, c) for c in candidates]
    top = max(scores)
    if min_merit and top < min_merit:
        return []
    tied = [c for score, c in zip(scores, candidates, strict=True) if score >= top - 1e-12]
    fewest = min(len(c) for c in tied)
    tied = sorted((c for c in tied if len(c) == fewest), key=str)
    return rng.sample(tied, min(picks, len(tied)))


steps = st.lists(st.tuples(st.sets(st.integers(0, len(TERMS) - 1)), st.booleans()), min_size=1, max_size=30)


@settings(max_examples=200, deadline=None)
@given(
    steps,
    st.lists(st.sets(st.integers(0, len(TERMS) - 1), min_size=2, max_size=3), max_size=6),
    st.data(),
    st.integers(0, 20),
    st.integers(1, 3),
    st.sampled_from([0.0, 0.2, 0.5]),
)
def test_creation_chooses_as_section_2_6_says(
    history: list[tuple[set[int], bool]],
    larger: list[set[int]],
    data: st.DataObject,
    cooldown: int,
    picks: int,
    min_merit: float,
) -> None:
    registry = ConjunctionRegistry()
    own = frozenset({Term(WATER, TemporalTag.NOW), Term(WATER, TemporalTag.FUT)})
    state = ReinforcerState(WATER, 0, "primary", 0, own)
    state.start_counting(registry)
    for group in larger:
        state.add_larger(registry, Conjunction(sorted((TERMS[i] for i in group), key=str)))
    singles = 0
    for held, rewarded in history:  # small counts, so that merits often tie
        singles = len(registry.count({TERMS[i] for i in held}))
        if rewarded:
            state.count_reward(registry, singles)
    table = state.in_table(registry, singles)
    members = [registry.kept[n] for n in array(NUMBER, table)]
    t = len(history)
    for c in data.draw(st.lists(st.sampled_from(members))):  # some are its predictors already
        state.predictors.append(LivePredictor(len(state.predictors) + 1, state, c, 0))
    for c in data.draw(st.lists(st.sampled_from(members))):  # some were displaced, at some step
        state.deleted[c] = data.draw(st.integers(0, t))
    seed = data.draw(st.integers(0, 2**16))
    found = creation.chosen(
        state, table, registry, t, cooldown=cooldown, picks=picks, rng=random.Random(seed), min_merit=min_merit
    )
    expected = _reference(state, members, registry, t, cooldown, picks, random.Random(seed), min_merit)
    assert found == expected
