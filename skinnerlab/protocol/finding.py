"""What the checker reports and where: a :class:`Finding` at a ``loc`` into the file's data, the ``loc``
of every transition of a phase, and the one wording of a name that does not exist (with "did you mean").
"""

from __future__ import annotations

from collections.abc import Iterable
from dataclasses import dataclass

from skinnerlab.errors import did_you_mean
from skinnerlab.protocol.model import ConditionalTransition, Phase, Timeout, Transition

__all__ = ["Finding", "Loc", "located_transitions", "unknown"]

Loc = tuple[str | int, ...]


@dataclass(frozen=True, slots=True)
class Finding:
    """One fault: where it is (a path into the file's data) and what is wrong, in words."""

    loc: Loc
    message: str
    at_key: bool = False
    fragment: str | None = None  # the part of the value at ``loc`` that is at fault, to point into it


def located_transitions(phase: Phase, loc: Loc) -> list[tuple[Loc, Transition | ConditionalTransition | Timeout]]:
    """Every way out of ``phase`` (at ``loc``) with its own ``loc``, in the file's order: the
    transitions of its events (``on``), its conditions (``when``), its ``timeout``."""
    found: list[tuple[Loc, Transition | ConditionalTransition | Timeout]] = []
    for event, value in phase.on.items():
        event_loc = (*loc, "on", str(event))
        if isinstance(value, list):
            found.extend(((*event_loc, i), transition) for i, transition in enumerate(value))
        else:
            found.append((event_loc, value))
    found.extend(((*loc, "when", i), transition) for i, transition in enumerate(phase.when))
    if phase.timeout is not None:
        found.append(((*loc, "timeout"), phase.timeout))
    return found


def unknown(what: str, name: str, known: Iterable[str]) -> str:
    """``unknown device 'swich1'; did you mean 'switch1'?``: a name that is not among ``known``."""
    known = list(known)
    return f"unknown {what} '{name}'" + did_you_mean(name, known)
