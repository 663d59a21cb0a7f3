"""Turn a trace into the paper's tables (Figures 4-6) and a per-stage summary, as plain text.

Pure functions of a trace, read whole (:class:`~skinnerlab.trace.reader.Trace`) or opened through
its index (:class:`~skinnerlab.trace.indexed.IndexedTrace`, whose steps stay on disk until a range
or a trial of them is asked for): no terminal, no colour, so the command line prints them and the
tests compare them with the paper line for line. The same trace gives the same text either way.
"""

from __future__ import annotations

import json
from collections import Counter
from collections.abc import Iterable, Sequence
from dataclasses import dataclass
from typing import TYPE_CHECKING, Any

from skinnerlab.errors import TraceError
from skinnerlab.records import MeasuresRecord, PredictorRecord, StepRecord, TrainerRecord, TrialRecord
from skinnerlab.trace.analyses import (
    by_variable,
    detection_specs,
    detection_table,
    matching,
    measures_entry,
    stage_measures,
)

if TYPE_CHECKING:
    from skinnerlab.trace.indexed import TraceLike as Trace

__all__ = [
    "MAX_VIEW_STEPS",
    "accuracy",
    "devices_line",
    "figure5",
    "figure6",
    "grouped_predictors",
    "initial_devices",
    "last_scored_trials",
    "predictors_alive",
    "predictors_table",
    "select_steps",
    "step_line",
    "summary",
    "summary_table",
    "trainer_line",
]

LAST_TRIALS = 20
"""``accuracy_last_20`` looks at this many of a stage's last trials."""


MAX_VIEW_STEPS = 1_000
"""The most steps a view prints: of a longer trial (a free-operant session is one trial) its last
ones, with a note; a longer range of steps is refused (``trace export`` writes every step)."""


def select_steps(trace: Trace, *, trial: int | None = None, steps: tuple[int, int] | None = None) -> list[StepRecord]:
    """The steps of one trial (with the inter-trial steps before it), or of an inclusive range of steps.

    With neither, the last trial that ended (or, before any did, the trial in progress). At most
    :data:`MAX_VIEW_STEPS`: a longer trial gives its last ones, a longer range is an error.
    """
    return _view_steps(trace, trial=trial, steps=steps)[0]


def _view_steps(
    trace: Trace, *, trial: int | None = None, steps: tuple[int, int] | None = None
) -> tuple[list[StepRecord], bool]:
    """:func:`select_steps`, and whether the trial had more steps than are shown."""
    if trial is not None and steps is not None:
        raise TraceError("give a trial or a range of steps, not both")
    if not trace.steps:
        raise TraceError(f"{trace.path} has no steps")
    if steps is not None:
        first, last = steps
        if first > last:
            raise TraceError(f"the range of steps {first}:{last} is empty (the first step comes after the last)")
        held = min(last, trace.steps[-1].t) - max(first, trace.steps[0].t) + 1  # the steps the trace has there
        if held > MAX_VIEW_STEPS:
            raise TraceError(
                f"the range {first}:{last} holds {held:,} steps; a view shows at most "
                f"{MAX_VIEW_STEPS:,} (ask for a shorter range, or write every step with 'skinnerlab trace export')"
            )
        chosen = _steps_between(trace, first, last)
        if not chosen:
            raise TraceError(
                f"no steps in {first}:{last}: the trace has steps {trace.steps[0].t} to {trace.steps[-1].t}"
            )
        return chosen, False
    if trial is None:
        trial = trace.trials[-1].trial if trace.trials else trace.steps[-1].trial
    chosen = _steps_of_trial(trace, trial, MAX_VIEW_STEPS + 1)
    if not chosen:
        numbers = [step.trial for step in trace.steps] if isinstance(trace.steps, list) else _trial_span(trace)
        raise TraceError(f"no trial {trial} in this trace: its trials run from {min(numbers)} to {max(numbers)}")
    return chosen[-MAX_VIEW_STEPS:], len(chosen) > MAX_VIEW_STEPS


def _steps_between(trace: Trace, first: int, last: int) -> list[StepRecord]:
    """The steps with ``first <= t <= last``: through the index when the trace has one."""
    if isinstance(trace.steps, list):
        return [step for step in trace.steps if first <= step.t <= last]
    return trace.steps.between(first, last)


def _steps_of_trial(trace: Trace, trial: int, last: int) -> list[StepRecord]:
    """The last ``last`` steps of one trial: through the index when the trace has one, near where its
    trial records say, reading only the chunks that hold them."""
    if isinstance(trace.steps, list):
        return [step for step in trace.steps if step.trial == trial][-last:]
    record = trace.trials[-1] if trace.trials and trace.trials[-1].trial == trial else None
    if record is None:
        record = trace.trials.find(lambda record: record.trial, trial)
    if record is not None:  # the search goes on before its start while the trial does (the interval before it)
        return trace.steps.of_trial(trial, around=(record.start, record.t), last=last)
    final = trace.steps[-1]
    if final.trial == trial:  # the trial in progress when the trace ended
        return trace.steps.of_trial(trial, around=(final.t, final.t), last=last)
    if trace.steps[0].trial <= trial < final.trial:  # no record of it ended: look everywhere
        return trace.steps.of_trial(trial, last=last)
    return []


def _trial_span(trace: Trace) -> list[int]:
    """The first and last steps' trial numbers (trial numbers only grow along a run)."""
    return [trace.steps[0].trial, trace.steps[-1].trial]


def initial_devices(trace: Trace) -> dict[str, str]:
    """Each device's initial state: ``metadata["run"]["devices_initial"]`` (a JSON object string).

    A device it does not name (or all of them, when it is missing or unreadable) takes its state
    at the trace's first step instead.
    """
    initial = dict(trace.steps[0].devices) if trace.steps else {}
    text = trace.run_metadata.get("devices_initial")
    if text is not None:
        try:
            value = json.loads(text)
        except ValueError:
            value = None
        if isinstance(value, dict):
            initial.update((name, state) for name, state in value.items() if isinstance(state, str))
    return initial


def step_line(step: StepRecord) -> str:
    """One step in Figure 5 notation: ``2987: CAN(...) SEE(switch1) AT(port-loc) -44-> GOTO(sw2-loc) [req by 211]``.

    The arrow names the predictor applied, or ``C`` when none did (§3.1), or ``E`` for an exploration step
    (the skinnerbot's ``exploration`` draw, an ε-greedy learner's ε draw), which the paper's figure does not
    tell apart from a clueless one; a trace written before steps recorded how they were chosen shows ``C``.
    """
    mark = step.predictor if step.predictor is not None else "E" if step.chosen == "exploration" else "C"
    arrow = f"-{mark}->"
    line = " ".join([f"{step.t}:", *step.internal, *step.percepts, arrow, step.action or "(none)"])
    if step.requested_by is not None:
        line += f" [req by {step.requested_by}]"
    return line


def figure5(trace: Trace, *, trial: int | None = None, steps: tuple[int, int] | None = None) -> str:
    """The paper's Figure 5: one line per step, and under it the devices not in their initial state."""
    initial = initial_devices(trace)
    chosen, cut = _view_steps(trace, trial=trial, steps=steps)
    lines = []
    if cut:
        lines.append(
            f"(trial {chosen[0].trial} is longer than {MAX_VIEW_STEPS:,} steps: its last {MAX_VIEW_STEPS:,} follow;"
            " --steps A:B shows others)"
        )
    pressed: dict[int, list[TrainerRecord]] = {}
    for record in trace.trainer:
        pressed.setdefault(record.t, []).append(record)
    for step in chosen:
        lines.append(step_line(step))
        changed = devices_line(step, initial)
        if changed:
            lines.append(changed)
        lines.extend(trainer_line(record) for record in pressed.get(step.t, ()))
    return "\n".join(lines)


def devices_line(step: StepRecord, initial: dict[str, str]) -> str:
    """The devices not in their ``initial`` state at a step, as Figure 5 shows them under it (empty if none)."""
    changed = [f"{name}: {state}" for name, state in step.devices.items() if initial.get(name) != state]
    return "  " + "  ".join(changed) if changed else ""


def trainer_line(record: TrainerRecord) -> str:
    """What a person did after a step (§4.2), under that step in Figure 5: ``  [trainer: reinforce]``."""
    return "  [trainer: " + " ".join([record.action, *record.arguments]) + "]"


def figure6(trace: Trace, *, trial: int | None = None, steps: tuple[int, int] | None = None) -> str:
    """The paper's Figure 6: the predictors applied in those steps, in the order first applied."""
    applied: dict[int, None] = {}
    for step in select_steps(trace, trial=trial, steps=steps):
        for number in (step.predictor, step.requested_by):
            if number is not None:
                applied.setdefault(number)
    if not applied:
        return "(no predictors applied)"
    texts: dict[int, str] = {}
    for record in trace.predictors:  # the latest created/snapshot text wins; a deleted one only if nothing else
        if record.event != "deleted" or record.id not in texts:
            texts[record.id] = record.text
    return "\n".join(f"{number}: {texts.get(number, '(unknown predictor)')}" for number in applied)


def predictors_alive(trace: Trace, *, at: int | None = None) -> list[PredictorRecord]:
    """The predictors created and not deleted by step ``at`` (default: the end), in order of creation.

    Each is its latest record at or before ``at``, so it carries the latest counts known then.
    """
    alive: dict[int, PredictorRecord] = {}
    for record in trace.predictors:
        if at is not None and record.t > at:
            break
        if record.event == "deleted":
            alive.pop(record.id, None)
        else:
            alive[record.id] = record
    return list(alive.values())


def predictors_table(trace: Trace, *, at: int | None = None) -> str:
    """Figure 4 style: the predictors alive at ``at``, grouped by consequent, with their counts, aligned."""
    alive = predictors_alive(trace, at=at)
    if not alive:
        return "(no predictors alive)" if at is None else f"(no predictors alive at step {at})"
    order: dict[str, int] = {}
    for record in trace.predictors:
        if record.event == "created":
            order.setdefault(record.consequent, len(order))
    return grouped_predictors(alive, order)


def grouped_predictors(alive: Sequence[PredictorRecord], order: dict[str, int], *, width: int | None = None) -> str:
    """The table of :func:`predictors_table` for these predictors (a live subject's, too), their consequents
    in ``order`` (the others after them); within ``width`` characters, long predictors cut short with ``…``."""
    groups: dict[str, list[PredictorRecord]] = {}
    for record in sorted(alive, key=lambda r: order.get(r.consequent, len(order))):
        groups.setdefault(record.consequent, []).append(record)

    header = ["id", "predictor", "applications", "successes", "merit", "demerit"]
    rows = {r.id: _predictor_row(r) for r in alive}
    widths = [max(len(row[column]) for row in [header, *rows.values()]) for column in range(len(header))]
    excess = 0 if width is None else sum(widths) + 2 * len(widths) - width
    if excess > 0:
        widths[1] = max(widths[1] - excess, len(header[1]))
        for row in rows.values():
            if len(row[1]) > widths[1]:
                row[1] = row[1][: widths[1] - 1] + "…"

    def format_row(row: Sequence[str]) -> str:
        cells = [row[0].rjust(widths[0]), row[1].ljust(widths[1])]
        cells += [cell.rjust(width) for cell, width in zip(row[2:], widths[2:], strict=True)]
        return "  " + "  ".join(cells)

    lines = [format_row(header)]
    for consequent, records in groups.items():
        lines.append(consequent)
        lines.extend(format_row(rows[r.id]) for r in records)
    return "\n".join(lines)


def _predictor_row(record: PredictorRecord) -> list[str]:
    """The cells of one predictor in the table: id, text, counts, merit and demerit."""
    return [
        str(record.id),
        record.text,
        str(record.applications),
        str(record.successes),
        f"{record.merit:.3f}",
        f"{record.demerit:.3f}",
    ]


def accuracy(trials: Sequence[TrialRecord]) -> float | None:
    """Correct / (correct + incorrect) over the scored trials among these (a correction trial is not scored,
    §4.1); None when none was correct or incorrect."""
    outcomes = Counter(trial.outcome for trial in trials if not trial.correction)
    judged = outcomes["correct"] + outcomes["incorrect"]
    return outcomes["correct"] / judged if judged else None


def _ratio(correct: int, incorrect: int) -> float | None:
    """Correct / (correct + incorrect), or None when both are zero."""
    return correct / (correct + incorrect) if correct + incorrect else None


def summary(trace: Trace) -> dict[str, Any]:
    """The run in figures: identity, and per stage trials, steps, reinforcers, outcomes and accuracy.

    A stage still running when the trace ends (a killed run) is counted from its trial and step records.
    """
    run = trace.run_metadata
    seed_text = run.get("seed")
    try:
        seed = int(seed_text) if seed_text is not None else None
    except ValueError:
        seed = None
    stages: list[dict[str, Any]] = []
    detection = detection_specs(trace.attachments)
    for stage, measures in zip(trace.stages, stage_measures(trace.stages, trace.measures), strict=True):
        # every trial of the stage, for the outcomes by variable (the trials' chunks, never the steps')
        everything = _last_trials(trace, stage.stage, stage.start, stage.t, None)
        trials = [trial for trial in everything if not trial.correction][-LAST_TRIALS:]  # the last scored
        stages.append(
            _analysed(
                {
                    "name": stage.stage,
                    "reason": stage.reason,
                    "trials": stage.trials,
                    "steps": stage.steps,
                    "reinforcers": stage.reinforcers,
                    "correct": stage.correct,
                    "incorrect": stage.incorrect,
                    "omissions": stage.omissions,
                    "corrections": stage.corrections,
                    "accuracy": _ratio(stage.correct, stage.incorrect),
                    "accuracy_last_20": accuracy(trials),
                },
                measures,
                everything,
                detection.get(stage.stage),
            )
        )
    stages.extend(_running_stages(trace, detection))
    created = [record for record in trace.predictors if record.event == "created"]
    return {
        "protocol": run.get("protocol"),
        "seed": seed,
        "subject": run.get("subject"),
        "complete": trace.complete,
        "steps": trace.run.steps if trace.run is not None else len(trace.steps),
        "stages": stages,
        "predictors_created": {
            "total": len(created),
            "by_consequent": dict(Counter(record.consequent for record in created)),
        },
        "predictors_final": [record.text for record in predictors_alive(trace)],
        "matching": matching(trace.measures),
    }


def _analysed(
    entry: dict[str, Any],
    measures: MeasuresRecord | None,
    trials: Sequence[TrialRecord],
    detection: tuple[str, str] | None,
) -> dict[str, Any]:
    """A summary's stage entry with its response measures, outcomes by trial variable and detection table."""
    entry["measures"] = None if measures is None else measures_entry(measures)
    entry["by_variable"] = by_variable(trials) if trials else {}
    entry["detection"] = None if detection is None or not trials else detection_table(trials, *detection)
    return entry


def _running_stages(trace: Trace, detection: dict[str, tuple[str, str]]) -> list[dict[str, Any]]:
    """Entries for the steps after the last StageRecord: a stage that had not ended when the trace did.

    The steps are counted as they stream by (one chunk at a time through the index), not kept.
    """
    last_end = trace.stages[-1].t if trace.stages else -1
    if isinstance(trace.steps, list):
        tail: Iterable[StepRecord] = (step for step in trace.steps if step.t > last_end)
    else:
        tail = trace.steps.iter_between(last_end + 1, _END)
    runs: list[_Run] = []
    for step in tail:
        if runs and runs[-1].name == step.stage:
            run = runs[-1]
            run.last = step.t
            run.steps += 1
            run.reinforcers += len(step.received)
        else:
            runs.append(_Run(step.stage, step.t, step.t, 1, len(step.received)))
    entries = []
    for run in runs:
        trials = _last_trials(trace, run.name, run.first, run.last, None)
        scored = [trial for trial in trials if not trial.correction]
        outcomes = Counter(trial.outcome for trial in scored)
        entries.append(
            _analysed(
                {
                    "name": run.name,
                    "reason": "running",
                    "trials": len(trials),
                    "steps": run.steps,
                    "reinforcers": run.reinforcers,
                    "correct": outcomes["correct"],
                    "incorrect": outcomes["incorrect"],
                    "omissions": outcomes["omission"],
                    "corrections": len(trials) - len(scored),
                    "accuracy": accuracy(scored),
                    "accuracy_last_20": accuracy(scored[-LAST_TRIALS:]),
                },
                None,
                trials,
                detection.get(run.name),
            )
        )
    return entries


@dataclass
class _Run:
    """Consecutive steps of one stage after the last StageRecord, counted."""

    name: str
    first: int
    last: int
    steps: int
    reinforcers: int


def _last_trials(
    trace: Trace, stage: str, first: int, last: int, count: int | None, *, scored: bool = False
) -> list[TrialRecord]:
    """The last ``count`` (or all) trials of ``stage`` that ended in steps ``first`` to ``last`` (only the
    scored ones, not correction trials, with ``scored``).

    Through the index, only the chunks of trials needed are read, from the end backwards.
    """

    def keep(trial: TrialRecord) -> bool:
        return trial.stage == stage and not (scored and trial.correction)

    if isinstance(trace.trials, list):
        found = [trial for trial in trace.trials if keep(trial) and first <= trial.t <= last]
        return found if count is None else found[-count:] if count else []
    if count is None:
        return [trial for trial in trace.trials.between(first, last) if keep(trial)]
    return trace.trials.last_between(first, last, count, keep)


def last_scored_trials(trace: Trace, stage: str, count: int = LAST_TRIALS) -> list[TrialRecord]:
    """The last ``count`` scored trials of ``stage`` over the whole run (a stage gone back to has several
    entries): the trials its last-20 accuracy is judged on, correction trials (§4.1) left out."""
    if isinstance(trace.trials, list):
        return (
            [trial for trial in trace.trials if trial.stage == stage and not trial.correction][-count:] if count else []
        )
    last_end = trace.stages[-1].t if trace.stages else -1
    found = _last_trials(trace, stage, last_end + 1, _END, count, scored=True)  # a stage still running at the end
    for entry in reversed(trace.stages):
        if len(found) >= count:
            break
        if entry.stage == stage:
            found[:0] = _last_trials(trace, stage, entry.start, entry.t, count - len(found), scored=True)
    return found[-count:] if count else []


_END = 2**62
"""A step after every step of any trace."""


def _fraction(value: float | None) -> str:
    """An accuracy to three decimals, or ``-`` when there is none."""
    return "-" if value is None else f"{value:.3f}"


def summary_table(summary: dict[str, Any]) -> str:
    """The summary as plain aligned text: a line on the run, one row per stage, a line on predictors."""
    identity = [
        f"protocol {summary.get('protocol') or '?'}",
        f"seed {summary.get('seed') if summary.get('seed') is not None else '?'}",
        f"subject {summary.get('subject') or '?'}",
        f"steps {summary.get('steps', 0)}",
        "complete" if summary.get("complete") else "incomplete",
    ]
    lines = ["   ".join(identity)]
    counted = ["trials", "steps", "reinforcers", "correct", "incorrect", "omissions"]
    if any(stage.get("corrections") for stage in summary.get("stages", [])):
        counted.append("corrections")  # correction trials, not scored (§4.1): shown only where there are some
    header = ["stage", "ended", *counted, "accuracy", f"last {LAST_TRIALS}"]
    rows = [
        [
            str(stage["name"]),
            str(stage.get("reason") or ""),
            *(str(stage.get(key, 0)) for key in counted),
            _fraction(stage["accuracy"]),
            _fraction(stage["accuracy_last_20"]),
        ]
        for stage in summary.get("stages", [])
    ]
    if rows:
        widths = [max(len(row[column]) for row in [header, *rows]) for column in range(len(header))]
        for row in [header, *rows]:
            cells = [row[0].ljust(widths[0]), row[1].ljust(widths[1])]
            cells += [cell.rjust(width) for cell, width in zip(row[2:], widths[2:], strict=True)]
            lines.append("  ".join(cells))
    else:
        lines.append("(no stages)")
    lines.extend(_analysis_lines(summary))
    created = summary.get("predictors_created", {"total": 0, "by_consequent": {}})
    by_consequent = ", ".join(f"{name} {count}" for name, count in created["by_consequent"].items())
    final = len(summary.get("predictors_final", []))
    detail = f" ({by_consequent})" if by_consequent else ""
    lines.append(f"predictors: {created['total']} created{detail}, {final} alive at the end")
    return "\n".join(lines)


def _number(value: float | None, digits: int = 2) -> str:
    """A figure to ``digits`` decimals (integers as they are), or ``-``."""
    if value is None:
        return "-"
    return str(int(value)) if float(value).is_integer() else f"{value:.{digits}f}"


def measures_line(measures: dict[str, Any]) -> str:
    """One stage's response measures in a line: responses, rate, PRP, IRT quartiles, run rate, breakpoint."""
    responses = ", ".join(f"{name} {count}" for name, count in measures["responses"].items()) or "none counted"
    parts = [
        f"responses {responses}",
        f"rate {_number(measures['response_rate'])}/100 steps",
        f"PRP {_number(measures['post_reinforcement_pause'])}",
    ]
    irt = measures.get("irt")
    if irt is not None:
        parts.append(f"IRT {_number(irt['median'])} ({_number(irt['q1'])}-{_number(irt['q3'])}, n {irt['n']})")
    else:
        parts.append("IRT -")
    parts.append(f"run rate {_number(measures['run_rate'], 3)}/step")
    if measures.get("breakpoint") is not None:
        parts.append(f"breakpoint {measures['breakpoint']}")
    return "; ".join(parts)


def _analysis_lines(summary: dict[str, Any]) -> list[str]:
    """The measures line of each stage (with its components and detection table), and the matching fit."""
    lines: list[str] = []
    for stage in summary.get("stages", []):
        measures = stage.get("measures")
        if measures is not None:
            lines.append(f"{stage['name']}: {measures_line(measures)}")
            for component in measures.get("components", []):
                lines.append(
                    f"  component {component['component']} {component['schedule']}: {component['steps']} steps, "
                    f"{component['responses']} responses ({_number(component['response_rate'])}/100 steps), "
                    f"{component['reinforcers']} reinforcers, PRP {_number(component['post_reinforcement_pause'])}"
                )
        detection = stage.get("detection")
        if detection is not None:
            lines.append(
                f"{stage['name']}: detection {detection['variable']} = {detection['signal']}: "
                f"hits {detection['hits']}, misses {detection['misses']}, false alarms {detection['false_alarms']}, "
                f"correct rejections {detection['correct_rejections']}; H {_fraction(detection['hit_rate'])}, "
                f"F {_fraction(detection['false_alarm_rate'])}, d' {detection['d_prime']:.2f}"
            )
    fit = (summary.get("matching") or {}).get("fit")
    if fit is not None:
        lines.append(
            f"matching over {fit['stages']} stages: a {fit['a']:.3f}, b {fit['b']:.3f}, r2 {_number(fit['r2'], 3)}"
        )
    return lines
