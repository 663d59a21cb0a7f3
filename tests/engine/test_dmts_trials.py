"""Single trials of protocols/dmts.yaml played step by step, against the paper's timing (Figure 5).

A press at t makes the pump run at t+1 and water arrive at the dispenser at t+2; a poke at t
extends both switches at t+1; a sample press at t lights the light at t+1.
"""

from __future__ import annotations

import pytest
from engine_support import (
    DELAYED_MATCH,
    MAGAZINE,
    SWITCH_PRESS,
    P,
    dmts_stage,
    run,
    script,
)

from skinnerlab.engine import SubjectError
from skinnerlab.errors import SkinnerlabError
from skinnerlab.subjects import Decision, Observation, ScriptError, Subject

GOTOS = ["GOTO(sw1-loc)", "GOTO(dispenser)", "GOTO(sw2-loc)", "GOTO(port-loc)"]
RESTING = {"switch1": "retracted", "switch2": "retracted", "light": "off", "pump": "off"}


def devices(**changed: str) -> dict[str, str]:
    return {**RESTING, **changed}


# The correct trial of Figure 5 (with switch1 as the sample), from port-loc.
CORRECT = [
    "GOTO(sw1-loc)",  # 0
    "PRESS(switch1)",  # 1: the sample press
    "GOTO(port-loc)",  # 2
    "POKE(poke-port)",  # 3
    "GOTO(sw1-loc)",  # 4
    "PRESS(switch1)",  # 5: the match press
    "GOTO(dispenser)",  # 6
]


def test_correct_trial_follows_the_papers_timing() -> None:
    protocol = dmts_stage(DELAYED_MATCH)
    records = run(protocol, script(protocol, CORRECT + ["GOTO(dispenser)"] * 30))

    expected = [
        # (phase, percepts, devices, available beyond the GOTOs)
        ("sample", ["SEE(switch1)", "AT(port-loc)"], devices(switch1="extended"), ["POKE(poke-port)"]),
        ("sample", ["SEE(switch1)", "AT(sw1-loc)"], devices(switch1="extended"), ["PRESS(switch1)"]),
        ("delay", ["SEE(light)", "AT(sw1-loc)"], devices(light="on"), []),
        ("delay", ["SEE(light)", "AT(port-loc)"], devices(light="on"), ["POKE(poke-port)"]),
        (
            "match",
            ["SEE(switch1)", "SEE(switch2)", "AT(port-loc)"],
            devices(switch1="extended", switch2="extended"),
            ["POKE(poke-port)"],
        ),
        (
            "match",
            ["SEE(switch1)", "SEE(switch2)", "AT(sw1-loc)"],
            devices(switch1="extended", switch2="extended"),
            ["PRESS(switch1)"],
        ),
        ("drink", ["HEAR(pump)", "AT(sw1-loc)"], devices(pump="running"), []),
        ("drink", ["AT(dispenser)", "RECEIVE(water)"], devices(), []),
    ]
    for t, (phase, percepts, state, extra) in enumerate(expected):
        step = records.step(t)
        assert (step.stage, step.trial, step.phase) == ("delayed-match", 1, phase), t
        assert step.percepts == percepts, t
        assert step.devices == state, t
        assert step.available == GOTOS + extra, t
        assert step.action == [*CORRECT, "GOTO(dispenser)"][t], t
        assert step.received == (["RECEIVE(water)"] if t == 7 else []), t

    first = records.trials[0]
    assert (first.t, first.trial, first.index, first.start) == (7, 1, 1, 0)
    assert first.outcome == "correct"
    assert first.choice == "switch1"
    assert first.correction is False
    assert first.variables == {"sample": "switch1", "other": "switch2"}
    assert records.received_steps() == [7]

    # The inter-trial interval: phase None, numbered as the next trial, nothing extended.
    iti = records.when(lambda s: s.phase is None)
    iti_length = len(iti)
    assert iti == list(range(8, 8 + iti_length))
    assert 9 <= iti_length <= 15
    for t in range(8, 8 + iti_length):
        step = records.step(t)
        assert (step.trial, step.phase, step.devices) == (2, None, devices()), t
    # Trial 2: the other sample (alternate), extended on its first step.
    start = 8 + iti_length
    step = records.step(start)
    assert (step.trial, step.phase) == (2, "sample")
    assert step.devices == devices(switch2="extended")
    assert step.percepts == ["SEE(switch2)", "AT(dispenser)"]


def test_wrong_switch_ends_the_trial_incorrect_with_no_pump_and_no_water() -> None:
    protocol = dmts_stage(DELAYED_MATCH)
    actions = CORRECT[:4] + ["GOTO(sw2-loc)", "PRESS(switch2)"] + ["GOTO(dispenser)"] * 8
    records = run(protocol, script(protocol, actions))

    step = records.step(5)
    assert step.phase == "match"
    assert step.percepts == ["SEE(switch1)", "SEE(switch2)", "AT(sw2-loc)"]
    assert step.available == [*GOTOS, "PRESS(switch2)"]
    trial = records.trials[0]
    assert (trial.t, trial.outcome, trial.choice, trial.correction) == (5, "incorrect", "switch2", False)
    # Both switches retract on the next step; the trial is over.
    step = records.step(6)
    assert (step.phase, step.trial) == (None, 2)
    assert step.devices == devices()
    assert step.percepts == ["AT(sw2-loc)"]
    assert records.device_steps("pump", "running") == []
    assert records.when(lambda s: "HEAR(pump)" in s.percepts) == []
    assert records.received_steps() == []
    assert records.when(lambda s: s.percepts[-1:] == ["AT(dispenser)"]) == list(range(7, 14))


def test_switch_press_stage_pump_then_water() -> None:
    protocol = dmts_stage(SWITCH_PRESS)
    records = run(protocol, script(protocol, ["GOTO(sw1-loc)", "PRESS(switch1)", "GOTO(dispenser)", "GOTO(port-loc)"]))
    assert records.step(0).devices == devices(switch1="extended")
    assert records.step(2).devices == devices(pump="running")
    assert records.step(2).percepts == ["HEAR(pump)", "AT(sw1-loc)"]
    assert records.step(3).percepts == ["AT(dispenser)", "RECEIVE(water)"]
    assert records.step(3).devices == devices()
    trial = records.trials[0]
    assert (trial.t, trial.outcome, trial.variables) == (3, "correct", {"sample": "switch1"})
    assert records.stages[0].reinforcers == 1


@pytest.mark.parametrize(
    ("detour", "arrival", "received"),
    [
        ([], 7, True),
        (["GOTO(sw2-loc)"], 8, True),
        (["GOTO(sw2-loc)", "GOTO(port-loc)"], 9, True),  # the last step of the window
        (["GOTO(sw2-loc)", "GOTO(port-loc)", "GOTO(sw1-loc)"], 10, False),  # too late
    ],
)
def test_water_is_available_for_three_steps_only(detour: list[str], arrival: int, received: bool) -> None:
    protocol = dmts_stage(DELAYED_MATCH)
    actions = CORRECT[:6] + detour + ["GOTO(dispenser)"] * 6
    records = run(protocol, script(protocol, actions))
    assert records.when(lambda s: "AT(dispenser)" in s.percepts)[0] == arrival
    assert records.received_steps() == ([arrival] if received else [])
    assert "RECEIVE(water)" not in records.step(10).percepts
    trial = records.trials[0]
    # The drink phase ends on the water, or after its 4 steps (6..9) when it is missed.
    assert (trial.t, trial.outcome) == ((arrival if received else 9), "correct")
    assert records.stages[0].reinforcers == (1 if received else 0)


def test_magazine_stage_pump_at_random_times_and_water_the_step_after() -> None:
    protocol = dmts_stage(MAGAZINE)
    records = run(protocol, script(protocol, ["GOTO(dispenser)"], then="repeat"), seed=3)

    assert [s.stage for s in records.stages] == ["magazine"]
    assert records.stages[0].reason == "trials"
    assert len(records.trials) == 10
    pumps = records.device_steps("pump", "running")
    waits = []
    for number, trial in enumerate(records.trials, 1):
        end = records.trials[number].start if number < len(records.trials) else records.steps[-1].t + 1
        in_trial = [t for t in pumps if trial.start <= t < end]
        assert len(in_trial) == 1, f"trial {number}: the pump runs once, not at {in_trial}"
        pump = in_trial[0]
        waits.append(pump - trial.start)
        assert 5 <= pump - trial.start <= 15
        assert records.step(pump - 1).phase == "wait"
        assert records.step(pump).phase == "pump"
        assert "HEAR(pump)" in records.step(pump).percepts
        # The subject waits at the dispenser, so it drinks the step after the pump.
        assert records.step(pump + 1).received == ["RECEIVE(water)"]
        assert (trial.t, trial.outcome) == (pump + 1, "correct")
        # No inter-trial interval: the next trial starts straight away.
        assert end == pump + 2
    assert len(set(waits)) > 1, "the waits are drawn, not fixed"
    assert records.received_steps() == [p + 1 for p in pumps]
    assert records.stages[0].reinforcers == 10
    assert records.run.reason == "completed"


def test_magazine_water_left_uncollected_is_an_omission() -> None:
    protocol = dmts_stage(MAGAZINE)
    records = run(protocol, script(protocol, ["GOTO(port-loc)"], then="repeat"), max_steps=200)
    pumps = records.device_steps("pump", "running")
    assert records.received_steps() == []
    complete = [trial for trial in records.trials if trial.outcome is not None]
    assert complete
    for trial in complete:
        (pump,) = [t for t in pumps if t >= trial.start][:1]
        assert (trial.t, trial.outcome) == (pump + 4, "omission")  # the pump phase's 5 steps


def test_sample_phase_timeout_is_an_omission() -> None:
    protocol = dmts_stage(DELAYED_MATCH)
    records = run(protocol, script(protocol, ["GOTO(port-loc)"] * 62))
    trial = records.trials[0]
    assert (trial.t, trial.start, trial.outcome, trial.choice) == (59, 0, "omission", None)
    assert records.device_steps("switch1", "extended") == list(range(60))
    assert records.step(59).phase == "sample"
    assert (records.step(60).phase, records.step(60).trial) == (None, 2)
    assert records.step(60).devices == devices()


def test_match_phase_timeout_withdraws_both_switches() -> None:
    protocol = dmts_stage(DELAYED_MATCH)
    records = run(protocol, script(protocol, CORRECT[:4] + ["GOTO(port-loc)"] * 62))
    # The match phase is entered at the end of step 3; its 60 steps are 4..63.
    assert records.when(lambda s: s.phase == "match") == list(range(4, 64))
    trial = records.trials[0]
    assert (trial.t, trial.outcome, trial.choice) == (63, "omission", None)
    assert records.step(64).devices == devices()


def test_unavailable_scripted_action_raises_a_script_error() -> None:
    protocol = dmts_stage(DELAYED_MATCH)
    with pytest.raises(ScriptError) as caught:
        run(protocol, script(protocol, ["GOTO(dispenser)", "PRESS(switch1)"]))
    assert isinstance(caught.value, SkinnerlabError)
    message = str(caught.value)
    assert "step 1" in message
    assert "PRESS(switch1)" in message
    assert "not available" in message
    assert "GOTO(sw1-loc)" in message  # it lists what was available


class _Cheater(Subject):
    kind = "cheater"

    def act(self, observation: Observation) -> Decision:
        return Decision(P("PRESS(switch2)"))


def test_subject_choosing_an_unavailable_action_raises_subject_error() -> None:
    protocol = dmts_stage(DELAYED_MATCH)
    subject = _Cheater(script(protocol, []).context, script(protocol, []).rng)
    with pytest.raises(SubjectError) as caught:
        run(protocol, subject)
    assert isinstance(caught.value, SkinnerlabError)
    message = str(caught.value)
    assert "step 0" in message
    assert "PRESS(switch2)" in message
    assert "not available" in message
