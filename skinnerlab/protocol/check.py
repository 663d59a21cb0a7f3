"""Checks a protocol beyond its schema: every name it uses exists, every phase can be reached and
can end, every stage can end, every criterion can be met.

This is the static checker of the protocol layer (like Gymnasium's ``check_env``): it runs before
anything is simulated, so a misspelt device fails in the editor, not after an hour of training.
Each finding carries the path of the offending value in the file, which the loader turns into
``FILE:LINE:COL``. The checker only reads the validated :class:`~skinnerlab.protocol.model.Protocol`.

The checks are grouped by what they reason about: names (:mod:`skinnerlab.protocol.check_names`),
expressions in scope (:mod:`skinnerlab.protocol.check_scope`), the phase graph and endings
(:mod:`skinnerlab.protocol.check_phase_graph`), and free-operant schedules
(:mod:`skinnerlab.protocol.check_schedule`), and what a person does by hand
(:mod:`skinnerlab.protocol.check_trainer`); :func:`check_protocol` is the one entry point.
"""

from __future__ import annotations

from skinnerlab.protocol.check_contingencies import check_contingencies
from skinnerlab.protocol.check_names import check_names, internal_predicates
from skinnerlab.protocol.check_phase_graph import check_phase_graph
from skinnerlab.protocol.check_schedule import check_schedules
from skinnerlab.protocol.check_scope import BUILTIN_FLAGS, check_expressions
from skinnerlab.protocol.check_trainer import check_trainer
from skinnerlab.protocol.finding import Finding
from skinnerlab.protocol.model import Protocol

__all__ = ["BUILTIN_FLAGS", "Finding", "check_protocol", "internal_predicates"]


def check_protocol(protocol: Protocol) -> list[Finding]:
    """Every fault the checker finds in ``protocol`` (empty when it is sound): its names, then its
    expressions, then its phase graph, then its schedules and contingencies, then
    what is done by hand; the loader sorts them into file
    order."""
    return [
        *check_names(protocol),
        *check_expressions(protocol),
        *check_phase_graph(protocol),
        *check_schedules(protocol),
        *check_contingencies(protocol),
        *check_trainer(protocol),
    ]
