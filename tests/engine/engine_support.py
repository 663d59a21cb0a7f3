"""Helpers shared by the engine tests: loading protocols, running them, and scripted subjects."""

from __future__ import annotations

import itertools
from collections.abc import Callable, Sequence
from functools import cache
from pathlib import Path

from skinnerlab.engine import ListSink, generator, simulate, subject_context
from skinnerlab.language.grammar import parse_predicate
from skinnerlab.language.predicate import Predicate
from skinnerlab.protocol import load_protocol, parse_protocol
from skinnerlab.protocol.model import Protocol
from skinnerlab.records import RunRecord, StageRecord, StepRecord, TrialRecord
from skinnerlab.subjects import Decision, Observation, ScriptSubject, Subject

PROTOCOLS = Path(__file__).resolve().parents[2] / "protocols"
DMTS = PROTOCOLS / "dmts.yaml"

MAGAZINE, SWITCH_PRESS, LIGHT_POKE, DELAYED_MATCH = range(4)


@cache
def dmts() -> Protocol:
    """protocols/dmts.yaml, loaded once."""
    return load_protocol(DMTS).protocol


def dmts_stage(index: int) -> Protocol:
    """dmts.yaml with only one of its stages."""
    protocol = dmts()
    return protocol.model_copy(update={"stages": [protocol.stages[index]]})


def protocol_from(text: str) -> Protocol:
    """A protocol from YAML text written in a test."""
    return parse_protocol(text, "<test>").protocol


def script(protocol: Protocol, actions: Sequence[str], then: str = "stop", seed: int = 0) -> ScriptSubject:
    """A script subject for ``protocol``'s box, seeded as the engine would seed it."""
    return ScriptSubject(subject_context(protocol.box), generator(seed, "subject"), list(actions), then=then)


class Run:
    """The records of one simulated run, sorted by kind."""

    def __init__(self, sink: ListSink) -> None:
        self.records = sink.records
        self.steps: list[StepRecord] = sink.of(StepRecord)
        self.trials: list[TrialRecord] = sink.of(TrialRecord)
        self.stages: list[StageRecord] = sink.of(StageRecord)
        self.runs: list[RunRecord] = sink.of(RunRecord)

    @property
    def run(self) -> RunRecord:
        assert len(self.runs) == 1
        assert self.records[-1] is self.runs[0], "the RunRecord must be the last record"
        return self.runs[0]

    def step(self, t: int) -> StepRecord:
        record = self.steps[t]
        assert record.t == t
        return record

    def when(self, test: Callable[[StepRecord], bool]) -> list[int]:
        """The steps at which ``test`` holds."""
        return [record.t for record in self.steps if test(record)]

    def device_steps(self, device: str, state: str) -> list[int]:
        """The steps at which ``device`` is in ``state``."""
        return self.when(lambda record: record.devices[device] == state)

    def received_steps(self, reinforcer: str = "RECEIVE(water)") -> list[int]:
        return self.when(lambda record: reinforcer in record.received)


def run(protocol: Protocol, subject: Subject | None = None, *, seed: int = 0, max_steps: int | None = None) -> Run:
    """Simulate ``protocol`` into a ListSink and return its records."""
    sink = ListSink()
    simulate(protocol, sink, seed=seed, subject=subject, max_steps=max_steps)
    return Run(sink)


def check_closed(records: Run, reason: str, steps: int, last_stage: str | None = None) -> None:
    """The run ended for ``reason`` after ``steps`` steps, every trial and stage that ran closed, in time."""
    run_record = records.run
    assert (run_record.reason, run_record.steps, run_record.t) == (reason, steps, steps - 1)
    assert [s.t for s in records.steps] == list(range(steps))
    # Every stage that ran has a StageRecord, in order, the last one closed with the run's reason.
    ran = [stage for stage, _ in itertools.groupby(s.stage for s in records.steps)]
    assert [s.stage for s in records.stages] == ran
    assert records.stages[-1].reason == (last_stage or reason)
    assert records.stages[-1].t == steps - 1
    # Every trial that ran has a TrialRecord; one still open at the end is closed on the last step.
    started = sorted({s.trial for s in records.steps if s.phase is not None})
    assert [t.trial for t in records.trials] == started
    last_step = records.steps[-1]
    if last_step.phase is not None:
        assert records.trials[-1].trial == last_step.trial
        assert records.trials[-1].t == steps - 1
    # The stage record's figures are those of its trials.
    for stage in records.stages:
        trials = [t for t in records.trials if t.stage == stage.stage and stage.start <= t.start <= stage.t]
        assert stage.trials == len(trials)
        assert stage.correct == sum(t.outcome == "correct" for t in trials)
        assert stage.omissions == sum(t.outcome == "omission" for t in trials)


@cache
def P(text: str) -> Predicate:  # noqa: N802 - reads like the paper's predicates
    """A predicate from its text, e.g. ``P("SEE(light)")``."""
    return parse_predicate(text)


SWITCH_LOCATION = {"switch1": "sw1-loc", "switch2": "sw2-loc"}


class DmtsPlayer(Subject):
    """A rule-based subject for DMTS stage 4 (and stage 3).

    It presses the lone extended switch (the sample), pokes when it sees the light, and in the
    match phase presses the switch ``choose(match_number, sample)`` names, if it is extended (it
    idles otherwise, until the phase times out); it goes to the dispenser when it hears the pump.
    """

    kind = "dmts-player"

    def __init__(self, protocol: Protocol, choose: Callable[[int, str | None], str]) -> None:
        super().__init__(subject_context(protocol.box), generator(0, "subject"))
        self.choose = choose
        self.matches = 0  # match phases seen so far
        self.sample: str | None = None
        self.poked = False
        self.target: str | None = None

    def _press(self, switch: str, percepts: frozenset[Predicate]) -> Predicate:
        location = SWITCH_LOCATION[switch]
        if P(f"AT({location})") in percepts:
            return P(f"PRESS({switch})")
        return P(f"GOTO({location})")

    def act(self, observation: Observation) -> Decision:
        percepts = observation.percepts
        visible = [s for s in ("switch1", "switch2") if P(f"SEE({s})") in percepts]
        if P("HEAR(pump)") in percepts:
            self.target = None
            return Decision(P("GOTO(dispenser)"))
        if P("SEE(light)") in percepts:
            if P("AT(port-loc)") in percepts:
                self.poked = True
                return Decision(P("POKE(poke-port)"))
            return Decision(P("GOTO(port-loc)"))
        if self.poked:  # the first step of the match phase
            self.poked = False
            self.target = self.choose(self.matches, self.sample)
            self.matches += 1
        if not visible:
            self.target = None
            return Decision(None)
        if self.target is not None:
            if self.target not in visible:
                return Decision(None)
            action = self._press(self.target, percepts)
            if action.name == "PRESS":
                self.target = None
            return Decision(action)
        if len(visible) == 1:  # the sample phase
            self.sample = visible[0]
            return Decision(self._press(visible[0], percepts))
        return Decision(None)
