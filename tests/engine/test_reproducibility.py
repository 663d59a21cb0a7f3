"""Runs are reproducible from their seed, the box's randomness is the subject's business of no
one else, and every run ends with closed trial, stage and run records."""

from __future__ import annotations

import itertools

import pytest
from engine_support import MAGAZINE, SWITCH_PRESS, Run, check_closed, dmts, run, script

from skinnerlab.engine import ListSink, generator, simulate, subject_context
from skinnerlab.parameters import RandomParameters
from skinnerlab.protocol.model import Protocol
from skinnerlab.records import StageRecord, StepRecord, TrialRecord
from skinnerlab.subjects import Decision, Observation, RandomSubject, Subject


def random_dmts() -> Protocol:
    return dmts().model_copy(update={"subject": RandomParameters()})


def dumps(records: Run) -> list[dict]:
    return [(type(record).__name__, record.model_dump()) for record in records.records]


def test_same_protocol_and_seed_give_identical_records() -> None:
    protocol = random_dmts()
    first = run(protocol, seed=7, max_steps=3000)
    second = run(protocol, seed=7, max_steps=3000)
    assert len(first.steps) == 3000
    assert len(first.trials) > 20
    assert dumps(first) == dumps(second)


def test_different_seeds_give_different_runs() -> None:
    protocol = random_dmts()
    first = run(protocol, seed=7, max_steps=1000)
    other = run(protocol, seed=8, max_steps=1000)
    assert [s.action for s in first.steps] != [s.action for s in other.steps]
    assert [(t.start, t.t) for t in first.trials] != [(t.start, t.t) for t in other.trials]


def test_the_protocols_seed_is_only_a_default() -> None:
    protocol = random_dmts()
    default = run(protocol, seed=protocol.seed, max_steps=500)
    reseeded = run(protocol.model_copy(update={"seed": 99}), seed=protocol.seed, max_steps=500)
    assert dumps(default) == dumps(reseeded)


def _magazine_waits(records: Run) -> list[int]:
    """For each magazine trial, the steps from its start to the pump."""
    pumps = records.device_steps("pump", "running")
    trials = [t for t in records.trials if t.stage == "magazine"]
    return [next(p for p in pumps if p >= trial.start) - trial.start for trial in trials]


def _inter_trials(records: Run, stage: str) -> list[int]:
    trials = [t for t in records.trials if t.stage == stage]
    return [b.start - a.t - 1 for a, b in itertools.pairwise(trials)]


def test_the_box_draws_the_same_trials_whatever_the_subject() -> None:
    protocol = dmts().model_copy(update={"stages": [dmts().stages[MAGAZINE], dmts().stages[SWITCH_PRESS]]})
    seed = 12
    randomly = run(protocol, RandomSubject(subject_context(protocol.box), generator(seed, "subject")), seed=seed)
    waiting = run(protocol, script(protocol, ["GOTO(dispenser)"], then="repeat", seed=seed), seed=seed)
    # The subjects behave differently...
    assert [s.action for s in randomly.steps[:50]] != [s.action for s in waiting.steps[:50]]
    assert [t.outcome for t in randomly.trials] != [t.outcome for t in waiting.trials]
    # ...but the trainer's draws are the same: magazine timings, variables, inter-trial intervals.
    assert len(randomly.trials) == len(waiting.trials) == 30
    assert _magazine_waits(randomly) == _magazine_waits(waiting)
    assert len(set(_magazine_waits(waiting))) > 1
    assert [t.variables for t in randomly.trials] == [t.variables for t in waiting.trials]
    assert _inter_trials(randomly, "switch-press") == _inter_trials(waiting, "switch-press")
    assert len(set(_inter_trials(waiting, "switch-press"))) > 1


def test_max_steps_ends_the_run_with_closed_records() -> None:
    records = run(random_dmts(), seed=3, max_steps=777)
    check_closed(records, "max_steps", 777)


def test_the_callers_max_steps_replaces_the_protocols_up_or_down() -> None:
    protocol = random_dmts().model_copy(update={"max_steps": 300})
    check_closed(run(protocol, seed=3), "max_steps", 300)
    check_closed(run(protocol, seed=3, max_steps=1000), "max_steps", 1000)
    check_closed(run(protocol, seed=3, max_steps=200), "max_steps", 200)


def test_a_run_cut_mid_trial_and_between_trials() -> None:
    protocol = random_dmts()
    full = run(protocol, seed=3, max_steps=1500)
    in_trial = next(s.t for s in full.steps if s.t > 300 and s.phase is not None)
    between = next(s.t for s in full.steps if s.t > 300 and s.phase is None)
    for cut in (in_trial, between):
        records = run(protocol, seed=3, max_steps=cut + 1)
        check_closed(records, "max_steps", cut + 1)
        assert [s.model_dump() for s in records.steps] == [s.model_dump() for s in full.steps[: cut + 1]]
        closed_before = [t.model_dump() for t in full.trials if t.t <= cut]
        assert [t.model_dump() for t in records.trials][: len(closed_before)] == closed_before
    # Cut in a trial's first phase, nothing has decided its outcome yet.
    cut = next(s.t for s in full.steps if s.phase == "present" and full.step(s.t + 1).phase == "present")
    records = run(protocol, seed=3, max_steps=cut + 1)
    assert (records.trials[-1].t, records.trials[-1].outcome) == (cut, None)


def test_a_run_cut_on_trial_and_stage_boundaries_has_no_empty_records() -> None:
    protocol = dmts().model_copy(update={"stages": [dmts().stages[MAGAZINE], dmts().stages[SWITCH_PRESS]]})
    full = run(protocol, script(protocol, ["GOTO(dispenser)"], then="repeat"))
    first_trial_end = full.trials[0].t  # the magazine has no ITI: trial 2 starts on the next step
    stage_end = full.stages[0].t  # switch-press starts on the next step
    for cut, last_stage in ((first_trial_end, None), (stage_end, "trials")):
        records = run(protocol, script(protocol, ["GOTO(dispenser)"], then="repeat"), max_steps=cut + 1)
        check_closed(records, "max_steps", cut + 1, last_stage)
        assert records.trials[-1].t == cut
        assert records.trials[-1].outcome == "correct"  # the trial that ended at the cut, not a new one
        for record in [*records.trials, *records.stages]:
            assert record.start <= record.t, record


class _Interrupted(Subject):
    kind = "interrupted"

    def act(self, observation: Observation) -> Decision:
        if observation.t == 40:
            raise KeyboardInterrupt
        return Decision(observation.available[0])


def test_interrupted_run_is_closed() -> None:
    protocol = random_dmts()
    sink = ListSink()
    ending = simulate(protocol, sink, subject=_Interrupted(subject_context(protocol.box), generator(0, "subject")))
    records = Run(sink)
    assert (ending.reason, ending.steps) == ("interrupted", 40)
    check_closed(records, "interrupted", 40)


def test_completed_run() -> None:
    protocol = dmts().model_copy(update={"stages": [dmts().stages[MAGAZINE]]})
    records = run(protocol, script(protocol, ["GOTO(dispenser)"], then="repeat"))
    steps = len(records.steps)
    assert records.run.reason == "completed"
    assert records.run.stages_completed == 1
    assert [s.reason for s in records.stages] == ["trials"]
    assert records.trials[-1].t == steps - 1
    assert records.run.t == steps - 1


@pytest.mark.parametrize("kind", [StepRecord, TrialRecord, StageRecord])
def test_records_validate_against_their_models(kind) -> None:
    # The engine builds records without validation (model_construct): they must still be valid.
    records = run(random_dmts(), seed=1, max_steps=400)
    for record in records.records:
        if isinstance(record, kind):
            assert kind.model_validate(record.model_dump()) == record


@pytest.mark.parametrize("where", ["StepRecord", "TrialRecord"])
def test_a_ctrl_c_while_a_record_is_written_still_closes_the_run_in_time_order(where: str) -> None:
    """A KeyboardInterrupt raised inside a sink's write (after the record landed) ends the run with
    closing records that never go back in time, so the trace writer accepts them."""
    from skinnerlab.engine import ListSink, simulate
    from skinnerlab.protocol import load_protocol

    class InterruptingSink(ListSink):
        def write(self, record: object) -> None:
            super().write(record)  # type: ignore[arg-type]
            if type(record).__name__ == where and record.t >= 90:  # type: ignore[attr-defined]
                raise KeyboardInterrupt

    protocol = load_protocol("protocols/dmts.yaml", ["subject.kind=random"]).protocol
    sink = InterruptingSink()
    ending = simulate(protocol, sink, seed=0)
    times = [record.t for record in sink.records]
    assert ending.reason == "interrupted"
    assert times == sorted(times)
    assert type(sink.records[-1]).__name__ == "RunRecord"
