"""The records of a run: the contract between the engine, which emits them, and the trace, which
stores them (one MCAP topic and JSON Schema per kind) and reads them back.

A small closed set, in the manner of pyControl's typed event log: what happened at each step, how
each trial and stage ended, and, for a learning subject, when predictors and reinforcers came and
went. Times are simulated steps; ``t`` is the step number, counted from 0.
"""

from __future__ import annotations

import typing
from typing import Any, ClassVar, Literal, Self, cast

from pydantic import BaseModel, ConfigDict, Field
from typing_extensions import TypedDict  # pydantic wants this one, not typing's, before Python 3.12

__all__ = [
    "CHOICES",
    "RECORD_TYPES",
    "Chosen",
    "ComponentMeasures",
    "ComponentRecord",
    "IrtSummary",
    "MeasuresRecord",
    "PredictorRecord",
    "Record",
    "ReinforcerRecord",
    "RunRecord",
    "StageRecord",
    "StepRecord",
    "TrainerAction",
    "TrainerRecord",
    "TrialRecord",
]

Outcome = Literal["correct", "incorrect", "omission"]
StageEnd = Literal["trials", "criterion", "breakpoint", "steps", "regress", "max_steps", "interrupted", "script"]
RunEnd = Literal["completed", "max_steps", "interrupted", "script"]
TrainerAction = Literal["reinforce", "set", "next-stage", "quit"]
"""What a human trainer can do between steps (§4.2's button, and the keys of ``skinnerlab train``)."""

Chosen = Literal[
    "predictor", "request", "clueless", "exploration", "greedy", "policy", "random", "script", "external", "idle"
]
"""How a step's action was chosen, the word a reader of Figure 5 (§3.1) needs to tell its arrows apart.

- ``predictor``: a predictor applied and asked for the action (Figure 5's ``-44->``);
- ``request``: a predictor of a ``CAN`` goal took it for the predictor that asked for the goal (``[req by 211]``, §2.5);
- ``clueless``: the skinnerbot had no predictor it could satisfy, and acted at random (Figure 5's ``-C->``, §2.5);
- ``exploration``: the skinnerbot's exploration draw (``exploration``), or an ε-greedy learner's ε draw: a random
  action taken whatever its predictors or values say (``-E->`` in ``trace view``);
- ``greedy``: an ε-greedy learner took an action of the largest value;
- ``policy``: a softmax learner's draw from its policy (neither greedy nor exploring: every draw is both);
- ``random``: an action at random by design (the random subject; a script after its list, ``then: random``);
- ``script``: the script subject's next scripted action;
- ``external``: an agent outside gave the decision (``Engine.step(decision)``, :mod:`skinnerlab.gym`);
- ``idle``: no action was taken (none was available).
"""

CHOICES: tuple[Chosen, ...] = typing.get_args(Chosen)
"""Every :data:`Chosen` word, in the order above."""


class Record(BaseModel):
    """Base of every record; ``topic`` is the MCAP topic it is written on."""

    model_config = ConfigDict(extra="forbid", frozen=True)
    topic: ClassVar[str]

    t: int = Field(description="The step this record belongs to.")

    @classmethod
    def unchecked(cls, values: dict[str, Any]) -> Self:
        """A record holding ``values`` as they are, unvalidated: what ``model_construct(**values)``
        makes, in a third of its time (no Python loop over the fields), for the engine's hot
        path (a step record a step). ``values`` is kept as the record's ``__dict__``: it must name
        every field, in the order the type declares them; otherwise this is ``model_construct``."""
        names = _FIELDS.get(cls)
        if names is None:
            names = _plain_fields(cls)
        if tuple(values) != names:
            return cast("Self", cls.model_construct(**values))  # the pydantic plugin types it as Record
        record = object.__new__(cls)  # as model_construct: BaseModel has no __new__ of its own
        _set(record, "__dict__", values)
        _set(record, "__pydantic_fields_set__", set(values))
        _set(record, "__pydantic_extra__", None)
        _set(record, "__pydantic_private__", None)
        return record


_set = object.__setattr__
_FIELDS: dict[type[Record], tuple[str, ...] | None] = {}


def _plain_fields(cls: type[Record]) -> tuple[str, ...] | None:
    """A record type's field names in order, if ``model_construct`` makes its records with nothing
    more than they hold (not a root model; no extra values kept, private attributes or post-init
    hook); else None."""
    try:
        return _FIELDS[cls]
    except KeyError:
        plain = not (
            cls.__pydantic_root_model__
            or cls.__private_attributes__
            or cls.__pydantic_post_init__
            or cls.model_config.get("extra") == "allow"
        )
        names = _FIELDS[cls] = tuple(cls.model_fields) if plain else None
        return names


class StepRecord(Record):
    """One step: what the subject perceived and could do, what it did and why (Figure 5)."""

    topic: ClassVar[str] = "/step"

    stage: str
    trial: int = Field(description="The trial in progress, or the next one during an inter-trial interval (1-based).")
    phase: str | None = Field(description="The trial phase, or None between trials.")
    internal: list[str] = Field(
        default_factory=list, description="The subject's own predicates this step: NOT(reinforced), CAN goals."
    )
    percepts: list[str] = Field(description="Predicates the subject perceived from the box, in the box's order.")
    available: list[str] = Field(description="Actions available to it.")
    action: str | None = Field(description="The action it took (None: none was available, or it idled).")
    predictor: int | None = Field(None, description="The predictor that chose the action; None when clueless.")
    requested_by: int | None = Field(None, description="The predictor whose CAN goal requested it ('[req by 211]').")
    chosen: Chosen | None = Field(
        None,
        description="How the action was chosen: predictor, request, clueless, exploration, greedy, policy, random,"
        " script, external or idle (None: a trace written before skinnerlab recorded it).",
    )
    devices: dict[str, str] = Field(description="Every device's state.")
    received: list[str] = Field(default_factory=list, description="Reinforcers delivered to the subject this step.")


class TrialRecord(Record):
    """A trial that ended at step ``t``."""

    topic: ClassVar[str] = "/trial"

    stage: str
    trial: int = Field(description="Trial number in the run (1-based).")
    index: int = Field(description="Trial number within its stage (1-based).")
    start: int = Field(description="Its first step.")
    outcome: Outcome | None
    choice: str | None = None
    correction: bool = Field(
        False,
        description="A correction trial (§4.1): it repeats a sample against a side bias and is not scored.",
    )
    variables: dict[str, str] = Field(default_factory=dict)


class StageRecord(Record):
    """A stage that ended at step ``t``, with its figures."""

    topic: ClassVar[str] = "/stage"

    stage: str
    index: int = Field(description="Its position in the protocol (0-based).")
    start: int
    reason: StageEnd
    trials: int
    steps: int
    reinforcers: int = Field(description="Primary reinforcers received.")
    correct: int = Field(description="Scored trials (not correction trials) that ended correct.")
    incorrect: int = Field(description="Scored trials that ended incorrect.")
    omissions: int = Field(description="Scored trials that ended in an omission.")
    corrections: int = Field(0, description="Correction trials (§4.1), not scored: counted apart from the rest.")


class ComponentRecord(Record):
    """The component of a stage's schedule in force from step ``t`` on (a Chain's link, a Mult's
    component, or a blackout), written when the stage starts and whenever it changes."""

    topic: ClassVar[str] = "/component"

    stage: str
    component: int = Field(description="Its position in the compound, from 0; -1 during a blackout.")
    schedule: str = Field(description="The component's schedule in canonical notation ('BO' in a blackout).")


class IrtSummary(TypedDict):
    """Inter-response times in steps (all operanda pooled): quartiles (R's type 7) and how many there were."""

    q1: float
    median: float
    q3: float
    n: int


class ComponentMeasures(TypedDict):
    """One component's share of a stage's measures (a Chain's link, a Mult's component, a blackout: -1)."""

    component: int
    schedule: str
    steps: int
    responses: int
    reinforcers: int
    response_rate: float | None
    post_reinforcement_pause: float | None


class MeasuresRecord(Record):
    """The response measures of a stage that ended at step ``t`` (written just before its StageRecord).

    The definitions are those of the operant literature (Ferster & Skinner 1957), counted by
    :mod:`skinnerlab.engine.measures`: a response is an action on one of the stage's operanda.
    """

    topic: ClassVar[str] = "/measures"

    stage: str
    index: int = Field(description="The stage's position in the protocol (0-based).")
    start: int
    steps: int
    responses: dict[str, int] = Field(description="Responses on each operandum (its text).")
    reinforcers: int = Field(description="Primary reinforcers received.")
    reinforced: dict[str, int] = Field(description="Reinforcers set up by each operandum's schedule.")
    response_rate: float | None = Field(description="Responses per 100 steps.")
    post_reinforcement_pause: float | None = Field(
        description="Median steps from a primary reinforcer received to the next response (Ferster & Skinner 1957)."
    )
    irt: IrtSummary | None = Field(description="Inter-response times from the stage's first response.")
    run_rate: float | None = Field(
        description="Responses per step of responding: steps minus the pauses after reinforcers and before responding."
    )
    breakpoint: int | None = Field(
        None, description="A progressive ratio's last ratio completed (Richardson & Roberts 1996)."
    )
    components: list[ComponentMeasures] = Field(
        default_factory=list, description="Per schedule component (empty for a stage without components)."
    )


class PredictorRecord(Record):
    """A learning subject created or deleted a predictor (§2.6)."""

    topic: ClassVar[str] = "/predictor"

    event: Literal["created", "deleted", "snapshot"] = Field(
        description="'snapshot': the predictor's counts when a stage or the run ended."
    )
    id: int
    text: str = Field(description="The predictor in the paper's notation.")
    consequent: str
    applications: int = 0
    successes: int = 0
    merit: float = 0.0
    demerit: float = 1.0
    reason: str = Field("", description="Why: the creation trigger, or the deletion rule that fired.")


class ReinforcerRecord(Record):
    """A learning subject acquired a conditioned reinforcer, or reset one's tables (§2.4, §2.1.2)."""

    topic: ClassVar[str] = "/reinforcer"

    event: Literal["acquired", "reset"]
    reinforcer: str
    level: int = Field(0, description="0 for a primary reinforcer; one more per link of the chain.")
    reason: str = ""


class TrainerRecord(Record):
    """What a human trainer did just before step ``t`` (``skinnerlab train``, or a replayed script).

    ``reinforce`` delivers the protocol's trainer reinforcer, received at ``t`` when the action
    rewarded was ``t - 1``'s (§4.2: an action at t is rewarded at t+1); ``set`` sets a device
    (``arguments``: the device and its state); ``next-stage`` ends the stage in progress at the end
    of step ``t`` (its StageRecord's reason is ``criterion``: the trainer's judgment); ``quit`` ends
    the run before step ``t`` (its RunRecord's reason is ``interrupted``). Replaying these records
    with the same protocol and seed gives the same trace, byte for byte.
    """

    topic: ClassVar[str] = "/trainer"

    action: TrainerAction
    arguments: list[str] = Field(default_factory=list, description="'set': the device and its new state.")


class RunRecord(Record):
    """The end of the run (the last record of a finished trace)."""

    topic: ClassVar[str] = "/run"

    reason: RunEnd
    steps: int
    stages_completed: int


RECORD_TYPES: tuple[type[Record], ...] = (
    StepRecord,
    TrialRecord,
    StageRecord,
    ComponentRecord,
    MeasuresRecord,
    PredictorRecord,
    ReinforcerRecord,
    RunRecord,
    TrainerRecord,
)
