"""Training by hand (§4.2): a person's actions on a running engine, each recorded, and a recorded session replayed.

§4.2's trainer pressed a radio trackball's button to reward the robot, and Sniffy the Virtual Rat's students
click to reinforce. :class:`ManualTrainer` is those hands on a steppable :class:`~skinnerlab.engine.Engine`:
between steps a person may reinforce now, set a device, move to the next stage or quit. Each action is a
:class:`~skinnerlab.records.TrainerRecord` at the last step run, ``t``, and takes effect from step ``t + 1``,
so a reward for the action of step t is received at t+1, as §4.2 requires (the clock ticks when an action
begins). :func:`parse_trainer_script` reads the same actions from a text of ``step: action`` lines, and
:class:`Replay` applies them to a run before its steps: the same protocol, seed and actions give the same
trace, byte for byte. No I/O and no waiting: a person's program (``skinnerlab train``) calls in when a key
is pressed, and the engine never waits for it.

A trainer script, one action a line (``#`` starts a comment; blank lines are ignored; steps in order)::

    41: reinforce           # reward the action of step 41: the trainer's reinforcer is received at 42
    60: set lever extended  # set a device to one of its states after step 60 (seen at step 61)
    300: next-stage         # end the stage in progress at the end of step 301
    900: quit               # end the run after step 900 (the trace's RunRecord says 'interrupted')
"""

from __future__ import annotations

import re
from collections.abc import Sequence
from typing import get_args

from skinnerlab.engine.engine import Engine
from skinnerlab.errors import TrainerError, did_you_mean
from skinnerlab.language.limits import MAX_INTEGER
from skinnerlab.protocol.model import Box
from skinnerlab.records import TrainerAction, TrainerRecord

__all__ = ["ACTIONS", "ManualTrainer", "Replay", "check_trainer_action", "parse_trainer_script"]

ACTIONS: tuple[TrainerAction, ...] = get_args(TrainerAction)
"""Every action a person can take: ``reinforce``, ``set``, ``next-stage``, ``quit``."""

_ARGUMENTS: dict[str, tuple[str, ...]] = {"reinforce": (), "set": ("DEVICE", "STATE"), "next-stage": (), "quit": ()}

_MAX_SHOWN = 20
"""The most faults of a script one error lists (the first ones, in file order)."""


def check_trainer_action(action: str, arguments: Sequence[str], box: Box) -> tuple[int, str] | None:
    """What is wrong with ``action`` and its ``arguments`` for ``box``, or None: the index of the word at
    fault (0 the action, 1 the first argument...) and why, in words."""
    if action not in _ARGUMENTS:
        return 0, f"unknown action '{action}' (reinforce, set, next-stage or quit)" + did_you_mean(action, ACTIONS)
    wanted = _ARGUMENTS[action]
    if len(arguments) != len(wanted):
        given = "nothing" if not arguments else f"'{' '.join(arguments)}'"
        return _usage(action, wanted, given)
    if action == "reinforce" and box.trainer_reinforcer() is None:
        return 0, (
            "the protocol has no trainer reinforcer to deliver: mark one reinforcer 'trainer: true' "
            "(its 'when' one 'DEVICE = STATE', 'delay: 0')"
        )
    if action == "set":
        device, state = arguments
        devices = box.devices
        if device not in devices:
            return 1, f"the box has no device '{device}'" + did_you_mean(device, devices)
        states = devices[device].states
        if state not in states:
            return 2, f"device '{device}' has no state '{state}' (its states: {', '.join(states)})" + did_you_mean(
                state, states
            )
    return None


def _usage(action: str, wanted: tuple[str, ...], given: str) -> tuple[int, str]:
    """The fault of an action given the wrong number of words."""
    usage = " ".join((action, *wanted))
    count = f"{len(wanted)} word{'s' * (len(wanted) != 1)}" if wanted else "nothing"
    return 0, f"'{usage}' takes {count} after '{action}', not {given}"


class ManualTrainer:
    """A person's hands on ``engine`` (§4.2): each method acts between steps and writes a TrainerRecord.

    An action needs a step to have run (it follows that step) and the run not to have ended; a fault a
    person makes (no trainer reinforcer, a device that is not there) is a :class:`TrainerError`, and
    then nothing is done or recorded.
    """

    def __init__(self, engine: Engine) -> None:
        self.engine = engine

    @property
    def reinforcer(self) -> str | None:
        """The trainer's reinforcer that :meth:`reinforce` delivers, e.g. ``SENSE(reward)``; None if none."""
        found = self.engine.protocol.box.trainer_reinforcer()
        return None if found is None else str(found[0])

    def reinforce(self) -> TrainerRecord:
        """Deliver the trainer's reinforcer: received at the coming step (t+1 for the action of step t)."""
        self._check("reinforce", ())
        found = self.engine.protocol.box.trainer_reinforcer()
        assert found is not None  # _check said there is one
        _, device, state = found
        self.engine.set_device(device, state)
        return self._record("reinforce", ())

    def set_device(self, device: str, state: str) -> TrainerRecord:
        """Set ``device`` to ``state``: the coming step sees it (a toy presented, a light lit)."""
        self._check("set", (device, state))
        self.engine.set_device(device, state)
        return self._record("set", (device, state))

    def next_stage(self) -> TrainerRecord:
        """End the stage in progress at the end of the coming step (its reason: ``criterion``, the trainer's)."""
        self._check("next-stage", ())
        self.engine.trainer.end_stage_by_hand()
        return self._record("next-stage", ())

    def quit(self) -> TrainerRecord:
        """End the run now, after the last step run: the trace is closed as a Ctrl-C closes it."""
        self._check("quit", ())
        record = self._record("quit", ())
        self.engine.end()
        return record

    def apply(self, record: TrainerRecord) -> TrainerRecord:
        """Do what ``record`` says (a replay), recording it again."""
        if record.action == "reinforce":
            return self.reinforce()
        if record.action == "set" and len(record.arguments) == 2:
            return self.set_device(*record.arguments)
        if record.action == "next-stage":
            return self.next_stage()
        if record.action == "quit":
            return self.quit()
        self._check(record.action, record.arguments)  # raises: 'set' with the wrong arguments
        raise AssertionError(f"unhandled trainer action {record.action!r}")  # pragma: no cover

    def _check(self, action: str, arguments: Sequence[str]) -> None:
        engine = self.engine
        if engine.done:
            reason = engine.ending.reason if engine.ending is not None else "closed"
            raise TrainerError(f"the run has ended ({reason}): cannot {action}")
        if engine.t == 0:
            raise TrainerError(f"no step has run yet: an action follows a step, so take a step before '{action}'")
        fault = check_trainer_action(action, arguments, engine.protocol.box)
        if fault is not None:
            raise TrainerError(fault[1])

    def _record(self, action: TrainerAction, arguments: Sequence[str]) -> TrainerRecord:
        record = TrainerRecord(t=self.engine.t - 1, action=action, arguments=list(arguments))
        self.engine.sink.write(record)
        return record


class Replay:
    """Recorded actions applied to a run, each just after its step: give it to :meth:`Engine.run` (as
    ``between``) or :func:`~skinnerlab.engine.simulate`. ``left`` are those the run ended before."""

    def __init__(self, records: Sequence[TrainerRecord]) -> None:
        steps = [record.t for record in records]
        if steps != sorted(steps):
            raise ValueError("a replay's records must be in the order of their steps")
        self.records = list(records)
        self.applied = 0  # the records taken so far, in order
        self._missed: list[TrainerRecord] = []  # taken but never applied: their step had passed (a late start)
        self._hands: ManualTrainer | None = None

    def __call__(self, engine: Engine) -> None:
        """Apply the actions recorded after the step before the coming one."""
        records = self.records
        if self.applied >= len(records) or records[self.applied].t >= engine.t:
            return  # nearly every step
        hands = self._hands
        if hands is None or hands.engine is not engine:
            hands = self._hands = ManualTrainer(engine)
        while self.applied < len(records) and records[self.applied].t < engine.t and not engine.done:
            record = records[self.applied]
            self.applied += 1
            if record.t == engine.t - 1:
                hands.apply(record)
            else:
                self._missed.append(record)

    @property
    def left(self) -> list[TrainerRecord]:
        """The actions not applied: the run ended before their step (or had passed it when the replay began)."""
        return [*self._missed, *self.records[self.applied :]]


_WORD = re.compile(r"\S+")


def parse_trainer_script(text: str, filename: str, box: Box) -> list[TrainerRecord]:
    """The actions of a trainer script (the module docstring has its format), checked against ``box``.

    Every faulty line is reported at once, as ``FILE:LINE:COL: what is wrong``, in a :class:`TrainerError`.
    """
    records: list[TrainerRecord] = []
    faults: list[str] = []
    last: int | None = None
    quit_at: int | None = None
    for number, line in enumerate(text.splitlines(), 1):
        body = line.split("#", 1)[0]
        if not body.strip():
            continue
        start = len(body) - len(body.lstrip())

        def fault(column: int, message: str, number: int = number) -> None:
            faults.append(f"{filename}:{number}:{column + 1}: {message}")

        step_text, colon, rest = body.partition(":")
        step_text = step_text.strip()
        if not colon:
            fault(start, f"expected 'STEP: ACTION', e.g. '41: reinforce', not '{body.strip()[:60]}'")
            continue
        if not (step_text.isascii() and step_text.isdigit()) or len(step_text) > 19 or int(step_text) > MAX_INTEGER:
            fault(start, f"a step is a whole number from 0 to {MAX_INTEGER:,}, not '{step_text[:40]}'")
            continue
        step = int(step_text)
        words = [(match.group(), len(body) - len(rest) + match.start()) for match in _WORD.finditer(rest)]
        if not words:
            fault(len(body.rstrip()), f"no action after '{step}:' (reinforce, set DEVICE STATE, next-stage or quit)")
            continue
        if quit_at is not None:
            fault(start, f"nothing can follow 'quit' (at step {quit_at}): the run has ended there")
            continue
        if last is not None and step < last:
            fault(start, f"the steps go in order: step {step} comes after step {last}")
            continue
        action, arguments = words[0][0], [word for word, _ in words[1:]]
        problem = check_trainer_action(action, arguments, box)
        if problem is not None:
            index, message = problem
            fault(words[min(index, len(words) - 1)][1], message)
            continue
        last = step
        if action == "quit":
            quit_at = step
        records.append(TrainerRecord(t=step, action=action, arguments=arguments))  # type: ignore[arg-type]
    if faults:
        shown = faults[:_MAX_SHOWN]
        if len(faults) > _MAX_SHOWN:
            shown.append(f"... and {len(faults) - _MAX_SHOWN} more")
        raise TrainerError("the trainer script has faults:\n" + "\n".join(shown))
    return records
