"""The learner's exact behaviour on dmts.yaml, pinned: speed work must not change what it does.

The learner's per-step loop is tuned for speed (benchmarks/run_rate.py); every such change must
leave its decisions, and the predictors it creates and deletes, exactly as they were. Float sums
taken in another order, or a set iterated in another order, can change a run long after the step
where they differ, so the whole run of one seed is pinned. A change to the model that is meant to
change behaviour updates the fingerprint below, after checking learning across seeds
(``python benchmarks/departures.py``, whose table is in docs/model.md).
"""

from __future__ import annotations

import hashlib
import json

from skinnerlab.engine import ListSink, simulate
from skinnerlab.protocol import load_protocol
from skinnerlab.records import PredictorRecord, RunRecord, StepRecord

#: dmts.yaml, seed 0: (steps, sha256 of every decision and every predictor event).
PINNED = (3833, "ec8ff5ce4968")  # issue 13: the defaults re-measured (docs/model.md, "Departures")


def fingerprint(sink: ListSink) -> str:
    """A digest of what the subject did at each step and of every predictor created or deleted."""
    lines = []
    for record in sink.records:
        if isinstance(record, StepRecord):
            lines.append([record.t, record.action, record.predictor, record.requested_by, record.internal])
        elif isinstance(record, PredictorRecord) and record.event != "snapshot":
            lines.append([record.t, record.event, record.id, record.text, record.reason])
    return hashlib.sha256(json.dumps(lines).encode()).hexdigest()[:12]


def test_the_learner_behaves_exactly_as_pinned_on_dmts() -> None:
    sink = ListSink()
    simulate(load_protocol("protocols/dmts.yaml").protocol, sink, seed=0)
    steps = sink.of(RunRecord)[-1].steps
    assert (steps, fingerprint(sink)) == PINNED, (
        "the learner's behaviour changed: if that was meant, check learning across seeds and update PINNED"
    )
