"""Temporal predicates ("terms"): a predicate with a tag saying when it holds (§2.2, Table 2).

Relative to the time ``t`` at which a conjunction is evaluated: ``:fut`` is true at ``t+1``,
``:now`` at ``t``, ``:prev`` at ``t-1`` and ``:past`` at some ``t' < t``. ``:now`` is implied
when no tag is written, and printed without it.
"""

from __future__ import annotations

from enum import StrEnum
from typing import ClassVar
from zlib import crc32

from skinnerlab.language.predicate import Predicate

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


class Term:
    """An immutable, interned temporal predicate such as ``PRESS(switch1):past``."""

    __slots__ = ("__weakref__", "_hash", "_text", "predicate", "tag")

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
        self = object.__new__(cls)
        text = str(predicate) if tag is TemporalTag.NOW else f"{predicate}:{tag.value}"
        object.__setattr__(self, "predicate", predicate)
        object.__setattr__(self, "tag", tag)
        object.__setattr__(self, "_text", text)
        object.__setattr__(self, "_hash", crc32(text.encode()))
        cls._interned[key] = self
        return self

    def __setattr__(self, key: str, value: object) -> None:
        raise AttributeError(f"{type(self).__name__} is immutable")

    def __delattr__(self, key: str) -> None:
        raise AttributeError(f"{type(self).__name__} is immutable")

    def __hash__(self) -> int:
        return self._hash

    def __reduce__(self) -> tuple[type[Term], tuple[Predicate, TemporalTag]]:
        return (Term, (self.predicate, self.tag))

    def __copy__(self) -> Term:
        return self

    def __deepcopy__(self, memo: dict) -> Term:
        return self

    def __str__(self) -> str:
        return self._text

    def __repr__(self) -> str:
        return f"Term({self._text!r})"

    def __lt__(self, other: Term) -> bool:
        return self._text < other._text
