"""Training by hand (§4.2): a person's actions on a running engine, recorded on /trainer, and replayed."""

from __future__ import annotations

from functools import cache
from pathlib import Path

import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from skinnerlab.engine import Engine, ListSink, simulate
from skinnerlab.engine.manual import ManualTrainer, Replay, parse_trainer_script
from skinnerlab.errors import TrainerError
from skinnerlab.protocol import load_protocol
from skinnerlab.protocol.model import Protocol
from skinnerlab.records import RunRecord, StageRecord, StepRecord, TrainerRecord, TrialRecord

PROTOCOLS = Path(__file__).resolve().parents[2] / "protocols"


@cache
def protocol(name: str) -> Protocol:
    return load_protocol(PROTOCOLS / f"{name}.yaml").protocol


def started(name: str, seed: int = 0, max_steps: int | None = None) -> tuple[Engine, ManualTrainer, ListSink]:
    sink = ListSink()
    engine = Engine(protocol(name), sink, seed=seed, max_steps=max_steps)
    engine.reset()
    return engine, ManualTrainer(engine), sink


def test_a_reinforcement_after_step_t_is_received_at_t_plus_1() -> None:
    engine, hands, sink = started("shaping")
    for _ in range(5):
        engine.step()
    record = hands.reinforce()
    assert record == TrainerRecord(t=4, action="reinforce", arguments=[])
    engine.step()
    engine.step()
    steps = sink.of(StepRecord)
    assert [step.t for step in steps if step.received] == [5]
    assert "SENSE(reward)" in steps[5].percepts and steps[5].devices["button"] == "reward"
    assert steps[6].devices["button"] == "idle"  # the button reverts after one step
    assert sink.records.index(record) == sink.records.index(steps[4]) + 1  # written between steps 4 and 5


def test_set_device_is_seen_at_the_coming_step_and_recorded() -> None:
    engine, hands, sink = started("toysort")
    engine.step()
    hands.set_device("platform", "green-toy")
    engine.step()
    step = sink.of(StepRecord)[1]
    assert step.devices["platform"] == "green-toy" and "SEE(green-toy)" in step.percepts
    assert sink.of(TrainerRecord) == [TrainerRecord(t=0, action="set", arguments=["platform", "green-toy"])]


@pytest.mark.parametrize(
    ("device", "state", "message"),
    [
        ("buton", "reward", "no device 'buton'; did you mean 'button'?"),
        ("button", "rewrd", "no state 'rewrd' (its states: idle, reward); did you mean 'reward'?"),
    ],
)
def test_a_wrong_device_or_state_is_refused_and_nothing_recorded(device: str, state: str, message: str) -> None:
    engine, hands, sink = started("shaping")
    engine.step()
    with pytest.raises(TrainerError, match=message.replace("(", r"\(").replace(")", r"\)").replace("?", r"\?")):
        hands.set_device(device, state)
    assert sink.of(TrainerRecord) == []


def test_an_action_needs_a_step_before_it_and_a_run_still_going() -> None:
    engine, hands, sink = started("shaping")
    with pytest.raises(TrainerError, match="no step has run yet"):
        hands.reinforce()
    engine.step()
    hands.quit()
    with pytest.raises(TrainerError, match=r"the run has ended \(interrupted\)"):
        hands.reinforce()
    assert [r.action for r in sink.of(TrainerRecord)] == ["quit"]


def test_reinforce_without_a_trainer_reinforcer_says_how_to_mark_one() -> None:
    engine, hands, _ = started("barpress")
    engine.step()
    assert hands.reinforcer is None
    with pytest.raises(TrainerError, match="mark one reinforcer 'trainer: true'"):
        hands.reinforce()


def test_toysort_s_button_is_the_trainer_reinforcer_without_being_marked() -> None:
    assert protocol("toysort").box.trainer_reinforcer() is not None
    _, hands, _ = started("toysort")
    assert hands.reinforcer == "SENSE(reward)"


def test_next_stage_ends_a_manual_stage_at_the_end_of_the_coming_step() -> None:
    engine, hands, sink = started("shaping")
    for _ in range(10):
        engine.step()
    hands.next_stage()
    engine.step()
    engine.step()
    (stage,) = sink.of(StageRecord)
    assert (stage.stage, stage.t, stage.steps, stage.reason) == ("by-hand", 10, 11, "criterion")
    assert sink.of(StepRecord)[11].stage == "on-its-own"


def test_next_stage_in_a_trial_stage_closes_the_trial_and_starts_none_after_it() -> None:
    engine, hands, sink = started("toysort", seed=2)
    for _ in range(3):
        engine.step()
    hands.next_stage()
    engine.step()
    for _ in range(5):
        engine.step()
    (stage,) = sink.of(StageRecord)
    assert stage.stage == "pink-left" and stage.t == 3 and stage.reason == "criterion"
    assert all(trial.start <= trial.t <= 3 for trial in sink.of(TrialRecord))
    assert {step.stage for step in sink.of(StepRecord)[4:]} == {"green-right"}


def test_next_stage_in_the_last_stage_completes_the_run() -> None:
    engine, hands, sink = started("shaping")
    engine.step()
    hands.next_stage()
    engine.step()
    hands.next_stage()
    engine.step()
    assert engine.done and engine.ending is not None and engine.ending.reason == "completed"
    assert [stage.reason for stage in sink.of(StageRecord)] == ["criterion", "criterion"]


def test_quit_closes_the_run_after_the_last_step_with_the_records_in_order() -> None:
    engine, hands, sink = started("shaping")
    for _ in range(3):
        engine.step()
    hands.reinforce()
    hands.quit()
    assert engine.done
    (run,) = sink.of(RunRecord)
    assert (run.t, run.reason, run.steps) == (2, "interrupted", 3)
    times = [record.t for record in sink.records]
    assert times == sorted(times)


ACTIONS = st.lists(
    st.tuples(
        st.integers(0, 60),
        st.sampled_from(["reinforce", "set-reward", "set-idle", "next-stage"]),
    ),
    max_size=12,
)


@settings(max_examples=15)
@given(actions=ACTIONS, quit_at=st.one_of(st.none(), st.integers(0, 70)), seed=st.integers(0, 3))
def test_a_replay_of_the_recorded_actions_gives_the_same_records(
    actions: list[tuple[int, str]], quit_at: int | None, seed: int
) -> None:
    """A person acting after chosen steps, then the same actions replayed from their records: the same run."""
    engine, hands, live = started("shaping", seed=seed, max_steps=80)
    plan: dict[int, list[str]] = {}
    for step, action in sorted(actions):
        plan.setdefault(step, []).append(action)
    if quit_at is not None:
        plan.setdefault(quit_at, []).append("quit")
    while not engine.done:
        engine.step()
        for action in plan.get(engine.t - 1, []):
            if engine.done:
                break
            if action == "reinforce":
                hands.reinforce()
            elif action.startswith("set-"):
                hands.set_device("button", action[4:])
            elif action == "next-stage":
                hands.next_stage()
            else:
                hands.quit()
    replayed = ListSink()
    replay = Replay(live.of(TrainerRecord))
    simulate(protocol("shaping"), replayed, seed=seed, max_steps=80, between=replay)
    assert replayed.records == live.records
    assert replay.left == []


def test_actions_after_the_run_are_left() -> None:
    records = [TrainerRecord(t=3, action="reinforce"), TrainerRecord(t=500, action="reinforce")]
    replay = Replay(records)
    simulate(protocol("shaping"), ListSink(), max_steps=20, between=replay)
    assert replay.left == records[1:]


SCRIPT = """\
# shaping by hand
3: reinforce
3: set button reward   # twice after step 3

10: next-stage
12: quit
"""


def test_a_script_reads_into_records() -> None:
    assert parse_trainer_script(SCRIPT, "s.txt", protocol("shaping").box) == [
        TrainerRecord(t=3, action="reinforce"),
        TrainerRecord(t=3, action="set", arguments=["button", "reward"]),
        TrainerRecord(t=10, action="next-stage"),
        TrainerRecord(t=12, action="quit"),
    ]


def test_every_bad_line_of_a_script_is_reported_at_its_place() -> None:
    text = (
        "3 reinforce\nx: reinforce\n  4: reinforc\n5: set buton reward\n6: set button rewrd\n2: quit\n7:\n"
        "8: next-stage now\n"
    )
    with pytest.raises(TrainerError) as caught:
        parse_trainer_script(text, "bad.txt", protocol("shaping").box)
    assert str(caught.value).splitlines() == [
        "the trainer script has faults:",
        "bad.txt:1:1: expected 'STEP: ACTION', e.g. '41: reinforce', not '3 reinforce'",
        "bad.txt:2:1: a step is a whole number from 0 to 9,223,372,036,854,775,807, not 'x'",
        "bad.txt:3:6: unknown action 'reinforc' (reinforce, set, next-stage or quit); did you mean 'reinforce'?",
        "bad.txt:4:8: the box has no device 'buton'; did you mean 'button'?",
        "bad.txt:5:15: device 'button' has no state 'rewrd' (its states: idle, reward); did you mean 'reward'?",
        "bad.txt:7:3: no action after '7:' (reinforce, set DEVICE STATE, next-stage or quit)",
        "bad.txt:8:1: nothing can follow 'quit' (at step 2): the run has ended there",
    ]


def test_a_script_s_steps_go_in_order_and_set_takes_two_words() -> None:
    with pytest.raises(TrainerError) as caught:
        parse_trainer_script("5: reinforce\n4: reinforce\n6: set button\n", "s.txt", protocol("shaping").box)
    assert str(caught.value).splitlines()[1:] == [
        "s.txt:2:1: the steps go in order: step 4 comes after step 5",
        "s.txt:3:4: 'set DEVICE STATE' takes 2 words after 'set', not 'button'",
    ]


def test_a_script_cannot_reinforce_without_a_trainer_reinforcer() -> None:
    with pytest.raises(TrainerError, match=r"s.txt:1:4: the protocol has no trainer reinforcer"):
        parse_trainer_script("1: reinforce\n", "s.txt", protocol("barpress").box)
