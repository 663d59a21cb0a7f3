"""The table passes of the learner's hot path (§2.3, §2.6), compiled where a C compiler was found.

Counting each step's satisfied conjunctions, counting a reward in a reinforcer's table, a table's
sums of reward rates and counts, its best entries, its candidates' merits and creation's top
candidates are where the learner spends most of its time. The counts they read and write are
integer arrays indexed by each conjunction's number in the registry (:mod:`.conjunctions`): the
global satisfied counts, and each reinforcer's baseline and reward counts (:mod:`.reinforcer`),
where a number past an array's end reads 0. ``pip install`` builds these passes in C
(``_tables.c``) when the machine has a C compiler; each C function does the same operations in the
same order as its Python twin here, so a run is bit for bit the same either way (docs/model.md,
"Speed"). Without the compiled module, or with the environment variable
``SKINNERLAB_PURE_PYTHON=1`` set before skinnerlab is imported, the Python below runs.
:data:`COMPILED` says which. The compiled module also lets the learner take the objects it keeps
for good, and that can be in no reference cycle, out of the garbage collector's walks
(:func:`untrack`).
"""

from __future__ import annotations

import importlib
import os
from array import array
from collections.abc import Callable, Collection, Iterator, Mapping, Sequence
from types import ModuleType
from typing import Any, TypeVar, cast

from skinnerlab.language.conjunction import Conjunction
from skinnerlab.language.term import Term
from skinnerlab.subjects.skinnerbot.merit import merit

__all__ = [
    "COMPILED",
    "COUNT",
    "NUMBER",
    "append_record",
    "best",
    "count_rewarded",
    "count_satisfied",
    "flagged",
    "kept_conjunction",
    "merits",
    "sums_by_pool",
    "table_numbers",
    "table_sums",
    "top_candidates",
    "untrack",
]

#: The array type code of the counts: signed 64-bit ints (a count past 2**63 - 1 is an OverflowError).
COUNT = "q"
#: The array type code of an unsigned 32-bit int here: conjunction and term numbers, as the C reads them.
NUMBER = next(code for code in "IL" if array(code).itemsize == 4)


def _at(values: Sequence[int], number: int) -> int:
    """``values[number]``, 0 past the end (a conjunction kept after the array was last extended)."""
    return values[number] if number < len(values) else 0


def count_satisfied(
    terms: set[Term],
    singles: list[Conjunction],
    buckets: Mapping[Term, bytearray],
    term_ids: Mapping[Term, int],
    numbers: Mapping[Conjunction, int],
    counts: array[int],
) -> bytes:
    """Count one step at which exactly ``terms`` held, in ``counts`` by number: the null conjunction
    (number 0), each of ``singles`` (the one-term conjunctions of ``terms``), and each conjunction
    indexed under a term of ``terms`` (taken in the set's order), all of whose terms held.

    Returns the numbers of every conjunction counted (null, singles, larger, in that order) as
    uint32s. ``buckets[term]`` holds a record of uint32s for each conjunction indexed under ``term``,
    in the order they were indexed: its number, how many other terms it has, and their numbers in
    ``term_ids``. One bytearray a bucket, read in place, keeps the compiled count on memory it
    reads in order."""
    satisfied = array(NUMBER, [0])
    counts[0] += 1
    for single in singles:
        number = numbers[single]
        counts[number] += 1
        satisfied.append(number)
    held = {term_ids[term] for term in terms if term in term_ids}
    for term in terms:
        bucket = buckets.get(term)
        if bucket is None:
            continue
        records = array(NUMBER, bytes(bucket))
        at, end = 0, len(records)
        while at < end:
            number, others = records[at], records[at + 1]
            at += 2 + others
            if held.issuperset(records[at - others : at]):
                counts[number] += 1
                satisfied.append(number)
    return satisfied.tobytes()


def _selected(numbers: Sequence[int], singles: int, excluded: Collection[int], own: bytes | bytearray) -> Iterator[int]:
    """The numbers after the first (the null conjunction's) of a count's ``numbers`` that are in a
    table: the ``singles`` one-term conjunctions unless ``excluded``, and the larger ones where
    ``own`` is non-zero at their number."""
    for at in range(1, len(numbers)):
        number = numbers[at]
        if number not in excluded if at <= singles else number < len(own) and own[number]:
            yield number


def count_rewarded(
    rewarded: array[int], satisfied: bytes, singles: int, excluded: Collection[int], own: bytes | bytearray
) -> None:
    """Count one reward in a reinforcer's table: one more for the null conjunction and for each
    conjunction of ``satisfied`` (numbers as :func:`count_satisfied` returns them) in the table.
    The ``singles`` numbers after the null one are one-term conjunctions, in the table unless
    ``excluded``; the rest are larger ones, in it where ``own`` is non-zero at their number.
    ``rewarded`` must reach the largest number."""
    numbers = array(NUMBER)
    numbers.frombytes(satisfied)
    rewarded[0] += 1
    for number in _selected(numbers, singles, excluded, own):
        rewarded[number] += 1


def table_numbers(satisfied: bytes, singles: int, excluded: Collection[int], own: bytes | bytearray) -> bytes:
    """0 (the null conjunction's number), then each of ``satisfied`` in the table, as
    :func:`count_rewarded` selects them, in order (uint32s)."""
    numbers = array(NUMBER)
    numbers.frombytes(satisfied)
    return array(NUMBER, [0, *_selected(numbers, singles, excluded, own)]).tobytes()


def flagged(satisfied: bytes, flags: bytes | bytearray, kept: list[Conjunction]) -> list[Conjunction]:
    """``kept[number]`` for each of the numbers ``satisfied`` (uint32s) where ``flags`` is
    non-zero, in order."""
    numbers = array(NUMBER)
    numbers.frombytes(satisfied)
    return [kept[number] for number in numbers if number < len(flags) and flags[number]]


def table_sums(
    flags: bytes | bytearray,
    excluded: Collection[int],
    counts: Sequence[int],
    baseline: Sequence[int],
    rewarded: Sequence[int],
) -> list[float]:
    """Sums of reward rate, its square, reward count and its square over the numbers where
    ``flags`` is non-zero, but for those ``excluded``, in ascending order (the order fixes the
    float sums; one never rewarded adds nothing)."""
    rates = squares = 0.0
    total = total_squares = 0
    for number, flag in enumerate(flags):
        if not flag or number in excluded:
            continue
        r = _at(rewarded, number)
        if r:  # a conjunction never rewarded adds nothing; one rewarded has been satisfied (n >= r > 0)
            rate = r / (counts[number] - _at(baseline, number))
            rates += rate
            squares += rate * rate
            total += r
            total_squares += r * r
    return [rates, squares, float(total), float(total_squares)]


_python_table_sums = table_sums  # the Python pass, which sums_by_pool's twin repeats


def sums_by_pool(
    one_term: bytes | bytearray,
    excluded: Collection[int],
    own: bytes | bytearray,
    counts: Sequence[int],
    baseline: Sequence[int],
    rewarded: Sequence[int],
) -> list[float]:
    """Growth's two pools: the :func:`table_sums` of a reinforcer's one-term conjunctions (where
    ``one_term`` is non-zero, but for ``excluded``), then those of its own (where ``own`` is:
    the null and larger ones); eight sums, each pool's in ascending order (one scan, compiled)."""
    return [
        *_python_table_sums(one_term, excluded, counts, baseline, rewarded),
        *_python_table_sums(own, (), counts, baseline, rewarded),
    ]


def best(
    numbers: bytes,
    rate_bar: float,
    reward_bar: float,
    counts: Sequence[int],
    baseline: Sequence[int],
    rewarded: Sequence[int],
) -> bytes:
    """Those of ``numbers`` (uint32s) whose reward rate (0 if never satisfied) reaches ``rate_bar``
    or whose reward count reaches ``reward_bar``, in order (uint32s)."""
    found = array(NUMBER)
    for number in array(NUMBER, numbers):
        n = counts[number] - _at(baseline, number)
        r = _at(rewarded, number)
        if (r / n if n > 0 else 0.0) >= rate_bar or r >= reward_bar:
            found.append(number)
    return found.tobytes()


def merits(numbers: bytes, counts: Sequence[int], baseline: Sequence[int], rewarded: Sequence[int]) -> list[float]:
    """The merit as a predictor of the table's reinforcer at each of ``numbers`` (uint32s; 0.0 if
    never rewarded)."""
    scores = []
    for number in array(NUMBER, numbers):
        r = _at(rewarded, number)
        scores.append(merit(r, counts[number] - _at(baseline, number)) if r else 0.0)
    return scores


def top_candidates(
    numbers: bytes,
    scores: list[float],
    kept: list[Conjunction],
    taken: Collection[Conjunction],
    deleted: Mapping[Conjunction, int],
    t: int,
    cooldown: int,
    min_merit: float,
) -> tuple[float, list[Conjunction]]:
    """Creation's candidates (§2.6; docs/model.md R20): of the conjunctions ``kept[number]`` at
    ``numbers`` (uint32s) but the first (the null one), those not ``taken`` nor deleted fewer than
    ``cooldown`` steps before ``t``. Returns the top of their ``scores`` (-1.0 if there is none)
    and those within 1e-12 of it, in order; none if the top is below 0, or below a non-zero
    ``min_merit``. A conjunction is tested for being a candidate only where its score would raise
    the top so far (``tests/subjects/test_creation.py`` checks this against §2.6 as written)."""
    table = array(NUMBER, numbers)

    def allowed(c: Conjunction) -> bool:
        return not (c in taken or (c in deleted and t - deleted[c] < cooldown))

    top = -1.0  # below every merit
    for at in range(1, len(table)):
        score = scores[at]
        if score > top and allowed(kept[table[at]]):
            top = score
    if top < 0.0 or (min_merit and top < min_merit):
        return top, []
    return top, [
        kept[table[at]] for at in range(1, len(table)) if scores[at] >= top - 1e-12 and allowed(kept[table[at]])
    ]


def untrack(kept: object) -> None:
    """Tell the cyclic garbage collector to stop tracking ``kept``, an object that can be in no
    reference cycle (a kept conjunction, or a set of terms: terms are interned and point at no
    container), so that its collections do not walk the thousands the learner keeps; reference
    counting frees it as before. In Python this does nothing (the ``gc`` module cannot untrack),
    and the run is the same either way."""


def kept_conjunction(cls: type[Conjunction], terms: tuple[Term, ...]) -> Conjunction:
    """The conjunction of ``terms``, distinct terms, in that order (``cls.of_distinct``), made to be
    kept for good: compiled, it and its tuple of terms are made untracked (:func:`untrack`) in
    the same call, and without a call into Python (a join makes about one a step)."""
    return cls.of_distinct(terms)


def append_record(buckets: dict[Term, bytearray], key: Term, number: int, others: list[int]) -> None:
    """Index conjunction ``number`` under ``key``: append to ``buckets[key]`` (made if there is none)
    its record as :func:`count_satisfied` reads it, uint32s: the number, how many others, and
    ``others``, the numbers of its other terms."""
    record = array(NUMBER, [number, len(others), *others]).tobytes()
    bucket = buckets.get(key)
    if bucket is None:
        buckets[key] = bytearray(record)
    else:
        bucket += record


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
    "count_satisfied": count_satisfied,
    "count_rewarded": count_rewarded,
    "flagged": flagged,
    "table_numbers": table_numbers,
    "table_sums": table_sums,
    "sums_by_pool": sums_by_pool,
    "best": best,
    "merits": merits,
    "top_candidates": top_candidates,
    "kept_conjunction": kept_conjunction,
    "append_record": append_record,
}

_module = _compiled()
#: Whether the compiled table passes are in use.
COMPILED = _module is not None
if _module is not None:
    # the counting functions raise OverflowError past 2**63 - 1, as the arrays do; the readers may
    # raise it earlier, where their C arithmetic would not be exact
    count_satisfied = _module.count_satisfied
    count_rewarded = _module.count_rewarded
    flagged = _module.flagged
    table_numbers = _module.table_numbers
    table_sums = _exact(_module.table_sums, table_sums)
    sums_by_pool = _exact(_module.sums_by_pool, sums_by_pool)
    best = _exact(_module.best, best)
    merits = _exact(_module.merits, merits)
    top_candidates = _module.top_candidates
    untrack = _module.untrack
    kept_conjunction = _module.kept_conjunction
    append_record = _module.append_record
