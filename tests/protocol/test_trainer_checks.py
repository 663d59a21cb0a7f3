"""``trainer: manual`` stages and the trainer's reinforcer (§4.2): what the checker accepts and where it points."""

from __future__ import annotations

import pytest

from skinnerlab.errors import ProtocolError
from skinnerlab.language.predicate import Predicate
from skinnerlab.protocol import parse_protocol

MANUAL = """\
name: by-hand
box:
  locations: [nest, lever-side]
  start: nest
  devices:
    button: {states: [idle, reward], reverts: {after: 1, to: idle}}
    light: {states: [off, on]}
  actions:
    GOTO(*): always
    PRESS(lever): AT(lever-side)
  reinforcers:
    SENSE(reward): {when: button = reward, delay: 0, trainer: true}
stages:
  - name: shape
    trainer: manual
"""


def problems(text: str) -> list[str]:
    with pytest.raises(ProtocolError) as caught:
        parse_protocol(text, "p.yaml")
    return [str(problem) for problem in caught.value.problems]


def test_a_manual_stage_needs_no_ending_of_its_own_and_names_its_reinforcer() -> None:
    loaded = parse_protocol(MANUAL, "p.yaml")
    assert loaded.protocol.stages[0].trainer == "manual"
    assert loaded.protocol.box.trainer_reinforcer() == (Predicate("SENSE", "reward"), "button", "reward")


def test_a_manual_stage_has_no_contingencies_of_its_own() -> None:
    text = MANUAL + "    free_reinforcement: {every: 5, do: [button := reward]}\n    trials: 3\n"
    assert problems(text) == [
        "p.yaml:16:5: stage 'shape' is 'trainer: manual': its contingencies are the person's, so it has no "
        "'free_reinforcement'",
        "p.yaml:17:5: stage 'shape' is 'trainer: manual': its contingencies are the person's, so it has no 'trials'",
    ]


def test_a_manual_stage_with_a_schedule_is_refused_at_the_key() -> None:
    text = MANUAL + "    schedule: {PRESS(lever): FR1, reinforce: [button := reward]}\n"
    assert problems(text) == [
        "p.yaml:16:5: stage 'shape' is 'trainer: manual': its contingencies are the person's, so it has no 'schedule'"
    ]


def test_only_manual_is_a_trainer() -> None:
    (problem,) = problems(MANUAL.replace("trainer: manual", "trainer: automatic"))
    assert problem.startswith("p.yaml:15:14: ") and "'manual'" in problem


def test_the_trainer_reinforcer_is_delivered_by_one_device_state_at_once() -> None:
    text = MANUAL.replace(
        "{when: button = reward, delay: 0, trainer: true}",
        "{when: button = reward & light = on, delay: 1, trainer: true}",
    )
    assert problems(text) == [
        "p.yaml:12:27: the trainer's reinforcer is delivered by setting one device, so its 'when' must be one "
        "'DEVICE = STATE', not 'button = reward & light = on'",
        "p.yaml:12:64: a press at step t must be received at t+1 (§4.2), so the trainer's reinforcer needs "
        "'delay: 0', not 1",
    ]


def test_the_default_delay_of_a_trainer_reinforcer_is_refused_at_its_mark() -> None:
    (problem,) = problems(MANUAL.replace("delay: 0, trainer: true", "trainer: true"))
    assert problem.startswith("p.yaml:12:44: a press at step t must be received at t+1 (§4.2)")


def test_only_one_reinforcer_is_the_trainer_s() -> None:
    text = MANUAL.replace(
        "    SENSE(reward): {when: button = reward, delay: 0, trainer: true}\n",
        "    SENSE(reward): {when: button = reward, delay: 0, trainer: true}\n"
        "    SEE(light): {when: light = on, delay: 0, trainer: true}\n",
    )
    assert problems(text) == [
        "p.yaml:13:46: only one reinforcer can be the trainer's ('reinforce now' delivers one): "
        "'SENSE(reward)' already is"
    ]


def test_without_a_mark_the_one_device_state_reinforcer_without_delay_is_the_trainer_s() -> None:
    unmarked = parse_protocol(MANUAL.replace(", trainer: true", ""), "p.yaml").protocol
    assert unmarked.box.trainer_reinforcer() == (Predicate("SENSE", "reward"), "button", "reward")
    delayed = parse_protocol(MANUAL.replace("delay: 0, trainer: true", "delay: 1"), "p.yaml").protocol
    assert delayed.box.trainer_reinforcer() is None
