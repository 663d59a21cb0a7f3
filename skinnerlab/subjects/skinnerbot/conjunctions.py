"""The conjunctions the learner keeps, and how often each has been satisfied (§2.3).

One registry for every reinforcer: each step the terms that held at the previous step are found
in working memory, and every kept conjunction all of whose terms are among them is *satisfied*
and counted once. Each kept conjunction has a number, its place in the counts (an integer array;
the null conjunction is 0), and conjunctions are indexed by one of their terms, so a step only
tests the conjunctions whose key term held (the hot path, compiled where it can be: :mod:`.tables`;
docs/model.md, "Speed"). A reinforcer's own table reads these global counts from the step it was
acquired or last reset (see :mod:`.reinforcer`).
"""

from __future__ import annotations

from array import array
from collections.abc import Iterable, Iterator, MutableMapping

from skinnerlab.language.conjunction import Conjunction
from skinnerlab.language.term import TemporalTag, Term
from skinnerlab.subjects.skinnerbot.tables import (
    COUNT,
    NUMBER,
    append_record,
    count_satisfied,
    flagged,
    kept_conjunction,
)

__all__ = ["NULL", "ConjunctionRegistry", "Counts", "reach", "term_order"]

#: The null conjunction: satisfied at every step; its reward rate is the reinforcer's base rate.
NULL = Conjunction(())

_TAG_RANK = {TemporalTag.PAST: 0, TemporalTag.PREV: 1, TemporalTag.NOW: 2, TemporalTag.FUT: 3}


_ORDER: dict[Term, tuple[int, str]] = {}  # each term's place in that order, worked out once


def term_order(term: Term) -> tuple[int, str]:
    """The paper's order of terms: remembered ones first, then the present, then ``:fut``."""
    found = _ORDER.get(term)
    if found is None:
        found = _ORDER[term] = (_TAG_RANK[term.tag], str(term.predicate))
    return found


def _sorted(terms: Iterable[Term]) -> tuple[Term, ...]:
    """``terms`` in the paper's order (:func:`term_order`)."""
    order = _ORDER
    for each in terms:  # each term's place, worked out once, then read at C speed by sorted
        if each not in order:
            term_order(each)
    return tuple(sorted(terms, key=order.__getitem__))


def _in_order(terms: tuple[Term, ...], term: Term) -> tuple[Term, ...]:
    """``terms``, in the paper's order (:func:`term_order`), with ``term``, not among them, put in
    its place: what sorting them all gives, since no two terms have the same place."""
    place, order = term_order(term), _ORDER
    for at in range(len(terms)):
        each = terms[at]
        if (order.get(each) or term_order(each)) > place:
            return (*terms[:at], term, *terms[at:])
    return (*terms, term)


def reach(values: array[int] | bytearray, size: int) -> None:
    """Extend ``values`` with zeros to at least ``size`` items (a number past the end reads 0)."""
    missing = size - len(values)
    if missing == 1:  # the common case: one conjunction kept since
        values.append(0)
    elif missing > 0:
        if isinstance(values, bytearray):
            values.extend(bytes(missing))
        else:
            values.frombytes(bytes(values.itemsize * missing))


class Counts(MutableMapping[Conjunction, int]):
    """Counts kept by conjunction number, read and written by conjunction, as a ``Counter`` is: a
    conjunction not counted reads 0, and only non-zero counts are listed (for tests and inspection;
    the learner's passes read the arrays)."""

    def __init__(self, numbers: dict[Conjunction, int], values: array[int]) -> None:
        self._numbers = numbers
        self._values = values

    def __getitem__(self, conjunction: Conjunction) -> int:
        number = self._numbers.get(conjunction)
        values = self._values
        return values[number] if number is not None and number < len(values) else 0

    def __setitem__(self, conjunction: Conjunction, value: int) -> None:
        number = self._numbers[conjunction]  # only a kept conjunction has a place
        reach(self._values, number + 1)
        self._values[number] = value

    def __delitem__(self, conjunction: Conjunction) -> None:
        self[conjunction] = 0

    def __iter__(self) -> Iterator[Conjunction]:
        values = self._values
        return (c for c, number in self._numbers.items() if number < len(values) and values[number])

    def __len__(self) -> int:
        return sum(1 for _ in self)


class ConjunctionRegistry:
    """Every conjunction the learner keeps, numbered, with the number of steps each has been satisfied."""

    def __init__(self) -> None:
        #: each kept conjunction's number: its place in the counts, in the order they were kept
        self.numbers: dict[Conjunction, int] = {NULL: 0}
        #: how often each has been satisfied, by number
        self.counts: array[int] = array(COUNT, [0])
        #: each kept conjunction, by number
        self.kept: list[Conjunction] = [NULL]
        #: non-zero at the number of each one-term conjunction
        self.one_term = bytearray(1)
        #: non-zero at the number of each conjunction a predictor uses (see :meth:`watch`)
        self.watched = bytearray(1)
        self._waiting: set[Conjunction] = set()  # watched, and not kept yet
        #: the numbers of the conjunctions satisfied at the last count (uint32s: null, singles, larger)
        self.satisfied: bytes = b""
        self._single: dict[Term, Conjunction] = {}
        self._singles_counted = 0  # how many of the satisfied were one-term conjunctions
        # the conjunctions indexed under each term, as uint32 records (number, how many other
        # terms, their numbers in _term_ids): what the count reads (tables.count_satisfied)
        self._buckets: dict[Term, bytearray] = {}
        self._term_ids: dict[Term, int] = {}
        self._size: dict[Term, int] = {}  # how many conjunctions each bucket holds
        self._by_terms: dict[frozenset[Term], Conjunction] = {}  # by its set of terms
        self._joined: dict[Conjunction, dict[Term, Conjunction]] = {}  # conjunction → term → joined

    @property
    def satisfied_count(self) -> Counts:
        """How often each kept conjunction has been satisfied, by conjunction."""
        return Counts(self.numbers, self.counts)

    def _keep(self, conjunction: Conjunction) -> int:
        """Number a new conjunction, counted from zero."""
        number = self.numbers[conjunction] = len(self.counts)
        self.counts.append(0)
        self.kept.append(conjunction)
        self.one_term.append(len(conjunction) == 1)
        waiting = self._waiting
        self.watched.append(bool(waiting) and conjunction in waiting)
        waiting.discard(conjunction)
        return number

    def watch(self, conjunction: Conjunction, watched: bool = True) -> None:
        """Mark whether a predictor uses ``conjunction``, so that each count lists it when it is
        satisfied (:meth:`watched_now`); one not kept yet is marked when it is."""
        number = self.numbers.get(conjunction)
        if number is not None:
            self.watched[number] = watched
        elif watched:
            self._waiting.add(conjunction)
        else:
            self._waiting.discard(conjunction)

    def watched_now(self) -> list[Conjunction]:
        """The watched conjunctions satisfied at the last count, in its order."""
        return flagged(self.satisfied, self.watched, self.kept)

    def single(self, term: Term) -> Conjunction:
        """The one-term conjunction of ``term`` (made once; every term seen is kept)."""
        found = self._single.get(term)
        if found is None:
            found = self._single[term] = Conjunction((term,))
            self._keep(found)
        return found

    def single_of(self, term: Term) -> Conjunction | None:
        """The one-term conjunction of ``term`` if it is kept (it is once the term has been seen)."""
        return self._single.get(term)

    def singles(self) -> Iterable[Conjunction]:
        """Every one-term conjunction kept (one per term ever seen), in the order they were kept."""
        return self._single.values()

    def single_count(self) -> int:
        """How many one-term conjunctions are kept."""
        return len(self._single)

    def joined(self, conjunction: Conjunction, term: Term) -> Conjunction:
        """``conjunction & term``, the same object each time (terms in the paper's order)."""
        single = self._single.get(term)  # a one-term conjunction is a set: the union runs at C speed
        key = conjunction | single if single is not None else frozenset.union(conjunction, (term,))
        found = self._by_terms.get(key)
        if found is None:
            if len(key) > len(conjunction) and (
                len(conjunction) <= 1 or self._by_terms.get(conjunction) is conjunction
            ):
                ordered = _in_order(conjunction.terms, term)  # a conjunction made here is in the paper's order
            else:
                ordered = _sorted(key)  # one made elsewhere may not be
            # untracked with its tuple where compiled: they hold interned terms only, in no cycle
            found = kept_conjunction(Conjunction, ordered)
            self._by_terms[found] = found  # a conjunction is its set of terms: it is its own key
        return found

    def extensions(self, conjunction: Conjunction, terms: Iterable[Term]) -> list[Conjunction]:
        """``conjunction & term`` for each of ``terms`` not in it already, in order (the growth
        step of §2.3, remembered per conjunction since the same pairs come up at every reward)."""
        known = self._joined.get(conjunction)
        if known is None:
            known = self._joined[conjunction] = {}
        found = []
        for term in terms:
            joined = known.get(term)
            if joined is None:
                if term in conjunction:
                    continue
                joined = known[term] = self.joined(conjunction, term)
            found.append(joined)
        return found

    def add(self, conjunction: Conjunction) -> bool:
        """Keep a conjunction of two or more terms; False if it was kept already."""
        if conjunction in self.numbers:
            return False
        number = self._keep(conjunction)
        # Index under its rarest term (the one satisfied least often so far), so that a step
        # tests it only when that term held; ties go to the smaller bucket.
        # (The first term of least (count, bucket size, text), as min() with that key would find.)
        counts, numbers, sizes = self.counts, self.numbers, self._size
        key: Term | None = None
        key_count = key_size = 0
        for term in conjunction.terms:
            count, size = counts[numbers[self.single(term)]], sizes.get(term, 0)
            if (
                key is None
                or count < key_count
                or (count == key_count and (size < key_size or (size == key_size and str(term) < str(key))))
            ):
                key, key_count, key_size = term, count, size
        assert key is not None, "a kept conjunction has two or more terms"
        ids = self._term_ids
        others = [ids.setdefault(term, len(ids)) for term in conjunction.terms if term is not key]
        append_record(self._buckets, key, number, others)
        self._size[key] = self._size.get(key, 0) + 1
        return True

    def count(self, terms: set[Term]) -> list[Conjunction]:
        """Count one step at which exactly ``terms`` held; returns their one-term conjunctions.

        The null conjunction, satisfied at every step, and the larger conjunctions all of whose
        terms held are counted too. The numbers of all those satisfied are left in
        :attr:`satisfied`, for the reinforcers' tables (the larger ones as conjunctions:
        :meth:`larger_satisfied`).
        """
        known, single = self._single, self.single
        singles = [known.get(term) or single(term) for term in terms]
        self.satisfied = count_satisfied(terms, singles, self._buckets, self._term_ids, self.numbers, self.counts)
        self._singles_counted = len(singles)
        return singles

    def larger_satisfied(self) -> list[Conjunction]:
        """The conjunctions of two or more terms satisfied at the last count, in its order."""
        kept, numbers = self.kept, array(NUMBER, self.satisfied)
        return [kept[number] for number in numbers[1 + self._singles_counted :]]

    def __len__(self) -> int:
        return len(self.counts)
