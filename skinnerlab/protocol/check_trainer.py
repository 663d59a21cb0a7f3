"""Checks of what a person does by hand (§4.2, ``skinnerlab train``): a ``trainer: manual`` stage leaves its
contingencies to the person, and the reinforcer marked ``trainer: true`` can be delivered by a press.

The rules are in :mod:`skinnerlab.protocol.model`'s docstring; the phase graph's checks let a manual stage
end by the person's "next stage" alone.
"""

from __future__ import annotations

from collections.abc import Iterator

from skinnerlab.protocol.finding import Finding, Loc
from skinnerlab.protocol.model import Protocol, Stage

__all__ = ["MANUAL_EXCLUDES", "check_trainer"]

MANUAL_EXCLUDES = ("trial", "schedule", "free_reinforcement", "trials", "correction", "regress", "detection")
"""The keys a ``trainer: manual`` stage may not have: its contingencies are the person's."""


def check_trainer(protocol: Protocol) -> Iterator[Finding]:
    """The findings about manual stages and the trainer's reinforcer."""
    for index, stage in enumerate(protocol.stages):
        if stage.trainer == "manual":
            yield from _check_manual(stage, ("stages", index))
    marked = [str(p) for p, r in protocol.box.reinforcers.items() if r.trainer]
    for extra in marked[1:]:
        yield Finding(
            ("box", "reinforcers", extra, "trainer"),
            f"only one reinforcer can be the trainer's ('reinforce now' delivers one): '{marked[0]}' already is",
            at_key=True,
        )
    for predicate, reinforcer in protocol.box.reinforcers.items():
        if not reinforcer.trainer:
            continue
        loc: Loc = ("box", "reinforcers", str(predicate))
        if reinforcer.press() is None:
            yield Finding(
                (*loc, "when"),
                f"the trainer's reinforcer is delivered by setting one device, so its 'when' must be one "
                f"'DEVICE = STATE', not '{reinforcer.when}'",
            )
        if reinforcer.delay != 0:
            yield Finding(
                (*loc, "delay") if "delay" in reinforcer.model_fields_set else (*loc, "trainer"),
                f"a press at step t must be received at t+1 (§4.2), so the trainer's reinforcer needs 'delay: 0', "
                f"not {reinforcer.delay}",
                at_key="delay" not in reinforcer.model_fields_set,
            )


def _check_manual(stage: Stage, loc: Loc) -> Iterator[Finding]:
    """A manual stage has no contingencies of its own."""
    for key in MANUAL_EXCLUDES:
        if getattr(stage, key) is not None:
            yield Finding(
                (*loc, key),
                f"stage '{stage.name}' is 'trainer: manual': its contingencies are the person's, so it has no '{key}'",
                at_key=True,
            )
