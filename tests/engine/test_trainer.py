"""The trainer's policies: correction trials, stage criteria and regression, free reinforcement,
extinction, the inter-trial interval and trial variables."""

from __future__ import annotations

import itertools

import pytest
from engine_support import DELAYED_MATCH, SWITCH_PRESS, DmtsPlayer, dmts_stage, protocol_from, run, script

from skinnerlab.engine import generator, subject_context
from skinnerlab.protocol.model import Criterion
from skinnerlab.subjects import Decision, Observation, Subject
from skinnerlab.trace.tables import accuracy

# --- correction trials (§4.1) ---------------------------------------------------------------------


def test_biased_subject_gets_correction_trials_with_only_the_sample_extended() -> None:
    protocol = dmts_stage(DELAYED_MATCH)
    records = run(protocol, DmtsPlayer(protocol, lambda n, sample: "switch1"), max_steps=400)
    trials = records.trials
    assert len(trials) >= 5
    summary = [(t.variables["sample"], t.choice, t.outcome, t.correction) for t in trials[:5]]
    assert summary == [
        ("switch1", "switch1", "correct", False),
        ("switch2", "switch1", "incorrect", False),
        ("switch1", "switch1", "correct", False),  # two against none: not yet a bias (min_choices 3)
        ("switch2", None, "omission", True),  # three against none: the under-chosen sample, switch2
        ("switch2", None, "omission", True),  # alternate would give switch1; the bias still holds
    ]
    for trial in trials[3:5]:
        assert trial.variables == {"sample": "switch2", "other": "switch1"}
        steps = [s for s in records.steps if s.trial == trial.trial]
        match = [s for s in steps if s.phase == "match"]
        assert len(match) == 60  # the biased subject will not press switch2: the phase times out
        for step in match:
            assert "SEE(switch2)" in step.percepts
            assert "SEE(switch1)" not in step.percepts
            assert step.devices["switch1"] == "retracted"
            assert step.devices["switch2"] == "extended"
    # Outside correction trials, the match phase extends both switches.
    for step in records.steps:
        if step.phase == "match" and step.trial <= 3:
            assert step.devices["switch1"] == step.devices["switch2"] == "extended"


def test_bias_means_more_than_bias_ratio_times_as_often() -> None:
    protocol = dmts_stage(DELAYED_MATCH)
    plan = ["switch1", "switch2", "switch1", "switch1"]  # 2:1 is no bias, 3:1 is (bias_ratio 2)

    def choose(n: int, sample: str | None) -> str:
        return plan[n] if n < len(plan) else sample  # type: ignore[return-value]

    records = run(protocol, DmtsPlayer(protocol, choose), max_steps=250)
    summary = [(t.variables["sample"], t.choice, t.outcome, t.correction) for t in records.trials[:6]]
    assert summary == [
        ("switch1", "switch1", "correct", False),
        ("switch2", "switch2", "correct", False),
        ("switch1", "switch1", "correct", False),
        ("switch2", "switch1", "incorrect", False),
        ("switch2", "switch2", "correct", True),  # 3:1 for switch1: correct switch2
        ("switch2", "switch2", "correct", False),  # 3:2 no longer a bias; alternate resumes (turn 6)
    ]


def test_scheduled_correction_keeps_the_drawn_sample() -> None:
    stage = dmts_stage(DELAYED_MATCH).stages[0]
    correction = stage.correction.model_copy(update={"sample": "scheduled"})
    protocol = dmts_stage(DELAYED_MATCH).model_copy(
        update={"stages": [stage.model_copy(update={"correction": correction})]}
    )
    records = run(protocol, DmtsPlayer(protocol, lambda n, sample: "switch1"), max_steps=400)
    summary = [(t.variables["sample"], t.outcome, t.correction) for t in records.trials[:5]]
    assert summary == [
        ("switch1", "correct", False),
        ("switch2", "incorrect", False),
        ("switch1", "correct", False),
        ("switch2", "omission", True),  # only switch2 is extended: the biased subject idles
        ("switch1", "correct", True),  # the alternation goes on; only switch1 is extended
    ]
    match = [s for s in records.steps if s.trial == 5 and s.phase == "match"]
    assert match
    assert all(s.devices["switch2"] == "retracted" for s in match)


@pytest.mark.parametrize(("in_a_row", "ended_at", "corrections"), [(3, 3, 0), (4, 9, 1)])
def test_correction_trials_are_not_scored(in_a_row: int, ended_at: int, corrections: int) -> None:
    """A correction trial offers only the correct switch (§4.1): the stage's counts, its criterion and the
    trace's accuracy leave it out, and the stage record counts it under ``corrections``."""
    plan = ["switch1", "switch2", "switch1", "switch1"]  # trial 4 incorrect; trial 5 a correction trial

    def choose(n: int, sample: str | None) -> str:
        return plan[n] if n < len(plan) else sample  # type: ignore[return-value]

    stage = dmts_stage(DELAYED_MATCH).stages[0]
    criterion = Criterion(in_a_row=in_a_row)
    protocol = dmts_stage(DELAYED_MATCH).model_copy(
        update={"stages": [stage.model_copy(update={"criterion": criterion})]}
    )
    records = run(protocol, DmtsPlayer(protocol, choose), max_steps=600)
    trials = records.trials
    first = records.stages[0]
    assert first.reason == "criterion"
    scored = [t for t in trials if not t.correction]
    # The run of correct scored trials: 3 at trial 3; after the error at 4, the correction trial at 5 does not
    # count, so 4 in a row is reached at trial 9, not 8.
    assert first.trials == ended_at
    assert [t.correction for t in trials[:ended_at]].count(True) == first.corrections == corrections
    if corrections:
        assert trials[4].correction and trials[4].outcome == "correct"
    assert (first.correct, first.incorrect, first.omissions) == (
        sum(t.outcome == "correct" for t in scored),
        sum(t.outcome == "incorrect" for t in scored),
        sum(t.outcome == "omission" for t in scored),
    )
    assert first.correct + first.incorrect + first.omissions + first.corrections == first.trials
    assert accuracy(trials) == first.correct / (first.correct + first.incorrect)


# --- stage criteria and regression ----------------------------------------------------------------

LEVERS = """
name: levers
box:
  locations: [lever-loc, dispenser]
  start: lever-loc
  devices:
    pump: {states: [off, running], reverts: {after: 1, to: off}}
  stimuli:
    HEAR(pump): pump = running
  actions:
    GOTO(*): always
    PRESS(left): AT(lever-loc)
    PRESS(right): AT(lever-loc)
  reinforcers:
    RECEIVE(water): {when: pump = running, delay: 1, at: dispenser, available_for: 1}
stages:
  - name: train
    trials: 20
    criterion: {accuracy: ACCURACY, window: 4}
    trial:
      phases:
        lever:
          on:
            PRESS(left): {do: [pump := running], outcome: correct, next: end}
            PRESS(right): {outcome: incorrect, next: end}
          timeout: {after: 3, outcome: omission, next: end}
      inter_trial: 2
  - name: after
    steps: 5
"""

BEHAVIOUR = {
    "c": ["PRESS(left)", "GOTO(lever-loc)", "GOTO(lever-loc)"],  # press, then the 2-step ITI
    "i": ["PRESS(right)", "GOTO(lever-loc)", "GOTO(lever-loc)"],
    "o": ["GOTO(lever-loc)"] * 5,  # let the 3-step phase time out, then the ITI
}


@pytest.mark.parametrize(
    ("accuracy", "pattern", "trials"),
    [
        (1.0, "cccc", 4),  # met after exactly `window` correct trials
        (1.0, "icccc", 5),
        (0.75, "iccc", 4),
        (1.0, "cocccc", 4),  # omissions are not judged: c,o,c,c is 2/2 correct
        (0.75, "ciiccc", 6),
        (1.0, "ic" * 10, 20),  # never met: the stage ends at its cap of 20 trials
    ],
)
def test_criterion_ends_the_stage(accuracy: float, pattern: str, trials: int) -> None:
    protocol = protocol_from(LEVERS.replace("ACCURACY", str(accuracy)))
    actions = [a for kind in pattern for a in BEHAVIOUR[kind]] + ["GOTO(lever-loc)"] * 10
    records = run(protocol, script(protocol, actions))
    first = records.stages[0]
    reason = "criterion" if trials < 20 else "trials"
    assert (first.stage, first.reason, first.trials) == ("train", reason, trials)
    last = records.trials[-1]
    assert last.index == trials
    assert first.t == last.t
    assert (first.correct, first.incorrect, first.omissions) == (
        pattern[:trials].count("c"),
        pattern[:trials].count("i"),
        pattern[:trials].count("o"),
    )
    # The next stage starts on the next step and runs its 5 steps.
    assert records.step(first.t + 1).stage == "after"
    second = records.stages[1]
    assert (second.stage, second.reason, second.start, second.steps) == ("after", "steps", first.t + 1, 5)
    assert records.run.reason == "completed"
    assert records.run.stages_completed == 2


REGRESS = """
name: regress
box:
  locations: [lever-loc]
  start: lever-loc
  actions:
    PRESS(left): always
    PRESS(right): always
stages:
  - name: easy
    trials: 2
    trial:
      phases:
        lever:
          on:
            PRESS(left): {outcome: correct, next: end}
            PRESS(right): {outcome: correct, next: end}
  - name: hard
    trials: 10
    regress: {to: easy, accuracy_below: 0.5, window: 2}
    trial:
      phases:
        lever:
          on:
            PRESS(left): {outcome: correct, next: end}
            PRESS(right): {outcome: incorrect, next: end}
"""


def test_regress_goes_back_to_the_named_stage() -> None:
    protocol = protocol_from(REGRESS)
    records = run(protocol, script(protocol, ["PRESS(right)"], then="repeat"), max_steps=13)
    # Each trial is one press; easy ends after 2 trials, hard regresses after 2 incorrect ones.
    summary = [(s.stage, s.index, s.reason, s.start, s.t, s.trials) for s in records.stages[:-1]]
    assert summary == [
        ("easy", 0, "trials", 0, 1, 2),
        ("hard", 1, "regress", 2, 3, 2),
        ("easy", 0, "trials", 4, 5, 2),
        ("hard", 1, "regress", 6, 7, 2),
        ("easy", 0, "trials", 8, 9, 2),
        ("hard", 1, "regress", 10, 11, 2),
    ]
    last = records.stages[-1]
    assert (last.stage, last.index, last.reason, last.start, last.t) == ("easy", 0, "max_steps", 12, 12)
    assert [s.stage for s in records.steps] == ["easy", "easy", "hard", "hard"] * 3 + ["easy"]
    assert [t.outcome for t in records.trials if t.stage == "hard"] == ["incorrect"] * 6
    assert records.run.reason == "max_steps"


def test_regress_is_judged_only_once_the_window_has_run() -> None:
    protocol = protocol_from(REGRESS.replace("window: 2", "window: 3"))
    actions = ["PRESS(left)", "PRESS(left)", "PRESS(right)", "PRESS(right)", "PRESS(left)", "PRESS(right)"]
    records = run(protocol, script(protocol, actions))
    # hard: incorrect, incorrect (2 trials: not judged yet), correct → 1/3 < 0.5: regress.
    summary = [(s.stage, s.reason, s.trials) for s in records.stages[:2]]
    assert summary == [("easy", "trials", 2), ("hard", "regress", 3)]
    assert [(s.stage, s.reason) for s in records.stages[2:]] == [("easy", "script")]


# --- free reinforcement and extinction ------------------------------------------------------------

FREE = """
name: free
box:
  locations: [corner, dispenser]
  start: dispenser
  devices:
    pump: {states: [off, running], reverts: {after: 1, to: off}}
  stimuli:
    HEAR(pump): pump = running
  actions:
    GOTO(*): always
  reinforcers:
    RECEIVE(water): {when: pump = running, delay: 1, at: dispenser, available_for: 3}
stages:
  - name: free
    steps: 50
    free_reinforcement: {every: 7, do: [pump := running]}
EXTINCTION
"""


def _stay(protocol, where: str = "dispenser"):
    return script(protocol, [f"GOTO({where})"], then="repeat")


def test_free_reinforcement_at_a_fixed_interval() -> None:
    protocol = protocol_from(FREE.replace("EXTINCTION", ""))
    records = run(protocol, _stay(protocol))
    assert records.device_steps("pump", "running") == list(range(7, 50, 7))
    assert records.when(lambda s: "HEAR(pump)" in s.percepts) == list(range(7, 50, 7))
    assert records.received_steps() == list(range(8, 50, 7))
    assert all(s.phase is None and s.trial == 1 for s in records.steps)
    stage = records.stages[0]
    assert (stage.reason, stage.start, stage.t, stage.steps, stage.trials, stage.reinforcers) == (
        "steps",
        0,
        49,
        50,
        0,
        6,
    )
    assert records.run.steps == 50


def test_free_reinforcement_is_given_whatever_the_subject_does() -> None:
    protocol = protocol_from(FREE.replace("EXTINCTION", ""))
    records = run(protocol, _stay(protocol, "corner"))
    assert records.device_steps("pump", "running") == list(range(7, 50, 7))
    assert records.received_steps() == []


def test_free_reinforcement_at_random_intervals() -> None:
    text = (
        FREE.replace("EXTINCTION", "").replace("every: 7", "every: 'uniform(5, 15)'").replace("steps: 50", "steps: 600")
    )
    protocol = protocol_from(text)
    records = run(protocol, _stay(protocol), seed=11)
    pumps = records.device_steps("pump", "running")
    gaps = [b - a for a, b in itertools.pairwise([0, *pumps])]
    assert all(5 <= gap <= 15 for gap in gaps), gaps
    assert len(set(gaps)) > 5
    assert records.received_steps() == [p + 1 for p in pumps if p + 1 < 600]


def test_extinction_withholds_effects_on_a_device() -> None:
    protocol = protocol_from(FREE.replace("EXTINCTION", "    extinction: {withhold: [pump]}"))
    records = run(protocol, _stay(protocol))
    assert records.device_steps("pump", "running") == []
    assert records.received_steps() == []
    assert records.stages[0].reinforcers == 0


def test_extinction_withholds_a_reinforcer() -> None:
    protocol = protocol_from(FREE.replace("EXTINCTION", "    extinction: {withhold: [RECEIVE(water)]}"))
    records = run(protocol, _stay(protocol))
    assert records.device_steps("pump", "running") == list(range(7, 50, 7))
    assert records.received_steps() == []


TWO_STAGES = """
name: two
box:
  locations: [lever-loc, dispenser]
  start: lever-loc
  devices:
    pump: {states: [off, running], reverts: {after: 1, to: off}}
  actions:
    GOTO(*): always
    PRESS(lever): AT(lever-loc)
stages:
  - name: first
    trials: 3
    FIRST
    trial: &press
      phases:
        lever:
          on:
            PRESS(lever): {do: [pump := running], outcome: correct, next: end}
      inter_trial: 1
  - name: second
    trials: 3
    SECOND
    trial: *press
"""


def test_extinction_stage_withholds_the_pump_on_presses() -> None:
    protocol = protocol_from(TWO_STAGES.replace("FIRST", "").replace("SECOND", "extinction: {withhold: [pump]}"))
    records = run(protocol, script(protocol, ["PRESS(lever)"] * 11))
    # Presses at 0, 2, 4 (first stage), 6, 8, 10 (extinction): the pump runs the step after each
    # press of the first stage only, including the last, which ends that stage.
    assert [t.t for t in records.trials] == [0, 2, 4, 6, 8, 10]
    assert records.device_steps("pump", "running") == [1, 3, 5]


def test_effects_of_an_extinction_stages_last_step_are_withheld() -> None:
    protocol = protocol_from(TWO_STAGES.replace("FIRST", "extinction: {withhold: [pump]}").replace("SECOND", ""))
    records = run(protocol, script(protocol, ["PRESS(lever)"] * 11))
    # The press at 4 ends the extinction stage: its pump is withheld too.
    assert records.device_steps("pump", "running") == [7, 9]


# --- the inter-trial interval ----------------------------------------------------------------------

ITI = """
name: iti
box:
  locations: [lever-loc]
  start: lever-loc
  devices:
    light: {states: [off, on]}
  stimuli:
    SEE(light): light = on
  actions:
    PRESS(lever): always
stages:
  - name: s
    trials: 8
    trial:
      phases:
        lit:
          enter: [light := on]
          on:
            PRESS(lever): {do: [light := off], outcome: correct, next: end}
      inter_trial: INTER
"""


def _trial_spans(records) -> list[tuple[int, int]]:
    return [(t.start, t.t) for t in records.trials]


def test_fixed_inter_trial_interval() -> None:
    protocol = protocol_from(ITI.replace("INTER", "4"))
    records = run(protocol, script(protocol, ["PRESS(lever)"], then="repeat"))
    # Each trial is one step (the press); 4 ITI steps follow it.
    assert _trial_spans(records) == [(5 * k, 5 * k) for k in range(8)]
    for step in records.steps:
        in_trial = step.t % 5 == 0
        assert step.phase == ("lit" if in_trial else None), step.t
        assert step.trial == step.t // 5 + (1 if in_trial else 2), step.t
        assert step.percepts == (["SEE(light)", "AT(lever-loc)"] if in_trial else ["AT(lever-loc)"])
    assert records.steps[-1].t == 35  # no ITI after the last trial of the last stage
    assert records.run.steps == 36


def test_drawn_inter_trial_interval() -> None:
    protocol = protocol_from(ITI.replace("INTER", "uniform(2, 6)").replace("trials: 8", "trials: 30"))
    seed = 5
    records = run(protocol, script(protocol, ["PRESS(lever)"], then="repeat"), seed=seed)
    spans = _trial_spans(records)
    gaps = [b[0] - a[1] - 1 for a, b in itertools.pairwise(spans)]
    assert all(2 <= gap <= 6 for gap in gaps)
    assert len(set(gaps)) >= 4
    # Nothing else in this protocol is random, so the ITIs are the box stream's first draws.
    rng = generator(seed, "box")
    assert gaps == [rng.randint(2, 6) for _ in gaps]
    for (_, end), (start, _) in itertools.pairwise(spans):
        between = [records.step(t) for t in range(end + 1, start)]
        assert all(s.phase is None for s in between)
        assert {s.trial for s in between} == {records.step(start).trial}


def test_dmts_inter_trial_intervals_are_between_9_and_15_steps() -> None:
    protocol = dmts_stage(SWITCH_PRESS)
    records = run(protocol, script(protocol, ["GOTO(port-loc)"], then="repeat"), seed=2)
    spans = _trial_spans(records)
    assert len(spans) == 20
    gaps = [b[0] - a[1] - 1 for a, b in itertools.pairwise(spans)]
    assert all(9 <= gap <= 15 for gap in gaps)
    assert len(set(gaps)) > 2
    assert len(records.when(lambda s: s.phase is None)) == sum(gaps)


STEPS_AND_TRIALS = """
name: steps-and-trials
box:
  locations: [lever-loc]
  start: lever-loc
  actions:
    PRESS(lever): always
stages:
  - name: s
    steps: 6
    trial: &press
      phases:
        lever:
          on:
            PRESS(lever): {outcome: correct, next: end}
  - name: t
    steps: 3
    trial: *press
"""


def test_trial_and_steps_limit_ending_together_start_no_phantom_trial() -> None:
    protocol = protocol_from(STEPS_AND_TRIALS)
    records = run(protocol, script(protocol, ["PRESS(lever)"], then="repeat"))
    # A trial a step: trial 6 ends at step 5, when the stage's 6 steps are up.
    first = [t for t in records.trials if t.stage == "s"]
    assert [(t.trial, t.start, t.t) for t in first] == [(k + 1, k, k) for k in range(6)]
    assert records.stages[0].trials == 6
    for trial in records.trials:
        assert trial.start <= trial.t
    assert [(s.t, s.stage, s.trial) for s in records.steps[6:]] == [(6, "t", 7), (7, "t", 8), (8, "t", 9)]
    assert [t.trial for t in records.trials] == list(range(1, 10))
    assert [(s.stage, s.trials) for s in records.stages] == [("s", 6), ("t", 3)]


# --- trial variables --------------------------------------------------------------------------------

VARIABLES = """
name: variables
box:
  locations: [a, b]
  start: a
  actions:
    GOTO(*): always
stages:
  - name: s
    trials: 30
    trial:
      variables:
        alt: alternate(x, y, z)
        rnd: random(x, y, z)
        bal: balanced(x, y, z)
        oth: other($alt)
        two: alternate(left, right)
        opp: other($two)
        dur: uniform(1, 3)
      phases:
        p:
          timeout: {after: $dur, next: end}
"""


def test_trial_variables() -> None:
    protocol = protocol_from(VARIABLES)
    records = run(protocol, script(protocol, ["GOTO(a)"], then="repeat"), seed=4)
    trials = records.trials
    assert len(trials) == 30
    values = [t.variables for t in trials]
    assert [v["alt"] for v in values] == ["x", "y", "z"] * 10
    assert [v["two"] for v in values] == ["left", "right"] * 15
    assert [v["opp"] for v in values] == ["right", "left"] * 15
    for block in range(10):
        assert sorted(v["bal"] for v in values[3 * block : 3 * block + 3]) == ["x", "y", "z"]
    assert [v["bal"] for v in values[:15]] != ["x", "y", "z"] * 5  # shuffled
    assert {v["rnd"] for v in values} == {"x", "y", "z"}
    for v in values:
        assert v["oth"] in {"x", "y", "z"} - {v["alt"]}
    assert len({(v["alt"], v["oth"]) for v in values}) == 6
    # A numeric variable as a phase's timeout: the trial lasts $dur steps.
    for trial in trials:
        assert trial.t - trial.start + 1 == int(trial.variables["dur"])
    assert {v["dur"] for v in values} == {"1", "2", "3"}


class _Idle(Subject):
    kind = "idle"

    def act(self, observation: Observation) -> Decision:
        return Decision(None)


def test_idle_subject_actions_are_none() -> None:
    protocol = dmts_stage(DELAYED_MATCH)
    records = run(protocol, _Idle(script(protocol, []).context, generator(0, "subject")), max_steps=70)
    assert all(s.action is None for s in records.steps)
    assert records.trials[0].outcome == "omission"


ITI_ACROSS_STAGES = """
name: iti-across-stages
box:
  locations: [lever-loc]
  start: lever-loc
  actions:
    PRESS(lever): always
stages:
  - name: a
    trials: 1
    trial: &press
      phases:
        lever:
          on:
            PRESS(lever): {outcome: correct, next: end}
      inter_trial: 5
  - name: b
    steps: 10
  - name: c
    trials: 1
    trial: *press
"""


def test_the_inter_trial_interval_runs_on_through_a_stage_without_trials() -> None:
    protocol = protocol_from(ITI_ACROSS_STAGES)
    records = run(protocol, script(protocol, ["PRESS(lever)"], then="repeat"))
    assert [(s.stage, s.start, s.t) for s in records.stages] == [("a", 0, 0), ("b", 1, 10), ("c", 11, 11)]
    # The 5-step interval after trial 1 elapsed during b: c's trial starts on c's first step.
    assert [(t.stage, t.start, t.t) for t in records.trials] == [("a", 0, 0), ("c", 11, 11)]
    assert records.step(11).phase == "lever"


def test_place_is_the_stage_trial_and_phase_read_one_by_one() -> None:
    """``place()`` is the engine's one call for what its three properties say, at every step and after the end."""
    from skinnerlab.engine import Engine, NullSink
    from skinnerlab.subjects import RandomSubject

    protocol = dmts_stage(3)
    engine = Engine(
        protocol,
        NullSink(),
        seed=1,
        subject=RandomSubject(subject_context(protocol.box), generator(1, "s")),
        max_steps=3000,
    )
    engine.reset()
    seen = set()
    while True:
        trainer = engine.trainer
        assert trainer.place() == (trainer.stage_name, trainer.upcoming_trial, trainer.phase_name)
        seen.add(trainer.phase_name is None)
        if engine.done:
            break
        engine.step()
    assert seen == {True, False}  # in trials and between them
