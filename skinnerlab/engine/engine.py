"""The engine: one run of a protocol, stepped from outside, and :func:`simulate`, which steps it to the end.

One run: the trainer starts the first stage; then each step the box says what the subject
perceives and may do, the subject acts, the step is recorded, and the trainer and the box apply
what the action, the percepts and the timers cause. :class:`Engine` holds that loop's state and
runs one step per :meth:`Engine.step`, in Gymnasium's reset/step shape, so a Gymnasium adapter or
a live trainer drives the very loop :func:`simulate` drives. All randomness comes from generators
seeded by the run's one seed (the box's and the subject's streams are separate, so the same seed
gives the same trial sequence whatever subject runs). No I/O and no waiting: records go to a sink.
"""

from __future__ import annotations

import random
from collections.abc import Callable
from dataclasses import dataclass, field
from typing import NamedTuple, cast

from skinnerlab.box.simulator import BoxSimulator, Glimpse
from skinnerlab.engine.sink import RecordSink
from skinnerlab.engine.trainer import Trainer
from skinnerlab.errors import SubjectError, did_you_mean
from skinnerlab.language.predicate import Predicate
from skinnerlab.protocol.model import Box, Protocol
from skinnerlab.records import Chosen, Record, RunEnd, RunRecord, StageEnd, StageRecord, StepRecord
from skinnerlab.subjects import Decision, Observation, Subject, SubjectContext, create_subject

__all__ = ["Engine", "RunEnding", "StepOutcome", "SubjectError", "generator", "simulate", "subject_context"]


def generator(seed: int, stream: str) -> random.Random:
    """The seeded generator of one stream (``box``, ``subject``) of a run."""
    return random.Random(f"skinnerlab/{seed}/{stream}")


def subject_context(box: Box) -> SubjectContext:
    """What a subject may know of a box before the run: innate reinforcers, repertoire, percepts."""
    return SubjectContext(
        primary_reinforcers=frozenset(p for p, r in box.reinforcers.items() if r.primary),
        actions=tuple(box.action_predicates()),
        percepts=frozenset(box.percept_predicates()),
        rewards={p: r.reward for p, r in box.reinforcers.items() if r.primary},
    )


@dataclass(slots=True)
class RunEnding:
    """How a run ended: why, after how many steps, and each stage's figures."""

    reason: RunEnd
    steps: int
    stages: list[StageRecord] = field(default_factory=list)
    stages_completed: int = 0


class StepOutcome(NamedTuple):
    """What one :meth:`Engine.step` did."""

    record: StepRecord | None  # the step's record; None when a script ran out instead of acting
    ended: list[Record]  # the trial and stage records of what ended at this step (the trainer's)
    ending: RunEnding | None  # how the run ended, when it ended with this step

    @property
    def done(self) -> bool:
        """Whether the run is over (the last stage ended, ``max_steps``, a script ran out)."""
        return self.ending is not None


_outcome = tuple.__new__

#: The one glimpse there is before a run's first observation.
_UNSEEN = Glimpse((), (), ())
_NONE: frozenset[Predicate] = frozenset()

_TEXTS: dict[tuple[Predicate, ...], list[str]] = {}
"""The texts of tuples of predicates written in step records, by tuple: a box shows the same few
tuples of percepts and actions step after step. Cleared when it reaches :data:`_TEXTS_KEPT`."""
_TEXTS_KEPT = 4096


def _texts(predicates: tuple[Predicate, ...]) -> list[str]:
    """The texts of ``predicates``, as a new list (a record owns its lists). Looking a tuple up costs
    C calls only (predicates hash in C, and interned ones compare by identity first); printing its
    predicates anew cost a Python ``__str__`` call each."""
    texts = _TEXTS.get(predicates)
    if texts is None:
        if len(_TEXTS) >= _TEXTS_KEPT:
            _TEXTS.clear()
        texts = _TEXTS[predicates] = [str(predicate) for predicate in predicates]
    return texts.copy()


def _implied(decision: Decision, external: bool) -> Chosen:
    """How a decision that does not say so was chosen: from outside, or what its predictor fields imply."""
    if decision.action is None:
        return "idle"
    if external:
        return "external"
    if decision.requested_by is not None:
        return "request"
    return "clueless" if decision.predictor is None else "predictor"


class Engine:
    """One run of ``protocol`` with ``subject`` (default: the protocol's), stepped from outside.

    ``engine.reset()`` starts a run (again, with the same ``seed`` or a new one); each
    ``engine.step()`` runs one step and returns a :class:`StepOutcome`; after the step that ends
    the run, ``engine.done`` is true and ``engine.ending`` says why and how it went.
    ``engine.run()`` steps it to the end (what :func:`simulate` does). Every record
    goes to ``sink``. ``max_steps`` replaces the protocol's limit, up or down; without it the
    protocol's applies. A subject the engine makes is made again, from the seed, at each reset;
    one the caller passes is used as it is. ``box``, ``trainer`` and ``subject`` are the run's,
    from its reset on (the devices and the subject's place; the stage, trial and phase).

    Between steps, from outside (a Gymnasium adapter, a live trainer; the engine never waits):

    - :attr:`observation` is what the subject has at the coming step: its percepts, the actions
      available and the primary reinforcers received (a reward's source);
    - ``step(Decision(action))`` takes that step's action from outside instead of asking the
      subject (the subject is not asked at that step; ``Decision(None)`` does nothing); an engine
      driven wholly from outside is given a subject that is never asked, so that no learner the
      protocol names is made or snapshotted;
    - :meth:`set_device` sets a device before the coming step is observed (a trainer's button
      pressed by hand, a toy presented), and :meth:`end` ends the run now (a quit), closing its
      records as a Ctrl-C does. The trainer's own choices (moving to the next stage, a stage left
      to a person) are :class:`~skinnerlab.engine.trainer.Trainer`'s, reached as ``engine.trainer``;
      :class:`~skinnerlab.engine.manual.ManualTrainer` presses these keys for a person and records each.
    """

    box: BoxSimulator
    trainer: Trainer
    subject: Subject

    def __init__(
        self,
        protocol: Protocol,
        sink: RecordSink,
        *,
        seed: int = 0,
        subject: Subject | None = None,
        max_steps: int | None = None,
    ) -> None:
        self.protocol = protocol
        self.sink = sink
        self.seed = seed
        self.max_steps = max_steps if max_steps is not None else protocol.max_steps  # the caller's request wins
        self.t = 0  # the coming step
        self.ending: RunEnding | None = None
        self._given_subject = subject
        self._started = False
        self._running = False  # between a reset and the run's end
        self._closing = False  # set once the run's closing records are being written
        self._recorded = -1  # the last step whose StepRecord was (being) written
        self._stages: list[StageRecord] = []
        self._ended: list[Record] = []  # what the trainer ended at the last step
        self._glimpse = _UNSEEN  # what the box showed at the coming step, once observed
        self._observation: Observation | None = None  # None until the coming step is observed

    # -- the run, in Gymnasium's shape ----------------------------------------------------------

    @property
    def done(self) -> bool:
        """Whether the run has ended (call :meth:`reset` to start another)."""
        return self.ending is not None

    def reset(self, *, seed: int | None = None) -> None:
        """Start a run (with ``seed``, else the engine's): a new box and trainer, the first stage begun.

        The records go on to the same sink; a run that had not ended gets no closing records
        (call :meth:`end` first for those).
        """
        if seed is not None:
            self.seed = seed
        protocol = self.protocol
        self.box = box = BoxSimulator(protocol.box)
        self.trainer = trainer = Trainer(
            protocol, generator(self.seed, "box"), schedule_rng=generator(self.seed, "schedule")
        )
        if self._given_subject is None:
            self.subject = create_subject(
                protocol.subject, subject_context(protocol.box), generator(self.seed, "subject")
            )
        else:
            self.subject = self._given_subject
        self.t = 0
        self.ending = None
        self._started = True
        self._running = True
        self._closing = False
        self._recorded = -1
        self._stages = []
        self._ended = []
        self._glimpse = _UNSEEN
        self._observation = None
        assignments: list[tuple[str, str]] = []
        for record in trainer.begin(box.situation, assignments):
            self.sink.write(record)
        box.set_devices(assignments)
        self._close_if_over()

    def step(self, decision: Decision | None = None) -> StepOutcome:
        """Run one step: observe, act (the subject, or ``decision`` given from outside), record, advance.

        Raises :class:`SubjectError` if the action is not available (the step is not taken: it may be
        taken again with another decision), and ``RuntimeError`` before :meth:`reset` or after the
        run has ended, as Gymnasium's ``ResetNeeded`` does.
        """
        record = self._step(decision)
        return _outcome(StepOutcome, (record, self._ended, self.ending))  # its __new__, without the Python call

    def _step(self, decision: Decision | None) -> StepRecord | None:
        """The step itself: :meth:`step` without its outcome (which :meth:`run` does not need)."""
        if not self._running:
            raise RuntimeError(self._reset_needed("call Engine.step()"))
        t = self.t
        observation = self._observation
        if observation is None:
            observation = self._observe()
        glimpse = self._glimpse
        available = glimpse.available
        subject = self.subject
        external = decision is not None
        if decision is None:
            decision = subject.act(observation)
        if decision.stop:
            self._ended = []
            self._close("script")
            return None
        action = decision.action
        # the set first: a tuple's "in" calls a predicate's Python __eq__ on each one before it
        if action is not None and action not in glimpse.offered and action not in available:
            chooser = "the decision given to Engine.step" if external else f"the {self._subject_name()} subject"
            raise SubjectError(
                f"step {t}: {chooser} chose {action}, which is not available "
                f"(available: {', '.join(map(str, available)) or 'none'})"
            )
        self._observation = None  # taken: a refused decision above leaves the step to be taken again
        box, trainer, write = self.box, self.trainer, self.sink.write
        situation = box.situation
        situation.action = action
        self._recorded = t  # set first: a Ctrl-C during the write must not close the run before t
        internal = decision.internal
        stage, trial, phase = trainer.place()
        record = StepRecord.unchecked(  # every field, in order: its __dict__ as it stands
            {
                "t": t,
                "stage": stage,
                "trial": trial,
                "phase": phase,
                "internal": _texts(internal) if internal else [],
                "percepts": list(glimpse.percept_texts),  # the record's own lists and dictionary
                "available": list(glimpse.available_texts),
                "action": None if action is None else str(action),
                "predictor": decision.predictor,
                "requested_by": decision.requested_by,
                "chosen": decision.chosen or _implied(decision, external),
                "devices": box.devices.copy(),
                "received": list(glimpse.received_texts),
            }
        )
        write(record)
        for event in subject.events():
            write(event)
        assignments: list[tuple[str, str]] = []
        ended = trainer.end_of_step(t, situation, assignments, len(observation.reinforcers))
        for ended_record in ended:
            write(ended_record)
            if isinstance(ended_record, StageRecord):
                self._stages.append(ended_record)
                for snapshot in subject.snapshot(t):
                    write(snapshot)
        self._ended = ended
        box.advance(assignments, action)
        self.t = t = t + 1
        if trainer.finished or (self.max_steps is not None and t >= self.max_steps):
            self._close_if_over()
        return record

    def run(self, between: Callable[[], None] | None = None) -> RunEnding:
        """Step the run to its end, as Mesa's ``Model.run_model`` does; a Ctrl-C ends it (:meth:`end`).

        ``between`` is called before each step (a person's recorded presses, replayed: it may set
        devices, ask for the next stage, or end the run). A Ctrl-C that comes while the closing
        records are being written is not caught: the run is then left unclosed, as it always was.
        """
        if not self._started:
            raise RuntimeError(self._reset_needed("call Engine.run()"))
        step = self._step  # the step without a StepOutcome each time
        try:
            if between is None:
                while self._running:
                    step(None)
            else:
                while self._running:
                    between()
                    if self._running:
                        step(None)
        except KeyboardInterrupt:
            if self._closing:
                raise
            self.end()
        assert self.ending is not None
        return self.ending

    def end(self) -> RunEnding:
        """End the run now, as a Ctrl-C does (reason ``interrupted``): the open trial and stage get
        their records and a RunRecord is written, so the trace is complete. A run already ended
        keeps its ending."""
        if self.ending is not None:
            return self.ending
        if not self._running:  # before a reset, or its closing records failed half-way
            raise RuntimeError(self._reset_needed("call Engine.end()"))
        return self._close("interrupted")

    # -- between steps --------------------------------------------------------------------------

    @property
    def observation(self) -> Observation:
        """What the subject has at the coming step: percepts, available actions, primary reinforcers
        received. The box is observed when this is first read (or by :meth:`step`), once a step."""
        if not self._running:
            raise RuntimeError(self._reset_needed("read Engine.observation"))
        observation = self._observation
        return observation if observation is not None else self._observe()

    def set_device(self, device: str, state: str) -> None:
        """Set ``device`` to ``state`` between steps, as a trial's entry effects are: no time passes.

        The coming step sees it: in its percepts and available actions, and a reinforcer whose
        ``when`` it makes hold is received at that step if its delay is 0 (a trainer's press at
        step t is received at t+1, §4.2). A stage's extinction does not withhold it. It must come
        before the coming step is observed (before :attr:`observation` is read).
        """
        if not self._running:
            raise RuntimeError(self._reset_needed("call Engine.set_device()"))
        if self._observation is not None:
            raise RuntimeError(f"step {self.t} is already observed: set devices before reading Engine.observation")
        devices = self.protocol.box.devices
        if device not in devices:
            raise ValueError(f"the box has no device '{device}'" + did_you_mean(device, devices))
        states = devices[device].states
        if state not in states:
            raise ValueError(f"device '{device}' has no state '{state}' (states: {', '.join(states)})")
        self.box.set_devices([(device, state)])

    # -- inside -----------------------------------------------------------------------------------

    def _observe(self) -> Observation:
        """Observe the box at the coming step (which uses up the reinforcers received)."""
        glimpse = self.box.observe(self.t, self.trainer.withheld_reinforcers)
        self._glimpse = glimpse
        if glimpse.received:
            primary = self.box.primary_reinforcers
            received = frozenset(r for r in glimpse.received if r in primary)
        else:
            received = _NONE
        observation = Observation(self.t, frozenset(self.box.situation.percepts), glimpse.available, received)
        self._observation = observation
        return observation

    def _close_if_over(self) -> RunEnding | None:
        """Close the run if the last stage has ended or the step limit is reached."""
        if self.trainer.finished:
            return self._close("completed")
        if self.max_steps is not None and self.t >= self.max_steps:
            return self._close("max_steps")
        return None

    def _close(self, reason: RunEnd) -> RunEnding:
        """Write the closing records (the open trial and stage, the predictors, the RunRecord)."""
        self._closing = True
        self._running = False
        t, trainer, write = self.t, self.trainer, self.sink.write
        # The last step that ran: a Ctrl-C between a step's record and the next step must not make
        # the closing records go back in time.
        last = max(t - 1, self._recorded, 0)
        if not trainer.finished:  # so the reason is not "completed", which comes with the trainer finished
            for record in trainer.abort(last, cast(StageEnd, reason)):
                write(record)
                if isinstance(record, StageRecord):
                    self._stages.append(record)
            for snapshot in self.subject.snapshot(last):
                write(snapshot)
        write(RunRecord.model_construct(t=last, reason=reason, steps=t, stages_completed=trainer.stages_completed))
        self.ending = RunEnding(reason, t, self._stages, trainer.stages_completed)
        return self.ending

    def _subject_name(self) -> str:
        return self.subject.kind or type(self.subject).__name__

    def _reset_needed(self, doing: str) -> str:
        """Gymnasium's ``ResetNeeded`` wording, for this engine."""
        if not self._started:
            return f"Cannot {doing} before calling Engine.reset()"
        ending = self.ending
        how = "" if ending is None else f" ({ending.reason} after {ending.steps} steps)"  # None: its close failed
        return f"Cannot {doing} after the run has ended{how} before calling Engine.reset()"


def simulate(
    protocol: Protocol,
    sink: RecordSink,
    *,
    seed: int = 0,
    subject: Subject | None = None,
    max_steps: int | None = None,
    between: Callable[[Engine], None] | None = None,
) -> RunEnding:
    """Run ``protocol`` with ``subject`` (default: the protocol's) and send every record to ``sink``.

    Ends when the last stage ends, at ``max_steps`` (which replaces the protocol's limit, up or
    down; without it, at the protocol's), when a script runs out, or on Ctrl-C; in every case the
    open trial and stage are closed and a RunRecord written, so the trace is complete. ``between``
    is given the engine before each step (a replayed trainer's presses: :mod:`skinnerlab.engine.manual`).
    """
    engine = Engine(protocol, sink, seed=seed, subject=subject, max_steps=max_steps)
    engine.reset()
    return engine.run(None if between is None else lambda: between(engine))
