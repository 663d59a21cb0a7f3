"""Checks of names: every location, device, state, predicate, trial variable, phase and stage that a
protocol names exists, and every stimulus, action and reinforcer is declared once as a plain
predicate; an unknown name gets "did you mean".
"""

from __future__ import annotations

from collections.abc import Iterator

from skinnerlab.errors import PredictorSyntaxError, did_you_mean
from skinnerlab.language.expression import is_variable
from skinnerlab.language.grammar import parse_predicate
from skinnerlab.language.predicate import Predicate
from skinnerlab.parameters import PredictorsParameters, ScriptParameters
from skinnerlab.protocol.check_scope import BUILTIN_FLAGS
from skinnerlab.protocol.finding import Finding, Loc, located_transitions, unknown
from skinnerlab.protocol.model import END, GOTO, LOCATION, Box, Protocol, Stage, Trial

__all__ = ["check_names", "internal_predicates"]


def internal_predicates(box: Box) -> set[Predicate]:
    """The skinnerbot's own predicates a fixed predictor may use: NOT(reinforced), CAN(action)."""
    return {Predicate("NOT", "reinforced"), *(Predicate("CAN", action) for action in box.action_predicates())}


def check_names(protocol: Protocol) -> Iterator[Finding]:
    """The findings about names in the box, the stages and the subject, in that order."""
    yield from _check_box(protocol.box)
    yield from _check_stages(protocol)
    yield from _check_subject(protocol)


def _check_box(box: Box) -> Iterator[Finding]:
    locations = box.locations
    if box.start not in locations:
        yield Finding(("box", "start"), unknown("location", box.start, locations))
    for name, device in box.devices.items():
        loc = ("box", "devices", name)
        if device.at is not None and device.at not in locations:
            yield Finding((*loc, "at"), unknown("location", device.at, locations))
        if device.initial is not None and device.initial not in device.states:
            yield Finding((*loc, "initial"), unknown(f"state of {name}", device.initial, device.states))
        if device.reverts is not None and device.reverts.to not in device.states:
            yield Finding((*loc, "reverts", "to"), unknown(f"state of {name}", device.reverts.to, device.states))
    for pattern in box.stimuli:
        loc = ("box", "stimuli", str(pattern))
        if _is_pattern(pattern):
            message = f"the stimulus '{pattern}' must be a plain predicate, without $variables or *"
            yield Finding(loc, message, at_key=True)
        if pattern.name == LOCATION:
            message = f"'{pattern}' is built in: the subject perceives AT(location) where it is"
            yield Finding(loc, message, at_key=True)
        if pattern in box.actions:
            yield Finding(loc, f"'{pattern}' is both a stimulus and an action", at_key=True)
    for pattern in box.actions:
        loc = ("box", "actions", str(pattern))
        if pattern.argument == "*" and pattern.name != GOTO:
            message = f"only {GOTO}(*) may use the wildcard *, which stands for every location"
            yield Finding(loc, message, at_key=True)
        elif _is_pattern(pattern) and pattern.argument != "*":
            message = f"the action '{pattern}' must be a plain predicate, without $variables"
            yield Finding(loc, message, at_key=True)
        if pattern.name == GOTO and pattern.argument not in ("*", *locations):
            yield Finding(loc, unknown("location", str(pattern.argument), locations), at_key=True)
    for pattern, reinforcer in box.reinforcers.items():
        loc = ("box", "reinforcers", str(pattern))
        if _is_pattern(pattern):
            yield Finding(loc, f"the reinforcer '{pattern}' must be a plain predicate", at_key=True)
        if pattern in box.stimuli or pattern in box.action_predicates():
            message = f"'{pattern}' is declared twice: as a reinforcer and as a stimulus or action"
            yield Finding(loc, message, at_key=True)
        if reinforcer.at is not None and reinforcer.at not in locations:
            yield Finding((*loc, "at"), unknown("location", reinforcer.at, locations))


def _check_stages(protocol: Protocol) -> Iterator[Finding]:
    earlier: list[str] = []
    for index, stage in enumerate(protocol.stages):
        loc: Loc = ("stages", index)
        if stage.name in earlier:
            yield Finding((*loc, "name"), f"stage name '{stage.name}' is used twice; stages need distinct names")
        if stage.trial is not None:
            yield from _check_trial(stage.trial, (*loc, "trial"))
        yield from _check_trainer(stage, protocol.box, loc, earlier)
        earlier.append(stage.name)


def _check_trial(trial: Trial, loc: Loc) -> Iterator[Finding]:
    for name in trial.variables:
        if name in BUILTIN_FLAGS:
            yield Finding((*loc, "variables", name), f"'{name}' is a built-in variable", at_key=True)
    phases = trial.phases
    if trial.start is not None and trial.start not in phases:
        yield Finding((*loc, "start"), unknown("phase", trial.start, phases))
    targets = [*phases, END]
    for name, phase in phases.items():
        for where, transition in located_transitions(phase, (*loc, "phases", name)):
            if transition.next not in targets:
                yield Finding((*where, "next"), unknown("phase (or 'end')", transition.next, targets))


def _check_trainer(stage: Stage, box: Box, loc: Loc, earlier: list[str]) -> Iterator[Finding]:
    if stage.regress is not None and stage.regress.to not in earlier:
        target = stage.regress.to
        if earlier:
            message = f"'{target}' is not an earlier stage" + did_you_mean(target, earlier)
        else:
            message = f"'{target}' is not an earlier stage: '{stage.name}' is the first stage, so it cannot regress"
        yield Finding((*loc, "regress", "to"), message)
    if stage.correction is not None and stage.trial is not None:
        name = stage.correction.variable
        if name not in stage.trial.variables:
            yield Finding((*loc, "correction", "variable"), unknown("trial variable", name, stage.trial.variables))
    if stage.extinction is not None:
        names = [*box.devices, *map(str, box.reinforcers)]
        for i, item in enumerate(stage.extinction.withhold):
            if item not in names:
                yield Finding((*loc, "extinction", "withhold", i), unknown("device or reinforcer", item, names))


def _check_subject(protocol: Protocol) -> Iterator[Finding]:
    subject, box = protocol.subject, protocol.box
    actions = box.action_predicates()
    if isinstance(subject, ScriptParameters):
        for i, text in enumerate(subject.actions):
            try:
                action = parse_predicate(text)
            except PredictorSyntaxError as error:
                yield Finding(("subject", "actions", i), f"'{text}': {error.message}")
                continue
            if action not in actions:
                yield Finding(("subject", "actions", i), unknown("action", text, map(str, actions)))
    elif isinstance(subject, PredictorsParameters):
        vocabulary = {*box.percept_predicates(), *actions, *internal_predicates(box)}
        for text in subject.levels:  # parsed only when the subject is built: check them here
            try:
                goal = parse_predicate(text)
            except PredictorSyntaxError as error:
                yield Finding(("subject", "levels", text), f"'{text}': {error.message}", at_key=True)
                continue
            if goal not in vocabulary:
                message = unknown("predicate", text, map(str, vocabulary))
                yield Finding(("subject", "levels", text), message, at_key=True)
        for i, predictor in enumerate(subject.predictors):
            for predicate in (predictor.consequent, *(term.predicate for term in predictor.antecedent)):
                if predicate not in vocabulary:
                    yield Finding(
                        ("subject", "predictors", i),
                        f"in '{predictor}': " + unknown("predicate", str(predicate), map(str, vocabulary)),
                    )


def _is_pattern(pattern: Predicate) -> bool:
    argument = pattern.innermost
    return argument == "*" or is_variable(argument)
