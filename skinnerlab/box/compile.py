"""Conditions and effects compiled to plain closures, so the per-step loop only calls functions.

A condition becomes a function of the box's :class:`Situation` at one step; an effect becomes a
``(device, state, guard)`` triple. Variables are bound before compiling (a trial compiles its
phases once per distinct set of variable values), so nothing is looked up by name per step, and
constant parts fold away (``$correction`` is known when a trial starts).

A flag (``$correction``, a ``bernoulli(p)`` variable) and a comparison of trial variables
(``$flag = true``, ``$ratio >= 5``) are known when the trial starts, so they fold to
:func:`ALWAYS` or :func:`NEVER`: zero cost per step. A numeric comparison reads the variables'
values as numbers (the checker refuses one whose variable can hold a name); a value that is not a
number when the trial compiles, from a protocol built around the checker, is a ValueError.
"""

from __future__ import annotations

import math
from collections.abc import Callable, Mapping, Set
from dataclasses import dataclass

from skinnerlab.language.expression import (
    COMPARISONS,
    AllOf,
    Always,
    AnyOf,
    Assign,
    Compare,
    Condition,
    Equals,
    Flag,
    Holds,
    Never,
    Not,
    Reference,
    substitute,
)
from skinnerlab.language.predicate import Predicate
from skinnerlab.protocol.model import LOCATION

__all__ = ["ALWAYS", "NEVER", "CompiledEffect", "Situation", "Test", "compile_condition", "compile_effect"]


class Situation:
    """What conditions are judged against at one step: device states, place, percepts, action.

    ``percepts`` is read, never changed in place: the box gives the same set for each step in a
    state, and a step's percepts are given to the subject too."""

    __slots__ = ("action", "devices", "location", "percepts")

    def __init__(self, devices: dict[str, str], location: str) -> None:
        self.devices = devices
        self.location = location
        self.percepts: Set[Predicate] = frozenset()
        self.action: Predicate | None = None


Test = Callable[[Situation], bool]


def ALWAYS(situation: Situation) -> bool:  # noqa: N802 - a constant-like function
    """The condition that always holds."""
    return True


def NEVER(situation: Situation) -> bool:  # noqa: N802
    """The condition that never holds."""
    return False


@dataclass(frozen=True, slots=True)
class CompiledEffect:
    """``device := state``, applied at the end of a step when ``guard`` (if any) holds."""

    device: str
    state: str
    guard: Test | None = None


def compile_condition(
    condition: Condition, bindings: Mapping[str, str], flags: Mapping[str, bool], domains: Mapping[str, frozenset[str]]
) -> Test:
    """A closure for ``condition`` with trial variables bound (``domains``: each variable's values)."""
    if isinstance(condition, Always):
        return ALWAYS
    if isinstance(condition, Never):
        return NEVER
    if isinstance(condition, Flag):
        if condition.variable in bindings:
            return ALWAYS if bindings[condition.variable] == "true" else NEVER
        return ALWAYS if flags.get(condition.variable, False) else NEVER
    if isinstance(condition, Compare):
        left_value, right_value = (
            _number(condition.left, bindings, condition),
            _number(condition.right, bindings, condition),
        )
        return ALWAYS if COMPARISONS[condition.operator](left_value, right_value) else NEVER
    if isinstance(condition, Holds):
        predicate = substitute(condition.pattern, bindings)
        if predicate.name == LOCATION and isinstance(predicate.argument, str):
            place = predicate.argument
            return lambda s: s.location == place
        return lambda s: s.action is predicate or predicate in s.percepts
    if isinstance(condition, Equals):
        left, right = condition.left, condition.right
        if left.is_variable and left.variable not in bindings and left.variable in flags:
            # A built-in flag compared with a value: $correction = true.
            same = ("true" if flags[left.variable] else "false") == _resolve(right, bindings, flags)
            return ALWAYS if same != condition.negated else NEVER
        if left.is_variable and (right.is_variable or right.text in domains.get(left.variable, ())):
            same = left.resolve(bindings) == _resolve(right, bindings, flags)
            return ALWAYS if same != condition.negated else NEVER
        device, state = left.resolve(bindings), right.resolve(bindings)
        if condition.negated:
            return lambda s: s.devices[device] != state
        return lambda s: s.devices[device] == state
    if isinstance(condition, Not):
        inner = compile_condition(condition.operand, bindings, flags, domains)
        if inner is ALWAYS:
            return NEVER
        if inner is NEVER:
            return ALWAYS
        return lambda s: not inner(s)
    if isinstance(condition, (AllOf, AnyOf)):
        parts = [compile_condition(o, bindings, flags, domains) for o in condition.operands]
        if isinstance(condition, AllOf):
            if any(p is NEVER for p in parts):
                return NEVER
            parts = [p for p in parts if p is not ALWAYS]
            if not parts:
                return ALWAYS
            return _all_of(parts)
        if any(p is ALWAYS for p in parts):
            return ALWAYS
        parts = [p for p in parts if p is not NEVER]
        if not parts:
            return NEVER
        return _any_of(parts)
    raise TypeError(f"not a condition: {condition!r}")


def _all_of(parts: list[Test]) -> Test:
    """The tests one after another, stopping at the first that fails, as ``all`` would: a closure
    a pair, since ``all`` over a generator cost a generator and a call a part, every step."""
    first = parts[0]
    if len(parts) == 1:
        return first
    rest = _all_of(parts[1:])
    return lambda s: first(s) and rest(s)


def _any_of(parts: list[Test]) -> Test:
    """The tests one after another, stopping at the first that holds, as ``any`` would."""
    first = parts[0]
    if len(parts) == 1:
        return first
    rest = _any_of(parts[1:])
    return lambda s: first(s) or rest(s)


def compile_effect(
    effect: Assign, bindings: Mapping[str, str], flags: Mapping[str, bool], domains: Mapping[str, frozenset[str]]
) -> CompiledEffect | None:
    """The effect with variables bound; None when its guard can never hold."""
    guard: Test | None = None
    if effect.guard is not None:
        guard = compile_condition(effect.guard, bindings, flags, domains)
        if effect.unless:
            guard = NEVER if guard is ALWAYS else ALWAYS if guard is NEVER else _negate(guard)
        if guard is NEVER:
            return None
        if guard is ALWAYS:
            guard = None
    return CompiledEffect(effect.device.resolve(bindings), effect.state.resolve(bindings), guard)


def _resolve(reference: Reference, bindings: Mapping[str, str], flags: Mapping[str, bool]) -> str:
    """The value a reference stands for: a name, a drawn variable's value, or a flag's true/false."""
    if reference.is_variable and reference.variable not in bindings and reference.variable in flags:
        return "true" if flags[reference.variable] else "false"
    return reference.resolve(bindings)


def _number(side: Reference | float, bindings: Mapping[str, str], condition: Compare) -> float:
    """A comparison's side as a number: a literal, or a variable's drawn value read as one."""
    if not isinstance(side, Reference):
        return side
    text = bindings[side.variable]
    try:
        return int(text)
    except ValueError:
        pass
    try:
        value = float(text)
    except ValueError:
        value = math.nan
    if math.isnan(value):
        raise ValueError(f"in '{condition}': {side} is '{text}', which is not a number")
    return value


def _negate(test: Test) -> Test:
    return lambda s: not test(s)
