"""The state machines of schedules of reinforcement: one object per schedule value, stepped once per
simulation step with what the subject did, answering whether a reinforcer comes at that step.

:func:`start` builds the machine of a :mod:`skinnerlab.language.schedule` value; ``state.step(response)``
advances it one step, where ``response`` is the operandum that was responded to at that step (``0``
for a schedule of one operandum; for ``Conc``, the index of the component whose operandum it was) or
``None``. Other compounds pass the response on unchanged (a ``Conc`` link of a Chain reads it as its
operandum); a ``Conc`` passes ``0`` to the component responded to. No I/O; every random draw comes
from the ``rng`` the caller passes.

Timing, the same for every machine. The machine starts at step 0; the k-th call of ``step`` is step k.
"Elapsed" counts the steps since the start or the last reinforcer, the current one included: FI3
reinforces a response at the 3rd step after the previous reinforcer (Ferster & Skinner 1957), FT3
delivers at every 3rd step. A response and a reinforcer in the same step: the response is the one
reinforced.

After ``step``, ``state.component`` is the component in force from the next step on (for Chain, Tand,
Mult and Mix; ``BLACKOUT`` during a blackout; 0 for the others) and ``state.changed`` says whether it
changed at this step, so the engine can present the component's stimulus (Chain and Mult signal their
components, Tand and Mix do not: Ferster & Skinner 1957, ch. 11-12). Completing a non-terminal link of
a Chain changes the component, it is not a reinforcer. ``Conc`` sets ``state.source`` to the
component that reinforced.

Where the literature leaves a choice, the choice made here (each documented at its machine):

- VI/VT intervals and VR ratios: a Fleshler & Hoffman (1962) progression of 20 values, sampled
  without replacement (:mod:`skinnerlab.engine.schedule_intervals`); ``variable="exponential"``
  draws geometric (discrete exponential) values instead. RI, RT and RR are constant-probability
  schedules: per step 1/t (RI sets a reinforcer up, RT delivers one), per response 1/n (RR).
- Limited hold: on interval schedules and DRL, the set-up reinforcer waits ``hold`` steps; on ratio
  schedules, the ratio must be completed within ``hold`` steps; other simple schedules refuse it.
- DRL, DRH: the inter-response time is timed from the previous response, or from the start.
- DRO: resetting; a response restarts the timer, a reinforcer too (Reynolds 1961).
- Mult and Mix change component after each reinforcer, or every ``component_duration`` if given;
  Mult in order, Mix at random (uniformly, the same component possibly again); a component's
  machine pauses while another is in force and resumes where it was.
- Chain and Tand links start afresh when entered; BO, if given, separates successive links too.
  Starting afresh never skips a value of a progression (a machine that just reinforced is fresh),
  and a PR keeps its place in its series: only its own reinforcers move it on.
- Conc: a changeover is a response on another operandum than the previous response's; a response
  within COD steps of the changeover (the changeover response included) is not passed to its
  component (it neither counts toward a ratio nor collects a set-up reinforcer, which waits).
- Alt: the first component to complete reinforces and all restart. Conj: a completed component
  waits (frozen) until the others complete; the response completing the last one is reinforced.
- Second order ``FR5(FI30s)``: each completion of the unit is a response of the outer schedule;
  ``state.unit_completed`` says when (for a brief stimulus).
"""

from __future__ import annotations

import random
from abc import ABC, abstractmethod
from typing import Literal, Protocol

from skinnerlab.engine.schedule_intervals import (
    DEFAULT_PROGRESSION,
    GeometricDraw,
    Progression,
    fleshler_hoffman,
    richardson_roberts,
)
from skinnerlab.language.schedule import (
    Compound,
    Continuous,
    Differential,
    Extinction,
    Interval,
    LimitedHold,
    Progressive,
    Ratio,
    Schedule,
    SecondOrder,
    Simple,
    Time,
    TimeSchedule,
    to_steps,
)

__all__ = [
    "BLACKOUT",
    "Alternative",
    "Chained",
    "Concurrent",
    "Conjunctive",
    "DifferentialHigh",
    "DifferentialLow",
    "DifferentialOther",
    "ExtinctionState",
    "FixedInterval",
    "FixedRatio",
    "FixedTime",
    "Multiple",
    "ProgressiveRatio",
    "RandomInterval",
    "RandomRatio",
    "RandomTime",
    "ScheduleState",
    "SecondOrderState",
    "Variable",
    "VariableInterval",
    "VariableRatio",
    "VariableTime",
    "breakpoint_of",
    "start",
]

BLACKOUT = -1
"""``state.component`` during a blackout (BO) between components: no component is in force."""

Variable = Literal["fleshler-hoffman", "exponential"]
"""How VI and VT intervals and VR ratios are drawn: a Fleshler–Hoffman progression (the default) or
geometric (discrete exponential) values."""


class _Draw(Protocol):
    """The values of a schedule: fixed (:class:`_Fixed`), from a Fleshler–Hoffman progression
    (:class:`~skinnerlab.engine.schedule_intervals.Progression`) or geometric
    (:class:`~skinnerlab.engine.schedule_intervals.GeometricDraw`)."""

    def draw(self) -> int:
        """The next value."""
        ...


class _Fixed:
    """Always the same value (FR, FI, FT)."""

    __slots__ = ("_value",)

    def __init__(self, value: int) -> None:
        self._value = value

    def draw(self) -> int:
        """The value."""
        return self._value


class ScheduleState(ABC):
    """The running state of one schedule: :meth:`step` once per simulation step; :meth:`restart` to
    begin afresh, as at :func:`start`."""

    __slots__ = ("changed", "component")

    def __init__(self) -> None:
        self.component = 0
        self.changed = False

    @abstractmethod
    def step(self, response: int | None) -> bool:
        """Advance one step; ``response`` is the operandum responded to (0 unless Conc) or None.
        True when a reinforcer is delivered at this step."""

    @abstractmethod
    def restart(self) -> None:
        """Start the requirement over (a compound entering or resetting this component): counters and
        timers to zero, a variable schedule's next value drawn, unless nothing has happened since the
        last draw (a machine that has just reinforced is already fresh: no value of a progression is
        skipped). A progressive ratio keeps its place in the series."""


# --- ratio schedules ----------------------------------------------------------------------------


class ExtinctionState(ScheduleState):
    """EXT: nothing is ever reinforced."""

    __slots__ = ()

    def step(self, response: int | None) -> bool:
        """Never a reinforcer."""
        return False

    def restart(self) -> None:
        """Nothing to reset."""


class _RatioState(ScheduleState, ABC):
    """Reinforces the response that completes the current ratio; with a limited hold, the ratio must
    be completed within ``hold`` steps of the previous reinforcer (or of the hold's last expiry), else
    the count starts again, the expiring step being the first of the new window."""

    __slots__ = ("_hold", "count", "elapsed", "ratio")

    def __init__(self, hold: int | None) -> None:
        super().__init__()
        self._hold = hold
        self.count = 0
        self.elapsed = 0
        self.ratio = 0

    @abstractmethod
    def _next_ratio(self) -> int: ...

    def _again(self) -> int:
        """The ratio when the requirement starts over without a reinforcer: a new one by default."""
        return self._next_ratio()

    def restart(self) -> None:
        """Count from 0 again (toward a newly drawn ratio), unless fresh already."""
        if self.count == 0 and self.elapsed == 0:
            return
        self.count = 0
        self.elapsed = 0
        self.ratio = self._again()

    def _reinforced(self) -> None:
        """What follows a reinforcer: the next ratio."""
        self.count = 0
        self.elapsed = 0
        self.ratio = self._next_ratio()

    def step(self, response: int | None) -> bool:
        """Count a response; reinforce when the count reaches the ratio."""
        if self._hold is not None:
            self.elapsed += 1
            if self.elapsed > self._hold:
                self.count = 0
                self.elapsed = 1
        if response is None:
            return False
        self.count += 1
        if self.count >= self.ratio:
            self._reinforced()
            return True
        return False


class FixedRatio(_RatioState):
    """FR n (CRF is FR1): every n-th response is reinforced (Ferster & Skinner 1957, ch. 4)."""

    __slots__ = ("_n",)

    def __init__(self, n: int, hold: int | None = None) -> None:
        super().__init__(hold)
        self._n = n
        self.ratio = n

    def _next_ratio(self) -> int:
        return self._n


class VariableRatio(_RatioState):
    """VR n: ratios drawn from a Fleshler–Hoffman progression with mean n (or geometric values), one
    after each reinforcer (Ferster & Skinner 1957, ch. 7)."""

    __slots__ = ("_draw",)

    def __init__(self, draw: _Draw, hold: int | None = None) -> None:
        super().__init__(hold)
        self._draw = draw
        self.ratio = draw.draw()

    def _next_ratio(self) -> int:
        return self._draw.draw()


class ProgressiveRatio(_RatioState):
    """PR: the ratio grows after each reinforcer, linearly (start, start + increment, ...) or along the
    Richardson & Roberts (1996) series from position ``start``. Tracks the steps since the last
    reinforcer and the last ratio completed, for :func:`breakpoint_of` (Hodos 1961)."""

    __slots__ = ("_exponential", "_increment", "_start", "completed", "idle", "position")

    def __init__(
        self, series: Literal["linear", "exponential"], start: int, increment: int, hold: int | None = None
    ) -> None:
        super().__init__(hold)
        self._exponential = series == "exponential"
        self._start = start
        self._increment = increment
        self.position = 0
        self.completed = 0
        self.idle = 0
        self.ratio = self._next_ratio()

    def _again(self) -> int:
        """The same ratio: only a reinforcer moves a progressive ratio on."""
        return self.ratio

    def _next_ratio(self) -> int:
        self.position += 1
        if self._exponential:
            return richardson_roberts(self._start + self.position - 1)
        return self._start + (self.position - 1) * self._increment

    def step(self, response: int | None) -> bool:
        """As a ratio; also counts the steps without a reinforcer."""
        ratio = self.ratio
        if super().step(response):
            self.completed = ratio
            self.idle = 0
            return True
        self.idle += 1
        return False


class RandomRatio(ScheduleState):
    """RR n: each response reinforced with probability 1/n, independently (a constant-probability
    ratio; Sidley & Schoenfeld 1964). It takes no limited hold: there is no ratio to complete."""

    __slots__ = ("_n", "_rng")

    def __init__(self, n: int, rng: random.Random) -> None:
        super().__init__()
        self._n = n
        self._rng = rng

    def step(self, response: int | None) -> bool:
        """A response is reinforced when ``rng.randrange(n)`` is 0."""
        return response is not None and (self._n == 1 or self._rng.randrange(self._n) == 0)

    def restart(self) -> None:
        """Nothing to reset: every response is a fresh chance."""


# --- interval schedules ---------------------------------------------------------------------------


class _IntervalState(ScheduleState):
    """Reinforces the first response once ``interval`` steps have elapsed since the last reinforcer (or
    the start). With a limited hold the set-up reinforcer is available for ``hold`` steps (elapsed
    interval … interval + hold − 1); at elapsed interval + hold it is withdrawn and a new interval
    begins, that step counting as its step 0, like a reinforcer's."""

    __slots__ = ("_draw", "_hold", "elapsed", "interval")

    def __init__(self, draw: _Draw, hold: int | None) -> None:
        super().__init__()
        self._draw = draw
        self._hold = hold
        self.elapsed = 0
        self.interval = draw.draw()

    def restart(self) -> None:
        """Time a newly drawn interval from now, unless fresh already."""
        if self.elapsed == 0:
            return
        self.elapsed = 0
        self.interval = self._draw.draw()

    def step(self, response: int | None) -> bool:
        """Time passes; a response after the interval (and within the hold) is reinforced."""
        self.elapsed += 1
        if self._hold is not None and self.elapsed >= self.interval + self._hold:
            self.restart()
            return False
        if response is not None and self.elapsed >= self.interval:
            self.restart()
            return True
        return False


class FixedInterval(_IntervalState):
    """FI t: the first response t steps after the last reinforcer (Ferster & Skinner 1957, ch. 5)."""

    __slots__ = ()

    def __init__(self, interval: int, hold: int | None = None) -> None:
        super().__init__(_Fixed(interval), hold)


class VariableInterval(_IntervalState):
    """VI t: as FI with intervals from a Fleshler & Hoffman (1962) progression of mean t, drawn without
    replacement (or geometric), timed from the last reinforcer (Ferster & Skinner 1957, ch. 6)."""

    __slots__ = ()

    def __init__(self, draw: _Draw, hold: int | None = None) -> None:
        super().__init__(draw, hold)


class RandomInterval(ScheduleState):
    """RI t: at every step without a reinforcer waiting, one is set up with probability 1/t (Millenson
    1963's constant-probability interval); the next response collects it. With a limited hold it
    waits ``hold`` steps, the setting-up step included; the step it is withdrawn may set one up anew."""

    __slots__ = ("_hold", "_rng", "_t", "held", "set_up")

    def __init__(self, t: int, rng: random.Random, hold: int | None = None) -> None:
        super().__init__()
        self._t = t
        self._rng = rng
        self._hold = hold
        self.set_up = False
        self.held = 0

    def restart(self) -> None:
        """No reinforcer waiting."""
        self.set_up = False
        self.held = 0

    def step(self, response: int | None) -> bool:
        """Maybe set a reinforcer up; a response collects a waiting one."""
        if self.set_up:
            self.held += 1
            if self._hold is not None and self.held > self._hold:
                self.set_up = False
        if not self.set_up and (self._t <= 1 or self._rng.randrange(self._t) == 0):
            self.set_up = True
            self.held = 1
        if response is not None and self.set_up:
            self.set_up = False
            return True
        return False


# --- time schedules -----------------------------------------------------------------------------


class _TimeState(ScheduleState):
    """Delivers a reinforcer whenever ``interval`` steps have elapsed since the last, whatever the
    subject does (response-independent)."""

    __slots__ = ("_draw", "elapsed", "interval")

    def __init__(self, draw: _Draw) -> None:
        super().__init__()
        self._draw = draw
        self.elapsed = 0
        self.interval = draw.draw()

    def restart(self) -> None:
        """Time a newly drawn interval from now, unless fresh already."""
        if self.elapsed == 0:
            return
        self.elapsed = 0
        self.interval = self._draw.draw()

    def step(self, response: int | None) -> bool:
        """A reinforcer when the interval is up."""
        self.elapsed += 1
        if self.elapsed >= self.interval:
            self.restart()
            return True
        return False


class FixedTime(_TimeState):
    """FT t: a reinforcer every t steps, response-independent (Zeiler 1968)."""

    __slots__ = ()

    def __init__(self, interval: int) -> None:
        super().__init__(_Fixed(interval))


class VariableTime(_TimeState):
    """VT t: as FT with intervals of mean t, drawn as VI's are."""

    __slots__ = ()

    def __init__(self, draw: _Draw) -> None:
        super().__init__(draw)


class RandomTime(ScheduleState):
    """RT t: a reinforcer at each step with probability 1/t, response-independent."""

    __slots__ = ("_rng", "_t")

    def __init__(self, t: int, rng: random.Random) -> None:
        super().__init__()
        self._t = t
        self._rng = rng

    def step(self, response: int | None) -> bool:
        """A reinforcer when ``rng.randrange(t)`` is 0."""
        return self._t == 1 or self._rng.randrange(self._t) == 0

    def restart(self) -> None:
        """Nothing to reset."""


# --- differential schedules -------------------------------------------------------------------------


class DifferentialLow(ScheduleState):
    """DRL t: a response is reinforced when at least t steps have passed since the previous response
    (or the start); every response restarts the timer (Ferster & Skinner 1957, ch. 9; Kramer &
    Rilling 1970). With a limited hold, only inter-response times t … t + hold − 1 are reinforced."""

    __slots__ = ("_hold", "_t", "since")

    def __init__(self, t: int, hold: int | None = None) -> None:
        super().__init__()
        self._t = t
        self._hold = hold
        self.since = 0

    def restart(self) -> None:
        """Time from now."""
        self.since = 0

    def step(self, response: int | None) -> bool:
        """A response reinforced if its inter-response time is long enough."""
        self.since += 1
        if response is None:
            return False
        irt = self.since
        self.since = 0
        return irt >= self._t and (self._hold is None or irt < self._t + self._hold)


class DifferentialHigh(ScheduleState):
    """DRH t: a response is reinforced when it comes within t steps of the previous response (or the
    start): short inter-response times, high rates, are reinforced."""

    __slots__ = ("_t", "since")

    def __init__(self, t: int) -> None:
        super().__init__()
        self._t = t
        self.since = 0

    def restart(self) -> None:
        """Time from now."""
        self.since = 0

    def step(self, response: int | None) -> bool:
        """A response reinforced if its inter-response time is at most t."""
        self.since += 1
        if response is None:
            return False
        irt = self.since
        self.since = 0
        return irt <= self._t


class DifferentialOther(ScheduleState):
    """DRO t (resetting): a reinforcer after t steps without a response; a response restarts the
    timer and so does the reinforcer (Reynolds 1961)."""

    __slots__ = ("_t", "quiet")

    def __init__(self, t: int) -> None:
        super().__init__()
        self._t = t
        self.quiet = 0

    def restart(self) -> None:
        """Time from now."""
        self.quiet = 0

    def step(self, response: int | None) -> bool:
        """A reinforcer at the t-th quiet step; a response resets."""
        if response is not None:
            self.quiet = 0
            return False
        self.quiet += 1
        if self.quiet >= self._t:
            self.quiet = 0
            return True
        return False


# --- compounds ------------------------------------------------------------------------------------


class Chained(ScheduleState):
    """Chain and Tand: links in sequence; completing a link enters the next (the next component, not a
    reinforcer), completing the last reinforces and enters the first. A link starts afresh when
    entered. With BO, ``blackout`` steps separate successive links (``component`` is BLACKOUT)."""

    __slots__ = ("_blackout", "_dark", "_links", "_next")

    def __init__(self, links: tuple[ScheduleState, ...], blackout: int) -> None:
        super().__init__()
        self._links = links
        self._blackout = blackout
        self._dark = 0
        self._next = 0

    def restart(self) -> None:
        """Back to the first link, afresh."""
        self.component = 0
        self._dark = 0
        self._links[0].restart()

    def _enter(self, link: int) -> None:
        self.changed = True
        if self._blackout:
            self.component = BLACKOUT
            self._dark = self._blackout
            self._next = link
        else:
            self.component = link
            self._links[link].restart()

    def step(self, response: int | None) -> bool:
        """Step the link in force; a completion moves on."""
        self.changed = False
        if self.component == BLACKOUT:
            self._dark -= 1
            if self._dark == 0:
                self.component = self._next
                self.changed = True
                self._links[self._next].restart()
            return False
        current = self.component
        if not self._links[current].step(response):
            return False
        last = current == len(self._links) - 1
        self._enter(0 if last else current + 1)
        return last


class Multiple(ScheduleState):
    """Mult and Mix: components that alternate, one in force at a time; after each reinforcer, or every
    ``duration`` steps in a component if given. Mult goes in order, Mix picks at random (uniformly,
    with replacement: Ferster & Skinner 1957, ch. 12). A component's machine pauses while another is
    in force. With BO, ``blackout`` steps separate components (``component`` is BLACKOUT)."""

    __slots__ = ("_blackout", "_components", "_dark", "_duration", "_next", "_rng", "_time")

    def __init__(
        self,
        components: tuple[ScheduleState, ...],
        blackout: int,
        duration: int | None,
        rng: random.Random | None,
    ) -> None:
        super().__init__()
        self._components = components
        self._blackout = blackout
        self._duration = duration
        self._rng = rng
        self._dark = 0
        self._next = 0
        self._time = 0
        self.component = self._pick(-1)

    def _pick(self, current: int) -> int:
        if self._rng is not None:
            return self._rng.randrange(len(self._components))
        return (current + 1) % len(self._components)

    def restart(self) -> None:
        """The first component (a random one for Mix), every component afresh."""
        for component in self._components:
            component.restart()
        self._dark = 0
        self._time = 0
        self.component = self._pick(-1)

    def step(self, response: int | None) -> bool:
        """Step the component in force; switch after a reinforcer or at the end of its duration."""
        self.changed = False
        if self.component == BLACKOUT:
            self._dark -= 1
            if self._dark == 0:
                self.component = self._next
                self.changed = True
            return False
        current = self.component
        reinforced = self._components[current].step(response)
        self._time += 1
        if (self._duration is None and reinforced) or (self._duration is not None and self._time >= self._duration):
            self._time = 0
            following = self._pick(current)
            if self._blackout:
                self.component = BLACKOUT
                self._dark = self._blackout
                self._next = following
                self.changed = True
            else:
                self.changed = following != current
                self.component = following
        return reinforced


class Concurrent(ScheduleState):
    """Conc: every component runs at once, each on its own operandum (``response`` is the component's
    index); with COD, a response within ``changeover_delay`` steps of a changeover (a response on
    another operandum than the previous one) is not passed to its component (Herrnstein 1961).
    ``source`` is the component that reinforced (the first, if several did at one step)."""

    __slots__ = ("_changeover_at", "_components", "_delay", "_last", "_now", "source")

    def __init__(self, components: tuple[ScheduleState, ...], changeover_delay: int) -> None:
        super().__init__()
        self._components = components
        self._delay = changeover_delay
        self._last = -1
        self._now = 0
        self._changeover_at = 0
        self.source = -1

    def restart(self) -> None:
        """Every component afresh, no changeover pending."""
        for component in self._components:
            component.restart()
        self._last = -1
        self._changeover_at = 0
        self.source = -1

    def step(self, response: int | None) -> bool:
        """Step every component, the one responded to with the response (unless within the COD)."""
        self._now += 1
        if response is not None:
            if not 0 <= response < len(self._components):
                raise ValueError(f"Conc has operanda 0 to {len(self._components) - 1}, not {response}")
            if self._last != -1 and response != self._last:
                self._changeover_at = self._now
            self._last = response
            if self._delay and self._now - self._changeover_at < self._delay and self._changeover_at:
                response = None
        self.source = -1
        for index, component in enumerate(self._components):
            if component.step(0 if index == response else None) and self.source == -1:
                self.source = index
        return self.source != -1


class Alternative(ScheduleState):
    """Alt: whichever component completes first reinforces, and every component restarts."""

    __slots__ = ("_components",)

    def __init__(self, components: tuple[ScheduleState, ...]) -> None:
        super().__init__()
        self._components = components

    def restart(self) -> None:
        """Every component afresh."""
        for component in self._components:
            component.restart()

    def step(self, response: int | None) -> bool:
        """Step every component; any completion reinforces."""
        done = False
        for component in self._components:
            if component.step(response):
                done = True
        if done:
            self.restart()
        return done


class Conjunctive(ScheduleState):
    """Conj: reinforcement when every component has completed; a completed component waits, not
    stepped, until the rest complete; then all restart."""

    __slots__ = ("_components", "_done", "_left")

    def __init__(self, components: tuple[ScheduleState, ...]) -> None:
        super().__init__()
        self._components = components
        self._done = [False] * len(components)
        self._left = len(components)

    def restart(self) -> None:
        """Every component afresh, none completed."""
        for index, component in enumerate(self._components):
            component.restart()
            self._done[index] = False
        self._left = len(self._components)

    def step(self, response: int | None) -> bool:
        """Step the components not yet completed; the last completion reinforces."""
        done = self._done
        for index, component in enumerate(self._components):
            if not done[index] and component.step(response):
                done[index] = True
                self._left -= 1
        if self._left == 0:
            self.restart()
            return True
        return False


class SecondOrderState(ScheduleState):
    """A second-order schedule, ``FR5(FI30s)``: each completion of the unit schedule is one response of
    the outer schedule, whose completion reinforces (Kelleher 1966). ``unit_completed`` says that the
    unit completed at this step (the engine may present a brief stimulus)."""

    __slots__ = ("_outer", "_unit", "unit_completed")

    def __init__(self, outer: ScheduleState, unit: ScheduleState) -> None:
        super().__init__()
        self._outer = outer
        self._unit = unit
        self.unit_completed = False

    def restart(self) -> None:
        """Both schedules afresh."""
        self._outer.restart()
        self._unit.restart()
        self.unit_completed = False

    def step(self, response: int | None) -> bool:
        """Step the unit with the response and the outer with the unit's completion."""
        self.unit_completed = self._unit.step(response)
        return self._outer.step(0 if self.unit_completed else None)


# --- building ----------------------------------------------------------------------------------------


def breakpoint_of(state: ProgressiveRatio, idle: int) -> int | None:
    """A PR schedule's breakpoint: the last ratio completed (0 if none) once ``idle`` steps have passed
    without a reinforcer, else None (Hodos 1961; Richardson & Roberts 1996)."""
    if idle < 1:
        raise ValueError(f"a breakpoint needs at least one step without a reinforcer, not {idle}")
    return state.completed if state.idle >= idle else None


class _Builder:
    """Turns schedule values into machines with one step length, generator and set of choices."""

    __slots__ = ("_count", "_duration", "_rng", "_step", "_variable")

    def __init__(self, step: Time, rng: random.Random, variable: Variable, count: int, duration: Time | None) -> None:
        self._step = step
        self._rng = rng
        self._variable = variable
        self._count = count
        self._duration = duration

    def steps(self, time: Time, what: str, least: int = 0) -> int:
        """A time in whole steps, at least ``least`` of them."""
        steps = to_steps(time, self._step)
        if steps < least:
            raise ValueError(f"{what} needs at least {least} step{'s' if least > 1 else ''}, not {time}")
        return steps

    def variable(self, mean: int) -> _Draw:
        """The draw of a variable schedule with this mean."""
        if self._variable == "exponential":
            return GeometricDraw(mean, self._rng)
        return Progression(fleshler_hoffman(mean, self._count), self._rng)

    def simple(self, schedule: Simple, hold: int | None) -> ScheduleState:
        """The machine of a simple schedule, with a limited hold of ``hold`` steps if not None."""
        if isinstance(schedule, Continuous):
            return FixedRatio(1, hold)
        if isinstance(schedule, Ratio):
            if schedule.kind == "FR":
                return FixedRatio(schedule.responses, hold)
            if schedule.kind == "VR":
                return VariableRatio(self.variable(schedule.responses), hold)
            if hold is not None:
                raise ValueError(f"a limited hold on {schedule}: each RR response is its own chance, there is no ratio")
            return RandomRatio(schedule.responses, self._rng)
        if isinstance(schedule, Progressive):
            return ProgressiveRatio(schedule.series, schedule.start, schedule.increment, hold)
        if isinstance(schedule, Interval):
            if schedule.kind == "FI":
                return FixedInterval(self.steps(schedule.time, str(schedule)), hold)
            mean = self.steps(schedule.time, str(schedule))
            if schedule.kind == "VI":
                return VariableInterval(self.variable(mean), hold)
            return RandomInterval(mean, self._rng, hold)
        if hold is not None:
            raise ValueError(f"a limited hold on {schedule}: only ratio, interval and DRL schedules hold a reinforcer")
        if isinstance(schedule, Extinction):
            return ExtinctionState()
        if isinstance(schedule, TimeSchedule):
            mean = self.steps(schedule.time, str(schedule), least=1)
            if schedule.kind == "FT":
                return FixedTime(mean)
            if schedule.kind == "VT":
                return VariableTime(self.variable(mean))
            return RandomTime(mean, self._rng)
        if isinstance(schedule, Differential):
            t = self.steps(schedule.time, str(schedule), least=1)
            if schedule.kind == "DRL":
                return DifferentialLow(t)
            return DifferentialHigh(t) if schedule.kind == "DRH" else DifferentialOther(t)
        raise TypeError(f"not a schedule: {schedule!r}")

    def build(self, schedule: Schedule) -> ScheduleState:
        """The machine of any schedule."""
        if isinstance(schedule, LimitedHold):
            hold = self.steps(schedule.hold, f"the limited hold of {schedule}", least=1)
            if isinstance(schedule.schedule, Differential) and schedule.schedule.kind == "DRL":
                return DifferentialLow(self.steps(schedule.schedule.time, str(schedule.schedule), least=1), hold)
            return self.simple(schedule.schedule, hold)
        if isinstance(schedule, SecondOrder):
            return SecondOrderState(self.build(schedule.outer), self.build(schedule.unit))
        if isinstance(schedule, Compound):
            return self.compound(schedule)
        return self.simple(schedule, None)

    def compound(self, schedule: Compound) -> ScheduleState:
        """The machine of a compound schedule."""
        parts = tuple(self.build(component) for component in schedule.components)
        blackout = 0 if schedule.blackout is None else self.steps(schedule.blackout, f"the BO of {schedule}")
        if schedule.kind in ("Chain", "Tand"):
            return Chained(parts, blackout)
        if schedule.kind in ("Mult", "Mix"):
            duration = None
            if self._duration is not None:
                duration = self.steps(self._duration, "a component's duration", least=1)
            elif any(isinstance(component, Extinction) for component in schedule.components):
                raise ValueError(
                    f"{schedule} changes component after each reinforcer, which EXT never gives: "
                    "give the components a duration"
                )
            return Multiple(parts, blackout, duration, self._rng if schedule.kind == "Mix" else None)
        if schedule.kind == "Conc":
            delay = 0
            if schedule.changeover_delay is not None:
                delay = self.steps(schedule.changeover_delay, f"the COD of {schedule}")
            return Concurrent(parts, delay)
        if schedule.kind == "Alt":
            return Alternative(parts)
        return Conjunctive(parts)


def start(
    schedule: Schedule,
    *,
    step: Time,
    rng: random.Random,
    variable: Variable = "fleshler-hoffman",
    progression: int = DEFAULT_PROGRESSION,
    component_duration: Time | None = None,
) -> ScheduleState:
    """The state machine of ``schedule`` at step 0, its times in steps of ``step``, its draws from ``rng``.

    ``variable`` says how VI/VT intervals and VR ratios are drawn (a Fleshler–Hoffman progression of
    ``progression`` values, or geometric values); ``component_duration``, if given, is how long each
    Mult or Mix component lasts (otherwise they change after each reinforcer). ValueError, worded,
    for a time that is not a whole number of steps or a combination no machine can run.
    """
    if variable not in ("fleshler-hoffman", "exponential"):
        raise ValueError(f"variable schedules draw 'fleshler-hoffman' or 'exponential', not {variable!r}")
    if progression < 1:
        raise ValueError(f"a progression needs at least one value, not {progression}")
    return _Builder(step, rng, variable, progression, component_duration).build(schedule)
