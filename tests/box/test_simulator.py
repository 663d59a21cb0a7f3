"""The box simulator keeps what a state shows and stamps its devices' ages; it must behave step for
step as the plain simulator it replaced, which judged every condition and aged every device each step."""

from __future__ import annotations

from collections.abc import Iterable
from pathlib import Path

import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from skinnerlab.box.compile import Situation, compile_condition
from skinnerlab.box.simulator import BoxSimulator, Glimpse
from skinnerlab.language.grammar import parse_predicate
from skinnerlab.language.predicate import Predicate
from skinnerlab.protocol import load_protocol, parse_protocol
from skinnerlab.protocol.model import GOTO, LOCATION, Box

PROTOCOLS = sorted(Path(__file__).resolve().parents[2].joinpath("protocols").glob("*.yaml"))

#: A box whose stimuli depend on earlier ones, whose actions depend on a reinforcer received, with
#: two reinforcers (one deliverable anywhere) and two devices that revert.
TANGLED = """
name: tangled
box:
  locations: [a, b]
  start: a
  devices:
    lamp: {states: [off, on], reverts: {after: 2, to: off}}
    bell: {states: [quiet, ringing], reverts: {after: 1, to: quiet}}
    door: {states: [shut, open]}
  stimuli:
    SEE(lamp): lamp = on
    HEAR(bell): bell = ringing
    SEE(both): SEE(lamp) & HEAR(bell)
    SEE(door): door = open | AT(b)
  actions:
    GOTO(*): always
    PULL(chain): AT(b) & door = open
    LICK(spout): RECEIVE(water) | RECEIVE(food)
  reinforcers:
    RECEIVE(water): {primary: true, when: bell = ringing, delay: 1, at: b, available_for: 2}
    RECEIVE(food): {primary: true, when: SEE(both), delay: 0, available_for: 1}
stages:
  - name: only
    steps: 10
"""


class PlainBox:
    """The simulator as it was: every condition judged and every device aged at every step."""

    def __init__(self, box: Box) -> None:
        self.devices = {name: device.initial_state for name, device in box.devices.items()}
        self.location = box.start
        self.ages = dict.fromkeys(self.devices, 1)
        self.reverts = [(n, d.reverts.after, d.reverts.to) for n, d in box.devices.items() if d.reverts is not None]
        self.stimuli = [(p, compile_condition(c, {}, {}, {})) for p, c in box.stimuli.items()]
        self.actions = [(p, compile_condition(c, {}, {}, {})) for p, c in box.action_predicates().items()]
        self.places = {location: Predicate(LOCATION, location) for location in box.locations}
        self.reinforcers = [
            [p, compile_condition(r.when, {}, {}, {}), r.delay, r.at, r.available_for, []]
            for p, r in box.reinforcers.items()
        ]

    def observe(self, t: int, withheld: frozenset[Predicate]) -> tuple[Glimpse, frozenset[Predicate]]:
        situation = Situation(self.devices, self.location)
        place = self.places[self.location]
        percepts = {place}
        situation.percepts = percepts
        ordered = [p for p, holds in self.stimuli if holds(situation) and not percepts.add(p)]  # type: ignore[func-returns-value]
        ordered.append(place)
        received = []
        for predicate, when, delay, at, available_for, windows in self.reinforcers:
            if predicate not in withheld and when(situation):
                first, last = t + delay, t + delay + available_for - 1
                if windows and windows[-1][1] >= first - 1:
                    windows[-1][1] = max(windows[-1][1], last)
                else:
                    windows.append([first, last])
            while windows and windows[0][1] < t:
                windows.pop(0)
            if windows and windows[0][0] <= t and (at is None or at == self.location):
                windows.pop(0)
                received.append(predicate)
                percepts.add(predicate)
        available = tuple(p for p, holds in self.actions if holds(situation))
        return Glimpse(tuple(ordered + received), tuple(received), available), frozenset(percepts)

    def set_devices(self, assignments: Iterable[tuple[str, str]]) -> None:
        for device, state in assignments:
            self.devices[device] = state
            self.ages[device] = 1

    def advance(self, assignments: Iterable[tuple[str, str]], action: Predicate | None) -> None:
        current, following, assigned = self.devices, dict(self.devices), set()
        for device, state in assignments:
            following[device] = state
            assigned.add(device)
        for device, after, to in self.reverts:
            if device not in assigned and current[device] != to and self.ages[device] >= after:
                following[device] = to
        for device in following:
            changed = device in assigned or following[device] != current[device]
            self.ages[device] = 1 if changed else self.ages[device] + 1
        self.devices = following
        if action is not None and action.name == GOTO and action.argument in self.places:
            self.location = str(action.argument)


def boxes() -> list[tuple[str, Box]]:
    return [(path.stem, load_protocol(path).protocol.box) for path in PROTOCOLS] + [
        ("tangled", parse_protocol(TANGLED, "tangled.yaml").protocol.box)
    ]


BOXES = boxes()


@pytest.mark.parametrize(("name", "box"), BOXES, ids=[name for name, _ in BOXES])
@settings(max_examples=25, deadline=None)
@given(data=st.data())
def test_the_box_shows_and_ages_as_the_plain_simulator(name: str, box: Box, data: st.DataObject) -> None:
    simulator, plain = BoxSimulator(box), PlainBox(box)
    states = [(device, state) for device, spec in box.devices.items() for state in spec.states]
    reinforcers = list(box.reinforcers)
    assignment = st.sampled_from(states) if states else st.nothing()
    for t in range(data.draw(st.integers(1, 40), label="steps")):
        if states and data.draw(st.booleans(), label="between steps"):
            early = data.draw(st.lists(assignment, max_size=2), label="set")
            simulator.set_devices(early)
            plain.set_devices(early)
        withheld = (
            frozenset(data.draw(st.lists(st.sampled_from(reinforcers), max_size=1))) if reinforcers else frozenset()
        )
        glimpse = simulator.observe(t, withheld)
        expected, percepts = plain.observe(t, withheld)
        assert glimpse[:3] == expected[:3], f"step {t}"
        assert simulator.situation.percepts == percepts
        assert glimpse.percept_texts == tuple(map(str, expected.percepts))
        assert glimpse.received_texts == tuple(map(str, expected.received))
        assert glimpse.available_texts == tuple(map(str, expected.available))
        action = data.draw(st.sampled_from(glimpse.available), label="action") if glimpse.available else None
        effects = data.draw(st.lists(assignment, max_size=3), label="effects") if states else []
        simulator.advance(effects, action)
        plain.advance(effects, action)
        assert simulator.devices == plain.devices
        assert simulator.location == plain.location


def test_a_state_seen_again_gives_the_same_glimpse() -> None:
    box = parse_protocol(TANGLED, "tangled.yaml").protocol.box
    simulator = BoxSimulator(box)
    first = simulator.observe(0)
    simulator.advance([("door", "open")], None)
    assert simulator.observe(1) != first
    simulator.advance([("door", "shut")], None)
    assert simulator.observe(2) is first  # judged once for its state, not again


def test_a_reinforcer_received_is_seen_by_the_actions_of_its_step() -> None:
    box = parse_protocol(TANGLED, "tangled.yaml").protocol.box
    simulator = BoxSimulator(box)
    simulator.set_devices([("lamp", "on"), ("bell", "ringing")])
    glimpse = simulator.observe(0)
    food, lick = parse_predicate("RECEIVE(food)"), parse_predicate("LICK(spout)")
    assert glimpse.received == (food,)
    assert glimpse.percepts[-1] == food and food in simulator.situation.percepts
    assert lick in glimpse.available
    assert glimpse.received_texts == ("RECEIVE(food)",)


def test_the_box_keeps_a_bounded_number_of_views(monkeypatch: pytest.MonkeyPatch) -> None:
    monkeypatch.setattr("skinnerlab.box.simulator._VIEWS_KEPT", 2)
    box = parse_protocol(TANGLED, "tangled.yaml").protocol.box
    simulator = BoxSimulator(box)
    for t, state in enumerate(["open", "shut", "open", "shut"]):
        simulator.observe(t)
        simulator.advance([("door", state)], None)
        assert len(simulator._views) <= 2


def test_a_device_set_between_steps_reverts_after_its_own_steps() -> None:
    box = parse_protocol(TANGLED, "tangled.yaml").protocol.box
    simulator = BoxSimulator(box)
    for t in range(5):  # the lamp is off and ages
        simulator.observe(t)
        simulator.advance([], None)
    simulator.set_devices([("lamp", "on")])  # as a trial's entry effects: a new state, age 1
    states = []
    for t in range(5, 9):
        simulator.observe(t)
        simulator.advance([], None)
        states.append(simulator.devices["lamp"])
    assert states == ["on", "off", "off", "off"]  # after 2 steps in the state, not at once
