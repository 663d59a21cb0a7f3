"""Conjunctions of temporal predicates (§2.2-§2.3).

A conjunction is a set of terms that must all hold: ``PRESS(switch1):past & PRESS(switch1)``.
Equality is set equality (the order of the terms does not change what it means); the order the
terms were written in is kept for printing, so a predictor copied from the paper prints back as
written. The empty conjunction is the *null conjunction* from which the learner's search starts.
"""

from __future__ import annotations

from collections.abc import Iterable, Iterator

from skinnerlab.language.term import Term

__all__ = ["Conjunction"]


class Conjunction:
    """An immutable conjunction of distinct terms, hashable and cheap to compare."""

    __slots__ = ("_hash", "_text", "term_set", "terms")

    terms: tuple[Term, ...]
    #: The terms as a set, for subset tests (§2.6, deletion rule 3) and the learner's hot path.
    term_set: frozenset[Term]

    def __init__(self, terms: Iterable[Term] = ()) -> None:
        ordered = tuple(terms)
        as_set = frozenset(ordered)
        if len(as_set) != len(ordered):
            seen: set[Term] = set()
            twice = next(t for t in ordered if t in seen or seen.add(t))
            raise ValueError(f"term '{twice}' appears twice in the conjunction")
        for term in ordered:
            if not isinstance(term, Term):
                raise TypeError(f"a conjunction holds terms, not {term!r}")
        text = " & ".join(map(str, ordered))
        object.__setattr__(self, "terms", ordered)
        object.__setattr__(self, "term_set", as_set)
        object.__setattr__(self, "_text", text)
        # Order-independent and the same in every process (no string-hash randomisation).
        object.__setattr__(self, "_hash", sum(t._hash for t in ordered) & 0xFFFFFFFFFFFF ^ len(ordered))

    def __setattr__(self, key: str, value: object) -> None:
        raise AttributeError(f"{type(self).__name__} is immutable")

    def __delattr__(self, key: str) -> None:
        raise AttributeError(f"{type(self).__name__} is immutable")

    def __eq__(self, other: object) -> bool:
        if self is other:
            return True
        if not isinstance(other, Conjunction):
            return NotImplemented
        return self._hash == other._hash and self.term_set == other.term_set

    def __hash__(self) -> int:
        return self._hash

    def __len__(self) -> int:
        return len(self.terms)

    def __iter__(self) -> Iterator[Term]:
        return iter(self.terms)

    def __contains__(self, term: object) -> bool:
        return term in self.term_set

    def __reduce__(self) -> tuple[type[Conjunction], tuple[tuple[Term, ...]]]:
        return (Conjunction, (self.terms,))

    def __str__(self) -> str:
        return self._text if self.terms else "(null conjunction)"

    def __repr__(self) -> str:
        return f"Conjunction({str(self)!r})"

    def is_strict_subset_of(self, other: Conjunction) -> bool:
        """True when every term of this conjunction is in ``other`` and ``other`` has more."""
        return self.term_set < other.term_set

    def with_term(self, term: Term) -> Conjunction:
        """This conjunction extended by ``term`` (the incremental search of §2.3)."""
        return Conjunction((*self.terms, term))
