"""``skinnerlab run``: runs a protocol, prints each stage's figures, writes and protects its trace."""

from __future__ import annotations

import json
from pathlib import Path

import pytest
from typer.testing import CliRunner

from skinnerlab.cli import app
from skinnerlab.trace import read_trace

DMTS = str(Path(__file__).resolve().parents[2] / "protocols" / "dmts.yaml")


@pytest.fixture
def in_tmp(tmp_path: Path, monkeypatch: pytest.MonkeyPatch) -> Path:
    monkeypatch.chdir(tmp_path)
    return tmp_path


def test_run_writes_a_trace_named_after_the_protocol_and_seed(runner: CliRunner, in_tmp: Path) -> None:
    result = runner.invoke(app, ["run", DMTS, "--subject", "random", "--seed", "4", "--max-steps", "400"])
    assert result.exit_code == 0, result.stderr
    trace = in_tmp / "runs" / "dmts-random-seed4.mcap"
    assert trace.exists()
    assert f"trace: {Path('runs') / 'dmts-random-seed4.mcap'}" in result.stdout
    for column in ("stage", "trials", "steps", "reinforcers", "correct", "incorrect", "accuracy"):
        assert column in result.stdout
    assert "magazine" in result.stdout
    assert "stopped after 400 steps" in result.stderr
    read = read_trace(trace)
    assert read.complete and len(read.steps) == 400
    assert read.metadata["run"]["seed"] == "4" and read.metadata["run"]["subject"] == "random"
    assert read.attachments["protocol.yaml"] == Path(DMTS).read_bytes()


def test_an_existing_trace_is_kept_without_force(runner: CliRunner, in_tmp: Path) -> None:
    arguments = ["run", DMTS, "--subject", "random", "--max-steps", "50", "--out", "one.mcap"]
    assert runner.invoke(app, arguments).exit_code == 0
    before = (in_tmp / "one.mcap").read_bytes()
    again = runner.invoke(app, arguments)
    assert again.exit_code == 1
    assert "already exists" in again.stderr and "--force" in again.stderr
    assert "Traceback" not in again.stderr
    assert (in_tmp / "one.mcap").read_bytes() == before
    assert runner.invoke(app, [*arguments, "--force"]).exit_code == 0


def test_the_same_protocol_and_seed_give_a_byte_identical_trace(runner: CliRunner, in_tmp: Path) -> None:
    for name in ("a.mcap", "b.mcap"):
        result = runner.invoke(app, ["run", DMTS, "--seed", "7", "--max-steps", "1500", "--out", name])
        assert result.exit_code == 0, result.stderr
    assert (in_tmp / "a.mcap").read_bytes() == (in_tmp / "b.mcap").read_bytes()
    other = runner.invoke(app, ["run", DMTS, "--seed", "8", "--max-steps", "1500", "--out", "c.mcap"])
    assert other.exit_code == 0
    assert (in_tmp / "c.mcap").read_bytes() != (in_tmp / "a.mcap").read_bytes()


def test_the_learner_reports_predictors_per_stage(runner: CliRunner, in_tmp: Path) -> None:
    result = runner.invoke(app, ["run", DMTS, "--max-steps", "1200", "--out", "learn.mcap"])
    assert result.exit_code == 0, result.stderr
    assert "predictors +/−" in result.stdout
    summary = runner.invoke(app, ["trace", "summary", "learn.mcap", "--json"])
    data = json.loads(summary.stdout)
    assert data["subject"] == "skinnerbot" and data["predictors_created"]["total"] > 0


def test_an_invalid_protocol_gets_the_validate_errors(runner: CliRunner, in_tmp: Path) -> None:
    bad = in_tmp / "bad.yaml"
    bad.write_text(Path(DMTS).read_text().replace("start: port-loc", "start: port-lc"))
    result = runner.invoke(app, ["run", str(bad)])
    assert result.exit_code == 1
    assert f"{bad}:24:10: unknown location 'port-lc'; did you mean 'port-loc'?" in result.stderr
    assert "Traceback" not in result.stderr


@pytest.mark.parametrize(
    ("arguments", "message"),
    [
        (["--subject", "rnadom"], "did you mean 'random'?"),
        (["--set", "subject.explortion=0.2"], "explortion"),
        (["--set", "nonsense"], "expected key=value"),
    ],
)
def test_bad_options_are_errors_not_tracebacks(
    runner: CliRunner, in_tmp: Path, arguments: list[str], message: str
) -> None:
    result = runner.invoke(app, ["run", DMTS, "--max-steps", "10", *arguments])
    assert result.exit_code == 1
    assert message in result.stderr
    assert "Traceback" not in result.stderr


def test_a_missing_protocol_and_a_wrong_flag(runner: CliRunner, in_tmp: Path) -> None:
    missing = runner.invoke(app, ["run", "nowhere.yaml"])
    assert missing.exit_code == 1 and "nowhere.yaml: no such file" in missing.stderr
    wrong = runner.invoke(app, ["run", DMTS, "--sead", "3"])
    assert wrong.exit_code == 2
