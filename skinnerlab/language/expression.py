"""Expressions that protocol files write in the predictor notation.

A protocol speaks of the box in four kinds of expression, each parsed by
``grammars/expression.lark`` and printed back by ``str()`` to text that parses to an equal value:

- a **condition** over percepts, actions, device states and trial variables:
  ``AT(sw1-loc) & switch1 = extended``, ``not $correction``, ``always``;
- an **effect** that sets a device's state, optionally guarded:
  ``$other := extended unless $correction``;
- a **duration** in steps: ``6``, ``uniform(9, 15)``, ``geometric(0.2)``, ``$delay``;
- a **trial variable**'s rule for drawing its value each trial: ``alternate(switch1, switch2)``,
  ``random(...)``, ``balanced(...)``, ``other($sample)``, or a duration.

Predicates inside expressions are *patterns*: their argument may be a trial variable
(``PRESS($sample)``) or, in a box's action list, the wildcard ``*`` (``GOTO(*)``: every location).
A pattern is an ordinary :class:`~skinnerlab.language.predicate.Predicate` whose argument text
starts with ``$`` or is ``*``; :func:`substitute` binds it to a ground predicate.
"""

from __future__ import annotations

from collections.abc import Mapping
from dataclasses import dataclass
from typing import TypeAlias

from skinnerlab.language.predicate import Predicate

__all__ = [
    "WILDCARD",
    "AllOf",
    "Alternate",
    "Always",
    "AnyOf",
    "Assign",
    "Balanced",
    "Condition",
    "Duration",
    "Equals",
    "Fixed",
    "Flag",
    "Generator",
    "Geometric",
    "Holds",
    "Never",
    "Not",
    "OtherThan",
    "RandomChoice",
    "Reference",
    "Uniform",
    "VariableDuration",
    "is_variable",
    "substitute",
]

WILDCARD = "*"


def is_variable(text: str) -> bool:
    """True for a trial-variable reference such as ``$sample``."""
    return text.startswith("$")


# --- references: a name, or a trial variable standing for one --------------------------------


@dataclass(frozen=True, slots=True)
class Reference:
    """A device, state, location or value name, or a ``$variable`` standing for one."""

    text: str

    @property
    def is_variable(self) -> bool:
        return is_variable(self.text)

    @property
    def variable(self) -> str:
        """The variable's name without the ``$``."""
        return self.text[1:]

    def resolve(self, bindings: Mapping[str, str]) -> str:
        """The name this reference stands for under ``bindings`` (variable name → value)."""
        return str(bindings[self.text[1:]]) if self.is_variable else self.text

    def __str__(self) -> str:
        return self.text


# --- conditions ------------------------------------------------------------------------------


@dataclass(frozen=True, slots=True)
class Always:
    """The condition that always holds (an action that is always available)."""

    def __str__(self) -> str:
        return "always"


@dataclass(frozen=True, slots=True)
class Never:
    """The condition that never holds."""

    def __str__(self) -> str:
        return "never"


@dataclass(frozen=True, slots=True)
class Holds:
    """A predicate pattern that holds: a percept the subject has or an action it takes."""

    pattern: Predicate

    def __str__(self) -> str:
        return str(self.pattern)


@dataclass(frozen=True, slots=True)
class Equals:
    """``left = right`` (or ``!=`` when ``negated``): a device's state, or a variable's value."""

    left: Reference
    right: Reference
    negated: bool = False

    def __str__(self) -> str:
        return f"{self.left} {'!=' if self.negated else '='} {self.right}"


@dataclass(frozen=True, slots=True)
class Flag:
    """A boolean trial variable that is true, such as ``$correction`` on a correction trial."""

    variable: str

    def __str__(self) -> str:
        return f"${self.variable}"


@dataclass(frozen=True, slots=True)
class Not:
    """The negation of a condition: ``not $correction``."""

    operand: Condition

    def __str__(self) -> str:
        inner = str(self.operand)
        return f"not ({inner})" if isinstance(self.operand, (AllOf, AnyOf)) else f"not {inner}"


@dataclass(frozen=True, slots=True)
class AllOf:
    """Conditions joined by ``&``; all must hold."""

    operands: tuple[Condition, ...]

    def __str__(self) -> str:
        return " & ".join(f"({o})" if isinstance(o, AnyOf) else str(o) for o in self.operands)


@dataclass(frozen=True, slots=True)
class AnyOf:
    """Conditions joined by ``|``; at least one must hold."""

    operands: tuple[Condition, ...]

    def __str__(self) -> str:
        return " | ".join(map(str, self.operands))


Condition: TypeAlias = Always | Never | Holds | Equals | Flag | Not | AllOf | AnyOf


# --- effects ---------------------------------------------------------------------------------


@dataclass(frozen=True, slots=True)
class Assign:
    """``device := state``, applied at the end of the step; ``guard`` gates it (``if``/``unless``)."""

    device: Reference
    state: Reference
    guard: Condition | None = None
    unless: bool = False

    def __str__(self) -> str:
        text = f"{self.device} := {self.state}"
        if self.guard is not None:
            text += f" {'unless' if self.unless else 'if'} {self.guard}"
        return text


# --- durations and trial variables -----------------------------------------------------------


@dataclass(frozen=True, slots=True)
class Fixed:
    """A fixed number of steps."""

    steps: int

    def __str__(self) -> str:
        return str(self.steps)


@dataclass(frozen=True, slots=True)
class Uniform:
    """A whole number of steps drawn uniformly from ``low..high`` inclusive."""

    low: int
    high: int

    def __str__(self) -> str:
        return f"uniform({self.low}, {self.high})"


@dataclass(frozen=True, slots=True)
class Geometric:
    """A number of steps ≥ 1 with a constant chance ``p`` of ending each step (mean ``1/p``)."""

    p: float

    def __str__(self) -> str:
        return f"geometric({self.p!r})"


@dataclass(frozen=True, slots=True)
class VariableDuration:
    """The duration held in a trial variable: ``$delay``."""

    variable: str

    def __str__(self) -> str:
        return f"${self.variable}"


Duration: TypeAlias = Fixed | Uniform | Geometric | VariableDuration


@dataclass(frozen=True, slots=True)
class Alternate:
    """Values taken in turn, trial after trial: ``alternate(switch1, switch2)``."""

    values: tuple[str, ...]

    def __str__(self) -> str:
        return f"alternate({', '.join(self.values)})"


@dataclass(frozen=True, slots=True)
class RandomChoice:
    """A value drawn at random each trial: ``random(switch1, switch2)``."""

    values: tuple[str, ...]

    def __str__(self) -> str:
        return f"random({', '.join(self.values)})"


@dataclass(frozen=True, slots=True)
class Balanced:
    """Values drawn in shuffled blocks, each once per block: ``balanced(switch1, switch2)``."""

    values: tuple[str, ...]

    def __str__(self) -> str:
        return f"balanced({', '.join(self.values)})"


@dataclass(frozen=True, slots=True)
class OtherThan:
    """A value of another variable's set other than its current one: ``other($sample)``."""

    variable: str

    def __str__(self) -> str:
        return f"other(${self.variable})"


Generator: TypeAlias = Alternate | RandomChoice | Balanced | OtherThan | Duration


# --- patterns --------------------------------------------------------------------------------


def substitute(pattern: Predicate, bindings: Mapping[str, str]) -> Predicate:
    """The ground predicate a pattern stands for: ``PRESS($sample)`` → ``PRESS(switch1)``."""
    argument = pattern.argument
    if isinstance(argument, Predicate):
        inner = substitute(argument, bindings)
        return pattern if inner is argument else Predicate(pattern.name, inner)
    if is_variable(argument):
        return Predicate(pattern.name, str(bindings[argument[1:]]))
    return pattern
