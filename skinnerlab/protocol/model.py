"""The protocol file format: a Skinner box, its contingencies, and staged training, as data.

A protocol says what the box is (locations, devices and their states), what the subject perceives
(stimuli) and can do (actions, and when each is available), what reinforces it (reinforcers and
how they are delivered), and how the trainer stages the training (stages of trials, each trial a
state machine of phases, with criteria, correction trials, free reinforcers and extinction).
Nothing about any particular task lives in Python: the engine runs any protocol.

Step semantics, which every protocol relies on (issue "The engine" implements them): at step ``t``
the subject perceives the box's state, acts, and then the box applies the transitions and effects
that the action, the percepts or a timer triggered; their result is what the subject perceives at
``t+1``. So a switch pressed at ``t`` makes the pump run at ``t+1`` and, with ``delay: 1``, water
arrive at ``t+2`` (Figure 5, steps 2988-2990).

Free-operant stages (Ferster & Skinner 1957). A stage without trials may have a ``schedule:`` of
reinforcement (:class:`StageSchedule`) and then ends on its ``steps`` (a session) or a ``criterion``;
a stage has trials or a schedule, not both. Its keys:

- the operanda: predicate keys, each one of the box's actions with its schedule
  (``PRESS(lever): VI30s``), or ``concurrent: {PRESS(left): VI30s, PRESS(right): VI60s}``, not both.
  A key without ``(`` is not an operandum: it must be one of the keys below (``reinforcee`` gets
  "did you mean 'reinforce'"). One operandum: a response is a step whose action is that operandum.
  Two or more run concurrently (one ``Conc``), with ``changeover_delay`` (COD, for two or more only):
  a response within the COD of a changeover is not counted (Herrnstein 1961);
- ``reinforce``: the effects of a reinforcer; applied at the end of the step that earns it, so the
  pump runs at the next step (as a trial's transition does). FT, VT and RT deliver without a response.
  A stage's ``extinction`` withholds them like any other effects;
- ``stimuli``: for a Chain or Mult of one operandum, exactly one entry (an effect or a list) per
  component, applied when the component comes into force (the first at the stage's start); Tand and
  Mix are unsignalled by definition and take none. ``blackout``: the effects during a BO;
- ``component_duration``: Mult and Mix change component after this long, not after each reinforcer
  (required when a component is EXT, which never reinforces);
- ``intervals`` (``fleshler-hoffman``, Fleshler & Hoffman 1962, or ``exponential``) and
  ``progression`` (values in a progression): how VI, VT and VR values are drawn.

Every time in a schedule (its intervals, holds, BO and COD, ``changeover_delay``,
``component_duration``) must be a whole number of steps of the protocol's ``step`` (1s by default):
``FI3s`` with ``step: 2s`` is refused where it is written. The engine writes a ``/component`` record
whenever a Chain, Tand, Mult or Mix component (or a blackout) comes into force.

Schedules in trial phases: ``on: {PRESS(lever): {schedule: FR5, do: [...], next: ...}}`` (also an
entry of a list of transitions, with ``if:``) fires when the schedule reinforces (Ferster & Skinner
1957). Its machine is stepped at every step the phase is in force, with the event at that step as
its response (a time schedule, FT, fires without the event); the ``if`` is judged only when it
reinforces (a reinforcer the guard refuses is lost). Each scheduled transition has its own machine,
which keeps its place across the phase's re-entries and the stage's trials (an FR5 whose trial timed
out keeps its count) and restarts when the stage (re)starts; a machine does not run while its phase
is not in force (an FI's time is the phase's). Times are whole steps of ``step``; VI/VR values come
from a Fleshler & Hoffman (1962) progression of 20, drawn from the run's own ``schedule`` stream.
``times`` and ``schedule`` on one transition are refused.

Between trials: ``trial.between`` has the shape of a phase's ``on``. At every step of the
inter-trial interval the first entry whose event occurs and whose ``if`` holds applies its ``do``
(effects outside any trial: no trial variables) and then ``continue`` (the default: the interval
runs on), ``restart`` (the interval is drawn again: the steps after the response are a whole new
interval, as a premature response resets the ITI in the 5-CSRTT and go/no-go work) or ``start``
(the next trial starts at the next step: an initiation poke).

Criteria: ``accuracy`` (with its ``window``), ``in_a_row``, ``reinforcers`` and ``response_rate``
form a conjunction: the stage ends (reason ``criterion``) at the step all that are given hold.
``accuracy`` and ``in_a_row`` are judged after each trial (and hold until the next), ``reinforcers``
(primary reinforcers received in the stage) and ``response_rate`` (responses per 100 steps over the
last ``window`` steps, once that many have run) at every step, so they also end free-operant stages.
``breakpoint: N`` ends the stage by itself (reason ``breakpoint``) after N steps in a row without a
primary reinforcer (Richardson & Roberts 1996); it is the one criterion that lets a stage without
``trials`` or ``steps`` end. A stage ended by a criterion mid-trial closes the trial at that step.

Trained by hand (§4.2, and Sniffy the Virtual Rat's "reinforce" button): ``skinnerlab train`` runs a
protocol live and lets a person reinforce now, set any device, move to the next stage or quit, each
recorded on the trace's ``/trainer`` topic (``run --trainer-script`` replays them). Its rules:

- a stage with ``trainer: manual`` leaves its contingencies entirely to the person: it has no
  ``trial``, ``schedule``, ``free_reinforcement``, ``trials``, ``correction``, ``regress`` or
  ``detection``, and ends on its ``steps``, a per-step ``criterion`` (``reinforcers``,
  ``response_rate``, ``breakpoint``), or the person's "next stage" (its StageRecord's reason is then
  ``criterion``: the trainer's judgment); without any of these it runs until the person ends it (or
  the protocol's ``max_steps``);
- "reinforce now" delivers the protocol's *trainer reinforcer*: the reinforcer marked
  ``trainer: true`` (at most one), or else the only reinforcer whose ``when`` is one ``DEVICE =
  STATE`` with ``delay: 0`` (toysort's trainer button). It sets that device to that state before the
  coming step, so the reinforcer is received at that step when the subject is where it is collected
  (anywhere without ``at``): pressed while step t's action is shown, it is received at t+1 (§4.2). A
  reinforcer marked ``trainer: true`` must have such a ``when`` and ``delay: 0``; its device should
  revert (``reverts: {after: 1, to: ...}``), or the reinforcer keeps being delivered;
- any stage may be driven by hand as well: "next stage" ends any stage (an open trial with it) at
  the end of the coming step, and the keys work in stages with contingencies of their own.

The models are strict (unknown keys are errors) and immutable; expressions are parsed on load
(see :mod:`skinnerlab.language.expression`).

Limits, so that no protocol can hang or crash a run (all refused with a located error on load):

- every expression, predicate and predictor is at most 10,000 characters long and nested at most 64
  deep, counting brackets and ``not`` (``MAX_TEXT_LENGTH``, ``MAX_NESTING`` in
  :mod:`skinnerlab.language.limits`);
- every whole number (steps, trials, windows, counts, a seed, a predictor's identifier) is at most
  2**63 - 1 (``MAX_INTEGER``); durations are 0 or more steps;
- ``geometric(p)`` needs 1e-9 ≤ p ≤ 1 (``MIN_GEOMETRIC_P``: a mean of at most a billion steps), and
  ``uniform(a, b)`` needs a ≤ b; a drawn duration never exceeds ``MAX_DRAWN_STEPS`` (2**63 - 1);
- a number with a fraction (a probability, a ratio, a subject's parameter) must be finite: NaN and
  infinities are refused, in the file and in ``--set`` overrides alike;
- a schedule's ``progression`` has at most 1,000 values (``MAX_PROGRESSION``: it is built in memory),
  and a time has at most 9 decimals of a second (a nanosecond, the trace's clock).
"""

from __future__ import annotations

from typing import Annotated, Any, Literal

from pydantic import (
    BaseModel,
    ConfigDict,
    Field,
    StringConstraints,
    ValidatorFunctionWrapHandler,
    field_validator,
    model_validator,
)
from pydantic_core import InitErrorDetails, PydanticCustomError, ValidationError

from skinnerlab.errors import NotationError
from skinnerlab.language.expression import Condition, Equals, Fixed
from skinnerlab.language.fields import (
    SYNTAX_ERROR_TYPE,
    ConditionField,
    Count,
    DurationField,
    EffectField,
    GeneratorField,
    NonNegativeCount,
    PatternField,
    ScheduleField,
    TimeField,
)
from skinnerlab.language.limits import MAX_PROGRESSION
from skinnerlab.language.predicate import Predicate
from skinnerlab.language.schedule import ONE_SECOND, Schedule, Time
from skinnerlab.parameters import SkinnerbotParameters, SubjectParameters

__all__ = [
    "END",
    "GOTO",
    "LOCATION",
    "BetweenTransition",
    "Box",
    "ConditionalTransition",
    "Correction",
    "Criterion",
    "Detection",
    "Device",
    "Extinction",
    "FreeReinforcement",
    "Outcome",
    "Phase",
    "Protocol",
    "Regression",
    "Reinforcer",
    "ResponseRate",
    "Reversion",
    "Stage",
    "StageSchedule",
    "Timeout",
    "Transition",
    "Trial",
]

#: The built-in movement vocabulary: ``GOTO(x)`` moves the subject, which is ``AT(x)`` next step.
GOTO = "GOTO"
LOCATION = "AT"
#: The pseudo-phase a transition names to end the trial.
END = "end"

NAME_PATTERN = r"^[A-Za-z_][A-Za-z0-9_]*(-[A-Za-z0-9_]+)*$"
Name = Annotated[str, StringConstraints(pattern=NAME_PATTERN, strict=True)]
Reference = Annotated[str, StringConstraints(pattern=r"^\$?[A-Za-z_][A-Za-z0-9_]*(-[A-Za-z0-9_]+)*$", strict=True)]
Probability = Annotated[float, Field(ge=0.0, le=1.0)]
Outcome = Literal["correct", "incorrect", "omission"]


class _Model(BaseModel):
    # NaN and infinities are refused in every float: a NaN passes no comparison, so a range check
    # alone would let it through to the trainer's arithmetic.
    model_config = ConfigDict(extra="forbid", frozen=True, populate_by_name=True, allow_inf_nan=False)


def _unique(values: list[str], what: str) -> list[str]:
    seen: set[str] = set()
    for value in values:
        if value in seen:
            raise ValueError(f"{what} '{value}' is listed twice")
        seen.add(value)
    return values


# --- the box ---------------------------------------------------------------------------------


class Reversion(_Model):
    """A device that returns to a state by itself: the pump runs for one step, then stops."""

    after: Count = Field(description="Steps the device stays in another state before reverting.")
    to: Name = Field(description="The state it reverts to.")


class Device(_Model):
    """A device of the box with discrete states: a switch, a light, a pump, a trainer's button."""

    states: Annotated[list[Name], Field(min_length=1)] = Field(description="Its states; the first is the initial one.")
    initial: Name | None = Field(None, description="The initial state, if not the first listed.")
    at: Name | None = Field(None, description="The location the device is at, if it has one.")
    reverts: Reversion | None = None
    description: str = ""

    @field_validator("states")
    @classmethod
    def _distinct(cls, states: list[str]) -> list[str]:
        return _unique(states, "state")

    @property
    def initial_state(self) -> str:
        """The state the device starts in."""
        return self.initial if self.initial is not None else self.states[0]


class Reinforcer(_Model):
    """A reinforcer the box delivers, such as ``RECEIVE(water)`` or a trainer's ``SENSE(reward)``.

    It becomes available ``delay`` steps after ``when`` holds and stays available for
    ``available_for`` steps; the subject receives it (and perceives its predicate) on the first of
    those steps it is at ``at`` (anywhere, if ``at`` is not given). Receiving it uses it up.
    """

    primary: bool = Field(True, description="An innate reinforcer (water, food, a trainer's reward), §1.2.")
    when: ConditionField = Field(description="The box state that delivers it, e.g. 'pump = running'.")
    delay: NonNegativeCount = Field(1, description="Steps from 'when' holding to availability.")
    at: Name | None = Field(None, description="Where it is collected (a location), if anywhere in particular.")
    available_for: Count = Field(1, description="Steps it stays available if not collected.")
    reward: Annotated[float, Field(gt=0.0, le=1e9)] = Field(
        1.0,
        description="What receiving it is worth to a reward-learning subject (Q-learning, a Gymnasium agent); "
        "the skinnerbot does not weigh reinforcers.",
    )
    trainer: bool = Field(
        False,
        exclude_if=lambda value: value is False,  # absent from protocols that do not say, as before
        description="The human trainer's reinforcer: what 'reinforce now' in 'skinnerlab train' delivers (§4.2). "
        "Its 'when' must be one 'DEVICE = STATE' and its delay 0.",
    )

    def press(self) -> tuple[str, str] | None:
        """The device and state that deliver it when set by hand: its ``when`` if that is one
        ``DEVICE = STATE`` (no variables, not ``!=``), else None."""
        when = self.when
        if isinstance(when, Equals) and not when.negated and not when.left.is_variable and not when.right.is_variable:
            return when.left.text, when.right.text
        return None


class Box(_Model):
    """The Skinner box: locations, devices, what the subject perceives and can do, what reinforces it."""

    locations: Annotated[list[Name], Field(min_length=1)]
    start: Name = Field(description="Where the subject starts.")
    devices: dict[Name, Device] = Field(default_factory=dict)
    stimuli: dict[PatternField, ConditionField] = Field(
        default_factory=dict,
        description="Predicates the subject perceives while their condition holds, e.g. "
        "'SEE(light): light = on'. AT(location) is perceived from where the subject is.",
    )
    actions: dict[PatternField, ConditionField] = Field(
        description="Actions and when each is available, e.g. 'PRESS(switch1): AT(sw1-loc) & switch1 = "
        "extended'. 'GOTO(*): always' offers GOTO(x) for every location; GOTO(x) moves the subject to x."
    )
    reinforcers: dict[PatternField, Reinforcer] = Field(default_factory=dict)

    @field_validator("locations")
    @classmethod
    def _distinct(cls, locations: list[str]) -> list[str]:
        return _unique(locations, "location")

    def action_predicates(self) -> dict[Predicate, Condition]:
        """Every ground action with its availability condition (``GOTO(*)`` expanded)."""
        expanded: dict[Predicate, Condition] = {}
        for pattern, condition in self.actions.items():
            if pattern.argument == "*":
                for location in self.locations:
                    expanded[Predicate(pattern.name, location)] = condition
            else:
                expanded[pattern] = condition
        return expanded

    def trainer_reinforcer(self) -> tuple[Predicate, str, str] | None:
        """The reinforcer "reinforce now" delivers, with the device and state that deliver it: the one
        marked ``trainer: true``, else the only one whose ``when`` is one ``DEVICE = STATE`` with delay 0
        (see the module docstring); None when there is no such reinforcer."""
        marked = [(p, r) for p, r in self.reinforcers.items() if r.trainer]
        candidates = marked or [(p, r) for p, r in self.reinforcers.items() if r.delay == 0 and r.press() is not None]
        if len(candidates) != 1:
            return None
        predicate, reinforcer = candidates[0]
        press = reinforcer.press()
        return None if press is None else (predicate, *press)

    def percept_predicates(self) -> set[Predicate]:
        """Every predicate the subject can perceive: stimuli, locations and reinforcers."""
        return {
            *self.stimuli,
            *(Predicate(LOCATION, location) for location in self.locations),
            *self.reinforcers,
        }


# --- trials ----------------------------------------------------------------------------------


class _Consequence(_Model):
    do: list[EffectField] = Field(default_factory=list, description="Effects applied, in order.")
    outcome: Outcome | None = Field(None, description="The trial's outcome, if this decides it.")
    choice: Reference | None = Field(
        None, description="What the subject chose (a value or a $variable), counted by correction trials."
    )
    next: Name = Field(description="The phase to enter, or 'end' to end the trial.")


class Transition(_Consequence):
    """What happens when an event of a phase occurs: effects, an outcome, the next phase.

    With a ``schedule`` the transition fires when the schedule reinforces: its machine is stepped at
    every step the phase is in force (the event at that step is its response), its guard is judged
    only then, and it keeps its place across the stage's trials (see the module docstring).
    """

    guard: ConditionField | None = Field(None, alias="if", description="Only when this condition holds.")
    times: Count = Field(1, description="Fire on this occurrence of the event within the phase (N pokes).")
    schedule: ScheduleField | None = Field(
        None, description="Fire when this schedule reinforces the event, e.g. FR5 or FI10s (instead of 'times')."
    )


class ConditionalTransition(_Consequence):
    """A transition taken as soon as a condition holds."""

    guard: ConditionField = Field(alias="if", description="The condition.")


class Timeout(_Consequence):
    """A phase timer of fixed or random length; it fires when the phase has lasted that long."""

    after: DurationField = Field(description="Steps, e.g. 6, 'uniform(5, 15)', 'geometric(0.1)', '$delay'.")


class Phase(_Model):
    """One state of a trial's state machine (pyControl's state, Bpod's state matrix row)."""

    description: str = ""
    enter: list[EffectField] = Field(default_factory=list, description="Effects applied on entering.")
    on: dict[PatternField, Transition | list[Transition]] = Field(
        default_factory=dict,
        description="Events (an action the subject takes, or a predicate it perceives) and what they do; "
        "a list is tried in order, the first whose 'if' holds fires.",
    )
    when: list[ConditionalTransition] = Field(default_factory=list)
    timeout: Timeout | None = None

    def transitions(self) -> list[tuple[Predicate | None, _Consequence]]:
        """Every way out of this phase as ``(event or None, transition)``, in the file's order."""
        found: list[tuple[Predicate | None, _Consequence]] = []
        for event, value in self.on.items():
            for transition in value if isinstance(value, list) else [value]:
                found.append((event, transition))
        found.extend((None, transition) for transition in self.when)
        if self.timeout is not None:
            found.append((None, self.timeout))
        return found


class BetweenTransition(_Model):
    """What an event does during the inter-trial interval: effects, then whether the interval runs on
    (``continue``), is drawn again from that step (``restart``: a premature response resets it), or
    ends so that the next trial starts at the next step (``start``: an initiation poke)."""

    do: list[EffectField] = Field(default_factory=list, description="Effects applied, in order.")
    guard: ConditionField | None = Field(None, alias="if", description="Only when this condition holds.")
    then: Literal["continue", "restart", "start"] = Field(
        "continue", description="'continue' the interval, 'restart' it, or 'start' the next trial at the next step."
    )


class Trial(_Model):
    """A trial: variables drawn at its start, a state machine of phases, an inter-trial interval."""

    variables: dict[Name, GeneratorField] = Field(
        default_factory=dict,
        description="Drawn in order at the start of each trial, e.g. 'sample: alternate(switch1, switch2)', "
        "'other: other($sample)', 'cue: random(go: 0.7, nogo: 0.3)' (weights relative to their sum), "
        "'probe: bernoulli(0.2)' (true or false, a flag: 'if: $probe'), 'ratio: uniform(2, 8)' (a number: "
        "'if: $ratio >= 5'). '$correction' is built in: true on a correction trial.",
    )
    phases: Annotated[dict[Name, Phase], Field(min_length=1)]
    start: Name | None = Field(None, description="The first phase, if not the first listed.")
    at_end: list[EffectField] = Field(default_factory=list, description="Effects applied whenever the trial ends.")
    max_steps: Count | None = Field(None, description="End the trial as an omission after this many steps.")
    inter_trial: DurationField = Field(Fixed(0), description="Steps between the end of a trial and the next.")
    between: dict[PatternField, BetweenTransition | list[BetweenTransition]] = Field(
        default_factory=dict,
        description="Events during the inter-trial interval and what they do (a list is tried in order, the first "
        "whose 'if' holds applies), e.g. 'PRESS(lever): {then: restart}'.",
    )

    @property
    def start_phase(self) -> str:
        """The name of the phase a trial starts in."""
        return self.start if self.start is not None else next(iter(self.phases))


# --- stages and the trainer ------------------------------------------------------------------


class ResponseRate(_Model):
    """A response rate: at least ``at_least`` responses per 100 steps over the last ``window`` steps."""

    at_least: Annotated[float, Field(ge=0.0)] = Field(description="Responses per 100 steps.")
    window: Count = Field(description="Over how many of the most recent steps (judged once that many have run).")
    of: list[PatternField] | None = Field(
        None, description="The actions that count as responses; every action of the box other than GOTO if not given."
    )


class Criterion(_Model):
    """When a stage has done its work. The keys given other than ``breakpoint`` form a conjunction: the
    stage ends (reason ``criterion``) once all of them hold; ``breakpoint`` ends it by itself (reason
    ``breakpoint``, Richardson & Roberts 1996). ``accuracy`` and ``in_a_row`` are judged after each
    scored trial (a correction trial is not scored, §4.1), ``reinforcers`` and ``response_rate`` at every
    step (so they work without trials too)."""

    accuracy: Probability | None = Field(None, description="Fraction correct of correct + incorrect trials.")
    window: Count | None = Field(None, description="Over how many of the most recent trials (with 'accuracy').")
    in_a_row: Count | None = Field(None, description="The last N trials all correct.")
    reinforcers: Count | None = Field(None, description="Primary reinforcers received in the stage, at least.")
    response_rate: ResponseRate | None = None
    breakpoint: Count | None = Field(
        None, description="End the stage after this many steps in a row without a primary reinforcer (PR)."
    )

    @model_validator(mode="after")
    def _complete(self) -> Criterion:
        if self.accuracy is not None and self.window is None:
            raise ValueError("'accuracy' needs a 'window': over how many of the most recent trials")
        if self.window is not None and self.accuracy is None:
            raise ValueError("'window' belongs with 'accuracy': give the accuracy to reach over it")
        given = (self.accuracy, self.in_a_row, self.reinforcers, self.response_rate, self.breakpoint)
        if all(value is None for value in given):
            raise ValueError(
                "a criterion needs at least one of 'accuracy' (with 'window'), 'in_a_row', 'reinforcers', "
                "'response_rate' or 'breakpoint'"
            )
        return self

    @property
    def per_trial(self) -> bool:
        """Whether it has a key judged after each trial (``accuracy``, ``in_a_row``)."""
        return self.accuracy is not None or self.in_a_row is not None

    @property
    def conjunction(self) -> bool:
        """Whether it has keys other than ``breakpoint`` (which end the stage with reason ``criterion``)."""
        return self.per_trial or self.reinforcers is not None or self.response_rate is not None


class Regression(_Model):
    """Go back to an earlier stage when the subject stalls (pyoperant's shaping 'revert')."""

    to: Name = Field(description="The earlier stage to go back to.")
    accuracy_below: Probability
    window: Count = Field(description="Judged over this many recent trials, once that many have run.")


class Correction(_Model):
    """Correction trials against a side bias (§4.1).

    Over the last ``window`` trials with a recorded ``choice``, if one value was chosen more than
    ``bias_ratio`` times as often as another (or ``min_choices`` times against none), the next
    trial is a correction trial: ``$correction`` is true and ``variable`` is set to the value chosen
    least (``sample: under-chosen``) or left as drawn (``sample: scheduled``). A correction trial is
    not scored, as in the animal literature: the stage's ``correct``/``incorrect``/``omissions`` and
    every accuracy, criterion and ``regress`` leave it out, and the stage record counts it under
    ``corrections``.
    """

    variable: Name = Field(description="The trial variable that holds the correct choice, e.g. sample.")
    window: Count = 10
    bias_ratio: Annotated[float, Field(gt=1.0)] = 2.0
    min_choices: Count = Field(3, description="Choices of one value, with none of the other, that count as a bias.")
    sample: Literal["under-chosen", "scheduled"] = "under-chosen"


class FreeReinforcement(_Model):
    """Free reinforcers at random times, whatever the subject does (magazine training, §3.1)."""

    every: DurationField = Field(description="Steps between deliveries, e.g. 15 or 'uniform(5, 15)'.")
    do: Annotated[list[EffectField], Field(min_length=1)] = Field(description="Effects that deliver it.")


class Extinction(_Model):
    """A stage where contingencies are withheld: effects on these devices and these reinforcers do nothing."""

    withhold: Annotated[list[str], Field(min_length=1)] = Field(
        description="Device names (their effects are skipped) and reinforcer predicates (never delivered)."
    )


class StageSchedule(_Model):
    """The schedule of reinforcement of a free-operant stage (Ferster & Skinner 1957): the responses it
    counts, each operandum's schedule, and what reinforcement does.

    Operanda are the mapping's predicate keys (``PRESS(lever): VI30s``); two or more are concurrent
    schedules, as is ``concurrent: {PRESS(left): VI30s, PRESS(right): VI60s}`` with a
    ``changeover_delay``. ``stimuli`` lists the effects that signal each component of a chained or
    multiple schedule (one effect, or a list, per component, in order).
    """

    model_config = ConfigDict(extra="allow", frozen=True, populate_by_name=True, allow_inf_nan=False)
    __pydantic_extra__: dict[str, ScheduleField] = Field(init=False)  # the operanda, keyed by their text

    concurrent: dict[PatternField, ScheduleField] | None = Field(
        None, description="Concurrent schedules, one per operandum: 'PRESS(left): VI30s'."
    )
    changeover_delay: TimeField | None = Field(
        None, description="COD: responses this soon after changing operandum are not counted (concurrent only)."
    )
    reinforce: Annotated[list[EffectField], Field(min_length=1)] = Field(
        description="What a reinforcer the schedule sets up does, e.g. ['pump := running']."
    )
    stimuli: list[EffectField | list[EffectField]] = Field(
        default_factory=list, description="Per component of a Chain or Mult: the effects that signal it."
    )
    blackout: list[EffectField] = Field(default_factory=list, description="Effects during a blackout (BO).")
    component_duration: TimeField | None = Field(
        None, description="Mult and Mix: change component after this long, instead of after each reinforcer."
    )
    intervals: Literal["fleshler-hoffman", "exponential"] = Field(
        "fleshler-hoffman", description="How VI, VT and VR values are drawn (Fleshler & Hoffman 1962, or geometric)."
    )
    progression: Annotated[int, Field(ge=1, le=MAX_PROGRESSION)] = Field(
        20, description="Values in a Fleshler-Hoffman progression (at most 1,000)."
    )

    @model_validator(mode="wrap")
    @classmethod
    def _operandum_keys(cls, data: Any, handler: ValidatorFunctionWrapHandler) -> StageSchedule:
        """A key without '(' is not an operandum: an unknown key (a misspelt ``reinforce``); a key with
        one must parse as a predicate. Both are reported at the key, before anything else."""
        if isinstance(data, dict):
            from skinnerlab.language.expression_grammar import parse_pattern

            known = {name for name in cls.model_fields}
            errors: list[InitErrorDetails] = []
            for key, value in data.items():
                if not isinstance(key, str) or key in known:
                    continue
                if "(" not in key:
                    errors.append({"type": "extra_forbidden", "loc": (key,), "input": value})
                    continue
                try:
                    parse_pattern(key)
                except NotationError as error:
                    context = {"message": error.message, "line": error.line, "column": error.column}
                    custom = PydanticCustomError(SYNTAX_ERROR_TYPE, "{message}", context)
                    errors.append({"type": custom, "loc": (key, "[key]"), "input": key})
            if errors:
                raise ValidationError.from_exception_data(cls.__name__, errors)
        return handler(data)  # type: ignore[no-any-return]

    @property
    def operanda(self) -> dict[Predicate, Schedule]:
        """Each operandum and its schedule, in the file's order (the keys, else ``concurrent``)."""
        from skinnerlab.language.expression_grammar import parse_pattern

        extra = self.__pydantic_extra__ or {}
        found = {parse_pattern(text): schedule for text, schedule in extra.items()}
        return found or dict(self.concurrent or {})


class Detection(_Model):
    """Which trial variable and value make a trial a signal trial, for hits, false alarms and d' (go/no-go)."""

    variable: Name = Field(description="The trial variable, e.g. cue.")
    signal: Name = Field(description="Its value on signal (go) trials; every other value is noise (no-go).")


class Stage(_Model):
    """A training stage: trials of one structure until a count, a step limit or a criterion is met."""

    name: Name
    description: str = ""
    trials: Count | None = Field(None, description="Trials in the stage, or the cap with a criterion.")
    steps: Count | None = Field(None, description="Steps in the stage, or the cap (a free-operant session).")
    criterion: Criterion | None = None
    regress: Regression | None = None
    trial: Trial | None = Field(None, description="The trial structure; none for a free-operant stage.")
    correction: Correction | None = None
    free_reinforcement: FreeReinforcement | None = None
    extinction: Extinction | None = None
    schedule: StageSchedule | None = Field(None, description="A free-operant stage's schedule of reinforcement.")
    detection: Detection | None = Field(None, description="Report hits, false alarms and d' by this trial variable.")
    trainer: Literal["manual"] | None = Field(
        None,
        exclude_if=lambda value: value is None,  # absent from protocols that do not say, as before
        description="'manual': the stage's contingencies are a person's, pressing keys in 'skinnerlab train' "
        "(§4.2); it ends on its 'steps', a per-step criterion or the person's 'next stage'.",
    )


class Protocol(_Model):
    """A training protocol: metadata, the subject, the box and the stages in order."""

    name: Name = Field(description="A short identifier; traces are named after it.")
    title: str = ""
    description: str = ""
    references: list[str] = Field(default_factory=list)
    tags: list[str] = Field(default_factory=list)
    seed: NonNegativeCount = Field(0, description="The default seed; --seed overrides it.")
    max_steps: Count | None = Field(200_000, description="End the run after this many steps, whatever the stages say.")
    step: TimeField = Field(ONE_SECOND, description="How long a step lasts: schedules' times are whole steps.")

    @field_validator("step")
    @classmethod
    def _step_lasts(cls, step: Time) -> Time:
        if step.seconds <= 0:
            raise ValueError(f"a step must last longer than 0s, not {step}")
        return step

    subject: SubjectParameters = Field(default_factory=SkinnerbotParameters)
    box: Box
    stages: Annotated[list[Stage], Field(min_length=1)]
