"""``preset: paper`` (issue 13 §2; docs/model.md, "Departures from the paper"): one key selects the
paper's literal reading of every departure, explicit keys still win, ``--set subject.preset=paper``
works, and the trace stores the values actually used.
"""

from __future__ import annotations

import json
import re
from pathlib import Path
from typing import Any

import pytest
from typer.testing import CliRunner

from skinnerlab.cli import app
from skinnerlab.parameters import PAPER_PRESET, SkinnerbotParameters, dotted, value_at
from skinnerlab.protocol import load_protocol
from skinnerlab.trace import read_trace

ROOT = Path(__file__).resolve().parents[2]
DMTS = ROOT / "protocols" / "dmts.yaml"


PAPER = dotted(PAPER_PRESET)


def test_the_preset_names_each_measured_reading_and_the_defaults_depart_from_three() -> None:
    """Every reading measured against the paper's (docs/model.md, "Departures from the paper") is a key
    of the preset; the default departs from the paper exactly where the departure measurably helped: one
    pick on a tie (R20) and growth on a trigger (R7)."""
    default = SkinnerbotParameters()
    assert set(PAPER) == {
        "picks_on_tie",
        "best_pools",
        "grow_on",
        "deletion.cooldown",
        "deletion.subset_keeps_instrumental",
        "nonstationarity.max_resets",
    }
    departing = {key for key, paper in PAPER.items() if value_at(default, key) != paper}
    assert departing == {"picks_on_tie", "grow_on"}


def test_preset_paper_sets_every_literal_reading() -> None:
    paper = SkinnerbotParameters(preset="paper")
    for key, value in PAPER.items():
        assert value_at(paper, key) == value, key
    # what the preset does not name keeps the default
    default = SkinnerbotParameters()
    untouched = {k: v for k, v in paper.model_dump().items() if k not in {"preset", *PAPER_PRESET}}
    assert untouched == {k: v for k, v in default.model_dump().items() if k in untouched}
    assert paper.deletion.false_alarm_demerit == default.deletion.false_alarm_demerit
    assert paper.nonstationarity.window == default.nonstationarity.window


def test_the_default_preset_is_the_defaults() -> None:
    assert SkinnerbotParameters(preset="default") == SkinnerbotParameters()
    assert SkinnerbotParameters().preset == "default"


@pytest.mark.parametrize(
    ("given", "key", "expected"),
    [
        ({"exploration": 0.2}, "exploration", 0.2),
        ({"picks_on_tie": 3}, "picks_on_tie", 3),
        ({"best_pools": "predicates"}, "best_pools", "predicates"),
        ({"deletion": {"cooldown": 50}}, "deletion.cooldown", 50),
        ({"nonstationarity": {"max_resets": 1}}, "nonstationarity.max_resets", 1),
    ],
)
def test_explicit_keys_win_over_the_preset(given: dict[str, Any], key: str, expected: object) -> None:
    parameters = SkinnerbotParameters.model_validate({"kind": "skinnerbot", "preset": "paper", **given})
    assert value_at(parameters, key) == expected
    # the rest of the preset still applies, nested siblings included
    for other, value in PAPER.items():
        if other != key:
            assert value_at(parameters, other) == value, other


def test_a_nested_model_given_whole_is_kept_whole() -> None:
    """A nested model passed as an object (not a mapping) is explicit in every field."""
    from skinnerlab.parameters import Deletion

    parameters = SkinnerbotParameters(preset="paper", deletion=Deletion())
    assert parameters.deletion == Deletion()
    assert parameters.picks_on_tie == 2


def test_the_resolved_parameters_validate_back_to_themselves() -> None:
    """What the trace stores (model_dump_json) reads back as the same values."""
    paper = SkinnerbotParameters.model_validate({"preset": "paper", "exploration": 0.2})
    assert SkinnerbotParameters.model_validate_json(paper.model_dump_json()) == paper


@pytest.mark.parametrize("key", ["subject.preset=paper", "preset=paper"])
def test_set_subject_preset(key: str) -> None:
    subject = load_protocol(DMTS, (key, "subject.deletion.cooldown=7")).protocol.subject
    assert isinstance(subject, SkinnerbotParameters)
    assert subject.preset == "paper"
    assert subject.deletion.cooldown == 7  # explicit, over the preset's 0
    assert subject.deletion.subset_keeps_instrumental is False
    assert subject.picks_on_tie == 2 and subject.nonstationarity.max_resets is None


def test_preset_in_a_protocol_file_with_a_users_key(tmp_path: Path) -> None:
    text = DMTS.read_text()
    subject = re.compile(r"^subject:.*?(?=^\S)", re.M | re.S)
    assert subject.search(text), "dmts.yaml has a subject block"
    written = tmp_path / "dmts.yaml"
    written.write_text(subject.sub("subject: {kind: skinnerbot, preset: paper, exploration: 0.2}\n", text, count=1))
    parameters = load_protocol(written).protocol.subject
    assert isinstance(parameters, SkinnerbotParameters)
    assert parameters.exploration == 0.2 and parameters.best_pools == "separate"


def test_the_cli_run_stores_the_values_used(runner: CliRunner, tmp_path: Path, monkeypatch: pytest.MonkeyPatch) -> None:
    monkeypatch.chdir(tmp_path)
    args = ["run", str(DMTS), "--set", "subject.preset=paper", "--set", "subject.picks_on_tie=3"]
    result = runner.invoke(app, [*args, "--max-steps", "200", "--out", "paper.mcap"])
    assert result.exit_code == 0, result.stderr
    stored = json.loads(read_trace(tmp_path / "paper.mcap").run_metadata["parameters"])
    assert stored["preset"] == "paper"
    assert stored["picks_on_tie"] == 3
    assert stored["deletion"]["cooldown"] == 0 and stored["deletion"]["subset_keeps_instrumental"] is False
    assert stored["nonstationarity"]["max_resets"] is None
    assert stored["grow_on"] == "every-reward" and stored["best_pools"] == "separate"


def _word(value: object) -> str:
    """A parameter value as the departures table of docs/model.md spells it first."""
    if value is None:
        return "none"
    if isinstance(value, bool):
        return str(value).lower()
    return str(value)


def test_the_departures_table_of_model_md_matches_the_parameters() -> None:
    """docs/model.md, "Departures from the paper": a row per entry of PAPER_PRESET, with today's
    default and the preset's value (the first word of each cell)."""
    doc = (ROOT / "docs" / "model.md").read_text(encoding="utf-8")
    section = doc.split("## Departures from the paper", 1)[1].split("\n## ", 1)[0]
    rows = [line.split(" | ") for line in section.splitlines() if line.startswith("| [R")]
    found = {cells[1].strip("`"): (cells[2], cells[3]) for cells in rows}
    assert set(found) == set(PAPER)
    default = SkinnerbotParameters()
    for key, (default_cell, paper_cell) in found.items():
        assert default_cell.split()[0].strip("`") == _word(value_at(default, key)), key
        assert paper_cell.split()[0].strip("`") == _word(PAPER[key]), key
