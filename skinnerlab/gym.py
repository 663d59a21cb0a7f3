"""Any protocol as a Gymnasium environment: :class:`ProtocolEnv`, registered as ``skinnerlab/Protocol-v0``.

The one module that imports gymnasium (``pip install 'skinnerlab[gym]'``). It drives the steppable
:class:`~skinnerlab.engine.Engine` with ``step(Decision(action))``, so the trainer (stages, criteria,
correction trials, schedules) runs exactly as in ``skinnerlab run``; the agent outside takes the
subject's place and sees only what a subject sees (the Subject interface's :class:`Observation`):

- observation: ``MultiBinary(n)`` over the box's percept vocabulary (``Box.percept_predicates()``:
  stimuli, ``AT(location)`` for each location, reinforcers), in the order of their text (``sorted``
  by ``str``); :attr:`ProtocolEnv.percepts` and ``info["percepts"]`` name the bits;
- action: ``Discrete(m)`` over the ground actions (``Box.action_predicates()``, ``GOTO(*)``
  expanded), in the protocol's order; :attr:`ProtocolEnv.actions` names them, and
  ``info["action_mask"]`` (``np.int8``, 1 = available) says which the coming step offers. An
  unavailable action is a no-op: the step is taken with no action (``Decision(None)``), as a
  subject with nothing to do takes it;
- reward: the primary reinforcers received at the step the action leads to, each worth the
  protocol's ``reward:`` (1 unless weighted; :meth:`SubjectContext.reward`);
- ``terminated`` when the last stage ends (the engine's ending ``completed``); ``truncated`` at
  ``max_steps`` (this env's, else the protocol's); ``info`` carries the coming step's ``stage``,
  ``trial`` and ``phase``, ``outcome`` when a trial ended at the step, and ``stage_ended`` (the
  stage's name) when a stage did.

Seeding follows Gymnasium: ``reset(seed=s)`` runs the protocol with seed ``s`` (the seed
``skinnerlab run --seed s`` uses: the same trial sequence) and seeds ``np_random``; a later
``reset()`` draws the next episode's seed from ``np_random``; the first ``reset()`` without one uses
the constructor's ``seed``, else the protocol's. With ``trace=PATH`` (or the wrapper
:class:`RecordTrace`) each episode is written as a normal skinnerlab trace (``skinnerlab trace
view`` and the plots read it). Gymnasium 1.x has no
plugin entry points, so ``gymnasium.make`` finds the id after ``import skinnerlab.gym``, or without
it as ``gymnasium.make("skinnerlab.gym:skinnerlab/Protocol-v0", protocol=...)``.
"""

from __future__ import annotations

import os
import random
from collections.abc import Iterable
from pathlib import Path
from typing import TYPE_CHECKING, Any, SupportsFloat

try:
    import gymnasium
    import numpy as np
    from gymnasium import spaces
except ModuleNotFoundError as missing:  # pragma: no cover - the test extra installs it
    raise ModuleNotFoundError(
        f"skinnerlab.gym needs gymnasium ({missing}): pip install 'skinnerlab[gym]'", name=missing.name
    ) from None

from skinnerlab.engine import NullSink, RecordSink
from skinnerlab.engine.engine import Engine, RunEnding, StepOutcome, subject_context
from skinnerlab.errors import SeedError, SkinnerlabError, TraceError
from skinnerlab.language.limits import MAX_INTEGER
from skinnerlab.language.predicate import Predicate
from skinnerlab.language.schedule import to_nanoseconds
from skinnerlab.outputs import check_output, clear_partial, partial_path
from skinnerlab.protocol import LoadedProtocol, Override, load_protocol, parse_override, parse_protocol
from skinnerlab.records import Record, StageRecord, StepRecord, TrialRecord
from skinnerlab.run import applied_max_steps, trace_metadata
from skinnerlab.subjects import Decision, Observation, Subject
from skinnerlab.trace.ownership import is_skinnerlab_trace, written_by_skinnerlab

if TYPE_CHECKING:
    from numpy.typing import NDArray

    from skinnerlab.trace.writer import TraceWriter

__all__ = ["ENV_ID", "EXTERNAL", "ProtocolEnv", "RecordTrace"]

ENV_ID = "skinnerlab/Protocol-v0"
"""The id ``gymnasium.make`` knows a protocol environment by (keywords: :class:`ProtocolEnv`'s, ``protocol=`` first)."""

EXTERNAL = "external"
"""The subject a trace of an episode names: an agent outside skinnerlab, driving the box through this module."""


class _Outside(Subject):
    """The engine's subject while an agent outside drives it: never asked (every step's decision is given)."""

    kind = EXTERNAL

    def act(self, observation: Observation) -> Decision:
        raise AssertionError("the agent outside decides every step of a ProtocolEnv")  # pragma: no cover


def _load(protocol: str | Path | LoadedProtocol, overrides: Iterable[str | Override]) -> LoadedProtocol:
    """The protocol, loaded and checked, with ``overrides`` applied (as :func:`~skinnerlab.run.run_protocol` does)."""
    extra = [parse_override(o) if isinstance(o, str) else o for o in overrides]
    if isinstance(protocol, LoadedProtocol):
        return parse_protocol(protocol.text, protocol.filename, (*protocol.overrides, *extra)) if extra else protocol
    return load_protocol(protocol, extra)


def _check_seed(seed: object) -> int:
    if isinstance(seed, bool) or not isinstance(seed, int | np.integer) or not 0 <= int(seed) <= MAX_INTEGER:
        raise SeedError(f"a seed is a whole number from 0 to {MAX_INTEGER:,}, not {seed!r}")
    return int(seed)


_NO_OP = Decision(None, chosen="idle")  # chosen as the engine would say: no call to work it out, every step
"""The decision an unavailable action becomes: the step is taken with no action."""


def _add_ended(info: dict[str, Any], ended: list[Record]) -> None:
    """Put what ended at the step in ``info``: ``outcome`` (a trial's) and ``stage_ended`` (a stage's name)."""
    for record in ended:
        if isinstance(record, TrialRecord):
            info["outcome"] = record.outcome
        elif isinstance(record, StageRecord):
            info["stage_ended"] = record.stage


class ProtocolEnv(gymnasium.Env[np.ndarray, np.int64]):
    """One protocol as a Gymnasium environment; an episode is one run of it (see the module's docstring).

    ``protocol`` is a file or a :class:`LoadedProtocol`; ``overrides`` are ``--set`` texts
    (``"stages.0.trials=5"``) or :class:`Override` values; ``max_steps`` replaces the protocol's
    limit (reached: ``truncated``). ``trace`` is a path: episode 0 is written there, episode k to
    ``STEM-k.SUFFIX`` beside it, each as ``NAME.partial`` renamed when the episode ends, is cut
    short by a reset, or the env is closed; an existing file is replaced only with ``force`` and
    only if it is a skinnerlab trace. ``render_mode="ansi"`` renders the last step in Figure 5's
    notation.
    """

    metadata: dict[str, Any] = {"render_modes": ["ansi"], "render_fps": 1}  # noqa: RUF012 - Gymnasium's class attribute

    def __init__(
        self,
        protocol: str | Path | LoadedProtocol,
        *,
        seed: int | None = None,
        overrides: Iterable[str | Override] = (),
        max_steps: int | None = None,
        trace: str | Path | None = None,
        force: bool = False,
        render_mode: str | None = None,
    ) -> None:
        if render_mode is not None and render_mode not in self.metadata["render_modes"]:
            raise SkinnerlabError(f"render_mode is None or 'ansi', not {render_mode!r}")
        self.loaded = loaded = _load(protocol, overrides)
        model = loaded.protocol
        self.render_mode = render_mode
        self.max_steps = applied_max_steps(model, max_steps)
        self._requested_max_steps = max_steps
        self._first_seed = _check_seed(model.seed if seed is None else seed)
        box = model.box
        #: The percept each observation bit stands for, in the order of their text.
        self.percepts: tuple[Predicate, ...] = tuple(sorted(box.percept_predicates(), key=str))
        #: The action each index stands for, in the protocol's order (``GOTO(*)`` expanded).
        self.actions: tuple[Predicate, ...] = tuple(box.action_predicates())
        self.percept_names: tuple[str, ...] = tuple(map(str, self.percepts))
        self.action_names: tuple[str, ...] = tuple(map(str, self.actions))
        self.observation_space = spaces.MultiBinary(len(self.percepts))
        self.action_space = spaces.Discrete(len(self.actions))
        self._bit = {p: i for i, p in enumerate(self.percepts)}
        self._reward = subject_context(box).reward
        self._observations: dict[frozenset[Predicate], NDArray[np.int8]] = {}  # percepts -> observation
        # available actions -> (action mask, indices offered); a protocol has few distinct ones
        self._masks: dict[tuple[Predicate, ...], tuple[NDArray[np.int8], frozenset[int]]] = {}
        self._count = len(self.actions)
        self._decisions = tuple(Decision(action, chosen="external") for action in self.actions)
        self._offered: frozenset[int] = frozenset()  # the indices the coming step offers
        self._none_available = np.zeros(len(self.actions), dtype=np.int8)
        outside = _Outside(subject_context(box), random.Random(0))
        self._engine = Engine(model, NullSink(), seed=self._first_seed, subject=outside, max_steps=self.max_steps)
        self._null: RecordSink = self._engine.sink
        self._trace = None if trace is None else Path(trace)
        self._force = force
        self._writer: TraceWriter | None = None
        self._writing: Path | None = None  # the episode's trace path while it is written
        self._episode = -1
        self._reset_once = False
        self._last: StepRecord | None = None

    # -- Gymnasium's API --------------------------------------------------------------------------

    def reset(
        self, *, seed: int | None = None, options: dict[str, Any] | None = None
    ) -> tuple[NDArray[np.int8], dict[str, Any]]:
        """Start an episode (a run of the protocol from its first stage); see the module's docstring for seeds."""
        if seed is not None or not self._reset_once:
            run_seed = _check_seed(seed) if seed is not None else self._first_seed
            super().reset(seed=run_seed)
        else:
            super().reset()
            run_seed = int(self.np_random.integers(0, MAX_INTEGER, endpoint=True))
        self._reset_once = True
        self._end_episode()
        self._episode += 1
        engine = self._engine
        engine.sink = self._start_trace(run_seed) if self._trace is not None else self._null
        self._last = None
        engine.reset(seed=run_seed)
        if engine.done:  # a protocol whose stages all end before a step (none shipped does)
            assert engine.ending is not None
            self._offered = frozenset()
            return self._final(engine.ending)[0], self._info(None, self._none_available.copy())
        observation = engine.observation
        mask, self._offered = self._mask(observation.available)
        return self._encode(observation.percepts), self._info(None, mask)

    def step(self, action: np.int64 | int) -> tuple[NDArray[np.int8], SupportsFloat, bool, bool, dict[str, Any]]:
        """One step with ``action`` (an index into :attr:`actions`; a no-op when it is not available)."""
        index = int(action)
        if not 0 <= index < self._count:
            raise SkinnerlabError(f"action {action!r} is not in Discrete({self._count})")
        engine = self._engine
        # Engine.step and Engine.observation without what this adapter does not need each step: the
        # StepOutcome (built below only at the end) and the property's checks (the run goes on)
        self._last = record = engine._step(self._decisions[index] if index in self._offered else _NO_OP)
        ending = engine.ending
        if ending is None:
            observation = engine._observe()
            # the cached arrays of what was seen before (nearly every step), copied: the agent may keep them
            cached = self._masks.get(observation.available)
            if cached is None:
                cached = self._new_mask(observation.available)
            self._offered = cached[1]
            bits = self._observations.get(observation.percepts)
            if bits is None:
                bits = self._new_observation(observation.percepts)
            stage, trial, phase = engine.trainer.place()
            info = {
                "stage": stage,
                "trial": trial,
                "phase": phase,
                "percepts": self.percept_names,
                "action_mask": cached[0].__copy__(),  # a new array, as copy() makes, without its arguments' parsing
            }
            if engine._ended:
                _add_ended(info, engine._ended)
            received = observation.reinforcers
            return bits.__copy__(), self._reward(received) if received else 0.0, False, False, info
        final, reward = self._final(ending)
        info = self._info(StepOutcome(record, engine._ended, ending), self._none_available.copy())
        self._end_episode()
        return final, reward, ending.reason == "completed", ending.reason == "max_steps", info

    def render(self) -> str | None:
        """With ``render_mode="ansi"``: the last step in Figure 5's notation (empty before the first step)."""
        if self.render_mode != "ansi":
            return None
        if self._last is None:
            return ""
        from skinnerlab.trace.tables import step_line

        return step_line(self._last)

    def close(self) -> None:
        """End an episode still running (its trace is kept, as a Ctrl-C keeps a run's) and finish its trace."""
        self._end_episode()
        super().close()

    def record_trace(self, path: str | Path | None, *, force: bool = False) -> None:
        """Write the episodes from the next reset on to ``path`` (as the constructor's ``trace``), or none."""
        self._trace = None if path is None else Path(path)
        self._force = force

    # -- inside -----------------------------------------------------------------------------------

    def _encode(self, percepts: frozenset[Predicate]) -> NDArray[np.int8]:
        """The observation of ``percepts``: one bit per percept of the vocabulary (a copy of a cached array:
        Gymnasium's checker wants new data at every call, which the agent may keep)."""
        bits = self._observations.get(percepts)
        return (bits if bits is not None else self._new_observation(percepts)).__copy__()

    def _new_observation(self, percepts: frozenset[Predicate]) -> NDArray[np.int8]:
        bits = np.zeros(len(self.percepts), dtype=np.int8)
        bits[[self._bit[percept] for percept in percepts]] = 1
        self._observations[percepts] = bits
        return bits

    def _mask(self, available: tuple[Predicate, ...]) -> tuple[NDArray[np.int8], frozenset[int]]:
        """The action mask of ``available`` (a copy of a cached array) and the indices it offers."""
        cached = self._masks.get(available)
        if cached is None:
            cached = self._new_mask(available)
        return cached[0].__copy__(), cached[1]

    def _new_mask(self, available: tuple[Predicate, ...]) -> tuple[NDArray[np.int8], frozenset[int]]:
        offered = frozenset(self.actions.index(action) for action in available)
        mask = np.zeros(self._count, dtype=np.int8)
        mask[list(offered)] = 1
        self._masks[available] = cached = (mask, offered)
        return cached

    def _info(self, outcome: StepOutcome | None, mask: NDArray[np.int8]) -> dict[str, Any]:
        """The step's ``info`` (the coming step's stage, trial and phase; what ended at this step)."""
        stage, trial, phase = self._engine.trainer.place()
        info: dict[str, Any] = {
            "stage": stage,
            "trial": trial,
            "phase": phase,
            "percepts": self.percept_names,
            "action_mask": mask,
        }
        if outcome is not None and outcome.ended:
            _add_ended(info, outcome.ended)
        return info

    def _final(self, ending: RunEnding) -> tuple[NDArray[np.int8], float]:
        """The observation after the run's last step (the box as it is left) and its reward: none, as in a run."""
        engine = self._engine
        glimpse = engine.box.observe(engine.t, engine.trainer.withheld_reinforcers)
        return self._encode(frozenset(glimpse.percepts)), 0.0

    def _episode_path(self) -> Path:
        assert self._trace is not None
        if self._episode == 0:
            return self._trace
        return self._trace.with_name(f"{self._trace.stem}-{self._episode}{self._trace.suffix}")

    def _start_trace(self, seed: int) -> TraceWriter:
        """Open the episode's trace (as ``NAME.partial``), with the metadata and attachments of ``skinnerlab run``'s."""
        from skinnerlab.trace import TraceWriter  # the only layer that knows MCAP

        path = self._episode_path()
        loaded = self.loaded
        inputs = [(Path(loaded.filename), "the protocol file")]
        check_output(path, force=self._force, what="a trace", ours=is_skinnerlab_trace, inputs=inputs, error=TraceError)
        partial = partial_path(path)
        try:
            clear_partial(partial, written_by_skinnerlab, TraceError)
        except OSError as error:
            raise TraceError(f"cannot write {partial}: {error.strerror or error}") from None
        metadata = trace_metadata(loaded, seed, self._requested_max_steps)
        metadata["run"]["subject"] = EXTERNAL
        metadata["run"]["parameters"] = '{"kind":"external","driver":"skinnerlab.gym"}'
        attachments = [
            ("protocol.yaml", "application/yaml", loaded.text.encode("utf-8")),
            ("protocol.resolved.json", "application/json", loaded.protocol.model_dump_json(indent=2).encode("utf-8")),
        ]
        writer = TraceWriter(
            partial, metadata=metadata, attachments=attachments, ns_per_step=to_nanoseconds(loaded.protocol.step)
        )
        self._writer, self._writing = writer, path
        return writer

    def _end_episode(self) -> None:
        """End a running episode (reason ``interrupted``), then finish its trace and rename it into place."""
        engine = self._engine
        if self._episode >= 0 and not engine.done:
            engine.end()
        writer, path = self._writer, self._writing
        if writer is None or path is None:
            return
        self._writer = self._writing = None
        engine.sink = self._null
        writer.close()
        partial = partial_path(path)
        try:
            check_output(path, force=self._force, what="a trace", ours=is_skinnerlab_trace, error=TraceError)
            os.replace(partial, path)
        except TraceError as error:
            raise TraceError(f"{error} (it appeared during the episode; its trace is kept as {partial})") from None
        except OSError as error:
            raise TraceError(f"cannot rename {partial} to {path}: {error.strerror or error}") from None


class RecordTrace(gymnasium.Wrapper[np.ndarray, np.int64, np.ndarray, np.int64]):
    """Record each episode of a :class:`ProtocolEnv` (under any other wrappers) as a skinnerlab trace at ``path``.

    The same as ``ProtocolEnv(..., trace=path, force=force)``, for an env made by ``gymnasium.make``:
    ``RecordTrace(gymnasium.make(ENV_ID, protocol=...), "runs/agent.mcap")``. Episode 0 goes to
    ``path``, episode k to ``STEM-k.SUFFIX``; close the env to finish an episode still running.
    """

    def __init__(self, env: gymnasium.Env[np.ndarray, np.int64], path: str | Path, *, force: bool = False) -> None:
        super().__init__(env)
        inner = env.unwrapped
        if not isinstance(inner, ProtocolEnv):
            raise SkinnerlabError(f"RecordTrace records a skinnerlab ProtocolEnv, not {type(inner).__name__}")
        inner.record_trace(path, force=force)


if ENV_ID not in gymnasium.registry:
    gymnasium.register(id=ENV_ID, entry_point="skinnerlab.gym:ProtocolEnv")
