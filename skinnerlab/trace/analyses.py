"""The analyses schedules are read by, from a run's records: per-stage response measures, the matching
law across concurrent stages, outcomes by trial variable, and a signal-detection table with d'.

Everything here reads the few event records (``/measures``, ``/stage``, ``/trial``) and the resolved
protocol attached to the trace, never the steps, so it stays fast on a run of a million steps.

- Matching (Baum 1974): for each stage whose measures have exactly two operanda with responses and
  reinforcers on both, the response ratio B1/B2 and the reinforcer ratio R1/R2 (operanda in the
  protocol's order); over two or more such stages, the least-squares fit of the generalised matching
  law log(B1/B2) = a log(R1/R2) + log b (base-10 logarithms, as the literature plots them): the
  sensitivity ``a``, the bias ``b`` (and ``log_b``) and the ``r2`` of the fit. Reinforcers here are
  those each operandum's schedule set up.
- Detection (Green & Swets 1966; Macmillan & Creelman 2005): for a stage with ``detection:
  {variable, signal}``, a trial whose variable has the signal value is a signal trial (correct: hit;
  incorrect or omission: miss), any other a noise trial (incorrect: false alarm; correct or omission:
  correct rejection). Rates and d' = z(H) - z(F) use the log-linear correction (Hautus 1995):
  H = (hits + 0.5) / (signal trials + 1), F = (false alarms + 0.5) / (noise trials + 1), so d' is
  finite when a rate would be 0 or 1; the uncorrected rates are reported beside them.
"""

from __future__ import annotations

import json
import math
from collections.abc import Iterable, Iterator, Mapping, Sequence
from statistics import NormalDist
from typing import TYPE_CHECKING, Any

from skinnerlab.records import MeasuresRecord, StageRecord, StepRecord, TrialRecord

if TYPE_CHECKING:
    from skinnerlab.trace.indexed import TraceLike

__all__ = [
    "by_variable",
    "d_prime",
    "detection_specs",
    "detection_table",
    "matching",
    "matching_fit",
    "measures_entry",
    "response_steps",
    "stage_measures",
]

OUTCOMES = ("correct", "incorrect", "omission")
"""A trial's outcomes, as counted by variable value."""


def measures_entry(record: MeasuresRecord) -> dict[str, Any]:
    """A stage's measures as plain values, for the summary's JSON."""
    return {
        "responses": dict(record.responses),
        "reinforcers": record.reinforcers,
        "reinforced": dict(record.reinforced),
        "response_rate": record.response_rate,
        "post_reinforcement_pause": record.post_reinforcement_pause,
        "irt": None if record.irt is None else dict(record.irt),
        "run_rate": record.run_rate,
        "breakpoint": record.breakpoint,
        "components": [dict(component) for component in record.components],
    }


def stage_measures(stages: Sequence[StageRecord], measures: Iterable[MeasuresRecord]) -> list[MeasuresRecord | None]:
    """Each stage record's measures (the one written with it: same stage, start and end), or None."""
    found = {(record.stage, record.start, record.t): record for record in measures}
    return [found.get((stage.stage, stage.start, stage.t)) for stage in stages]


def _pair(record: MeasuresRecord) -> tuple[list[str], list[int], list[int]] | None:
    """The two operanda, their responses and their reinforcers, when both have some of each."""
    if len(record.responses) != 2:
        return None
    operanda = list(record.responses)
    responses = [record.responses[o] for o in operanda]
    reinforced = [record.reinforced.get(o, 0) for o in operanda]
    if min(responses) <= 0 or min(reinforced) <= 0:
        return None
    return operanda, responses, reinforced


def matching_fit(points: Sequence[tuple[float, float]]) -> dict[str, Any] | None:
    """Least-squares fit of log10(B1/B2) = a log10(R1/R2) + log10 b over ``(R1/R2, B1/B2)`` points (Baum 1974).

    None with fewer than two points or when every reinforcer ratio is the same (no slope to fit).
    """
    if len(points) < 2:
        return None
    xs = [math.log10(r) for r, _ in points]
    ys = [math.log10(b) for _, b in points]
    n = len(points)
    mean_x, mean_y = sum(xs) / n, sum(ys) / n
    sxx = sum((x - mean_x) ** 2 for x in xs)
    if sxx == 0:
        return None
    sxy = sum((x - mean_x) * (y - mean_y) for x, y in zip(xs, ys, strict=True))
    a = sxy / sxx
    log_b = mean_y - a * mean_x
    ss_total = sum((y - mean_y) ** 2 for y in ys)
    ss_residual = sum((y - (a * x + log_b)) ** 2 for x, y in zip(xs, ys, strict=True))
    r2 = 1 - ss_residual / ss_total if ss_total > 0 else None
    return {"a": a, "log_b": log_b, "b": 10**log_b, "r2": r2, "stages": n}


def matching(measures: Iterable[MeasuresRecord]) -> dict[str, Any]:
    """Response and reinforcer ratios per two-operandum stage, and the generalised matching law fitted across them."""
    stages: list[dict[str, Any]] = []
    points: list[tuple[float, float]] = []
    for record in measures:
        pair = _pair(record)
        if pair is None:
            continue
        operanda, responses, reinforced = pair
        response_ratio, reinforcer_ratio = responses[0] / responses[1], reinforced[0] / reinforced[1]
        points.append((reinforcer_ratio, response_ratio))
        stages.append(
            {
                "stage": record.stage,
                "index": record.index,
                "operanda": operanda,
                "responses": responses,
                "reinforcers": reinforced,
                "response_ratio": response_ratio,
                "reinforcer_ratio": reinforcer_ratio,
            }
        )
    return {"stages": stages, "fit": matching_fit(points)}


def by_variable(trials: Iterable[TrialRecord]) -> dict[str, dict[str, dict[str, int]]]:
    """Outcome counts of the scored trials among these (correction trials left out, §4.1) by each trial
    variable's value: ``{variable: {value: {outcome: n}}}``."""
    table: dict[str, dict[str, dict[str, int]]] = {}
    for trial in trials:
        if trial.correction:
            continue
        outcome = trial.outcome if trial.outcome is not None else "omission"
        for variable, value in trial.variables.items():
            counts = table.setdefault(variable, {}).setdefault(value, dict.fromkeys(OUTCOMES, 0))
            counts[outcome] += 1
    return {variable: dict(sorted(values.items())) for variable, values in sorted(table.items())}


def d_prime(hits: int, misses: int, false_alarms: int, correct_rejections: int) -> float:
    """d' = z(H) - z(F) with the log-linear correction (Hautus 1995): 0.5 added to each count of a rate's
    numerator and 1 to its denominator, so that it is finite even with no false alarms."""
    z = NormalDist().inv_cdf
    hit_rate = (hits + 0.5) / (hits + misses + 1)
    false_alarm_rate = (false_alarms + 0.5) / (false_alarms + correct_rejections + 1)
    return z(hit_rate) - z(false_alarm_rate)


def detection_table(trials: Iterable[TrialRecord], variable: str, signal: str) -> dict[str, Any]:
    """Hits, misses, false alarms and correct rejections of the scored trials among these (correction trials
    left out), their rates and d' (see the module)."""
    hits = misses = false_alarms = rejections = 0
    for trial in trials:
        value = trial.variables.get(variable)
        if value is None or trial.correction:
            continue
        if value == signal:
            if trial.outcome == "correct":
                hits += 1
            else:
                misses += 1
        elif trial.outcome == "incorrect":
            false_alarms += 1
        else:
            rejections += 1
    signals, noises = hits + misses, false_alarms + rejections
    return {
        "variable": variable,
        "signal": signal,
        "hits": hits,
        "misses": misses,
        "false_alarms": false_alarms,
        "correct_rejections": rejections,
        "hit_rate": hits / signals if signals else None,
        "false_alarm_rate": false_alarms / noises if noises else None,
        "d_prime": d_prime(hits, misses, false_alarms, rejections),
    }


def detection_specs(attachments: Mapping[str, bytes]) -> dict[str, tuple[str, str]]:
    """Each stage's ``detection: {variable, signal}`` by stage name, from the resolved protocol in the trace."""
    resolved = attachments.get("protocol.resolved.json")
    if resolved is None:
        return {}
    try:
        stages = json.loads(resolved)["stages"]
        found: dict[str, tuple[str, str]] = {}
        for stage in stages:
            detection = stage.get("detection")
            if detection:
                found[str(stage["name"])] = (str(detection["variable"]), str(detection["signal"]))
        return found
    except (ValueError, KeyError, TypeError, AttributeError):
        return {}


def response_steps(trace: TraceLike, *, stage: str | None = None) -> Iterator[tuple[StepRecord, int | None]]:
    """Each response step with its inter-response time (None for the first of a stage entry), as the tally
    counts them: an action on one of the stage's operanda as its measures name them (for a stage without
    measures, any action but a move), all operanda pooled, timed from the stage's first response.
    ``stage`` keeps only that stage's. The steps stream from disk."""
    counted: dict[str, set[str]] = {}
    for record in trace.measures:
        counted.setdefault(record.stage, set()).update(record.responses)
    previous: int | None = None
    current: str | None = None
    operanda: set[str] | None = None
    for step in trace.steps:
        if step.stage != current:
            current, previous, operanda = step.stage, None, counted.get(step.stage)
        action = step.action
        if action is None or (stage is not None and step.stage != stage):
            continue
        if action not in operanda if operanda is not None else action.startswith("GOTO("):
            continue
        yield step, None if previous is None else step.t - previous
        previous = step.t
