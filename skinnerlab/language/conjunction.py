"""Conjunctions of temporal predicates (§2.2-§2.3).

A conjunction is a set of terms that must all hold: ``PRESS(switch1):past & PRESS(switch1)``.
Equality is set equality (the order of the terms does not change what it means); the order the
terms were written in is kept for printing, so a predictor copied from the paper prints back as
written. The empty conjunction is the *null conjunction* from which the learner's search starts.

A conjunction *is* a ``frozenset`` of its terms, so hashing, equality and subset tests run at C
speed in the learner's per-step loop; its hash comes from the terms' text-derived hashes, so it is
the same in every run.
"""

from __future__ import annotations

from collections.abc import Iterable, Iterator
from typing import Any

from skinnerlab.language.term import Term

__all__ = ["Conjunction"]


class Conjunction(frozenset[Term]):
    """An immutable conjunction of distinct terms, hashable and cheap to compare."""

    __slots__ = ("_text", "terms")

    terms: tuple[Term, ...]
    _text: str  # unset until first printed: the learner makes thousands and prints few

    def __new__(cls, terms: Iterable[Term] = ()) -> Conjunction:
        ordered = tuple(terms)
        for term in ordered:
            if not isinstance(term, Term):
                raise TypeError(f"a conjunction holds terms, not {term!r}")
        self = super().__new__(cls, ordered)
        if len(self) != len(ordered):
            seen: set[Term] = set()
            for twice in ordered:
                if twice in seen:
                    raise ValueError(f"term '{twice}' appears twice in the conjunction")
                seen.add(twice)
        object.__setattr__(self, "terms", ordered)
        return self

    def __init__(self, terms: Iterable[Term] = ()) -> None:  # the work is done in __new__
        pass

    @classmethod
    def of_distinct(cls, terms: tuple[Term, ...]) -> Conjunction:
        """The conjunction of ``terms``, known to be distinct terms, in that order, made without
        checking them (the learner's joins of §2.3 make thousands)."""
        self = frozenset.__new__(cls, terms)
        object.__setattr__(self, "terms", terms)
        return self

    def __setattr__(self, key: str, value: object) -> None:
        raise AttributeError(f"{type(self).__name__} is immutable")

    def __delattr__(self, key: str) -> None:
        raise AttributeError(f"{type(self).__name__} is immutable")

    __hash__ = frozenset.__hash__
    __eq__ = frozenset.__eq__
    __ne__ = frozenset.__ne__

    def __iter__(self) -> Iterator[Term]:
        return iter(self.terms)

    def __reduce__(self) -> tuple[type[Conjunction], tuple[tuple[Term, ...]]]:
        return (Conjunction, (self.terms,))

    def __copy__(self) -> Conjunction:
        return self

    def __deepcopy__(self, memo: dict[int, Any]) -> Conjunction:
        return self

    def __str__(self) -> str:
        text: str | None = getattr(self, "_text", None)
        if text is None:
            text = " & ".join(map(str, self.terms)) if self.terms else "(null conjunction)"
            object.__setattr__(self, "_text", text)
        return text

    def __repr__(self) -> str:
        return f"Conjunction({str(self)!r})"

    @property
    def term_set(self) -> frozenset[Term]:
        """The terms as a set (the conjunction itself), for subset tests (§2.6, deletion rule 3)."""
        return self

    def is_strict_subset_of(self, other: Conjunction) -> bool:
        """True when every term of this conjunction is in ``other`` and ``other`` has more."""
        return frozenset.__lt__(self, other)

    def with_term(self, term: Term) -> Conjunction:
        """This conjunction extended by ``term`` (the incremental search of §2.3)."""
        return Conjunction((*self.terms, term))
