"""The step semantics of skinnerlab.protocol.model, on small protocols: the order of a phase's
ways out, one transition a step, `times`, timeouts, device reversion, movement and percepts."""

from __future__ import annotations

import pytest
from engine_support import protocol_from, run, script

PHASES = """
name: phases
box:
  locations: [lever-loc, dispenser]
  start: lever-loc
  devices:
    buzzer: {states: [off, on], reverts: {after: 3, to: off}}
    light: {states: [off, on]}
  stimuli:
    HEAR(buzzer): buzzer = on
    SEE(light): light = on
  actions:
    GOTO(*): always
    PRESS(lever): AT(lever-loc)
stages:
  - name: s
    trials: 1
    trial:
      phases:
        start:
          enter: [buzzer := on]
          on:
            PRESS(lever): {next: pressed}
          when:
            - {if: AT(dispenser), next: moved}
          timeout: {after: 2, next: timed-out}
        pressed:
          when:
            - {if: AT(lever-loc), next: again}
        again:
          on:
            HEAR(buzzer): {outcome: correct, next: end}
          timeout: {after: 1, outcome: incorrect, next: end}
        moved:
          timeout: {after: 1, outcome: omission, next: end}
        timed-out:
          enter: [light := on]
          timeout: {after: 1, outcome: omission, next: end}
"""


def _phases(records) -> list[str | None]:
    return [s.phase for s in records.steps]


def test_an_event_beats_a_condition_and_the_timeout() -> None:
    protocol = protocol_from(PHASES)
    records = run(protocol, script(protocol, ["GOTO(lever-loc)", "PRESS(lever)", "GOTO(lever-loc)", "GOTO(lever-loc)"]))
    # The press at 1 is also the step the 2-step timeout is due: the event wins. 'pressed' then
    # lasts one step although its condition holds at once: one transition a step.
    assert _phases(records) == ["start", "start", "pressed", "again"]
    # HEAR(buzzer) at 0, 1, 2 (3 steps, then it reverts): at 3 it is gone, so 'again' times out.
    assert records.device_steps("buzzer", "on") == [0, 1, 2]
    assert records.when(lambda s: "HEAR(buzzer)" in s.percepts) == [0, 1, 2]
    assert (records.trials[0].t, records.trials[0].outcome) == (3, "incorrect")


def test_a_perceived_event_fires() -> None:
    protocol = protocol_from(PHASES)
    records = run(protocol, script(protocol, ["PRESS(lever)", "GOTO(lever-loc)", "GOTO(lever-loc)"]))
    assert _phases(records) == ["start", "pressed", "again"]
    assert (records.trials[0].t, records.trials[0].outcome) == (2, "correct")  # HEAR(buzzer) at 2


def test_a_condition_is_judged_on_the_state_at_t_and_beats_the_timeout() -> None:
    protocol = protocol_from(PHASES)
    records = run(protocol, script(protocol, ["GOTO(dispenser)", "GOTO(dispenser)", "GOTO(dispenser)"]))
    # GOTO at 0 puts the subject AT(dispenser) at 1: the condition fires at the end of step 1,
    # the step the timeout is also due.
    assert [s.percepts[-1] for s in records.steps] == ["AT(lever-loc)", "AT(dispenser)", "AT(dispenser)"]
    assert _phases(records) == ["start", "start", "moved"]
    assert (records.trials[0].t, records.trials[0].outcome) == (2, "omission")


def test_timeout_fires_at_the_end_of_the_nth_step_and_entry_effects_show_next() -> None:
    protocol = protocol_from(PHASES)
    records = run(protocol, script(protocol, ["GOTO(lever-loc)"] * 3))
    assert _phases(records) == ["start", "start", "timed-out"]
    assert records.device_steps("light", "on") == [2]
    assert records.step(2).percepts == ["HEAR(buzzer)", "SEE(light)", "AT(lever-loc)"]
    assert (records.trials[0].t, records.trials[0].outcome) == (2, "omission")


TIMES = """
name: times
box:
  locations: [lever-loc, corner]
  start: lever-loc
  devices:
    pump: {states: [off, running], reverts: {after: 1, to: off}}
  actions:
    GOTO(*): always
    PRESS(lever): AT(lever-loc)
stages:
  - name: s
    trials: 2
    trial:
      phases:
        lever:
          on:
            PRESS(lever): {times: 3, do: [pump := running], outcome: correct, next: end}
            GOTO(corner): {next: corner}
        corner:
          on:
            GOTO(lever-loc): {next: lever}
      inter_trial: 1
"""


def test_times_counts_occurrences_within_one_visit_of_the_phase() -> None:
    protocol = protocol_from(TIMES)
    actions = [
        "PRESS(lever)",  # 0: 1st
        "PRESS(lever)",  # 1: 2nd
        "GOTO(corner)",  # 2: leaves the phase, which forgets its count
        "GOTO(lever-loc)",  # 3: back in 'lever' from 4
        "PRESS(lever)",  # 4: 1st of this visit
        "PRESS(lever)",  # 5
        "PRESS(lever)",  # 6: 3rd: the pump runs at 7
        "PRESS(lever)",  # 7: the ITI
        "PRESS(lever)",  # 8: trial 2, 1st
        "PRESS(lever)",  # 9
        "PRESS(lever)",  # 10: 3rd
    ]
    records = run(protocol, script(protocol, actions))
    assert _phases(records) == ["lever"] * 3 + ["corner"] + ["lever"] * 3 + [None] + ["lever"] * 3
    assert [(t.start, t.t, t.outcome) for t in records.trials] == [(0, 6, "correct"), (8, 10, "correct")]
    assert records.device_steps("pump", "running") == [7]


def test_goto_moves_the_subject_next_step() -> None:
    protocol = protocol_from(TIMES)
    records = run(protocol, script(protocol, ["GOTO(corner)", "GOTO(corner)", "GOTO(lever-loc)", "GOTO(corner)"]))
    assert [s.percepts for s in records.steps] == [["AT(lever-loc)"], ["AT(corner)"], ["AT(corner)"], ["AT(lever-loc)"]]
    assert [s.available for s in records.steps] == [
        ["GOTO(lever-loc)", "GOTO(corner)", "PRESS(lever)"],
        ["GOTO(lever-loc)", "GOTO(corner)"],
        ["GOTO(lever-loc)", "GOTO(corner)"],
        ["GOTO(lever-loc)", "GOTO(corner)", "PRESS(lever)"],
    ]


MAX_STEPS = """
name: max-steps
box:
  locations: [here]
  start: here
  devices:
    light: {states: [off, on]}
  actions:
    WAIT(here): always
stages:
  - name: s
    trials: 2
    trial:
      phases:
        lit:
          enter: [light := on]
          timeout: {after: 50, next: end}  # the checker wants a way out; max_steps comes first
      at_end: [light := off]
      max_steps: 4
      inter_trial: 2
"""


def test_trial_max_steps_is_an_omission_and_at_end_effects_apply() -> None:
    protocol = protocol_from(MAX_STEPS)
    records = run(protocol, script(protocol, ["WAIT(here)"], then="repeat"))
    assert [(t.start, t.t, t.outcome) for t in records.trials] == [(0, 3, "omission"), (6, 9, "omission")]
    assert records.device_steps("light", "on") == [0, 1, 2, 3, 6, 7, 8, 9]


REVERTS = """
name: reverts
box:
  locations: [here]
  start: here
  devices:
    door: {states: [closed, open], reverts: {after: AFTER, to: closed}}
  actions:
    PUSH(door): always
    WAIT(here): always
stages:
  - name: s
    steps: 12
    trial:
      phases:
        p:
          on:
            PUSH(door): {do: [door := open], next: p}
          timeout: {after: 100, next: end}
"""


@pytest.mark.parametrize("after", [1, 2, 4])
def test_a_device_reverts_after_k_steps(after: int) -> None:
    protocol = protocol_from(REVERTS.replace("AFTER", str(after)))
    records = run(protocol, script(protocol, ["PUSH(door)"] + ["WAIT(here)"] * 11))
    assert records.device_steps("door", "open") == list(range(1, 1 + after))


def test_a_device_set_again_stays_in_its_state() -> None:
    protocol = protocol_from(REVERTS.replace("AFTER", "2"))
    records = run(protocol, script(protocol, ["PUSH(door)", "WAIT(here)", "PUSH(door)"] + ["WAIT(here)"] * 9))
    # Open at 1 and 2 from the first push, set again at the end of 2: open at 3 and 4 too.
    assert records.device_steps("door", "open") == [1, 2, 3, 4]


REINFORCERS = """
name: reinforcers
box:
  locations: [here, there]
  start: here
  devices:
    bell: {states: [off, ringing], reverts: {after: 1, to: off}}
  stimuli:
    HEAR(bell): bell = ringing
  actions:
    GOTO(*): always
    RING(bell): always
  reinforcers:
    SENSE(reward): {when: bell = ringing, delay: 0}
    RECEIVE(food): {primary: false, when: bell = ringing, delay: 2, at: there, available_for: 2}
stages:
  - name: s
    steps: 10
    trial:
      phases:
        p:
          on:
            RING(bell): {do: [bell := ringing], next: p}
          timeout: {after: 100, next: end}
"""


def test_reinforcer_delay_place_and_window() -> None:
    protocol = protocol_from(REINFORCERS)
    records = run(
        protocol, script(protocol, ["RING(bell)", "GOTO(here)", "GOTO(here)", "GOTO(there)", "GOTO(there)"] * 2)
    )
    # Rung at 0 and 5: ringing at 1 and 6. SENSE(reward) (delay 0, anywhere) arrives with it;
    # RECEIVE(food) waits at 'there' at 3-4 and 8-9; the subject gets there at 4 and at 9.
    assert records.device_steps("bell", "ringing") == [1, 6]
    assert records.received_steps("SENSE(reward)") == [1, 6]
    assert records.step(1).percepts == ["HEAR(bell)", "AT(here)", "SENSE(reward)"]
    assert records.received_steps("RECEIVE(food)") == [4, 9]
    assert records.step(4).percepts == ["AT(there)", "RECEIVE(food)"]
    # Only primary reinforcers count in the stage's figures.
    assert records.stages[0].reinforcers == 2


GUARDS = """
name: guards
box:
  locations: [lever-loc, dispenser]
  start: lever-loc
  devices:
    light: {states: [off, on]}
    buzzer: {states: [off, on]}
  stimuli:
    SEE(light): light = on
    HEAR(buzzer): buzzer = on
  actions:
    GOTO(*): always
    PRESS(lever): AT(lever-loc)
stages:
  - name: s
    trials: 4
    trial:
      variables:
        lit: alternate(on, off)
      phases:
        choose:
          enter: [light := $lit]
          on:
            PRESS(lever):
              - {if: light = on, outcome: correct, next: end}
              - {if: $lit = on, outcome: omission, next: end}
              - {outcome: incorrect, next: end}
      at_end: [light := off]
      inter_trial: 1
"""


def test_the_first_transition_whose_guard_holds_fires() -> None:
    protocol = protocol_from(GUARDS)
    records = run(protocol, script(protocol, ["PRESS(lever)"], then="repeat"))
    assert [(t.start, t.variables["lit"], t.outcome) for t in records.trials] == [
        (0, "on", "correct"),
        (2, "off", "incorrect"),
        (4, "on", "correct"),
        (6, "off", "incorrect"),
    ]
    assert records.device_steps("light", "on") == [0, 4]


ORDER = """
name: order
box:
  locations: [lever-loc, dispenser]
  start: lever-loc
  devices:
    buzzer: {states: [off, on]}
    light: {states: [off, on]}
  stimuli:
    HEAR(buzzer): buzzer = on
  actions:
    GOTO(*): always
    PRESS(lever): AT(lever-loc)
stages:
  - name: s
    trials: 1
    trial:
      phases:
        p:
          enter: [buzzer := on]
          on:
            FIRST
            SECOND
          timeout: {after: 1, outcome: omission, next: end}
"""


@pytest.mark.parametrize("heard_first", [True, False])
def test_events_are_tried_in_the_order_listed(heard_first: bool) -> None:
    heard = "HEAR(buzzer): {outcome: correct, next: end}"
    pressed = "PRESS(lever): {outcome: incorrect, next: end}"
    first, second = (heard, pressed) if heard_first else (pressed, heard)
    protocol = protocol_from(ORDER.replace("FIRST", first).replace("SECOND", second))
    records = run(protocol, script(protocol, ["PRESS(lever)"]))
    # At step 0 the subject both hears the buzzer and presses: the event listed first fires.
    assert records.trials[0].outcome == ("correct" if heard_first else "incorrect")


EFFECT_GUARDS = """
name: effect-guards
box:
  locations: [lever-loc, dispenser]
  start: lever-loc
  devices:
    light: {states: [off, on]}
  actions:
    GOTO(*): always
stages:
  - name: s
    steps: 4
    trial:
      phases:
        p:
          on:
            GOTO(dispenser): {do: [light := on if AT(dispenser)], next: p}
          timeout: {after: 10, next: end}
"""


def test_effect_guards_are_judged_on_the_state_at_t() -> None:
    protocol = protocol_from(EFFECT_GUARDS)
    records = run(protocol, script(protocol, ["GOTO(dispenser)"] * 4))
    # At 0 the subject is still at lever-loc (it is AT(dispenser) from 1): no light until 2.
    assert records.device_steps("light", "on") == [2, 3]
