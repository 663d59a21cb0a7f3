"""The Textual app of ``skinnerlab train``: a protocol run live, a person at the keys (§4.2; Sniffy the Virtual Rat).

It drives the steppable :class:`~skinnerlab.engine.Engine` of a :class:`~skinnerlab.run.LiveRun` from a Textual
timer: each tick runs the steps the pace allows (bounded in time, so the screen never freezes and the engine
never waits on it), and the keys act between steps through :class:`~skinnerlab.engine.manual.ManualTrainer`.
The panels: the box (its places, where the subject is, every device's state), the step stream in Figure 5's
notation (the full width: an action is at the end of its line), the live predictors grouped by consequent
with merit and demerit (Figure 4), and a status line with
the stage, trial and their figures. Every line is plain text, readable without colour; it fits 80x24.
"""

from __future__ import annotations

import time
from collections import deque
from collections.abc import Callable
from typing import ClassVar

from textual.app import App, ComposeResult
from textual.binding import Binding, BindingType
from textual.screen import ModalScreen
from textual.timer import Timer
from textual.widgets import Footer, Log, OptionList, Static
from textual.widgets.option_list import Option

from skinnerlab.errors import SkinnerlabError
from skinnerlab.records import PredictorRecord, Record, StageRecord, StepRecord, TrainerRecord, TrialRecord
from skinnerlab.run import LiveRun
from skinnerlab.trace.tables import devices_line, grouped_predictors, step_line, trainer_line

__all__ = ["PACES", "Feed", "TrainerApp"]

PACES: tuple[float | None, ...] = (0.5, 1, 2, 4, 8, 16, 32, 64, 128, None)
"""Steps per second, slowest first; None is as fast as it goes."""

_START_PACE = 2  # 2 steps per second: time to see an action and reward it at t+1 (§4.2)
_TICK = 1 / 30  # seconds between timer ticks
_BUDGET = 0.04  # the most seconds of stepping per tick, so keys and the screen stay live
_STREAM_LINES = 400  # lines the step stream keeps


class Feed:
    """The records of the run as they are written, kept for the panels until they are shown."""

    def __init__(self) -> None:
        self.lines: deque[str] = deque(maxlen=_STREAM_LINES)
        self.last_step: StepRecord | None = None
        self.initial: dict[str, str] = {}
        self.consequents: dict[str, int] = {}  # in the order their first predictor was created
        self.received = 0

    def write(self, record: Record) -> None:
        """Take one record (the LiveRun's ``watch``)."""
        if isinstance(record, StepRecord):
            self.last_step = record
            self.lines.append(step_line(record))
            changed = devices_line(record, self.initial)
            if changed:
                self.lines.append(changed)
            self.received += len(record.received)
        elif isinstance(record, TrainerRecord):
            self.lines.append(trainer_line(record))
        elif isinstance(record, TrialRecord):
            self.lines.append(f"  -- trial {record.trial} ended: {record.outcome or 'no outcome'} --")
        elif isinstance(record, StageRecord):
            self.lines.append(
                f"  == stage {record.stage} ended ({record.reason}): {record.steps} steps, "
                f"{record.reinforcers} reinforcers, {record.trials} trials =="
            )
        elif isinstance(record, PredictorRecord) and record.event == "created":
            self.consequents.setdefault(record.consequent, len(self.consequents))

    def take(self) -> list[str]:
        """The stream's lines not yet shown."""
        lines = list(self.lines)
        self.lines.clear()
        return lines


class DevicePicker(ModalScreen[tuple[str, str] | None]):
    """A small picker of every device's states: choose one to set it now (a toy presented, a light lit)."""

    BINDINGS: ClassVar[list[BindingType]] = [Binding("escape", "cancel", "cancel")]
    DEFAULT_CSS = """
    DevicePicker { align: center middle; }
    DevicePicker > OptionList { width: 50; height: auto; max-height: 18; border: solid $accent; }
    """

    def __init__(self, choices: list[tuple[str, str, bool]]) -> None:
        super().__init__()
        self.choices = choices

    def compose(self) -> ComposeResult:
        options = [
            Option(f"{device} := {state}" + ("   (now)" if current else ""), id=f"{index}")
            for index, (device, state, current) in enumerate(self.choices)
        ]
        picker = OptionList(*options, id="picker")
        picker.border_title = "set a device (enter; esc cancels)"
        yield picker

    def on_option_list_option_selected(self, event: OptionList.OptionSelected) -> None:
        """Set the chosen device to the chosen state."""
        device, state, _ = self.choices[int(event.option.id or 0)]
        self.dismiss((device, state))

    def action_cancel(self) -> None:
        """Close without setting anything."""
        self.dismiss(None)


class TrainerApp(App[None]):
    """Run ``live`` at a pace a person sets, with keys to reinforce, set devices, move on and quit."""

    TITLE = "skinnerlab train"
    ENABLE_COMMAND_PALETTE = False
    CSS = """
    #status { height: 2; padding: 0 1; text-wrap: nowrap; text-overflow: ellipsis; }
    #box { height: auto; max-height: 6; border: solid $secondary; padding: 0 1; }
    #stream { height: 1fr; border: solid $secondary; }
    #predictors { height: 7; border: solid $secondary; padding: 0 1; text-wrap: nowrap; text-overflow: ellipsis; }
    """
    BINDINGS: ClassVar[list[BindingType]] = [
        Binding("space", "run_pause", "run"),
        Binding("s", "single", "step"),
        Binding("minus", "slower", "slow"),
        Binding("plus,equals_sign", "faster", "fast", key_display="+"),
        Binding("x", "fastest", "max"),
        Binding("r", "reinforce", "reinforce"),
        Binding("d", "device", "device"),
        Binding("n", "next_stage", "next"),
        Binding("q", "quit_session", "quit"),
        Binding("ctrl+c", "quit_session", "quit", show=False, priority=True),
    ]

    def __init__(self, live: LiveRun, feed: Feed) -> None:
        super().__init__()
        self.live = live
        self.feed = feed
        feed.initial = dict(live.engine.box.initial_devices)
        self.pace = _START_PACE
        self.running = False
        self.message = "space runs, s takes one step"
        self._due = 0.0  # steps owed to the pace since the last tick
        self._last_tick = time.monotonic()
        self._timer: Timer | None = None

    # -- the screen -----------------------------------------------------------------------------

    def compose(self) -> ComposeResult:
        yield Static(id="status", markup=False)
        yield Static(id="box", markup=False)
        yield Log(id="stream", max_lines=_STREAM_LINES, auto_scroll=True)
        yield Static(id="predictors", markup=False)
        yield Footer()

    def on_mount(self) -> None:
        """Title the panels, show the first state and start the timer (which steps only while running)."""
        self.query_one("#box").border_title = "box"
        self.query_one("#stream").border_title = "steps (Figure 5)"
        self.query_one("#predictors").border_title = "predictors (Figure 4)"
        self._timer = self.set_interval(_TICK, self._tick)
        self.refresh_panels()

    def refresh_panels(self) -> None:
        """Show what changed: new stream lines, the box, the predictors and the status line."""
        lines = self.feed.take()
        if lines:
            self.query_one("#stream", Log).write_lines(lines)
        self.query_one("#box", Static).update(self.box_text())
        self.query_one("#predictors", Static).update(self.predictors_text())
        self.query_one("#status", Static).update(self.status_text())

    def box_text(self) -> str:
        """The box: its places with the subject's in brackets, every device and its state, the trainer's reinforcer."""
        engine = self.live.engine
        box = engine.box
        places = "  ".join(f"[{place}]" if place == box.location else place for place in engine.protocol.box.locations)
        devices = " · ".join(f"{name} = {state}" for name, state in box.devices.items()) or "(none)"
        reinforcer = self.live.hands.reinforcer
        given = f"r gives {reinforcer}" if reinforcer else "no trainer reinforcer for r"
        return f"places: {places}   (the subject is at [{box.location}])\ndevices: {devices}   ({given})"

    def predictors_text(self) -> str:
        """The subject's predictors now, grouped by consequent (Figure 4), or why there are none."""
        engine = self.live.engine
        alive = engine.subject.snapshot(engine.t)
        if not alive:
            return "(no predictors yet: reinforce an action and watch them appear)"
        alive.sort(key=lambda record: -record.merit)  # the strongest first in each group: the panel is short
        width = self.query_one("#predictors", Static).content_region.width or 76
        return grouped_predictors(alive, self.feed.consequents, width=width)

    def status_text(self) -> str:
        """Two lines: the run, its pace and the last message; the stage and trial with their figures."""
        engine = self.live.engine
        protocol = engine.protocol
        pace = PACES[self.pace]
        speed = "as fast as it goes" if pace is None else f"{pace:g} steps/s"
        if engine.done:
            state = f"ENDED ({engine.ending.reason if engine.ending else 'closed'}): q saves the trace"
        else:
            state = ("RUNNING" if self.running else "PAUSED") + f" at {speed}"
        first = f"{protocol.name} · seed {engine.seed} · step {engine.t} · {state}"
        progress = engine.trainer.progress
        second = "no stage in progress"
        if progress is not None:
            stage = progress.stage
            manual = " (manual)" if stage.trainer == "manual" else ""
            cap = f"/{stage.steps}" if stage.steps is not None else ""
            second = (
                f"stage {progress.index + 1}/{len(protocol.stages)} {stage.name}{manual}: "
                f"{progress.steps}{cap} steps, {progress.reinforcers} reinforcers"
            )
            if stage.trial is not None:
                outcomes = progress.scored  # as the stage record counts them: correction trials apart
                phase = engine.trainer.phase_name or "between trials"
                second += (
                    f"; trial {engine.trainer.upcoming_trial} ({phase}): {outcomes.count('correct')} correct, "
                    f"{outcomes.count('incorrect')} incorrect"
                )
        return "\n".join([first + (f" · {self.message}" if self.message else ""), second])

    # -- stepping -------------------------------------------------------------------------------

    def _tick(self) -> None:
        """Run the steps the pace owes since the last tick, for at most ``_BUDGET`` seconds."""
        now = time.monotonic()
        elapsed, self._last_tick = now - self._last_tick, now
        if not self.running or self.live.engine.done:
            self._due = 0.0
            return
        pace = PACES[self.pace]
        self._due = min(self._due + (elapsed * pace if pace is not None else float("inf")), 1e6)
        stop = now + _BUDGET
        stepped = False
        while self._due >= 1 and time.monotonic() < stop and self.running:
            self._due -= 1
            stepped = True
            if not self._step():
                break
        if stepped:
            self.refresh_panels()

    def _step(self) -> bool:
        """One step of the run; False when the run is over or the subject failed (the app pauses)."""
        engine = self.live.engine
        if engine.done:
            self.running = False
            return False
        try:
            engine.step()
        except SkinnerlabError as error:
            self.running = False
            self.message = f"stopped: {error}"
            return False
        if engine.done:
            self.running = False
            self.message = ""
        return not engine.done

    # -- the keys -------------------------------------------------------------------------------

    def action_run_pause(self) -> None:
        """Run or pause."""
        if self.live.engine.done:
            return
        self.running = not self.running
        self.message = "" if self.running else "paused"
        self._due = 0.0
        self.refresh_panels()

    def action_single(self) -> None:
        """Take one step (pausing first)."""
        self.running = False
        self.message = "one step"
        self._step()
        self.refresh_panels()

    def action_slower(self) -> None:
        """Fewer steps a second."""
        self.pace = max(self.pace - 1, 0)
        self.refresh_panels()

    def action_faster(self) -> None:
        """More steps a second, up to as fast as it goes."""
        self.pace = min(self.pace + 1, len(PACES) - 1)
        self.refresh_panels()

    def action_fastest(self) -> None:
        """As fast as it goes."""
        self.pace = len(PACES) - 1
        self.refresh_panels()

    def action_reinforce(self) -> None:
        """Deliver the trainer's reinforcer: received at the coming step (§4.2)."""
        self._act(self.live.hands.reinforce, "reinforced step {t}")

    def action_next_stage(self) -> None:
        """End the stage in progress at the end of the coming step."""
        self._act(self.live.hands.next_stage, "next stage after step {t}")

    def action_device(self) -> None:
        """Open the device picker (the run pauses while it is open)."""
        engine = self.live.engine
        devices = engine.protocol.box.devices
        if not devices:
            self.message = "the box has no devices"
            self.refresh_panels()
            return
        was_running, self.running = self.running, False
        choices = [
            (name, state, engine.box.devices.get(name) == state)
            for name, device in devices.items()
            for state in device.states
        ]

        def chosen(choice: tuple[str, str] | None) -> None:
            if choice is not None:
                self._act(lambda: self.live.hands.set_device(*choice), f"{choice[0]} := {choice[1]} after step {{t}}")
            self.running = was_running and not engine.done
            self.refresh_panels()

        self.push_screen(DevicePicker(choices), chosen)

    def _act(self, act: Callable[[], TrainerRecord], said: str) -> None:
        """Do a person's action; a fault they made is shown, not raised."""
        try:
            record = act()
        except SkinnerlabError as error:
            self.message = str(error)
        else:
            self.message = said.format(t=record.t)
        self.refresh_panels()

    def action_quit_session(self) -> None:
        """Quit: the run ends here (a ``quit`` on /trainer, so a replay ends here too) and its trace is saved."""
        engine = self.live.engine
        if not engine.done and engine.t > 0:
            self.live.hands.quit()
        self.running = False
        self.exit()
