"""The trainer: stages in order, the trials of each, and the trainer's policies (§3.1, §4.1).

It decides when a trial starts and ends, draws its variables (with correction trials against a
side bias), runs the inter-trial interval and its contingencies (``between``:
:mod:`skinnerlab.engine.between_trials`), keeps the stage's phase-schedule machines, delivers free
reinforcers, withholds contingencies in extinction, and ends a stage on its trial count, step limit,
criterion or breakpoint (:mod:`skinnerlab.engine.criterion`) or at a person's word (a manual stage's
"next stage", §4.2), or goes back a stage when the subject stalls. It emits trial and stage records; it
never touches a file.
"""

from __future__ import annotations

import random
from collections import deque
from dataclasses import dataclass, field

from skinnerlab.box.compile import CompiledEffect, Situation, compile_effect
from skinnerlab.engine.between_trials import Between, compile_between
from skinnerlab.engine.criterion import CriterionRun, accuracy
from skinnerlab.engine.free_operant import FreeOperantRun
from skinnerlab.engine.measures import ResponseTally, components_of, operanda_of
from skinnerlab.engine.trial import Machines, TrialPlan, TrialRun, applied, compile_trial, phase_machines
from skinnerlab.engine.variables import VariableDrawer, draw_duration
from skinnerlab.language.predicate import Predicate
from skinnerlab.protocol.model import Protocol, Stage
from skinnerlab.records import MeasuresRecord, Record, StageEnd, StageRecord, TrialRecord

__all__ = ["Trainer", "accuracy"]


@dataclass(slots=True)
class _StageProgress:
    """The running figures of the stage in progress."""

    index: int
    stage: Stage
    start: int
    drawer: VariableDrawer | None
    tally: ResponseTally
    trials: int = 0  # the trials ended in the stage, correction trials included
    scored: list[str | None] = field(default_factory=list)  # the scored trials' outcomes (not correction trials, §4.1)
    choices: deque[str] = field(default_factory=deque)
    steps: int = 0
    reinforcers: int = 0
    free_in: int | None = None
    free_effects: list[CompiledEffect] = field(default_factory=list)
    withheld_devices: frozenset[str] = frozenset()
    withheld_reinforcers: frozenset[Predicate] = frozenset()
    free_operant: FreeOperantRun | None = None  # the stage's schedule, running (a free-operant stage)
    criterion: CriterionRun | None = None
    per_step: CriterionRun | None = None  # the criterion, when part of it is judged every step
    machines: Machines = field(default_factory=dict)  # the schedule machines of its trials' phases
    between: Between | None = None  # its trials' contingencies between trials


class Trainer:
    """Runs a protocol's stages; the engine calls :meth:`begin` once and :meth:`end_of_step` each step."""

    def __init__(self, protocol: Protocol, rng: random.Random, *, schedule_rng: random.Random | None = None) -> None:
        self.protocol = protocol
        self.rng = rng
        self.schedule_rng = schedule_rng  # the run's "schedule" stream: every schedule draws from it
        self._pending: list[Record] = []  # records of a stage's start, returned with what ended before it
        self._held: list[Record] = []  # records of the coming step, returned once it has run
        self._stepped: FreeOperantRun | None = None  # the schedule that ran at the last step
        self.trial: TrialRun | None = None
        self.trial_number = 0  # trials started so far in the run
        self.iti_remaining = 0
        self.finished = False
        self.stages_completed = 0
        self.progress: _StageProgress | None = None
        self._plans: dict[tuple[int, tuple[tuple[str, str], ...], bool], TrialPlan] = {}
        self._reinforcer_names = {str(p): p for p in protocol.box.reinforcers}
        self._iti_bindings: dict[str, str] = {}  # the last trial's variables, for its interval drawn again
        self._stage_effects_from = 0  # where this step's assignments by the stage in progress begin
        self._counted = [(operanda_of(s, protocol.box), components_of(s)) for s in protocol.stages]
        self._by_hand = False  # a person asked for the next stage (§4.2): the stage ends at the next step's end

    # -- what the engine reads each step --------------------------------------------------------

    @property
    def stage_name(self) -> str:
        return self.progress.stage.name if self.progress is not None else self.protocol.stages[-1].name

    @property
    def phase_name(self) -> str | None:
        return self.trial.phase.name if self.trial is not None else None

    @property
    def upcoming_trial(self) -> int:
        """The trial in progress, or the next one between trials."""
        return self.trial.number if self.trial is not None else self.trial_number + 1

    def place(self) -> tuple[str, int, str | None]:
        """:attr:`stage_name`, :attr:`upcoming_trial` and :attr:`phase_name`, in one call: the engine
        and the Gymnasium environment read all three every step."""
        progress, trial = self.progress, self.trial
        stage = progress.stage.name if progress is not None else self.protocol.stages[-1].name
        if trial is not None:
            return stage, trial.number, trial.phase.name
        return stage, self.trial_number + 1, None

    @property
    def free_operant(self) -> FreeOperantRun | None:
        """The free-operant schedule that ran at the last step (its ``reinforced_by``, ``component``,
        ``breakpoint``): that of the stage in progress then, even if that step ended it; None before
        the first step or when that stage has no schedule."""
        return self._stepped

    @property
    def withheld_reinforcers(self) -> frozenset[Predicate]:
        return self.progress.withheld_reinforcers if self.progress is not None else frozenset()

    # -- the run --------------------------------------------------------------------------------

    def end_stage_by_hand(self) -> None:
        """End the stage in progress at the end of the coming step, at a person's word (``skinnerlab train``):
        its open trial ends with it, and its StageRecord's reason is ``criterion`` (the trainer's judgment)."""
        self._by_hand = True

    def begin(self, situation: Situation, assignments: list[tuple[str, str]]) -> list[Record]:
        """Start the first stage (and its first trial) before step 0; returns the records of its start."""
        self._stage_effects_from = len(assignments)
        self._start_stage(0, 0, situation, assignments)
        return self._filtered([], assignments)

    def end_of_step(
        self, t: int, situation: Situation, assignments: list[tuple[str, str]], received: int
    ) -> list[Record]:
        """Advance trials, timers and stages by one step; returns the records of what ended.

        A record of what comes into force at the next step (a schedule's component, a stage's first
        one) is held back until that step has run: a run that ends first (its step limit, a script
        run out, a quit) never had it, and the trace's records stay in the order of their steps.
        """
        records = self._advance(t, situation, assignments, received)
        if not records and not self._held:  # nearly every step: nothing ended, nothing held back
            return records
        held, self._held = self._held, [record for record in records if record.t > t]
        return [*held, *(record for record in records if record.t <= t)] if held or self._held else records

    def _advance(self, t: int, situation: Situation, assignments: list[tuple[str, str]], received: int) -> list[Record]:
        """:meth:`end_of_step` before the records of the next step are held back."""
        progress = self.progress
        if progress is None:
            return []
        records: list[Record] = []
        self._stage_effects_from = len(assignments)
        progress.steps += 1
        progress.reinforcers += received
        if progress.per_step is not None:
            progress.per_step.count(t, situation.action, received)
        component = None
        running = self._stepped = progress.free_operant
        if running is not None:
            in_force = running.component  # the component in force at t, before the schedule steps
            component = running.step(t, situation.action, situation, assignments)
            progress.tally.step(t, situation.action, received, running.reinforced_by, in_force)
        else:
            progress.tally.step(t, situation.action, received)
        if self.trial is not None:
            if self.trial.step(situation, assignments):
                ended = self._end_trial(t)
                records.append(ended)
                if self._stage_over_after_trial(t, situation, assignments, records, judged=not ended.correction):
                    return self._filtered(records, assignments)
        else:  # between trials; the interval also runs on through a stage without trials
            then = progress.between.judge(situation, assignments) if progress.between is not None else None
            if then == "restart":
                assert progress.stage.trial is not None  # between belongs to a trial structure
                interval = progress.stage.trial.inter_trial
                self.iti_remaining = draw_duration(interval, self._schedule_stream(), self._iti_bindings) + 1
            elif then == "start":
                self.iti_remaining = 1
            self.iti_remaining = max(self.iti_remaining - 1, 0)
            if (
                self.iti_remaining <= 0
                and progress.stage.trial is not None
                and not self._out_of_steps(progress)
                and not self._criterion_met(progress)
                and not self._by_hand
            ):
                self._start_trial(t + 1, situation, assignments)
        if progress.free_in is not None:
            progress.free_in -= 1
            if progress.free_in <= 0:
                assignments.extend(applied(progress.free_effects, situation))
                free = progress.stage.free_reinforcement
                assert free is not None  # free_in is set only for a stage with free reinforcement
                progress.free_in = draw_duration(free.every, self.rng, {})
        if progress.per_step is not None and self.progress is progress:
            reason = progress.per_step.judged()
            if reason is not None:
                return self._filtered(self._end_stage_now(t, reason, situation, assignments, records), assignments)
        stage = progress.stage
        if stage.steps is not None and progress.steps >= stage.steps and self.progress is progress:
            self._end_stage_now(t, "steps", situation, assignments, records)
        if self._by_hand and self.progress is progress:
            self._end_stage_now(t, "criterion", situation, assignments, records)
        if component is not None and self.progress is progress:  # not for a stage that ended at t
            records.append(component)
        return self._filtered(records, assignments)

    def _end_stage_now(
        self, t: int, reason: StageEnd, situation: Situation, assignments: list[tuple[str, str]], records: list[Record]
    ) -> list[Record]:
        """End the stage at step ``t`` in the middle of whatever runs: the open trial ends with it."""
        if self.trial is not None:
            assignments.extend(applied(self.trial.plan.at_end, situation))
            records.append(self._end_trial(t))
        records.extend(self._end_stage(t, reason, situation, assignments))
        return records

    def abort(self, t: int, reason: StageEnd) -> list[Record]:
        """End the run now (interrupted, out of steps): the open trial and stage get their records.

        ``t`` is the last step that ran; a trial or stage that was due to start after it (on the
        step the run did not reach) never ran, so it gets no record.
        """
        records: list[Record] = []
        if self.progress is None:
            return records
        if self.trial is not None and self.trial.start <= t:
            records.append(self._end_trial(t))
        if self.progress.start <= t:
            records.append(self._measures_record(t))
            records.append(self._stage_record(t, reason))
        self.progress = None
        self.finished = True
        return records

    # -- trials ---------------------------------------------------------------------------------

    def _start_trial(self, start: int, situation: Situation, assignments: list[tuple[str, str]]) -> None:
        progress = self.progress
        assert progress is not None and progress.drawer is not None
        stage = progress.stage
        assert stage.trial is not None
        correction, forced = self._correction(progress)
        bindings = progress.drawer.draw(forced)
        flags = {"correction": correction}
        key = (progress.index, tuple(bindings.items()), correction)
        plan = self._plans.get(key)
        if plan is None:
            plan = self._plans[key] = compile_trial(stage.trial, bindings, flags, progress.drawer.domains)
        self.trial_number += 1
        self.trial = TrialRun(
            plan,
            bindings,
            correction,
            self.trial_number,
            progress.trials + 1,
            start,
            self.rng,
            machines=progress.machines,
        )
        self.trial.enter(plan.start, assignments, situation)

    def _correction(self, progress: _StageProgress) -> tuple[bool, dict[str, str] | None]:
        """Whether the next trial is a correction trial (§4.1), and the variable it forces."""
        policy = progress.stage.correction
        if policy is None or progress.drawer is None:
            return False, None
        values = sorted(progress.drawer.domains.get(policy.variable, ()))
        if len(values) < 2:
            return False, None
        counts = {value: 0 for value in values}
        for choice in progress.choices:
            if choice in counts:
                counts[choice] += 1
        most, least = max(counts.values()), min(counts.values())
        biased = (least > 0 and most / least > policy.bias_ratio) or (least == 0 and most >= policy.min_choices)
        if not biased:
            return False, None
        if policy.sample == "scheduled":
            return True, None
        neglected = [value for value in values if counts[value] == least]
        return True, {policy.variable: neglected[self.rng.randrange(len(neglected))]}

    def _end_trial(self, t: int) -> TrialRecord:
        trial, progress = self.trial, self.progress
        assert trial is not None and progress is not None
        progress.trials += 1
        if not trial.correction:  # a correction trial offers only the correct choice (§4.1): it is not scored
            progress.scored.append(trial.outcome)
        policy = progress.stage.correction
        if policy is not None and trial.choice is not None:
            progress.choices.append(trial.choice)
            while len(progress.choices) > policy.window:
                progress.choices.popleft()
        self.trial = None
        self._iti_bindings = trial.bindings
        spec = progress.stage.trial
        self.iti_remaining = draw_duration(spec.inter_trial, self.rng, trial.bindings) if spec is not None else 0
        return TrialRecord.model_construct(
            t=t,
            stage=progress.stage.name,
            trial=trial.number,
            index=trial.index,
            start=trial.start,
            outcome=trial.outcome,
            choice=trial.choice,
            correction=trial.correction,
            variables=dict(trial.bindings),
        )

    # -- stages ---------------------------------------------------------------------------------

    def _stage_over_after_trial(
        self, t: int, situation: Situation, assignments: list[tuple[str, str]], records: list[Record], *, judged: bool
    ) -> bool:
        """After a trial: end the stage (count, criterion) or go back (regress); else maybe start the next.
        A trial not ``judged`` (a correction trial) changes neither the criterion nor regress."""
        progress = self.progress
        assert progress is not None
        stage, scored = progress.stage, progress.scored
        reason: StageEnd | None = None
        if judged and progress.criterion is not None and progress.criterion.after_trial(scored):
            reason = "criterion"
        if reason is None and judged and stage.regress is not None and len(scored) >= stage.regress.window:
            recent = accuracy(scored[-stage.regress.window :])
            if recent is not None and recent < stage.regress.accuracy_below:
                reason = "regress"
        if reason is None and stage.trials is not None and progress.trials >= stage.trials:
            reason = "trials"
        if reason is not None:
            records.extend(self._end_stage(t, reason, situation, assignments))
            return True
        if (
            self.iti_remaining <= 0
            and not self._out_of_steps(progress)
            and not self._criterion_met(progress)
            and not self._by_hand
        ):
            self._start_trial(t + 1, situation, assignments)
        return False

    @staticmethod
    def _criterion_met(progress: _StageProgress) -> bool:
        """Whether a criterion judged every step ends the stage this step (it ends later in the step:
        start no trial in it)."""
        return progress.per_step is not None and progress.per_step.judged() is not None

    @staticmethod
    def _out_of_steps(progress: _StageProgress) -> bool:
        """Whether the stage's step limit is reached (it ends this step: start no trial in it)."""
        steps = progress.stage.steps
        return steps is not None and progress.steps >= steps

    def _end_stage(
        self, t: int, reason: StageEnd, situation: Situation, assignments: list[tuple[str, str]]
    ) -> tuple[MeasuresRecord, StageRecord]:
        """End the stage in progress at step ``t``: its measures and stage records; start the next stage."""
        progress = self.progress
        assert progress is not None
        measures = self._measures_record(t)
        record = self._stage_record(t, reason)
        self._by_hand = False  # asked of the stage that ends now, whatever ended it
        self._filtered([], assignments)  # this step's effects so far belong to the ending stage
        self._stage_effects_from = len(assignments)
        self.stages_completed += 1
        if reason == "regress":
            regress = progress.stage.regress
            assert regress is not None  # a stage regresses only by its own rule
            target = regress.to
            following = next(i for i, s in enumerate(self.protocol.stages) if s.name == target)
        else:
            following = progress.index + 1
        if following >= len(self.protocol.stages):
            self.progress = None
            self.finished = True
        else:
            self._start_stage(following, t + 1, situation, assignments)
        return measures, record

    def _measures_record(self, t: int) -> MeasuresRecord:
        progress = self.progress
        assert progress is not None
        running = progress.free_operant  # a progressive ratio's breakpoint: its last ratio completed
        breakpoint = running.breakpoint if running is not None else None
        return progress.tally.record(t, progress.stage.name, progress.index, progress.start, breakpoint=breakpoint)

    def _stage_record(self, t: int, reason: StageEnd) -> StageRecord:
        progress = self.progress
        assert progress is not None
        scored = progress.scored
        trials = progress.trials
        return StageRecord.model_construct(
            t=t,
            stage=progress.stage.name,
            index=progress.index,
            start=progress.start,
            reason=reason,
            trials=trials,
            steps=progress.steps,
            reinforcers=progress.reinforcers,
            correct=scored.count("correct"),
            incorrect=scored.count("incorrect"),
            omissions=scored.count("omission"),
            corrections=trials - len(scored),
        )

    def _start_stage(self, index: int, start: int, situation: Situation, assignments: list[tuple[str, str]]) -> None:
        stage = self.protocol.stages[index]
        drawer = VariableDrawer(stage.trial.variables, self.rng) if stage.trial is not None else None
        progress = _StageProgress(index, stage, start, drawer, ResponseTally(*self._counted[index]))
        if stage.criterion is not None:
            progress.criterion = CriterionRun(stage.criterion, self.protocol.box)
            progress.per_step = progress.criterion if progress.criterion.per_step else None
        if stage.trial is not None:
            progress.machines = self._phase_machines(stage)
            progress.between = compile_between(stage.trial)
        if stage.free_reinforcement is not None:
            progress.free_in = draw_duration(stage.free_reinforcement.every, self.rng, {})
            compiled = (compile_effect(effect, {}, {}, {}) for effect in stage.free_reinforcement.do)
            progress.free_effects = [effect for effect in compiled if effect is not None]
        if stage.extinction is not None:
            withheld = stage.extinction.withhold
            progress.withheld_devices = frozenset(w for w in withheld if w not in self._reinforcer_names)
            progress.withheld_reinforcers = frozenset(
                self._reinforcer_names[w] for w in withheld if w in self._reinforcer_names
            )
        if stage.schedule is not None:
            progress.free_operant = FreeOperantRun(
                stage.name, stage.schedule, self.protocol.step, self._schedule_stream()
            )
            record = progress.free_operant.begin(start, situation, assignments)
            if record is not None:
                self._pending.append(record)
        self.progress = progress
        if stage.trial is not None and self.iti_remaining <= 0:
            self._start_trial(start, situation, assignments)

    def _phase_machines(self, stage: Stage) -> Machines:
        """Fresh schedule machines for the stage's phases (none for a stage without phase schedules)."""
        assert stage.trial is not None
        if not any(
            item.schedule is not None
            for phase in stage.trial.phases.values()
            for value in phase.on.values()
            for item in (value if isinstance(value, list) else [value])
        ):
            return {}
        return phase_machines(stage.trial, self.protocol.step, self._schedule_stream())

    def _schedule_stream(self) -> random.Random:
        """The run's "schedule" stream, which phase schedules and intervals drawn again draw from."""
        if self.schedule_rng is None:
            raise ValueError("this protocol's schedules draw from the run's schedule stream: give a schedule_rng")
        return self.schedule_rng

    def _filtered(self, records: list[Record], assignments: list[tuple[str, str]]) -> list[Record]:
        """Drop assignments to devices the current stage withholds (extinction); add the records of a
        stage's start (its schedule's first component) after those of what ended before it.

        Only the assignments made since the current stage began are judged by its extinction: on
        the step a stage ends, the effects before the change belong to the stage that ended.
        """
        progress = self.progress
        if progress is not None and progress.withheld_devices:
            start = self._stage_effects_from
            withheld = progress.withheld_devices
            assignments[start:] = [a for a in assignments[start:] if a[0] not in withheld]
        if self._pending:
            records.extend(self._pending)
            self._pending = []
        return records
