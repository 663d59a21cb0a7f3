"""Drawing trial variables and durations from their rules, with the run's seeded generator.

Each stage keeps its own draw state (where an alternation is, what is left of a balanced block),
so a protocol's sequence of samples depends only on the seed and the stage's own history.
"""

from __future__ import annotations

import math
import random
from collections.abc import Mapping

from skinnerlab.language.expression import (
    Alternate,
    Balanced,
    Duration,
    Fixed,
    Generator,
    Geometric,
    OtherThan,
    RandomChoice,
    Uniform,
    VariableDuration,
)

__all__ = ["VariableDrawer", "domains", "draw_duration"]


def draw_duration(duration: Duration, rng: random.Random, bindings: Mapping[str, str]) -> int:
    """A number of steps from a duration rule (``geometric(p)``: ≥ 1, mean ``1/p``)."""
    if isinstance(duration, Fixed):
        return duration.steps
    if isinstance(duration, Uniform):
        return rng.randint(duration.low, duration.high)
    if isinstance(duration, Geometric):
        if duration.p >= 1.0:
            return 1
        return 1 + int(math.log(1.0 - rng.random()) / math.log(1.0 - duration.p))
    if isinstance(duration, VariableDuration):
        return int(bindings[duration.variable])
    raise TypeError(f"not a duration: {duration!r}")


def domains(variables: Mapping[str, Generator]) -> dict[str, frozenset[str]]:
    """Each name-valued variable's possible values (numeric ones are left out)."""
    found: dict[str, frozenset[str]] = {}
    for name, generator in variables.items():
        if isinstance(generator, (Alternate, RandomChoice, Balanced)):
            found[name] = frozenset(generator.values)
        elif isinstance(generator, OtherThan) and generator.variable in found:
            found[name] = found[generator.variable]
    return found


class VariableDrawer:
    """Draws one stage's trial variables, trial after trial."""

    def __init__(self, variables: Mapping[str, Generator], rng: random.Random) -> None:
        self.variables = dict(variables)
        self.rng = rng
        self.domains = domains(variables)
        self._turns: dict[str, int] = {}
        self._blocks: dict[str, list[str]] = {}

    def draw(self, forced: Mapping[str, str] | None = None) -> dict[str, str]:
        """Values for the next trial, in declaration order; ``forced`` fixes some (correction trials)."""
        values: dict[str, str] = {}
        for name, generator in self.variables.items():
            value = self._draw(name, generator, values)
            if forced and name in forced:
                value = forced[name]
            values[name] = value
        return values

    def _draw(self, name: str, generator: Generator, earlier: Mapping[str, str]) -> str:
        if isinstance(generator, Alternate):
            turn = self._turns.get(name, 0)
            self._turns[name] = turn + 1
            return generator.values[turn % len(generator.values)]
        if isinstance(generator, RandomChoice):
            return generator.values[self.rng.randrange(len(generator.values))]
        if isinstance(generator, Balanced):
            block = self._blocks.get(name)
            if not block:
                block = list(generator.values)
                self.rng.shuffle(block)
                self._blocks[name] = block
            return block.pop()
        if isinstance(generator, OtherThan):
            current = earlier[generator.variable]
            others = sorted(self.domains[name] - {current})
            return others[0] if len(others) == 1 else others[self.rng.randrange(len(others))]
        return str(draw_duration(generator, self.rng, earlier))
