"""The steppable engine: stepped by hand it is simulate, record for record; reset reproduces; it
refuses to step outside a run as Gymnasium does; and it takes actions, devices and an end from outside."""

from __future__ import annotations

from pathlib import Path

import pytest
from engine_support import MAGAZINE, PROTOCOLS, Run, check_closed, dmts, dmts_stage, run, script

from skinnerlab.engine import Engine, ListSink, StepOutcome, SubjectError, generator, simulate
from skinnerlab.engine import subject_context as context_of
from skinnerlab.language.grammar import parse_predicate
from skinnerlab.parameters import RandomParameters
from skinnerlab.protocol import load_protocol
from skinnerlab.protocol.model import Protocol
from skinnerlab.records import MeasuresRecord, Record, RunRecord, StageRecord, StepRecord, TrialRecord
from skinnerlab.subjects import Decision, Observation, RandomSubject, Subject

FILES = sorted([*PROTOCOLS.glob("*.yaml"), *PROTOCOLS.glob("*.yml")])
STEPS = 300


def dumps(records: list[Record]) -> list[tuple[str, dict]]:
    return [(type(record).__name__, record.model_dump()) for record in records]


def random_dmts() -> Protocol:
    return dmts().model_copy(update={"subject": RandomParameters()})


def stepped(engine: Engine) -> list[StepOutcome]:
    """Step ``engine`` by hand to the end of its run."""
    outcomes = [engine.step()]
    while not engine.done:
        outcomes.append(engine.step())
    return outcomes


class NeverAsked(Subject):
    """A subject for an engine driven from outside: asking it is a failure."""

    kind = "never-asked"

    def act(self, observation: Observation) -> Decision:
        raise AssertionError(f"the subject was asked at step {observation.t}")


# --- stepped by hand, it is simulate -------------------------------------------------------------


@pytest.mark.parametrize("kind", ["own", "random"])
@pytest.mark.parametrize("path", FILES, ids=[path.name for path in FILES])
def test_stepping_by_hand_gives_the_records_simulate_gives(path: Path, kind: str) -> None:
    protocol = load_protocol(path).protocol
    if kind == "random":
        protocol = protocol.model_copy(update={"subject": RandomParameters()})
    simulated = ListSink()
    ending = simulate(protocol, simulated, seed=2, max_steps=STEPS)

    sink = ListSink()
    engine = Engine(protocol, sink, seed=2, max_steps=STEPS)
    engine.reset()
    outcomes = stepped(engine)

    assert dumps(sink.records) == dumps(simulated.records)
    assert engine.ending == ending
    # Each outcome holds its step's record and what ended at it, as the sink received them.
    assert [o.record for o in outcomes] == sink.of(StepRecord)
    ended = [record for o in outcomes for record in o.ended]
    closing = [r for r in sink.records if isinstance(r, (TrialRecord, StageRecord)) and r not in ended]
    assert all(r.t == ending.steps - 1 for r in closing)  # only the open trial and stage, closed at the end
    assert [o.done for o in outcomes] == [False] * (len(outcomes) - 1) + [True]
    assert outcomes[-1].ending is engine.ending


def test_run_steps_on_to_the_end_from_where_the_hand_stopped() -> None:
    protocol = dmts()
    sink = ListSink()
    engine = Engine(protocol, sink, seed=6, max_steps=500)
    with pytest.raises(RuntimeError, match=r"^Cannot call Engine.run\(\) before calling Engine.reset\(\)$"):
        engine.run()
    engine.reset()
    for _ in range(120):
        engine.step()
    ending = engine.run()
    assert ending is engine.ending and engine.done
    assert dumps(sink.records) == dumps(run(protocol, seed=6, max_steps=500).records)
    assert engine.run() is ending  # nothing more to run


def test_the_outcome_says_what_ended_at_the_step() -> None:
    protocol = dmts_stage(MAGAZINE)
    engine = Engine(protocol, ListSink(), subject=script(protocol, ["GOTO(dispenser)"], then="repeat"))
    engine.reset()
    outcomes = stepped(engine)
    ended = [(o.record.t, r) for o in outcomes if o.record is not None for r in o.ended]
    trials = [(t, r) for t, r in ended if isinstance(r, TrialRecord)]
    assert [r for _, r in trials] == Run(engine.sink).trials
    assert len(trials) == protocol.stages[0].trials
    assert all(t == record.t for t, record in trials)  # each at the step it ended
    assert [type(r) for r in outcomes[-1].ended] == [TrialRecord, MeasuresRecord, StageRecord]
    last = outcomes[-1].ending
    assert last is not None and (last.reason, last.steps, last.stages_completed) == ("completed", engine.t, 1)


def test_a_script_that_runs_out_ends_the_run_without_a_step_record() -> None:
    protocol = random_dmts()
    engine = Engine(protocol, ListSink(), subject=script(protocol, ["GOTO(dispenser)", "GOTO(dispenser)"]))
    engine.reset()
    outcomes = stepped(engine)
    assert [o.record is None for o in outcomes] == [False, False, True]
    assert outcomes[-1].ending is not None and outcomes[-1].ending.reason == "script"
    check_closed(Run(engine.sink), "script", 2)


# --- reset -------------------------------------------------------------------------------------------


def test_reset_with_the_same_seed_reproduces_the_run() -> None:
    protocol = dmts()  # the learner: its own state is made again too
    sink = ListSink()
    engine = Engine(protocol, sink, seed=4, max_steps=400)
    engine.reset()
    stepped(engine)
    first = list(sink.records)
    engine.reset()
    stepped(engine)
    assert dumps(sink.records[len(first) :]) == dumps(first)
    engine.reset(seed=5)
    stepped(engine)
    assert dumps(sink.records[2 * len(first) :]) != dumps(first)
    assert engine.seed == 5


def test_reset_during_a_run_starts_it_again() -> None:
    protocol = random_dmts()
    sink = ListSink()
    engine = Engine(protocol, sink, seed=1, max_steps=200)
    engine.reset()
    for _ in range(50):
        engine.step()
    cut = len(sink.records)
    engine.reset()
    stepped(engine)
    assert dumps(sink.records[cut:]) == dumps(run(protocol, seed=1, max_steps=200).records)


# --- outside a run: Gymnasium's ResetNeeded, in words -------------------------------------------------


def test_stepping_before_reset_is_an_error() -> None:
    engine = Engine(random_dmts(), ListSink())
    with pytest.raises(RuntimeError) as caught:
        engine.step()
    assert str(caught.value) == "Cannot call Engine.step() before calling Engine.reset()"
    assert not engine.done and engine.ending is None


def test_stepping_after_the_end_is_an_error() -> None:
    sink = ListSink()
    engine = Engine(random_dmts(), sink, max_steps=10)
    engine.reset()
    stepped(engine)
    count = len(sink.records)
    for attempt in (engine.step, lambda: engine.step(Decision(None)), lambda: engine.observation):
        with pytest.raises(RuntimeError) as caught:
            attempt()
        assert "after the run has ended (max_steps after 10 steps) before calling Engine.reset()" in str(caught.value)
    with pytest.raises(RuntimeError) as caught:
        engine.step()
    assert str(caught.value) == (
        "Cannot call Engine.step() after the run has ended (max_steps after 10 steps) before calling Engine.reset()"
    )
    assert len(sink.records) == count  # nothing more was written


# --- from outside: actions, observations, devices, the end -------------------------------------------


def test_an_external_action_is_applied_and_the_subject_is_not_asked() -> None:
    protocol = random_dmts()
    engine = Engine(protocol, ListSink(), subject=NeverAsked(context_of(protocol.box), generator(0, "subject")))
    engine.reset()
    goto = parse_predicate("GOTO(dispenser)")
    first = engine.observation
    assert goto in first.available
    assert parse_predicate("AT(dispenser)") not in first.percepts
    outcome = engine.step(Decision(goto))
    assert outcome.record is not None
    assert (outcome.record.action, outcome.record.predictor) == ("GOTO(dispenser)", None)
    assert parse_predicate("AT(dispenser)") in engine.observation.percepts  # it went there
    idle = engine.step(Decision(None))
    assert idle.record is not None and idle.record.action is None


def test_an_unavailable_external_action_is_refused() -> None:
    protocol = random_dmts()
    engine = Engine(protocol, ListSink(), subject=NeverAsked(context_of(protocol.box), generator(0, "subject")))
    engine.reset()
    available = ", ".join(map(str, engine.observation.available))
    with pytest.raises(SubjectError) as caught:
        engine.step(Decision(parse_predicate("PRESS(switch1)")))
    assert str(caught.value) == (
        f"step 0: the decision given to Engine.step chose PRESS(switch1), which is not available "
        f"(available: {available})"
    )
    # The step was not taken: the same observation, another decision.
    observation = engine.observation
    assert observation.t == 0
    outcome = engine.step(Decision(observation.available[0]))
    assert outcome.record is not None and outcome.record.t == 0
    assert outcome.record.action == str(observation.available[0])


def test_the_observation_before_choosing_is_what_the_step_records() -> None:
    """Percepts, available actions and the primary reinforcers received (the reward) are known
    before the action is chosen, and are those of the step's record."""
    protocol = dmts_stage(MAGAZINE)
    engine = Engine(protocol, ListSink(), subject=RandomSubject(context_of(protocol.box), generator(3, "subject")))
    engine.reset()
    rewarded = 0
    while not engine.done:
        observation = engine.observation
        assert engine.observation is observation  # observed once a step
        outcome = engine.step()
        record = outcome.record
        assert record is not None and record.t == observation.t
        assert set(record.percepts) == {str(p) for p in observation.percepts}
        assert record.available == [str(p) for p in observation.available]
        assert {str(p) for p in observation.reinforcers} == set(record.received)
        rewarded += len(observation.reinforcers)
    assert rewarded == sum(len(s.received) for s in Run(engine.sink).steps) > 0


def test_a_device_set_between_steps_is_seen_at_the_coming_step() -> None:
    """A trainer's button pressed by hand after step t: the reinforcer it gives is received at t+1 (§4.2)."""
    protocol = load_protocol(PROTOCOLS / "toysort.yaml", ["subject={kind: random}"]).protocol
    engine = Engine(protocol, ListSink(), seed=1)
    engine.reset()
    for _ in range(5):
        engine.step()
    assert engine.box.devices["trainer"] == "idle"
    engine.set_device("trainer", "reward")
    assert parse_predicate("SENSE(reward)") in engine.observation.reinforcers
    pressed = engine.step().record
    assert pressed is not None and pressed.t == 5
    assert pressed.devices["trainer"] == "reward" and pressed.received == ["SENSE(reward)"]
    after = engine.step().record
    assert after is not None and after.devices["trainer"] == "idle" and after.received == []  # it reverts, as pressed


def test_a_device_is_set_only_before_the_coming_step_is_observed() -> None:
    protocol = load_protocol(PROTOCOLS / "toysort.yaml", ["subject={kind: random}"]).protocol
    engine = Engine(protocol, ListSink())
    with pytest.raises(RuntimeError, match=r"^Cannot call Engine.set_device\(\) before calling Engine.reset\(\)$"):
        engine.set_device("trainer", "reward")
    engine.reset()
    with pytest.raises(ValueError, match=r"^the box has no device 'trainr'; did you mean 'trainer'\?$"):
        engine.set_device("trainr", "reward")
    with pytest.raises(ValueError, match=r"^device 'trainer' has no state 'on' \(states: idle, reward\)$"):
        engine.set_device("trainer", "on")
    engine.observation  # noqa: B018 - reading it observes the box
    with pytest.raises(
        RuntimeError, match=r"^step 0 is already observed: set devices before reading Engine\.observation$"
    ):
        engine.set_device("trainer", "reward")


def test_ending_the_run_from_outside_closes_it_as_a_ctrl_c_does() -> None:
    protocol = random_dmts()
    sink = ListSink()
    engine = Engine(protocol, sink, seed=3)
    with pytest.raises(RuntimeError, match=r"^Cannot call Engine.end\(\) before calling Engine.reset\(\)$"):
        engine.end()
    engine.reset()
    for _ in range(321):
        engine.step()
    ending = engine.end()
    assert (ending.reason, ending.steps) == ("interrupted", 321)
    check_closed(Run(sink), "interrupted", 321)
    assert engine.done and engine.end() is ending  # ending an ended run changes nothing
    assert isinstance(sink.records[-1], RunRecord) and sum(isinstance(r, RunRecord) for r in sink.records) == 1


def test_a_ctrl_c_while_the_run_is_being_closed_is_not_caught() -> None:
    """As before the engine was steppable: the closing records are written outside the Ctrl-C guard."""

    class InterruptingSink(ListSink):
        def write(self, record: Record) -> None:
            super().write(record)
            if isinstance(record, StageRecord) and record.reason == "max_steps":
                raise KeyboardInterrupt

    sink = InterruptingSink()
    with pytest.raises(KeyboardInterrupt):
        simulate(random_dmts(), sink, seed=0, max_steps=100)
    assert not any(isinstance(r, RunRecord) for r in sink.records)


def test_each_step_record_owns_its_lists_of_texts() -> None:
    """The texts of the percepts and actions are made once for each state of the box, but each
    record gets its own lists and its own devices: changing one record changes no other, nor the box."""
    steps = run(random_dmts(), max_steps=200).steps
    assert len(steps) == 200
    for name in ("internal", "percepts", "available", "received", "devices"):
        lists = [getattr(step, name) for step in steps]
        assert len({id(texts) for texts in lists}) == len(lists), name
    assert len({tuple(step.percepts) for step in steps}) < 20  # the same few percepts again and again: cached


def test_the_cache_of_texts_stays_bounded() -> None:
    from skinnerlab.engine import engine

    predicates = [parse_predicate(f"SEE(light{i})") for i in range(engine._TEXTS_KEPT + 10)]
    for predicate in predicates:
        assert engine._texts((predicate,)) == [str(predicate)]
    assert len(engine._TEXTS) <= engine._TEXTS_KEPT
