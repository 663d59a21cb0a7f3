"""Tests of skinnerlab.protocol.overrides: ``--set key=value`` parsed, applied, and named in problems."""

from __future__ import annotations

from typing import Any

import pytest

from skinnerlab.errors import Problem, ProtocolError
from skinnerlab.protocol.overrides import apply_override, overridden, override_problem, parse_override


def test_a_key_of_the_subject_may_skip_subject() -> None:
    override = parse_override("exploration=0.2")
    assert (override.path, override.value, str(override)) == (("subject", "exploration"), 0.2, "--set exploration=0.2")


def test_the_value_is_yaml_and_text_that_is_not_stays_text() -> None:
    assert parse_override("stages.shaping.trials = 50").value == 50
    assert parse_override("name=[a").value == "[a"
    assert parse_override("name=").value == ""


def test_an_unknown_key_is_refused_with_did_you_mean() -> None:
    with pytest.raises(ProtocolError) as caught:
        parse_override("explor=1")
    assert caught.value.problems == [
        Problem("--set explor=1", 0, 0, "unknown key 'explor'; did you mean 'exploration'?")
    ]


def test_a_stage_may_be_named_instead_of_numbered() -> None:
    data: dict[str, Any] = {"stages": [{"name": "shaping", "trials": 3}]}
    override = parse_override("stages.shaping.trials=50")
    assert apply_override(data, override) == []
    assert data == {"stages": [{"name": "shaping", "trials": 50}]}
    assert overridden(("stages", 0, "trials"), [override], data) is override
    assert overridden(("stages", 0, "name"), [override], data) is None


def test_an_unknown_stage_is_a_problem_of_the_override() -> None:
    data: dict[str, Any] = {"stages": [{"name": "shaping", "trials": 3}]}
    assert apply_override(data, parse_override("stages.shapin.trials=50")) == [
        Problem("--set stages.shapin.trials=50", 0, 0, "no item 'shapin' in stages; did you mean 'shaping'?")
    ]


def test_a_fault_in_an_overridden_value_names_the_override() -> None:
    problem = override_problem(parse_override("stages.0.trials=x"), ("stages", 0, "trials"), "bad")
    assert str(problem) == "--set stages.0.trials=x: stages.0.trials: bad"


def test_applying_an_override_never_changes_the_override() -> None:
    """A mapping value is copied in: a later override of a key inside it edits the protocol's data, not the
    Override, so the same overrides applied to a second protocol give the same result."""
    whole, inner = parse_override("subject={kind: qlearning}"), parse_override("subject.alpha=0.5")
    results = []
    for _ in range(2):
        data: dict[str, Any] = {"name": "p"}
        assert apply_override(data, whole) == [] and apply_override(data, inner) == []
        results.append(data["subject"])
    assert results == [{"kind": "qlearning", "alpha": 0.5}] * 2
    assert whole.value == {"kind": "qlearning"}
    fresh: dict[str, Any] = {"name": "p"}
    apply_override(fresh, whole)
    assert fresh["subject"] == {"kind": "qlearning"}
