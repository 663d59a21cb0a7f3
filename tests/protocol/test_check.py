"""Tests of skinnerlab.protocol.check and its rooms: each check module finds the faults of its kind,
and check_protocol is their sum (the corpus in test_malformed_protocols.py pins the wording)."""

from __future__ import annotations

from test_malformed_protocols import BASE, replaced

from skinnerlab.protocol.check import Finding, check_protocol
from skinnerlab.protocol.check_names import check_names
from skinnerlab.protocol.check_phase_graph import check_phase_graph
from skinnerlab.protocol.check_scope import check_expressions
from skinnerlab.protocol.model import Protocol
from skinnerlab.protocol.yaml_document import parse_yaml


def protocol(text: str) -> Protocol:
    return Protocol.model_validate(parse_yaml(text, "p.yaml").data)


def test_the_base_protocol_has_no_findings() -> None:
    assert check_protocol(protocol(BASE)) == []


def test_a_misspelt_phase_is_a_finding_of_names_only() -> None:
    found = protocol(replaced("outcome: correct, choice: $side, next: drink", "outcome: correct, next: drnk"))
    (finding,) = check_names(found)
    assert finding == Finding(
        ("stages", 0, "trial", "phases", "present", "on", "PRESS(lever)", "next"),
        "unknown phase (or 'end') 'drnk'; did you mean 'drink'?",
    )
    assert list(check_expressions(found)) == []
    assert [f.message for f in check_phase_graph(found)] == ["phase 'drink' can never be reached from 'present'"]
    assert check_protocol(found) == [*check_names(found), *check_expressions(found), *check_phase_graph(found)]


def test_an_unknown_state_in_an_effect_is_a_finding_of_scope() -> None:
    found = protocol(replaced("enter: [lever := extended]", "enter: [lever := extnded]"))
    assert list(check_names(found)) == [] and list(check_phase_graph(found)) == []
    (finding,) = check_expressions(found)
    assert finding.loc == ("stages", 0, "trial", "phases", "present", "enter", 0)
    assert finding.message == "in 'lever := extnded': unknown state of lever 'extnded'; did you mean 'extended'?"
    assert finding.fragment == "lever := extnded"


def test_a_stage_that_never_ends_is_a_finding_of_the_phase_graph() -> None:
    found = protocol(replaced("    trials: 10\n", ""))
    assert list(check_names(found)) == [] and list(check_expressions(found)) == []
    (finding,) = check_phase_graph(found)
    assert finding.loc == ("stages", 0, "name")
    assert finding.message.startswith("stage 'train' never ends")
