"""The nonstationarity detector (§2.1.2, §3.1; docs/model.md R11): when the world changes, start counting again.

A predictor that was established before its recent window (enough applications, high merit) and
whose window is now confidently worse (the window's demerit below that long-run merit) has turned
unreliable: its reinforcer's contingencies have changed. The reset then clears that reinforcer's
tables and its predictors' success counts, and lifts the deletion cooldown, so that old rules may
be tried again.
"""

from __future__ import annotations

from skinnerlab.parameters import Nonstationarity
from skinnerlab.subjects.skinnerbot.conjunctions import ConjunctionRegistry
from skinnerlab.subjects.skinnerbot.merit import demerit, merit
from skinnerlab.subjects.skinnerbot.predictor import LivePredictor
from skinnerlab.subjects.skinnerbot.reinforcer import ReinforcerState

__all__ = ["reset", "turned_unreliable"]


def turned_unreliable(predictor: LivePredictor, settings: Nonstationarity) -> bool:
    """Whether ``predictor``, established before its recent window, is now confidently worse."""
    recent = predictor.recent
    if not settings.enabled or len(recent) < settings.window:
        return False
    earlier = predictor.applications - len(recent)
    if earlier < settings.established_applications:
        return False
    long_run = merit(predictor.successes - sum(recent), earlier)
    return long_run >= settings.established_merit and demerit(sum(recent), len(recent)) < long_run


def reset(state: ReinforcerState, registry: ConjunctionRegistry, settings: Nonstationarity) -> bool:
    """Reset what the learner knows of one reinforcer, unless it has had its resets; True if done."""
    if settings.max_resets is not None and state.resets >= settings.max_resets:
        return False
    state.resets += 1
    state.deleted.clear()  # the contingencies changed: old rules may be worth trying again
    if settings.clears == "tables-and-predictors":
        state.start_counting(registry)
    for predictor in state.predictors:
        if settings.scope == "failing" and predictor.recent and all(predictor.recent):
            continue
        predictor.applications = predictor.successes = 0
        predictor.recent.clear()
    return True
