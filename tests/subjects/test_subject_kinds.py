"""The learner and the fixed set are two classes on one acting half (§2.5); create_subject picks by kind."""

from __future__ import annotations

import random
from typing import Any

from bot_support import CONTEXT, PRESS_BAR, Driver

from skinnerlab.parameters import PredictorsParameters, SkinnerbotParameters
from skinnerlab.subjects import PredictorsSubject, Skinnerbot, create_subject
from skinnerlab.subjects.skinnerbot import Acting
from skinnerlab.subjects.skinnerbot.predictor import LivePredictor
from skinnerlab.subjects.skinnerbot.reinforcer import ReinforcerState


def test_each_kind_has_its_own_class_and_parameters() -> None:
    learner = create_subject(SkinnerbotParameters(), CONTEXT, random.Random(0))
    fixed = create_subject(PredictorsParameters(predictors=["RECEIVE(water) ← PRESS(bar)"]), CONTEXT, random.Random(0))
    assert type(learner) is Skinnerbot and learner.kind == "skinnerbot"
    assert type(fixed) is PredictorsSubject and fixed.kind == "predictors"
    assert isinstance(learner, Acting) and isinstance(fixed, Acting)
    assert isinstance(learner.parameters, SkinnerbotParameters)
    assert isinstance(fixed.parameters, PredictorsParameters)
    assert "kind" not in vars(learner) and "kind" not in vars(fixed)  # the kind is the class's


def test_a_fixed_set_counts_its_predictors_but_learns_nothing() -> None:
    """It keeps its rules and their counts (merit ranks them) and creates, deletes or acquires nothing."""
    parameters = PredictorsParameters(predictors=["7: RECEIVE(water) ← PRESS(bar)", "8: RECEIVE(water) ← SEE(light)"])
    driver = Driver(PredictorsSubject(CONTEXT, random.Random(0), parameters))
    goals = {predicate: state.level for predicate, state in driver.bot.reinforcers.items()}  # its chain's (§2.4)
    pressed = False
    for t in range(60):
        decision = driver.step("SEE(light)" if t % 7 == 0 else "", reward=pressed)
        pressed = decision.action == PRESS_BAR
    assert driver.records == []
    counts = {p.id: (p.applications, p.successes) for p in driver.bot.predictors()}
    assert list(counts) == [7, 8]
    assert counts[7][0] > 0 and counts[8][0] > 0
    assert {predicate: state.level for predicate, state in driver.bot.reinforcers.items()} == goals


def test_a_variant_of_the_learner_may_subclass_it_in_python() -> None:
    """Where the learner runs compiled (setup.py), its classes stay open to subclasses written in
    Python, and the compiled step calls their hooks: here a variant that notes each false alarm
    and the rewards it was told of, then learns as the skinnerbot does."""

    class Noting(Skinnerbot):
        kind = "noting"

        def __init__(self, *arguments: Any) -> None:
            super().__init__(*arguments)
            self.alarms: list[int] = []
            self.rewarded_at: list[int] = []

        def _false_alarm(self, predictor: LivePredictor, t: int) -> None:
            self.alarms.append(predictor.id)
            super()._false_alarm(predictor, t)

        def _reinforced(self, received: list[ReinforcerState], *rest: Any) -> None:
            self.rewarded_at.append(rest[-1])
            super()._reinforced(received, *rest)

    bot = Noting(CONTEXT, random.Random(0), SkinnerbotParameters(exploration=0.0))
    driver = Driver(bot)
    pressed = False
    for _ in range(80):
        pressed = driver.step(reward=pressed).action == PRESS_BAR
    assert bot.kind == "noting" and isinstance(bot, Acting)
    assert bot.rewarded_at and all(t > 0 for t in bot.rewarded_at)
    assert driver.created() and bot.alarms, (driver.created(), bot.alarms)
    plain = Driver(Skinnerbot(CONTEXT, random.Random(0), SkinnerbotParameters(exploration=0.0)))
    pressed = False
    for _ in range(80):
        pressed = plain.step(reward=pressed).action == PRESS_BAR
    assert driver.created() == plain.created()  # the hooks' overrides change nothing it does
