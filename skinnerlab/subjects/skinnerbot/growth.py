"""Growth of the conjunction tables (§2.3; docs/model.md R6, R7): the best conjunctions joined with the best terms.

"Best" is a reward rate or a reward count at least ``best_sd`` standard deviations above the mean
over the reinforcer's table (population SD; conjunctions never satisfied since the reinforcer's
acquisition or reset have rate 0, R6). The best conjunctions that held at the step before the
reward are each joined with the best single terms that held, up to ``max_terms`` terms; a new
conjunction counts from zero (R7). It runs when the reward calls for new predictors, as
creation does (``grow_on``).
"""

from __future__ import annotations

from collections.abc import Iterable, Mapping

from skinnerlab.language.conjunction import Conjunction
from skinnerlab.parameters import SkinnerbotParameters
from skinnerlab.subjects.skinnerbot.conjunctions import NULL, ConjunctionRegistry
from skinnerlab.subjects.skinnerbot.reinforcer import ReinforcerState

__all__ = ["grow"]


def grow(
    state: ReinforcerState, table: list[Conjunction], registry: ConjunctionRegistry, parameters: SkinnerbotParameters
) -> None:
    """Add to ``state``'s table the joins of its best conjunctions with its best terms; ``table``
    is the satisfied conjunctions of its table."""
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
