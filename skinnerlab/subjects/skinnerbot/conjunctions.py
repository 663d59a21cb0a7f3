"""The conjunctions the learner keeps, and how often each has been satisfied (§2.3).

One registry for every reinforcer: each step the terms that held at the previous step are found
in working memory, and every kept conjunction all of whose terms are among them is *satisfied*
and counted once. Conjunctions are indexed by one of their terms, so a step only tests the
conjunctions whose key term held (the hot path, compiled where it can be: :mod:`.tables`;
docs/model.md, "Speed"). A reinforcer's own table reads
these global counts from the step it was acquired or last reset (see :mod:`.reinforcer`).
"""

from __future__ import annotations

from array import array
from collections import Counter
from collections.abc import Iterable

from skinnerlab.language.conjunction import Conjunction
from skinnerlab.language.term import TemporalTag, Term
from skinnerlab.subjects.skinnerbot.tables import count_larger

__all__ = ["NULL", "ConjunctionRegistry", "term_order"]

#: The null conjunction: satisfied at every step; its reward rate is the reinforcer's base rate.
NULL = Conjunction(())


#: The array type code of an unsigned 32-bit int here (the compiled count reads rests as uint32s).
_UINT32 = next(code for code in "IL" if array(code).itemsize == 4)

_TAG_RANK = {TemporalTag.PAST: 0, TemporalTag.PREV: 1, TemporalTag.NOW: 2, TemporalTag.FUT: 3}


_ORDER: dict[Term, tuple[int, str]] = {}  # each term's place in that order, worked out once


def term_order(term: Term) -> tuple[int, str]:
    """The paper's order of terms: remembered ones first, then the present, then ``:fut``."""
    found = _ORDER.get(term)
    if found is None:
        found = _ORDER[term] = (_TAG_RANK[term.tag], str(term.predicate))
    return found


class ConjunctionRegistry:
    """Every conjunction the learner keeps, with the number of steps each has been satisfied."""

    def __init__(self) -> None:
        self.satisfied_count: Counter[Conjunction] = Counter({NULL: 0})
        self._single: dict[Term, Conjunction] = {}
        self._index: dict[Term, list[Conjunction]] = {}
        # each bucket entry's other terms, in step, by number (what the compiled count tests)
        self._rests: dict[Term, list[bytes]] = {}
        self._term_ids: dict[Term, int] = {}
        self._size: dict[Term, int] = {}
        self._by_terms: dict[frozenset[Term], Conjunction] = {}
        self._joined: dict[Conjunction, dict[Term, Conjunction]] = {}  # conjunction → term → joined

    def single(self, term: Term) -> Conjunction:
        """The one-term conjunction of ``term`` (made once; every term seen is kept)."""
        found = self._single.get(term)
        if found is None:
            found = self._single[term] = Conjunction((term,))
            self.satisfied_count.setdefault(found, 0)
        return found

    def singles(self) -> Iterable[Conjunction]:
        """Every one-term conjunction kept (one per term ever seen)."""
        return self._single.values()

    def joined(self, conjunction: Conjunction, term: Term) -> Conjunction:
        """``conjunction & term``, the same object each time (terms in the paper's order)."""
        key = conjunction.term_set | {term}
        found = self._by_terms.get(key)
        if found is None:
            found = self._by_terms[key] = Conjunction(sorted(key, key=term_order))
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
        if conjunction in self.satisfied_count:
            return False
        self.satisfied_count[conjunction] = 0
        # Index under its rarest term (the one satisfied least often so far), so that a step
        # tests it only when that term held; ties go to the smaller bucket.
        counts = self.satisfied_count
        key = min(
            conjunction.terms,
            key=lambda term: (counts.get(self.single(term), 0), self._size.get(term, 0), str(term)),
        )
        self._index.setdefault(key, []).append(conjunction)
        ids = self._term_ids
        others = array(_UINT32, [ids.setdefault(term, len(ids)) for term in conjunction.terms if term is not key])
        self._rests.setdefault(key, []).append(others.tobytes())
        self._size[key] = self._size.get(key, 0) + 1
        return True

    def count(self, terms: set[Term]) -> tuple[list[Conjunction], list[Conjunction]]:
        """Count one step at which exactly ``terms`` held.

        Returns the satisfied one-term conjunctions and the satisfied larger ones; the null
        conjunction, satisfied at every step, is counted too.
        """
        counts = self.satisfied_count
        counts[NULL] += 1
        known, single = self._single, self.single
        singles = [known.get(term) or single(term) for term in terms]
        counts.update(singles)  # counted in C
        return singles, count_larger(terms, self._index, self._rests, self._term_ids, counts)

    def __len__(self) -> int:
        return len(self.satisfied_count)
