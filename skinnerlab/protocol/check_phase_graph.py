"""Checks of the phase graph and of endings: every phase of a trial can be reached from its start and
can reach 'end', every stage can end, and every criterion, regress and correction has what it needs
to act (a window that fits the stage, outcomes to judge, choices to count).
"""

from __future__ import annotations

from collections.abc import Iterator

from skinnerlab.protocol.finding import Finding, Loc
from skinnerlab.protocol.model import END, Protocol, Stage, Trial

__all__ = ["check_phase_graph"]


def check_phase_graph(protocol: Protocol) -> Iterator[Finding]:
    """The findings about each stage's ending, its trial's phases, and what its trainer judges."""
    for index, stage in enumerate(protocol.stages):
        loc: Loc = ("stages", index)
        yield from _check_stage_ending(stage, loc)
        if stage.trial is not None:
            yield from _check_reachability(stage.trial, (*loc, "trial"))
            yield from _check_judged(stage, stage.trial, loc)


def _check_stage_ending(stage: Stage, loc: Loc) -> Iterator[Finding]:
    """A stage must be able to end, and its criterion must be satisfiable.

    A free-operant stage (a ``schedule``) ends on its ``steps``; a ``breakpoint`` ends a stage by itself
    (a progressive-ratio session ends at its breakpoint); the other criteria need a cap (``trials`` or
    ``steps``), as they may never be met. A ``trainer: manual`` stage ends when the person says (§4.2).
    """
    criterion = stage.criterion
    breakpoint = criterion is not None and criterion.breakpoint is not None
    if stage.trainer == "manual":
        pass  # the person's "next stage" ends it, whatever else it has
    elif stage.schedule is not None and stage.trial is None and stage.steps is None and not breakpoint:
        message = (
            f"free-operant stage '{stage.name}' never ends: give 'steps' (a session's length) "
            "or a criterion's 'breakpoint'"
        )
        yield Finding((*loc, "schedule"), message, at_key=True)
    elif stage.trials is None and stage.steps is None and not breakpoint:
        yield Finding(
            (*loc, "name"),
            f"stage '{stage.name}' never ends: give 'trials' (a count, or the cap for a criterion), 'steps', "
            "or a criterion's 'breakpoint'",
        )
    elif stage.trial is None and stage.steps is None and not breakpoint:
        yield Finding((*loc, "trials"), f"stage '{stage.name}' has no 'trial' structure, so it needs 'steps'")
    if stage.trial is None:
        for key in ("trials", "correction", "regress"):
            if stage.trainer == "manual":
                break  # the manual stage's own check says why these do not belong there
            if getattr(stage, key) is not None and not (key == "trials" and stage.steps is None):
                message = f"stage '{stage.name}' has '{key}' but no 'trial' structure"
                yield Finding((*loc, key), message, at_key=True)
        if criterion is not None:
            for key in ("accuracy", "in_a_row"):
                if getattr(criterion, key) is not None:
                    message = (
                        f"the criterion's '{key}' judges trials, but stage '{stage.name}' has no 'trial' structure"
                    )
                    yield Finding((*loc, "criterion", key), message, at_key=True)
    if criterion is not None and stage.trials is not None:
        for key in ("window", "in_a_row"):
            count = getattr(criterion, key)
            if count is not None and count > stage.trials:
                yield Finding(
                    (*loc, "criterion", key),
                    f"the criterion's {key} of {count} trials is longer than the stage's cap of "
                    f"{stage.trials} trials, so it can never be met",
                )
    rate = criterion.response_rate if criterion is not None else None
    if rate is not None and stage.steps is not None and rate.window > stage.steps:
        yield Finding(
            (*loc, "criterion", "response_rate", "window"),
            f"the response rate's window of {rate.window} steps is longer than the stage's {stage.steps} steps, "
            "so it can never be met",
        )
    if stage.regress is not None and stage.trials is not None and stage.regress.window > stage.trials:
        yield Finding(
            (*loc, "regress", "window"),
            f"the regress window of {stage.regress.window} trials is longer than the stage's "
            f"{stage.trials} trials, so it can never act",
        )


def _check_judged(stage: Stage, trial: Trial, loc: Loc) -> Iterator[Finding]:
    """Correction trials need a transition that records a choice; a criterion or a regress, outcomes."""
    transitions = [t for phase in trial.phases.values() for _, t in phase.transitions()]
    if stage.correction is not None and not any(t.choice is not None for t in transitions):
        yield Finding(
            (*loc, "correction"),
            "correction trials count the subject's choices, but no transition records one "
            "(add 'choice: $sample' to the transitions of the choice phase)",
            at_key=True,
        )
    judges = stage.criterion is not None and stage.criterion.per_trial
    if judges or stage.regress is not None:
        outcomes = {t.outcome for t in transitions}
        if not outcomes & {"correct", "incorrect"}:
            what = "criterion" if judges else "regress"
            yield Finding(
                (*loc, what),
                f"the {what} judges accuracy, but no transition gives a 'correct' or 'incorrect' outcome",
                at_key=True,
            )


def _check_reachability(trial: Trial, loc: Loc) -> Iterator[Finding]:
    phases = trial.phases
    if trial.start_phase not in phases:
        return
    edges = {name: {t.next for _, t in phase.transitions()} for name, phase in phases.items()}
    reached = _closure(trial.start_phase, edges)
    for name in phases:
        if name not in reached:
            message = f"phase '{name}' can never be reached from '{trial.start_phase}'"
            yield Finding((*loc, "phases", name), message, at_key=True)
    for name in [phase for phase in phases if phase in reached]:
        if trial.max_steps is not None:
            continue  # the trial's step limit ends it from any phase
        if not edges[name]:
            yield Finding(
                (*loc, "phases", name),
                f"phase '{name}' has no way out: add an 'on' event, a 'when' condition or a 'timeout'",
                at_key=True,
            )
        elif END not in _closure(name, edges):
            message = f"from phase '{name}' the trial can never reach 'end'"
            yield Finding((*loc, "phases", name), message, at_key=True)


def _closure(start: str, edges: dict[str, set[str]]) -> set[str]:
    seen, todo = {start}, [start]
    while todo:
        for target in edges.get(todo.pop(), ()):
            if target not in seen:
                seen.add(target)
                todo.append(target)
    return seen
