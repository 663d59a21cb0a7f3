"""Temporal predicates ("terms"): a predicate with a tag saying when it holds (§2.2, Table 2).

Relative to the time ``t`` at which a conjunction is evaluated: ``:fut`` is true at ``t+1``,
``:now`` at ``t``, ``:prev`` at ``t-1`` and ``:past`` at some ``t' < t``. ``:now`` is implied
when no tag is written, and printed without it.
"""

from __future__ import annotations

from enum import StrEnum
from typing import ClassVar

from skinnerlab.language.predicate import Predicate
from skinnerlab.language.symbol import Symbol

__all__ = ["TemporalTag", "Term"]


class TemporalTag(StrEnum):
    """The four temporal tags of Table 2."""

    FUT = "fut"
    NOW = "now"
    PREV = "prev"
    PAST = "past"

    def __str__(self) -> str:
        return self.value

    @classmethod
    def names(cls) -> str:
        """The tags as written, for messages: ``:fut, :now, :prev, :past``."""
        return ", ".join(f":{tag.value}" for tag in cls)


class Term(Symbol):
    """An immutable, interned temporal predicate such as ``PRESS(switch1):past``: a symbol
    (:mod:`.symbol`), so equality is identity and hashing runs in C."""

    _interned: ClassVar[dict[tuple[Predicate, TemporalTag], Term]] = {}

    predicate: Predicate
    tag: TemporalTag

    def __new__(cls, predicate: Predicate, tag: TemporalTag = TemporalTag.NOW) -> Term:
        key = (predicate, tag)
        existing = cls._interned.get(key)
        if existing is not None:
            return existing
        if not isinstance(predicate, Predicate):
            raise TypeError(f"a term needs a Predicate, not {predicate!r}")
        tag = TemporalTag(tag)
        self = super().__new__(cls, str(predicate) if tag is TemporalTag.NOW else f"{predicate}:{tag.value}")
        object.__setattr__(self, "predicate", predicate)
        object.__setattr__(self, "tag", tag)
        cls._interned[key] = self
        return self

    def __reduce__(self) -> tuple[type[Term], tuple[Predicate, TemporalTag]]:
        return (Term, (self.predicate, self.tag))
