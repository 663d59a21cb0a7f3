"""Checks a protocol beyond its schema: every name it uses exists, every phase can be reached and
can end, every stage can end, every criterion can be met.

This is the static checker of the protocol layer (like Gymnasium's ``check_env``): it runs before
anything is simulated, so a misspelt device fails in the editor, not after an hour of training.
Each finding carries the path of the offending value in the file, which the loader turns into
``FILE:LINE:COL``. The checker only reads the validated :class:`~skinnerlab.protocol.model.Protocol`.
"""

from __future__ import annotations

from collections.abc import Iterable, Iterator
from dataclasses import dataclass, field

from skinnerlab.errors import PredictorSyntaxError, did_you_mean
from skinnerlab.language.expression import (
    AllOf,
    Alternate,
    AnyOf,
    Assign,
    Balanced,
    Condition,
    Duration,
    Equals,
    Flag,
    Generator,
    Holds,
    Not,
    OtherThan,
    RandomChoice,
    Reference,
    VariableDuration,
    is_variable,
    substitute,
)
from skinnerlab.language.grammar import parse_predicate
from skinnerlab.language.predicate import Predicate
from skinnerlab.parameters import PredictorsParameters, ScriptParameters
from skinnerlab.protocol.model import END, GOTO, LOCATION, Box, Phase, Protocol, Stage, Trial

__all__ = ["BUILTIN_FLAGS", "Finding", "check_protocol", "internal_predicates"]

#: Trial variables every trial has: true on a correction trial (§4.1).
BUILTIN_FLAGS = ("correction",)

Loc = tuple[str | int, ...]


@dataclass(frozen=True, slots=True)
class Finding:
    """One fault: where it is (a path into the file's data) and what is wrong, in words."""

    loc: Loc
    message: str
    at_key: bool = False
    fragment: str | None = None  # the part of the value at ``loc`` that is at fault, to point into it


#: A variable's possible values: a set of names, or None for a number of steps.
Domain = frozenset[str] | None
#: The domain of a variable whose own rule is at fault (already reported): checks that use it are skipped.
_BROKEN: frozenset[str] = frozenset({"\0"})


@dataclass
class _Scope:
    """What a condition or effect may refer to at one place in the protocol."""

    box: Box
    variables: dict[str, Domain] = field(default_factory=dict)
    actions_allowed: bool = True


def internal_predicates(box: Box) -> set[Predicate]:
    """The skinnerbot's own predicates a fixed predictor may use: NOT(reinforced), CAN(action)."""
    return {Predicate("NOT", "reinforced"), *(Predicate("CAN", action) for action in box.action_predicates())}


def check_protocol(protocol: Protocol) -> list[Finding]:
    """Every fault the checker finds in ``protocol``, in file order (empty when it is sound)."""
    return [*_check_box(protocol.box), *_check_stages(protocol), *_check_subject(protocol)]


# --- the box ---------------------------------------------------------------------------------


def _check_box(box: Box) -> Iterator[Finding]:
    locations = box.locations
    if box.start not in locations:
        yield Finding(("box", "start"), _unknown("location", box.start, locations))
    for name, device in box.devices.items():
        loc = ("box", "devices", name)
        if device.at is not None and device.at not in locations:
            yield Finding((*loc, "at"), _unknown("location", device.at, locations))
        if device.initial is not None and device.initial not in device.states:
            yield Finding((*loc, "initial"), _unknown(f"state of {name}", device.initial, device.states))
        if device.reverts is not None and device.reverts.to not in device.states:
            yield Finding((*loc, "reverts", "to"), _unknown(f"state of {name}", device.reverts.to, device.states))
    scope = _Scope(box, actions_allowed=False)
    for pattern, condition in box.stimuli.items():
        loc = ("box", "stimuli", str(pattern))
        if _is_pattern(pattern):
            yield Finding(loc, f"the stimulus '{pattern}' must be a plain predicate, without $variables or *", True)
        if pattern.name == LOCATION:
            yield Finding(loc, f"'{pattern}' is built in: the subject perceives AT(location) where it is", True)
        if pattern in box.actions:
            yield Finding(loc, f"'{pattern}' is both a stimulus and an action", True)
        yield from _check_condition(condition, scope, loc)
    for pattern, condition in box.actions.items():
        loc = ("box", "actions", str(pattern))
        if pattern.argument == "*" and pattern.name != GOTO:
            yield Finding(loc, f"only {GOTO}(*) may use the wildcard *, which stands for every location", True)
        elif _is_pattern(pattern) and pattern.argument != "*":
            yield Finding(loc, f"the action '{pattern}' must be a plain predicate, without $variables", True)
        if pattern.name == GOTO and pattern.argument not in ("*", *locations):
            yield Finding(loc, _unknown("location", str(pattern.argument), locations), True)
        yield from _check_condition(condition, scope, loc)
    for pattern, reinforcer in box.reinforcers.items():
        loc = ("box", "reinforcers", str(pattern))
        if _is_pattern(pattern):
            yield Finding(loc, f"the reinforcer '{pattern}' must be a plain predicate", True)
        if pattern in box.stimuli or pattern in box.action_predicates():
            yield Finding(loc, f"'{pattern}' is declared twice: as a reinforcer and as a stimulus or action", True)
        if reinforcer.at is not None and reinforcer.at not in locations:
            yield Finding((*loc, "at"), _unknown("location", reinforcer.at, locations))
        yield from _check_condition(reinforcer.when, scope, (*loc, "when"))


# --- stages, trials, phases ------------------------------------------------------------------


def _check_stage_ending(stage: Stage, loc: Loc) -> Iterator[Finding]:
    """A stage must be able to end, and its criterion must be satisfiable."""
    if stage.trials is None and stage.steps is None:
        yield Finding(
            (*loc, "name"),
            f"stage '{stage.name}' never ends: give 'trials' (a count, or the cap for a criterion) or 'steps'",
        )
    elif stage.trial is None and stage.steps is None:
        yield Finding((*loc, "trials"), f"stage '{stage.name}' has no 'trial' structure, so it needs 'steps'")
    if stage.trial is None:
        for key in ("trials", "criterion", "correction", "regress"):
            if getattr(stage, key) is not None and not (key == "trials" and stage.steps is None):
                yield Finding((*loc, key), f"stage '{stage.name}' has '{key}' but no 'trial' structure", True)
    if stage.criterion is not None and stage.trials is not None and stage.criterion.window > stage.trials:
        yield Finding(
            (*loc, "criterion", "window"),
            f"the criterion's window of {stage.criterion.window} trials is longer than the stage's cap of "
            f"{stage.trials} trials, so it can never be met",
        )
    if stage.regress is not None and stage.trials is not None and stage.regress.window > stage.trials:
        yield Finding(
            (*loc, "regress", "window"),
            f"the regress window of {stage.regress.window} trials is longer than the stage's "
            f"{stage.trials} trials, so it can never act",
        )


def _check_stages(protocol: Protocol) -> Iterator[Finding]:
    earlier: list[str] = []
    for index, stage in enumerate(protocol.stages):
        loc: Loc = ("stages", index)
        if stage.name in earlier:
            yield Finding((*loc, "name"), f"stage name '{stage.name}' is used twice; stages need distinct names")
        yield from _check_stage_ending(stage, loc)
        variables: dict[str, Domain] = {name: frozenset({"true", "false"}) for name in BUILTIN_FLAGS}
        if stage.trial is not None:
            variables, findings = _trial_variables(stage.trial, (*loc, "trial"))
            yield from findings
            yield from _check_trial(stage.trial, _Scope(protocol.box, variables), (*loc, "trial"))
        scope = _Scope(protocol.box, variables)
        yield from _check_trainer(stage, scope, loc, earlier)
        earlier.append(stage.name)


def _check_trainer(stage: Stage, scope: _Scope, loc: Loc, earlier: list[str]) -> Iterator[Finding]:
    if stage.regress is not None and stage.regress.to not in earlier:
        target = stage.regress.to
        if earlier:
            message = f"'{target}' is not an earlier stage" + did_you_mean(target, earlier)
        else:
            message = f"'{target}' is not an earlier stage: '{stage.name}' is the first stage, so it cannot regress"
        yield Finding((*loc, "regress", "to"), message)
    trial = stage.trial
    if stage.correction is not None and trial is not None:
        name = stage.correction.variable
        domain = scope.variables.get(name)
        if name not in trial.variables:
            yield Finding((*loc, "correction", "variable"), _unknown("trial variable", name, trial.variables))
        elif domain is None or len(domain) < 2:
            yield Finding(
                (*loc, "correction", "variable"),
                f"correction trials need '{name}' to choose among two or more values, e.g. alternate(switch1, switch2)",
            )
        if not any(t.choice is not None for phase in trial.phases.values() for _, t in phase.transitions()):
            yield Finding(
                (*loc, "correction"),
                "correction trials count the subject's choices, but no transition records one "
                "(add 'choice: $sample' to the transitions of the choice phase)",
                True,
            )
    if (stage.criterion is not None or stage.regress is not None) and trial is not None:
        outcomes = {t.outcome for phase in trial.phases.values() for _, t in phase.transitions()}
        if not outcomes & {"correct", "incorrect"}:
            what = "criterion" if stage.criterion is not None else "regress"
            yield Finding(
                (*loc, what),
                f"the {what} judges accuracy, but no transition gives a 'correct' or 'incorrect' outcome",
                True,
            )
    if stage.free_reinforcement is not None:
        free = stage.free_reinforcement
        yield from _check_duration(free.every, scope, (*loc, "free_reinforcement", "every"))
        for i, effect in enumerate(free.do):
            yield from _check_effect(effect, scope, (*loc, "free_reinforcement", "do", i))
    if stage.extinction is not None:
        names = [*scope.box.devices, *map(str, scope.box.reinforcers)]
        for i, item in enumerate(stage.extinction.withhold):
            if item not in names:
                yield Finding((*loc, "extinction", "withhold", i), _unknown("device or reinforcer", item, names))


def _trial_variables(trial: Trial, loc: Loc) -> tuple[dict[str, Domain], list[Finding]]:
    """Each trial variable's possible values, in the order they are drawn."""
    domains: dict[str, Domain] = {name: frozenset({"true", "false"}) for name in BUILTIN_FLAGS}
    findings: list[Finding] = []
    for name, generator in trial.variables.items():
        if name in BUILTIN_FLAGS:
            findings.append(Finding((*loc, "variables", name), f"'{name}' is a built-in variable", True))
        domain, problem = _domain(generator, domains)
        if problem:
            fragment = f"${generator.variable}" if isinstance(generator, (OtherThan, VariableDuration)) else None
            findings.append(Finding((*loc, "variables", name), problem, fragment=fragment))
            domain = _BROKEN
        domains[name] = domain
    return domains, findings


def _domain(generator: Generator, earlier: dict[str, Domain]) -> tuple[Domain, str | None]:
    if isinstance(generator, (Alternate, RandomChoice, Balanced)):
        return frozenset(generator.values), None
    if isinstance(generator, OtherThan):
        if generator.variable not in earlier:
            return None, _unknown("earlier trial variable", f"${generator.variable}", [f"${v}" for v in earlier])
        domain = earlier[generator.variable]
        if domain is _BROKEN:
            return _BROKEN, None
        if domain is None or len(domain) < 2:
            return None, f"other(${generator.variable}) needs ${generator.variable} to have two or more values"
        return domain, None
    if isinstance(generator, VariableDuration) and earlier.get(generator.variable, frozenset()) is not None:
        return None, _unknown("earlier numeric trial variable", f"${generator.variable}", [f"${v}" for v in earlier])
    return None, None


def _check_trial(trial: Trial, scope: _Scope, loc: Loc) -> Iterator[Finding]:
    phases = trial.phases
    if trial.start is not None and trial.start not in phases:
        yield Finding((*loc, "start"), _unknown("phase", trial.start, phases))
    yield from _check_duration(trial.inter_trial, scope, (*loc, "inter_trial"))
    for i, effect in enumerate(trial.at_end):
        yield from _check_effect(effect, scope, (*loc, "at_end", i))
    for name, phase in phases.items():
        yield from _check_phase(phase, scope, (*loc, "phases", name), phases)
    yield from _check_reachability(trial, loc)


def _check_phase(phase: Phase, scope: _Scope, loc: Loc, phases: dict[str, Phase]) -> Iterator[Finding]:
    targets = [*phases, END]
    for i, effect in enumerate(phase.enter):
        yield from _check_effect(effect, scope, (*loc, "enter", i))
    entries: list[tuple[Loc, Predicate | None, object]] = []
    for event, value in phase.on.items():
        event_loc = (*loc, "on", str(event))
        yield from _check_event(event, scope, event_loc)
        if isinstance(value, list):
            entries.extend(((*event_loc, i), event, t) for i, t in enumerate(value))
        else:
            entries.append((event_loc, event, value))
    entries.extend(((*loc, "when", i), None, t) for i, t in enumerate(phase.when))
    if phase.timeout is not None:
        entries.append(((*loc, "timeout"), None, phase.timeout))
        yield from _check_duration(phase.timeout.after, scope, (*loc, "timeout", "after"))
    for where, _event, transition in entries:
        guard = getattr(transition, "guard", None)
        if guard is not None:
            yield from _check_condition(guard, scope, (*where, "if"))
        for i, effect in enumerate(transition.do):
            yield from _check_effect(effect, scope, (*where, "do", i))
        if transition.next not in targets:
            yield Finding((*where, "next"), _unknown("phase (or 'end')", transition.next, targets))
        if transition.choice is not None:
            yield from _check_reference_value(transition.choice, scope, (*where, "choice"))


def _check_reachability(trial: Trial, loc: Loc) -> Iterator[Finding]:
    phases = trial.phases
    if trial.start_phase not in phases:
        return
    edges = {name: {t.next for _, t in phase.transitions()} for name, phase in phases.items()}
    reached = _closure(trial.start_phase, edges)
    for name in phases:
        if name not in reached:
            yield Finding(
                (*loc, "phases", name), f"phase '{name}' can never be reached from '{trial.start_phase}'", True
            )
    for name in [phase for phase in phases if phase in reached]:
        if trial.max_steps is not None:
            continue  # the trial's step limit ends it from any phase
        if not edges[name]:
            yield Finding(
                (*loc, "phases", name),
                f"phase '{name}' has no way out: add an 'on' event, a 'when' condition or a 'timeout'",
                True,
            )
        elif END not in _closure(name, edges):
            yield Finding((*loc, "phases", name), f"from phase '{name}' the trial can never reach 'end'", True)


def _closure(start: str, edges: dict[str, set[str]]) -> set[str]:
    seen, todo = {start}, [start]
    while todo:
        for target in edges.get(todo.pop(), ()):
            if target not in seen:
                seen.add(target)
                todo.append(target)
    return seen


# --- conditions, effects, events -------------------------------------------------------------


def _check_event(event: Predicate, scope: _Scope, loc: Loc) -> Iterator[Finding]:
    for problem in _pattern_problems(event, scope, allow_actions=True):
        yield Finding(loc, problem, True)


def _pattern_problems(pattern: Predicate, scope: _Scope, *, allow_actions: bool) -> Iterator[str]:
    """Why ``pattern`` names nothing the subject can perceive (or do), for each value of its variables."""
    box = scope.box
    percepts = box.percept_predicates()
    actions = box.action_predicates()
    argument = pattern.innermost
    if argument == "*":
        yield f"the wildcard * belongs only in the box's action list ({GOTO}(*)), not in '{pattern}'"
        return
    if is_variable(argument):
        variable = argument[1:]
        if variable not in scope.variables:
            yield _unknown("trial variable", argument, _names(scope))
            return
        domain = scope.variables[variable]
        if domain is _BROKEN:
            return
        if domain is None:
            yield f"${variable} holds a number of steps, not a name, so '{pattern}' means nothing"
            return
        grounds = [substitute(pattern, {variable: value}) for value in sorted(domain)]
    else:
        grounds = [pattern]
    known = {*percepts, *actions} if allow_actions else percepts
    for ground in grounds:
        if ground in known:
            continue
        if not allow_actions and ground in actions:
            yield f"'{ground}' is an action; conditions in the box speak of what the subject perceives"
        else:
            what = "predicate the subject perceives or does" if allow_actions else "predicate the subject perceives"
            yield _unknown(what, str(ground), map(str, known))


def _check_condition(condition: Condition, scope: _Scope, loc: Loc) -> Iterator[Finding]:
    """The findings in every part of ``condition``, in text order.

    A walk with an explicit stack, not a recursion: a condition built in Python may be nested
    deeper than the interpreter's stack (parsed ones are bounded by the language's ``MAX_NESTING``).
    """
    todo = [condition]
    while todo:
        part = todo.pop()
        if isinstance(part, Not):
            todo.append(part.operand)
        elif isinstance(part, (AllOf, AnyOf)):
            todo.extend(reversed(part.operands))
        else:
            yield from _check_atom(part, scope, loc)


def _check_atom(condition: Condition, scope: _Scope, loc: Loc) -> Iterator[Finding]:
    if isinstance(condition, Holds):
        for problem in _pattern_problems(condition.pattern, scope, allow_actions=scope.actions_allowed):
            yield Finding(loc, f"in '{condition}': {problem}", fragment=str(condition))
    elif isinstance(condition, Equals):
        yield from _check_comparison(condition, scope, loc)
    elif isinstance(condition, Flag) and condition.variable not in BUILTIN_FLAGS:
        yield Finding(
            loc,
            _unknown("true/false variable", "$" + condition.variable, ["$" + f for f in BUILTIN_FLAGS]),
            fragment="$" + condition.variable,
        )


def _check_comparison(condition: Equals, scope: _Scope, loc: Loc) -> Iterator[Finding]:
    left, right = condition.left, condition.right
    if left.is_variable:
        if left.variable not in scope.variables:
            yield Finding(
                loc, f"in '{condition}': " + _unknown("trial variable", left.text, _names(scope)), fragment=left.text
            )
            return
        domain = scope.variables[left.variable]
        if domain is _BROKEN:
            return
        if right.is_variable or (domain is not None and right.text in domain):
            if right.is_variable and right.variable not in scope.variables:
                yield Finding(
                    loc,
                    f"in '{condition}': " + _unknown("trial variable", right.text, _names(scope)),
                    fragment=right.text,
                )
            return  # a comparison of values
    for problem in _state_problems(left, right, scope):
        yield Finding(loc, f"in '{condition}': {problem}", fragment=str(condition))


def _check_effect(effect: Assign, scope: _Scope, loc: Loc) -> Iterator[Finding]:
    for problem in _state_problems(effect.device, effect.state, scope):
        yield Finding(loc, f"in '{effect}': {problem}", fragment=f"{effect.device} := {effect.state}")
    if effect.guard is not None:
        yield from _check_condition(effect.guard, scope, loc)


def _state_problems(device: Reference, state: Reference, scope: _Scope) -> Iterator[str]:
    """Why ``device`` is not a device with a state ``state``, for every value of their variables."""
    devices = scope.box.devices
    names = _values(device, scope)
    if names is _BROKEN or _values(state, scope) is _BROKEN:
        return
    if names is None:
        yield _unknown("trial variable", device.text, _names(scope))
        return
    states = _values(state, scope)
    if states is None:
        yield _unknown("trial variable", state.text, _names(scope))
        return
    for name in sorted(names):
        if name not in devices:
            if device.is_variable:
                yield f"{device.text} can be '{name}', which is not a device" + did_you_mean(name, devices)
            else:
                yield _unknown("device", name, devices)
            continue
        for value in sorted(states):
            if value not in devices[name].states:
                yield _unknown(f"state of {name}", value, devices[name].states)


def _values(reference: Reference, scope: _Scope) -> frozenset[str] | None:
    if not reference.is_variable:
        return frozenset({reference.text})
    return scope.variables.get(reference.variable) if reference.variable in scope.variables else None


def _check_reference_value(reference: str, scope: _Scope, loc: Loc) -> Iterator[Finding]:
    if is_variable(reference) and reference[1:] not in scope.variables:
        yield Finding(loc, _unknown("trial variable", reference, _names(scope)))


def _check_duration(duration: Duration, scope: _Scope, loc: Loc) -> Iterator[Finding]:
    if isinstance(duration, VariableDuration):
        if duration.variable not in scope.variables:
            yield Finding(loc, _unknown("trial variable", "$" + duration.variable, _names(scope)))
        elif scope.variables[duration.variable] is not None:
            yield Finding(loc, f"${duration.variable} holds names, not a number of steps")


# --- the subject -----------------------------------------------------------------------------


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
                yield Finding(("subject", "actions", i), _unknown("action", text, map(str, actions)))
    elif isinstance(subject, PredictorsParameters):
        vocabulary = {*box.percept_predicates(), *actions, *internal_predicates(box)}
        for text in subject.levels:  # parsed only when the subject is built: check them here
            try:
                goal = parse_predicate(text)
            except PredictorSyntaxError as error:
                yield Finding(("subject", "levels", text), f"'{text}': {error.message}", True)
                continue
            if goal not in vocabulary:
                yield Finding(("subject", "levels", text), _unknown("predicate", text, map(str, vocabulary)), True)
        for i, predictor in enumerate(subject.predictors):
            for predicate in (predictor.consequent, *(term.predicate for term in predictor.antecedent)):
                if predicate not in vocabulary:
                    yield Finding(
                        ("subject", "predictors", i),
                        f"in '{predictor}': " + _unknown("predicate", str(predicate), map(str, vocabulary)),
                    )


# --- wording ---------------------------------------------------------------------------------


def _is_pattern(pattern: Predicate) -> bool:
    argument = pattern.innermost
    return argument == "*" or is_variable(argument)


def _names(scope: _Scope) -> list[str]:
    return ["$" + name for name in scope.variables if name not in BUILTIN_FLAGS]


def _unknown(what: str, name: str, known: Iterable[str]) -> str:
    known = list(known)
    return f"unknown {what} '{name}'" + did_you_mean(name, known)
