"""The table passes of the learner's hot path (§2.3, §2.6), compiled where a C compiler was found.

Counting each step's satisfied conjunctions, counting a reward in a reinforcer's table, a table's
sums of reward rates and counts, its best entries and its candidates' merits are where the learner
spends most of its time, and they are loops over dicts of counts that Python runs an operation at
a time. ``pip install`` builds them in C (``_tables.c``) when the machine has a C compiler; each C
function does the same operations in the same order as its Python twin here, so a run is bit for
bit the same either way (docs/model.md, "Speed"). Without the compiled module, or with the
environment variable ``SKINNERLAB_PURE_PYTHON=1`` set before skinnerlab is imported, the Python
below runs. :data:`COMPILED` says which.
"""

from __future__ import annotations

import importlib
import os
from collections import Counter
from collections.abc import Callable, Iterable, Mapping
from types import ModuleType
from typing import Any, TypeVar, cast

from skinnerlab.language.conjunction import Conjunction
from skinnerlab.language.term import Term
from skinnerlab.subjects.skinnerbot.merit import merit

__all__ = ["COMPILED", "best", "count_larger", "count_members", "merits", "table_sums"]


def count_larger(
    terms: set[Term],
    index: Mapping[Term, list[Conjunction]],
    rests: Mapping[Term, list[bytes]],
    term_ids: Mapping[Term, int],
    counts: Counter[Conjunction],
) -> list[Conjunction]:
    """The conjunctions of ``index[term]`` for each term of ``terms`` (in the set's order) all of
    whose terms held, in bucket order, each counted once in ``counts``. ``rests[term]`` is each
    bucket entry's terms other than ``term``, as their numbers in ``term_ids`` (uint32s): what the
    compiled version tests, against a bitset of the terms that held."""
    larger: list[Conjunction] = []
    holds = terms.issuperset  # the subset tests run in C, a bucket at a time
    for term in terms:
        bucket = index.get(term)
        if bucket:
            larger += filter(holds, bucket)
    counts.update(larger)  # counted in C
    return larger


def count_members(counter: Counter[Conjunction], items: list[Conjunction], members: set[Conjunction]) -> None:
    """Count once each of ``items`` that is one of ``members``, in order."""
    counter.update(filter(members.__contains__, items))


def table_sums(
    conjunctions: Iterable[Conjunction],
    counts: Mapping[Conjunction, int],
    baseline: Mapping[Conjunction, int],
    rewarded: Mapping[Conjunction, int],
) -> list[float]:
    """Sums of reward rate, its square, reward count and its square over ``conjunctions``, in
    their order (the order fixes the float sums; one never rewarded adds nothing)."""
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


def best(
    conjunctions: list[Conjunction],
    rate_bar: float,
    reward_bar: float,
    counts: Mapping[Conjunction, int],
    baseline: Mapping[Conjunction, int],
    rewarded: Mapping[Conjunction, int],
) -> list[Conjunction]:
    """Those of ``conjunctions`` whose reward rate (0 if never satisfied) reaches ``rate_bar`` or
    whose reward count reaches ``reward_bar``, in order."""
    found = []
    since, reward_count = baseline.get, rewarded.get
    for c in conjunctions:
        n = counts[c] - since(c, 0)
        r = reward_count(c, 0)
        if (r / n if n > 0 else 0.0) >= rate_bar or r >= reward_bar:
            found.append(c)
    return found


def merits(
    conjunctions: list[Conjunction],
    counts: Mapping[Conjunction, int],
    baseline: Mapping[Conjunction, int],
    rewarded: Mapping[Conjunction, int],
) -> list[float]:
    """Each conjunction's merit as a predictor of the table's reinforcer (0.0 if never rewarded)."""
    since, reward_count = baseline.get, rewarded.get
    scores = []
    for c in conjunctions:
        r = reward_count(c, 0)
        scores.append(merit(r, counts[c] - since(c, 0)) if r else 0.0)
    return scores


def _compiled() -> ModuleType | None:
    """The compiled module, unless it was not built or ``SKINNERLAB_PURE_PYTHON`` asks for the Python."""
    if os.environ.get("SKINNERLAB_PURE_PYTHON", "") not in ("", "0"):
        return None
    try:
        return importlib.import_module("skinnerlab.subjects.skinnerbot._tables")
    except ImportError:
        return None


F = TypeVar("F", bound=Callable[..., Any])


def _exact(compiled: Callable[..., Any], python: F) -> F:
    """The compiled function, or the Python one for counts too large for its C arithmetic (it then
    raises OverflowError before changing anything)."""

    def call(*args: Any) -> Any:
        try:
            return compiled(*args)
        except OverflowError:
            return python(*args)

    call.__doc__ = python.__doc__
    return cast(F, call)


#: The Python versions, kept whichever runs: the tests compare the two.
PYTHON: dict[str, Callable[..., Any]] = {
    "count_larger": count_larger,
    "count_members": count_members,
    "table_sums": table_sums,
    "best": best,
    "merits": merits,
}

_module = _compiled()
#: Whether the compiled table passes are in use.
COMPILED = _module is not None
if _module is not None:
    # the counting functions never overflow (they add Python ints); the readers may
    count_larger = _module.count_larger
    count_members = _module.count_members
    table_sums = _exact(_module.table_sums, table_sums)
    best = _exact(_module.best, best)
    merits = _exact(_module.merits, merits)
