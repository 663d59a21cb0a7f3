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
    """What the box offers the subject at one step, and the texts a step record writes of it."""

    percepts: tuple[Predicate, ...]  # stimuli (box order), AT(place), reinforcers received
    received: tuple[Predicate, ...]  # reinforcers delivered this step
    available: tuple[Predicate, ...]  # actions the subject may take
    percept_texts: tuple[str, ...] = ()  # each percept printed, in order (made once for each state)
    received_texts: tuple[str, ...] = ()
    available_texts: tuple[str, ...] = ()
    offered: frozenset[Predicate] = frozenset()  # the available actions as a set: membership without a Python ``==``


def _glimpse(
    percepts: tuple[Predicate, ...], received: tuple[Predicate, ...], available: tuple[Predicate, ...]
) -> Glimpse:
    """A glimpse with its texts."""
    return Glimpse(
        percepts,
        received,
        available,
        tuple(map(str, percepts)),
        tuple(map(str, received)),
        tuple(map(str, available)),
        frozenset(available),
    )


@dataclass(slots=True)
class _Reinforcer:
    predicate: Predicate
    when: Test
    delay: int
    at: str | None
    available_for: int
    primary: bool
    windows: list[list[int]]  # [first, last] steps at which it can be collected


@dataclass(frozen=True, slots=True)
class _View:
    """What the box shows in one state (place and device states) when no reinforcer is received: a
    function of that state alone, since the stimuli and actions are judged on nothing else."""

    stimuli: tuple[Predicate, ...]  # the stimuli that hold, in the box's order, then AT(place)
    percepts: frozenset[Predicate]
    glimpse: Glimpse  # with nothing received


_VIEWS_KEPT = 4096
"""The states whose views a box keeps (a box of many devices can reach more; then it starts again)."""


class BoxSimulator:
    """One box's physical state, advanced one step at a time."""

    def __init__(self, box: Box) -> None:
        self.box = box
        self.initial_devices = {name: device.initial_state for name, device in box.devices.items()}
        self.devices: dict[str, str] = dict(self.initial_devices)
        self.location: str = box.start
        # A device's age (steps in its state) is the advances since its stamp, plus one: no count a
        # device a step, and only the devices that change are touched.
        self._advances = 0
        self._stamps = dict.fromkeys(self.devices, 0)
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
        self._views: dict[tuple[str, ...], _View] = {}
        self._state: tuple[str, ...] | None = None  # the place and device states, None once they change

    def observe(self, t: int, withheld: frozenset[Predicate] = frozenset()) -> Glimpse:
        """The percepts, reinforcers received and available actions at step ``t``.

        Stimuli are judged in the box's order (a stimulus may depend on an earlier one), then the
        reinforcers' delivery conditions; a reinforcer whose window is open and that the subject
        is in place to collect is received now and used up. What the stimuli and actions give in
        a state is judged once and kept; the reinforcers' windows are judged every step.
        """
        situation = self.situation
        situation.devices = devices = self.devices
        situation.location = location = self.location
        situation.action = None
        state = self._state
        if state is None:
            state = self._state = (location, *devices.values())
        view = self._views.get(state)
        if view is None:
            view = self._view(state)
        percepts = situation.percepts = view.percepts
        received: list[Predicate] | None = None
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
            if windows and windows[0][0] <= t and (reinforcer.at is None or reinforcer.at == location):
                windows.pop(0)
                if received is None:
                    received = []
                received.append(reinforcer.predicate)
                percepts = situation.percepts = percepts | {reinforcer.predicate}  # later conditions see it
        if received is None:
            return view.glimpse
        available = tuple(predicate for predicate, holds in self._actions if holds is ALWAYS or holds(situation))
        return _glimpse((*view.stimuli, *received), tuple(received), available)

    def _view(self, state: tuple[str, ...]) -> _View:
        """Judge the stimuli and actions in the situation's state (``state``), and keep what they give."""
        situation = self.situation
        place = self._places[situation.location]
        percepts = {place}
        situation.percepts = percepts
        ordered: list[Predicate] = []
        for predicate, holds in self._stimuli:
            if holds(situation):
                percepts.add(predicate)
                ordered.append(predicate)
        ordered.append(place)
        available = tuple(predicate for predicate, holds in self._actions if holds(situation))
        stimuli = tuple(ordered)
        view = _View(stimuli, frozenset(percepts), _glimpse(stimuli, (), available))
        if len(self._views) >= _VIEWS_KEPT:
            self._views.clear()
        self._views[state] = view
        return view

    def set_devices(self, assignments: Iterable[tuple[str, str]]) -> None:
        """Apply effects without time passing (a trial's entry effects before the first step)."""
        devices, stamps, now = self.devices, self._stamps, self._advances
        for device, state in assignments:
            devices[device] = state
            stamps[device] = now
            self._state = None

    def advance(self, assignments: Iterable[tuple[str, str]], action: Predicate | None) -> None:
        """Apply the step's effects (in order, later ones win), device reversion and movement.

        A device assigned at this step, or reverted, is one step in its state at the next; the
        others are a step older. The box's ``devices`` is changed in place: a step record keeps a copy.
        """
        devices, stamps = self.devices, self._stamps
        age = self._advances + 1  # a device's age at this step is this less its stamp
        self._advances = now = age
        assigned: set[str] | None = None
        for device, state in assignments:
            devices[device] = state
            stamps[device] = now
            if assigned is None:
                assigned = set()
            assigned.add(device)
        if assigned is not None:
            self._state = None
        for device, after, to in self._reverts:
            if devices[device] != to and age - stamps[device] >= after and (assigned is None or device not in assigned):
                devices[device] = to
                stamps[device] = now
                self._state = None
        destination = self._moves.get(action) if action is not None else None
        if destination is not None and destination != self.location:
            self.location = destination
            self._state = None
