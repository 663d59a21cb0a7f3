"""Growth of the conjunction tables (§2.3; docs/model.md R6, R7): the best conjunctions joined with the best terms.

"Best" is a reward rate or a reward count at least ``best_sd`` standard deviations above the mean
over the reinforcer's table (population SD; conjunctions never satisfied since the reinforcer's
acquisition or reset have rate 0, R6). The best conjunctions that held at the step before the
reward are each joined with the best single terms that held, up to ``max_terms`` terms; a new
conjunction counts from zero (R7). It runs when the reward calls for new predictors, as
creation does (``grow_on``).
"""

from __future__ import annotations

from array import array

from skinnerlab.parameters import SkinnerbotParameters
from skinnerlab.subjects.skinnerbot.conjunctions import NULL, ConjunctionRegistry
from skinnerlab.subjects.skinnerbot.reinforcer import ReinforcerState
from skinnerlab.subjects.skinnerbot.tables import NUMBER, best, sums_by_pool, untrack

__all__ = ["grow"]


def grow(state: ReinforcerState, table: bytes, registry: ConjunctionRegistry, parameters: SkinnerbotParameters) -> None:
    """Add to ``state``'s table the joins of its best conjunctions with its best terms; ``table``
    is the numbers of the satisfied conjunctions of its table (uint32s, the null conjunction's
    first, then the one-term ones)."""
    # the counts, by conjunction number (tables.py)
    counts = (registry.counts, state.baseline_counts, state.reward_counts)
    kept, excluded = registry.kept, state.excluded_numbers(registry)
    singles_size = registry.single_count() - len(excluded)
    # The population statistics of rates and reward counts: over the single terms alone (the
    # best predicates) and over the whole table (the best conjunctions), each summed in the order
    # the conjunctions were kept.
    pools = sums_by_pool(registry.one_term, excluded, state.own, *counts)
    sums, larger_sums = pools[:4], pools[4:]  # larger_sums: the null conjunction and the larger ones
    whole = [a + b for a, b in zip(sums, larger_sums, strict=True)]
    size = singles_size + 1 + len(state.larger)
    rate_bar, reward_bar = _bars(whole, size, parameters.best_sd)
    held = [kept[number] for number in array(NUMBER, best(table, rate_bar, reward_bar, *counts))]
    if parameters.best_pools in ("separate", "predicates") and singles_size:
        single_rate_bar, single_reward_bar = _bars(sums, singles_size, parameters.best_sd)
        one_term = _one_term(table, registry.one_term)
        found = best(one_term, single_rate_bar, single_reward_bar, *counts)
        singles = [kept[number].terms[0] for number in array(NUMBER, found)]
        if parameters.best_pools == "predicates":
            # a best predicate joins with every temporal term of it that held (PRESS(x) and PRESS(x):past)
            chosen = {term.predicate for term in singles}
            terms = [kept[number].terms[0] for number in array(NUMBER, one_term)]
            singles = [term for term in terms if term.predicate in chosen]
    else:
        singles = [c.terms[0] for c in held if len(c) == 1]
    own, max_terms, extended = state.larger, parameters.max_terms, state.extended
    wanted = set(singles)
    for conjunction in held:
        if conjunction is NULL or len(conjunction) >= max_terms:
            continue  # the null conjunction joined with a term is that term, already kept
        done = extended.get(conjunction)
        if done is None:
            done = extended[conjunction] = set()
            untrack(done)  # a set of interned terms, kept for good: in no cycle
            terms = singles
        elif wanted <= done:
            continue  # joined with each of these terms before: the joins are in the table
        else:
            terms = [term for term in singles if term not in done]
        for larger in registry.extensions(conjunction, terms):
            if larger not in own:
                state.add_larger(registry, larger)
        done |= wanted


def _one_term(table: bytes, one_term: bytearray) -> bytes:
    """The numbers of the one-term conjunctions of a table's numbers: those after the null
    conjunction's, up to the first larger one."""
    numbers = array(NUMBER, table)
    end = 1
    while end < len(numbers) and one_term[numbers[end]]:
        end += 1
    return numbers[1:end].tobytes()


def _bars(sums: list[float], size: int, sds: float) -> tuple[float, float]:
    """``mean + sds·SD`` of the rates and of the reward counts, from their sums and sums of squares."""
    bars = []
    for total, squares in ((sums[0], sums[1]), (sums[2], sums[3])):
        mean = total / size
        variance = max(0.0, squares / size - mean * mean)
        bars.append(mean + sds * variance**0.5)
    return bars[0], bars[1]
