"""The subjects' parameters: validated data with the paper's defaults.

A protocol names its subject and may override any parameter; ``--set subject.key=value`` on the
command line overrides it again. Every choice the paper leaves open is a named parameter here
(``docs/model.md`` gives each reading, R1 … R24, and its reasons). Only data lives
here: the subjects that use these parameters import this module, never the other way round.
"""

from __future__ import annotations

from typing import Annotated, Any, Literal

from pydantic import BaseModel, ConfigDict, Field, field_validator, model_validator

from skinnerlab.language.fields import Count, NonNegativeCount, PredictorField

__all__ = [
    "DEFAULT_PERSISTENCE",
    "PAPER_PRESET",
    "ActorCriticParameters",
    "Deletion",
    "Nonstationarity",
    "PredictorsParameters",
    "QLearningParameters",
    "RandomParameters",
    "SarsaParameters",
    "ScriptParameters",
    "SkinnerbotParameters",
    "SubjectParameters",
    "dotted",
    "value_at",
]

Probability = Annotated[float, Field(ge=0.0, le=1.0)]


class _Parameters(BaseModel):
    # NaN and infinities are refused in every float (a NaN passes no comparison, so it would slip
    # through a range check into the learner's arithmetic); whole numbers are bounded Counts.
    model_config = ConfigDict(extra="forbid", frozen=True, allow_inf_nan=False)


#: Working-memory persistence in steps per predicate kind (§2.2: AT and GOTO 2, SEE and HEAR 6,
#: PRESS 8; the rest are docs/model.md R3). Counted from the last time the item was true
#: (docs/model.md R1).
DEFAULT_PERSISTENCE: dict[str, int] = {
    "AT": 2,
    "GOTO": 2,
    "SEE": 6,
    "HEAR": 6,
    "PRESS": 8,
    "POKE": 8,
    "RECEIVE": 6,
    "NOT": 4,
    "CAN": 0,
}


class Deletion(_Parameters):
    """Thresholds of the three deletion rules (§2.6; docs/model.md R8)."""

    false_alarm_demerit: Probability = Field(
        0.3, description="Rule 1: after a false alarm, delete a predictor whose demerit is below this."
    )
    displace_min_applications: Count = Field(
        5, description="Rule 2: a predictor is displaced only after this many applications."
    )
    subset_merit_tolerance: Probability = Field(
        0.05, description="Rule 3: a strict-subset predictor whose merit is within this of ours replaces us."
    )
    subset_min_applications: Count = Field(10, description="Rule 3: both predictors need this many applications first.")
    cooldown: NonNegativeCount = Field(
        0,
        description="Steps for which a conjunction whose predictor was displaced (rules 2 and 3) is not made "
        "a predictor of that reinforcer again (a reset lifts it). §2.6 has none, the default (docs/model.md R20: "
        "300 was measured and did not help).",
    )
    cooldown_rule_1: bool = Field(
        False,
        description="Whether a conjunction whose predictor rule 1 deleted (false alarms) cools down too, for "
        "'cooldown' steps, as after rules 2 and 3; false: it may be proposed again at once (docs/model.md R20; "
        "measured in docs/experiments.md: the predictor economy).",
    )
    subset_keeps_instrumental: bool = Field(
        False,
        description="Rule 3: true asks the subset to keep the predictor's instrumental terms (its actions and "
        "AT(x):fut), so a Pavlovian rule never replaces one that says what to do; false, the default, is §2.6's "
        "literal rule 3 (docs/model.md R22: true was measured and did not help).",
    )


class Nonstationarity(_Parameters):
    """When a reinforcer's established predictors turn unreliable, reset its tables (§2.1.2, §3.1)."""

    enabled: bool = True
    window: Count = Field(10, description="Recent applications compared with the long-run record.")
    established_applications: Count = Field(
        10, description="A predictor is established after this many applications..."
    )
    established_merit: Probability = Field(0.7, description="...and with at least this merit.")
    scope: Literal["all", "failing"] = Field(
        "all",
        description="Reset every predictor's success counts ('all'), or spare those still right "
        "in their recent window ('failing').",
    )
    max_resets: Count | None = Field(
        None,
        description="Resets allowed per reinforcer; none (the default, §2.1.2) = each time the criterion holds. "
        "One was a departure for staged protocols, whose contingencies change once per reinforcer; measured, "
        "it does not help DMTS and spends extinction's reset early (docs/model.md R11).",
    )
    clears: Literal["tables-and-predictors", "predictors"] = Field(
        "tables-and-predictors",
        description="What a reset clears: the reinforcer's conjunction tables and its predictors' success "
        "counts (§2.1.2), or only the predictors' counts (a reading that failed elsewhere, docs/model.md R11).",
    )


#: What ``preset: paper`` sets: the paper's literal reading of every choice that was measured against
#: another (docs/model.md, "Departures from the paper"): two picks on a tie and no cooldown (§2.6,
#: R20), the pools of §2.3 joined as they stand (R21), growth at every receipt (§2.3, R7), literal
#: rule 3 (§2.6, R22), and as many nonstationarity resets as the criterion calls for (§2.1.2, R11).
#: The defaults depart from two of them, where the departure measurably helps: one pick on a tie and
#: growth only on a trigger. Nested keys are the nested models' fields.
PAPER_PRESET: dict[str, Any] = {
    "picks_on_tie": 2,
    "best_pools": "separate",
    "grow_on": "every-reward",
    "deletion": {"cooldown": 0, "subset_keeps_instrumental": False},
    "nonstationarity": {"max_resets": None},
}


def dotted(mapping: dict[str, Any], prefix: str = "") -> dict[str, Any]:
    """Nested keys as the dotted paths ``--set`` takes: ``{'deletion': {'cooldown': 0}}`` -> ``{'deletion.cooldown':
    0}`` (``dotted(PAPER_PRESET)`` lists the preset's readings one by one)."""
    out: dict[str, Any] = {}
    for key, value in mapping.items():
        if isinstance(value, dict):
            out.update(dotted(value, f"{prefix}{key}."))
        else:
            out[f"{prefix}{key}"] = value
    return out


def value_at(parameters: BaseModel, key: str) -> Any:
    """The value of a dotted key in a subject's parameters: ``value_at(p, 'deletion.cooldown')``, and a
    mapping's entry too (``'persistence.PRESS'``)."""
    node: Any = parameters
    for part in key.split("."):
        node = node[part] if isinstance(node, dict) else getattr(node, part)
    return node


def _fill(given: dict[str, Any], preset: dict[str, Any]) -> dict[str, Any]:
    """``given`` with the keys it lacks taken from ``preset``, nested mappings merged key by key (a
    nested model given as an object, not a mapping, is explicit as a whole and kept)."""
    filled = dict(given)
    for key, value in preset.items():
        if key not in filled:
            filled[key] = _fill({}, value) if isinstance(value, dict) else value
        elif isinstance(value, dict) and isinstance(filled[key], dict):
            filled[key] = _fill(filled[key], value)
    return filled


class SkinnerbotParameters(_Parameters):
    """The learning model of Touretzky & Saksida (1997), §2.2-§2.6."""

    kind: Literal["skinnerbot"] = "skinnerbot"
    preset: Literal["default", "paper"] = Field(
        "default",
        description="'default': the measured readings; 'paper': the paper's literal reading of every departure "
        "(PAPER_PRESET; docs/model.md, Departures from the paper). Keys given explicitly win over the preset.",
    )
    persistence: dict[str, NonNegativeCount] = Field(
        default_factory=lambda: dict(DEFAULT_PERSISTENCE),
        description="Working-memory persistence in steps per predicate kind (§2.2); "
        "kinds not given keep the paper's values.",
    )
    default_persistence: NonNegativeCount = Field(6, description="Persistence of predicate kinds not listed.")
    exploration: Probability = Field(
        0.1, description="Chance of a random available action even when a predictor applies (§2.5)."
    )
    lookahead: Annotated[int, Field(ge=0, le=3)] = Field(
        2, description="Steps ahead over which :prev and :past terms may still be completed (Figure 5)."
    )
    request_discount: Probability = Field(
        0.9,
        description="A CAN goal requested by a blocked predictor ranks at the requester's merit times the "
        "helper's, times this (the extra step may fail); 1 ranks it as the requester (§2.5).",
    )
    max_terms: Annotated[int, Field(ge=1, le=6)] = Field(3, description="Largest conjunction searched.")
    best_sd: Annotated[float, Field(ge=0.0)] = Field(
        1.0, description="'Best' conjunctions lie this many standard deviations above the mean (§2.3)."
    )
    picks_on_tie: Count = Field(
        1,
        description="Candidates made predictors on a tie. §2.6 says two; one creates far fewer predictors per "
        "DMTS run, nearer the paper's 'about 300', and learns as well (docs/model.md R20, measured).",
    )
    creation_min_merit: Probability = Field(
        0.0,
        description="A candidate becomes a predictor only with at least this merit (§2.6 has no floor: 0). "
        "Above M(1, 1) = 0.2, a conjunction rewarded once is never made a predictor: it needs a second reward "
        "(measured in docs/experiments.md: the predictor economy).",
    )
    best_pools: Literal["one", "separate", "predicates"] = Field(
        "separate",
        description="How the pools of §2.3 are judged: 'predicates' judges single terms among single terms "
        "and joins a best predicate in every temporal form that held (PRESS(x) and PRESS(x):past); "
        "'separate' joins only the best terms themselves; 'one' judges terms and conjunctions together "
        "over the whole table.",
    )
    grow_on: Literal["every-reward", "trigger"] = Field(
        "trigger",
        description="Grow new conjunctions at every receipt of the reinforcer (§2.3), or only when a predictor "
        "would be created (an unexpected reward or a false alarm since the last one): as accurate, with far "
        "fewer conjunctions to count at every step (docs/model.md R7, measured).",
    )
    stimulus_counting: Literal["onset", "presence"] = Field(
        "onset", description="A stimulus reinforcer counts as received at its onset, or on every step it is present."
    )
    reinforced_by: Literal["acquired", "primary"] = Field(
        "acquired",
        description="What makes NOT(reinforced) false: any acquired reinforcer except CAN goals, "
        "or only primary ones (§3.1; docs/model.md R4).",
    )
    acquisition_merit: Probability = Field(
        0.5, description="A stimulus becomes a conditioned reinforcer in a predictor of this merit (§2.4)."
    )
    deletion: Deletion = Field(default_factory=Deletion)
    nonstationarity: Nonstationarity = Field(default_factory=Nonstationarity)

    @model_validator(mode="before")
    @classmethod
    def _apply_preset(cls, data: Any) -> Any:
        # A preset fills only the keys the user did not give, so explicit keys win; the validated
        # model holds the values actually used (and the trace's run metadata stores them).
        if isinstance(data, dict) and data.get("preset") == "paper":
            return _fill(data, PAPER_PRESET)
        return data

    @field_validator("persistence", mode="after")
    @classmethod
    def _keep_paper_values(cls, value: dict[str, int]) -> dict[str, int]:
        return {**DEFAULT_PERSISTENCE, **value}


class RandomParameters(_Parameters):
    """A subject that takes a uniformly random available action each step."""

    kind: Literal["random"] = "random"


class ScriptParameters(_Parameters):
    """A subject that plays a fixed list of actions, for tests and demonstrations."""

    kind: Literal["script"] = "script"
    actions: list[str] = Field(default_factory=list, description="Actions to take in order, e.g. GOTO(sw1-loc).")
    then: Literal["repeat", "random", "stop"] = Field(
        "random", description="What to do when the list runs out: start again, act at random, or end the run."
    )


class PredictorsParameters(_Parameters):
    """A fixed set of predictors acting with the skinnerbot's action selection, without learning."""

    kind: Literal["predictors"] = "predictors"
    predictors: list[PredictorField] = Field(default_factory=list, description="Predictors in the paper's notation.")
    levels: dict[str, NonNegativeCount] = Field(
        default_factory=dict,
        description="Each goal's level in the chain (0 = primary), e.g. {'SEE(light)': 4}; "
        "by default derived from the predictors (§2.4).",
    )
    exploration: Probability = 0.0
    lookahead: Annotated[int, Field(ge=0, le=3)] = 2
    persistence: dict[str, NonNegativeCount] = Field(default_factory=lambda: dict(DEFAULT_PERSISTENCE))
    default_persistence: NonNegativeCount = 6

    @field_validator("persistence", mode="after")
    @classmethod
    def _keep_paper_values(cls, value: dict[str, int]) -> dict[str, int]:
        return {**DEFAULT_PERSISTENCE, **value}


StepSize = Annotated[float, Field(gt=0.0, le=1.0)]
Temperature = Annotated[float, Field(gt=0.0, le=1e6)]
#: Steps of (percept set, action) history in a tabular learner's state: 0 is the percept set alone.
History = Annotated[int, Field(ge=0, le=100)]


class _ActionValueParameters(_Parameters):
    """What Q-learning and expected SARSA share: step size, discount, the behaviour policy, the state."""

    alpha: StepSize = Field(0.1, description="Step size of the update.")
    gamma: Probability = Field(0.9, description="Discount of the next state's value, per step.")
    policy: Literal["epsilon-greedy", "softmax"] = Field(
        "epsilon-greedy", description="Act greedily but at random with chance epsilon, or by softmax on the values."
    )
    epsilon: Probability = Field(0.1, description="epsilon-greedy: chance of a uniformly random available action.")
    temperature: Temperature = Field(1.0, description="softmax: the temperature dividing the values.")
    initial: Annotated[float, Field(ge=-1e9, le=1e9)] = Field(
        0.0, description="Value of a state and action not yet updated (above 0: optimistic exploration)."
    )
    history: History = Field(
        0, description="The state is the percept set and the last k (percept set, action) pairs (non-Markov tasks)."
    )


class QLearningParameters(_ActionValueParameters):
    """Tabular Q-learning (Watkins 1989) over the percept set; learns only from primary reinforcers."""

    kind: Literal["qlearning"] = "qlearning"


class SarsaParameters(_ActionValueParameters):
    """Expected SARSA (van Seijen et al. 2009) over the percept set; learns only from primary reinforcers."""

    kind: Literal["sarsa"] = "sarsa"


class ActorCriticParameters(_Parameters):
    """One-step tabular actor-critic (Sutton & Barto 2018, ch. 13); learns only from primary reinforcers."""

    kind: Literal["actor-critic"] = "actor-critic"
    alpha: StepSize = Field(0.1, description="The critic's step size.")
    beta: StepSize = Field(0.1, description="The actor's step size.")
    gamma: Probability = Field(0.9, description="Discount of the next state's value, per step.")
    temperature: Temperature = Field(1.0, description="The softmax temperature dividing the preferences.")
    history: History = Field(
        0, description="The state is the percept set and the last k (percept set, action) pairs (non-Markov tasks)."
    )


SubjectParameters = Annotated[
    SkinnerbotParameters
    | RandomParameters
    | ScriptParameters
    | PredictorsParameters
    | QLearningParameters
    | SarsaParameters
    | ActorCriticParameters,
    Field(discriminator="kind"),
]
