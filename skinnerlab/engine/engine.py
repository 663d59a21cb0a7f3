"""The engine: drives the box, the trainer and the subject, step by step, and emits records.

One run: the trainer starts the first stage; then each step the box says what the subject
perceives and may do, the subject acts, the step is recorded, and the trainer and the box apply
what the action, the percepts and the timers cause. All randomness comes from generators seeded
by the run's one seed (the box's and the subject's streams are separate, so the same seed gives
the same trial sequence whatever subject runs). No I/O: records go to a sink.
"""

from __future__ import annotations

import random
from dataclasses import dataclass, field

from skinnerlab.box.simulator import BoxSimulator
from skinnerlab.engine.sink import RecordSink
from skinnerlab.engine.trainer import Trainer
from skinnerlab.errors import SubjectError
from skinnerlab.protocol.model import Box, Protocol
from skinnerlab.records import RunRecord, StageRecord, StepRecord
from skinnerlab.subjects import Observation, Subject, SubjectContext, create_subject

__all__ = ["RunEnding", "SubjectError", "generator", "simulate", "subject_context"]


def generator(seed: int, stream: str) -> random.Random:
    """The seeded generator of one stream (``box``, ``subject``) of a run."""
    return random.Random(f"skinnerlab/{seed}/{stream}")


def subject_context(box: Box) -> SubjectContext:
    """What a subject may know of a box before the run: innate reinforcers, repertoire, percepts."""
    return SubjectContext(
        primary_reinforcers=frozenset(p for p, r in box.reinforcers.items() if r.primary),
        actions=tuple(box.action_predicates()),
        percepts=frozenset(box.percept_predicates()),
    )


@dataclass(slots=True)
class RunEnding:
    """How a run ended: why, after how many steps, and each stage's figures."""

    reason: str
    steps: int
    stages: list[StageRecord] = field(default_factory=list)
    stages_completed: int = 0


def simulate(
    protocol: Protocol,
    sink: RecordSink,
    *,
    seed: int = 0,
    subject: Subject | None = None,
    max_steps: int | None = None,
) -> RunEnding:
    """Run ``protocol`` with ``subject`` (default: the protocol's) and send every record to ``sink``.

    Ends when the last stage ends, at ``max_steps`` (which replaces the protocol's limit, up or
    down; without it, at the protocol's), when a script runs out, or on Ctrl-C; in every case the
    open trial and stage are closed and a RunRecord written, so the trace is complete.
    """
    box = BoxSimulator(protocol.box)
    trainer = Trainer(protocol, generator(seed, "box"))
    if subject is None:
        subject = create_subject(protocol.subject, subject_context(protocol.box), generator(seed, "subject"))
    limit = max_steps if max_steps is not None else protocol.max_steps  # the caller's request wins
    primary = box.primary_reinforcers
    situation = box.situation
    write = sink.write
    stages: list[StageRecord] = []
    assignments: list[tuple[str, str]] = []
    trainer.begin(situation, assignments)
    box.set_devices(assignments)
    t = 0
    recorded = -1  # the last step whose StepRecord was (being) written
    reason = "completed"
    try:
        while not trainer.finished:
            if limit is not None and t >= limit:
                reason = "max_steps"
                break
            glimpse = box.observe(t, trainer.withheld_reinforcers)
            received = frozenset(r for r in glimpse.received if r in primary) if glimpse.received else frozenset()
            available = glimpse.available
            decision = subject.act(Observation(t, frozenset(situation.percepts), available, received))
            if decision.stop:
                reason = "script"
                break
            action = decision.action
            if action is not None and action not in available:
                raise SubjectError(
                    f"step {t}: the {subject.kind or type(subject).__name__} subject chose {action}, which is "
                    f"not available (available: {', '.join(map(str, available)) or 'none'})"
                )
            situation.action = action
            recorded = t  # set first: a Ctrl-C during the write must not close the run before t
            write(
                StepRecord.model_construct(
                    t=t,
                    stage=trainer.stage_name,
                    trial=trainer.upcoming_trial,
                    phase=trainer.phase_name,
                    internal=[str(p) for p in decision.internal],
                    percepts=[str(p) for p in glimpse.percepts],
                    available=[str(p) for p in available],
                    action=None if action is None else str(action),
                    predictor=decision.predictor,
                    requested_by=decision.requested_by,
                    devices=box.devices,
                    received=[str(p) for p in glimpse.received],
                )
            )
            for record in subject.events():
                write(record)
            assignments = []
            for record in trainer.end_of_step(t, situation, assignments, len(received)):
                write(record)
                if isinstance(record, StageRecord):
                    stages.append(record)
                    for snapshot in subject.snapshot(t):
                        write(snapshot)
            box.advance(assignments, action)
            t += 1
    except KeyboardInterrupt:
        reason = "interrupted"
    # The last step that ran: a Ctrl-C between a step's record and the next step must not make
    # the closing records go back in time.
    last = max(t - 1, recorded, 0)
    if not trainer.finished:
        for record in trainer.abort(last, reason):
            write(record)
            if isinstance(record, StageRecord):
                stages.append(record)
        for snapshot in subject.snapshot(last):
            write(snapshot)
    write(RunRecord.model_construct(t=last, reason=reason, steps=t, stages_completed=trainer.stages_completed))
    return RunEnding(reason, t, stages, trainer.stages_completed)
