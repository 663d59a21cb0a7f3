"""The Skinner box as a simulator: device states and their timers, the subject's place,
reinforcer delivery, and what the subject perceives and can do at each step.

It knows nothing of trials or stages (the engine's trainer drives those through effects) and does
no I/O. Per step the engine calls :meth:`BoxSimulator.observe`, lets the subject act, and calls
:meth:`BoxSimulator.advance` with the effects the trainer chose; the model's step semantics are in
:mod:`skinnerlab.protocol.model`.
"""

from __future__ import annotations

from collections.abc import Iterable
from dataclasses import dataclass
from typing import NamedTuple

from skinnerlab.box.compile import ALWAYS, Situation, Test, compile_condition
from skinnerlab.language.predicate import Predicate
from skinnerlab.protocol.model import GOTO, LOCATION, Box

__all__ = ["BoxSimulator", "Glimpse"]


class Glimpse(NamedTuple):
    """What the box offers the subject at one step."""

    percepts: tuple[Predicate, ...]  # stimuli (box order), AT(place), reinforcers received
    received: tuple[Predicate, ...]  # reinforcers delivered this step
    available: tuple[Predicate, ...]  # actions the subject may take


@dataclass(slots=True)
class _Reinforcer:
    predicate: Predicate
    when: Test
    delay: int
    at: str | None
    available_for: int
    primary: bool
    windows: list[list[int]]  # [first, last] steps at which it can be collected


class BoxSimulator:
    """One box's physical state, advanced one step at a time."""

    def __init__(self, box: Box) -> None:
        self.box = box
        self.initial_devices = {name: device.initial_state for name, device in box.devices.items()}
        self.devices: dict[str, str] = dict(self.initial_devices)
        self.location: str = box.start
        self._ages = dict.fromkeys(self.devices, 1)
        self._reverts = [
            (name, device.reverts.after, device.reverts.to)
            for name, device in box.devices.items()
            if device.reverts is not None
        ]
        no_bindings: dict[str, str] = {}
        self._stimuli = [
            (predicate, compile_condition(condition, no_bindings, {}, {}))
            for predicate, condition in box.stimuli.items()
        ]
        self._actions = [
            (predicate, compile_condition(condition, no_bindings, {}, {}))
            for predicate, condition in box.action_predicates().items()
        ]
        self._places = {location: Predicate(LOCATION, location) for location in box.locations}
        self._moves = {
            predicate: predicate.argument
            for predicate, _ in self._actions
            if predicate.name == GOTO and isinstance(predicate.argument, str) and predicate.argument in self._places
        }
        self._reinforcers = [
            _Reinforcer(
                predicate,
                compile_condition(spec.when, no_bindings, {}, {}),
                spec.delay,
                spec.at,
                spec.available_for,
                spec.primary,
                [],
            )
            for predicate, spec in box.reinforcers.items()
        ]
        self.primary_reinforcers = frozenset(r.predicate for r in self._reinforcers if r.primary)
        self.situation = Situation(self.devices, self.location)

    def observe(self, t: int, withheld: frozenset[Predicate] = frozenset()) -> Glimpse:
        """The percepts, reinforcers received and available actions at step ``t``.

        Stimuli are judged in the box's order (a stimulus may depend on an earlier one), then the
        reinforcers' delivery conditions; a reinforcer whose window is open and that the subject
        is in place to collect is received now and used up.
        """
        situation = self.situation
        situation.devices = self.devices
        situation.location = self.location
        situation.action = None
        place = self._places[self.location]
        percepts = {place}
        situation.percepts = percepts
        ordered: list[Predicate] = []
        for predicate, holds in self._stimuli:
            if holds is ALWAYS or holds(situation):  # an identity test, not a call, where it always holds
                percepts.add(predicate)
                ordered.append(predicate)
        ordered.append(place)
        received: list[Predicate] = []
        for reinforcer in self._reinforcers:
            windows = reinforcer.windows
            if reinforcer.predicate not in withheld and reinforcer.when(situation):
                first = t + reinforcer.delay
                last = first + reinforcer.available_for - 1
                if windows and windows[-1][1] >= first - 1:
                    windows[-1][1] = max(windows[-1][1], last)
                else:
                    windows.append([first, last])
            while windows and windows[0][1] < t:
                windows.pop(0)
            if windows and windows[0][0] <= t and (reinforcer.at is None or reinforcer.at == self.location):
                windows.pop(0)
                received.append(reinforcer.predicate)
                percepts.add(reinforcer.predicate)
        ordered.extend(received)
        available = tuple(predicate for predicate, holds in self._actions if holds is ALWAYS or holds(situation))
        return Glimpse(tuple(ordered), tuple(received), available)

    def set_devices(self, assignments: Iterable[tuple[str, str]]) -> None:
        """Apply effects without time passing (a trial's entry effects before the first step)."""
        self.devices = dict(self.devices)
        for device, state in assignments:
            self.devices[device] = state
            self._ages[device] = 1

    def advance(self, assignments: Iterable[tuple[str, str]], action: Predicate | None) -> None:
        """Apply the step's effects (in order, later ones win), device reversion and movement."""
        current = self.devices
        nxt = dict(current)
        ages = self._ages
        assigned: set[str] = set()
        for device, state in assignments:
            nxt[device] = state
            assigned.add(device)
        for device, after, to in self._reverts:
            if device not in assigned and current[device] != to and ages[device] >= after:
                nxt[device] = to
        for device in nxt:
            ages[device] = 1 if device in assigned or nxt[device] != current[device] else ages[device] + 1
        self.devices = nxt
        destination = self._moves.get(action) if action is not None else None
        if destination is not None:
            self.location = destination
