"""Predicates: the ground atoms the skinnerbot perceives, does and predicts (§2.2).

A predicate is a name and one argument, which may itself be a predicate: ``AT(sw1-loc)``,
``NOT(reinforced)``, ``CAN(PRESS(switch1))``. Predicates are symbols (:mod:`.symbol`): interned, so equality is
identity, and hashed in C from their text, so set and dict orders are the same in every run. They
are dictionary keys in the learner's per-step loop, which makes that matter.
"""

from __future__ import annotations

import re
from typing import ClassVar

from skinnerlab.language.symbol import Symbol

__all__ = ["NAME", "Predicate"]

#: A predicate's name, or a plain argument: letters, digits, underscores, inner hyphens (``sw1-loc``).
NAME = re.compile(r"[A-Za-z_][A-Za-z0-9_]*(-[A-Za-z0-9_]+)*")
#: An argument may also be a trial variable (``$sample``) or the wildcard ``*`` in protocol patterns.
_ARGUMENT = re.compile(r"\$?[A-Za-z_][A-Za-z0-9_]*(-[A-Za-z0-9_]+)*|\*")


class Predicate(Symbol):
    """An immutable, interned predicate ``NAME(argument)``."""

    _interned: ClassVar[dict[tuple[str, str | Predicate], Predicate]] = {}

    name: str
    argument: str | Predicate

    def __new__(cls, name: str, argument: str | Predicate) -> Predicate:
        key = (name, argument)
        existing = cls._interned.get(key)
        if existing is not None:
            return existing
        if not isinstance(name, str):
            raise TypeError(f"a predicate name is a string, not {name!r}")
        if not isinstance(argument, (str, Predicate)):
            raise TypeError(f"a predicate argument is a name or a predicate, not {argument!r}")
        if not NAME.fullmatch(name):
            raise ValueError(f"a predicate name is letters, digits, '_' and inner '-', not {name!r}")
        if isinstance(argument, str) and not _ARGUMENT.fullmatch(argument):
            raise ValueError(f"a predicate argument is a name or a predicate, not {argument!r}")
        self = super().__new__(cls, f"{name}({argument})")
        object.__setattr__(self, "name", name)
        object.__setattr__(self, "argument", argument)
        cls._interned[key] = self
        return self

    def __reduce__(self) -> tuple[type[Predicate], tuple[str, str | Predicate]]:
        return (Predicate, (self.name, self.argument))

    @property
    def innermost(self) -> str:
        """The name at the bottom of a nested predicate: ``bar`` for ``CAN(PRESS(bar))``.

        A loop, not a recursion: a predicate built in Python may be nested deeper than the stack.
        """
        argument = self.argument
        while isinstance(argument, Predicate):
            argument = argument.argument
        return argument
