"""`skinnerlab trace view|predictors|summary`: output, the default trace, bad input, errors without tracebacks."""

from __future__ import annotations

import json
import os
import re
from pathlib import Path

import pytest
from mcap.reader import make_reader
from typer.testing import CliRunner

from skinnerlab.cli import app
from skinnerlab.records import PredictorRecord, Record, RunRecord, StageRecord, StepRecord, TrialRecord
from skinnerlab.trace import TraceWriter

INITIAL = {"bar": "retracted", "light": "off"}
PRESS = "CAN(PRESS(bar)) ← AT(bar):fut"
FOOD = "RECEIVE(food) ← SEE(light) & PRESS(bar)"


def run_records(trials: int = 3) -> list[Record]:
    """A tiny FR1 run: four steps a trial, two predictors, a stage and a RunRecord."""
    records: list[Record] = [
        PredictorRecord(t=0, event="created", id=1, text=PRESS, consequent="CAN(PRESS(bar))"),
        PredictorRecord(t=0, event="created", id=2, text=FOOD, consequent="RECEIVE(food)"),
    ]
    t = 0
    for trial in range(1, trials + 1):
        start = t
        for phase, action, predictor in [(None, "GOTO(bar)", 1), ("lit", "PRESS(bar)", 2), ("lit", None, None)]:
            records.append(
                StepRecord(
                    t=t,
                    stage="fr1",
                    trial=trial,
                    phase=phase,
                    percepts=["SEE(light)"] if phase else [],
                    available=["GOTO(bar)", "PRESS(bar)"],
                    action=action,
                    predictor=predictor,
                    devices={**INITIAL, "light": "on"} if phase else INITIAL,
                    received=["food"] if action is None else [],
                )
            )
            t += 1
        records.append(TrialRecord(t=t - 1, stage="fr1", trial=trial, index=trial, start=start, outcome="correct"))
    records.append(
        PredictorRecord(
            t=t - 1,
            event="snapshot",
            id=2,
            text=FOOD,
            consequent="RECEIVE(food)",
            applications=trials,
            successes=trials,
            merit=1.0,
            demerit=0.0,
        )
    )
    records.append(
        StageRecord(
            t=t - 1,
            stage="fr1",
            index=0,
            start=0,
            reason="trials",
            trials=trials,
            steps=t,
            reinforcers=trials,
            correct=trials,
            incorrect=0,
            omissions=0,
        )
    )
    records.append(RunRecord(t=t - 1, reason="completed", steps=t, stages_completed=1))
    return records


def make_trace(path: Path, trials: int = 3) -> Path:
    """Write the tiny run to ``path``."""
    metadata = {
        "run": {"protocol": "fr1", "seed": "5", "subject": "predictors", "devices_initial": json.dumps(INITIAL)}
    }
    with TraceWriter(path, metadata=metadata) as writer:
        writer.write_all(run_records(trials))
    return path


@pytest.fixture
def trace_file(tmp_path: Path) -> Path:
    """A finished trace of three trials."""
    return make_trace(tmp_path / "fr1.mcap")


def test_view_prints_figure5_then_figure6(runner: CliRunner, trace_file: Path) -> None:
    result = runner.invoke(app, ["trace", "view", str(trace_file)])
    assert result.exit_code == 0, result.stderr
    assert result.stdout == (
        "6: -1-> GOTO(bar)\n"
        "7: SEE(light) -2-> PRESS(bar)\n"
        "  light: on\n"
        "8: SEE(light) -C-> (none)\n"
        "  light: on\n"
        "\n"
        f"1: {PRESS}\n"
        f"2: {FOOD}\n"
    )
    assert result.stderr == ""


def test_view_a_trial_or_steps(runner: CliRunner, trace_file: Path) -> None:
    result = runner.invoke(app, ["trace", "view", str(trace_file), "--trial", "1"])
    assert result.exit_code == 0, result.stderr
    assert result.stdout.splitlines()[0] == "0: -1-> GOTO(bar)"
    result = runner.invoke(app, ["trace", "view", str(trace_file), "--steps", "4:4"])
    assert result.exit_code == 0, result.stderr
    assert result.stdout == f"4: SEE(light) -2-> PRESS(bar)\n  light: on\n\n2: {FOOD}\n"


def test_view_defaults_to_the_newest_run(runner: CliRunner, tmp_path: Path, monkeypatch: pytest.MonkeyPatch) -> None:
    monkeypatch.chdir(tmp_path)
    result = runner.invoke(app, ["trace", "view"])
    assert result.exit_code == 1
    assert result.stderr.startswith("error: no trace given and no runs/*.mcap here")
    old = make_trace(tmp_path / "runs" / "b-old.mcap", trials=5)
    new = make_trace(tmp_path / "runs" / "a-new.mcap", trials=2)
    os.utime(old, (1_000_000, 1_000_000))
    os.utime(new, (2_000_000, 2_000_000))
    result = runner.invoke(app, ["trace", "view"])
    assert result.exit_code == 0, result.stderr
    assert result.stdout.startswith("3: -1-> GOTO(bar)\n")  # trial 2 of the newer file


@pytest.mark.parametrize("steps", ["abc", "3", "1:x", "5:2", ":"])
def test_bad_steps_is_a_usage_error(runner: CliRunner, trace_file: Path, steps: str) -> None:
    result = runner.invoke(app, ["trace", "view", str(trace_file), "--steps", steps])
    assert result.exit_code == 2
    assert "--steps" in result.stderr and "FIRST" in result.stderr
    assert "Traceback" not in result.stderr + result.stdout


def test_trial_and_steps_together_is_a_usage_error(runner: CliRunner, trace_file: Path) -> None:
    result = runner.invoke(app, ["trace", "view", str(trace_file), "--trial", "1", "--steps", "0:2"])
    assert result.exit_code == 2
    assert "not both" in result.stderr


def test_unknown_trial_is_an_error(runner: CliRunner, trace_file: Path) -> None:
    result = runner.invoke(app, ["trace", "view", str(trace_file), "--trial", "9"])
    assert result.exit_code == 1
    assert result.stderr == "error: no trial 9 in this trace: its trials run from 1 to 3\n"


def test_predictors(runner: CliRunner, trace_file: Path) -> None:
    result = runner.invoke(app, ["trace", "predictors", str(trace_file)])
    assert result.exit_code == 0, result.stderr
    lines = result.stdout.splitlines()
    assert lines[0].split() == ["id", "predictor", "applications", "successes", "merit", "demerit"]
    assert lines[1] == "CAN(PRESS(bar))"
    assert re.split(r"\s{2,}", lines[2].strip()) == ["1", PRESS, "0", "0", "0.000", "1.000"]
    assert lines[3] == "RECEIVE(food)"
    assert lines[4].split()[-4:] == ["3", "3", "1.000", "0.000"]
    result = runner.invoke(app, ["trace", "predictors", str(trace_file), "--at", "3"])
    assert result.stdout.splitlines()[4].split()[-4:] == ["0", "0", "0.000", "1.000"]  # before the snapshot


def test_summary_json(runner: CliRunner, trace_file: Path) -> None:
    result = runner.invoke(app, ["trace", "summary", str(trace_file), "--json"])
    assert result.exit_code == 0, result.stderr
    figures = json.loads(result.stdout)
    assert figures["protocol"] == "fr1" and figures["seed"] == 5 and figures["complete"] is True
    assert figures["steps"] == 9
    assert figures["stages"] == [
        {
            "name": "fr1",
            "reason": "trials",
            "trials": 3,
            "steps": 9,
            "reinforcers": 3,
            "correct": 3,
            "incorrect": 0,
            "omissions": 0,
            "corrections": 0,
            "accuracy": 1.0,
            "accuracy_last_20": 1.0,
            "measures": None,
            "by_variable": {},
            "detection": None,
        }
    ]
    assert figures["matching"] == {"stages": [], "fit": None}
    assert figures["predictors_created"] == {"total": 2, "by_consequent": {"CAN(PRESS(bar))": 1, "RECEIVE(food)": 1}}


def test_summary_table(runner: CliRunner, trace_file: Path) -> None:
    result = runner.invoke(app, ["trace", "summary", str(trace_file)])
    assert result.exit_code == 0, result.stderr
    assert result.stdout.splitlines()[0] == "protocol fr1   seed 5   subject predictors   steps 9   complete"
    assert "\x1b" not in result.stdout  # no ANSI codes when not a terminal


def test_a_truncated_trace_warns_on_stderr(runner: CliRunner, tmp_path: Path) -> None:
    whole = make_trace(tmp_path / "whole.mcap")
    with whole.open("rb") as stream:
        summary = make_reader(stream).get_summary()
    assert summary is not None
    data = whole.read_bytes()
    step_channel = next(channel.id for channel in summary.channels.values() if channel.topic == "/step")
    chunk = next(index for index in summary.chunk_indexes if step_channel in index.message_index_offsets)
    for end, steps in [
        (chunk.chunk_start_offset + chunk.chunk_length, "9 steps up to step 8"),
        (chunk.chunk_start_offset, "0 steps"),
    ]:
        cut = tmp_path / f"cut{end}.mcap"
        cut.write_bytes(data[:end])
        result = runner.invoke(app, ["trace", "summary", str(cut)])
        assert result.exit_code == 0, result.stderr
        assert result.stderr == f"warning: {cut}: trace is truncated (the run was killed?): recovered {steps}\n"
        assert "incomplete" in result.stdout


@pytest.mark.parametrize("command", ["view", "predictors", "summary"])
def test_missing_file(runner: CliRunner, tmp_path: Path, command: str) -> None:
    result = runner.invoke(app, ["trace", command, str(tmp_path / "nope.mcap")])
    assert result.exit_code == 1
    assert result.stderr == f"error: {tmp_path / 'nope.mcap'}: no such file\n"


@pytest.mark.parametrize("command", ["view", "predictors", "summary"])
def test_not_a_trace(runner: CliRunner, tmp_path: Path, command: str) -> None:
    path = tmp_path / "protocol.yaml"
    path.write_text("name: fr1\nstages: []\n")
    result = runner.invoke(app, ["trace", command, str(path)])
    assert result.exit_code == 1
    assert result.stderr == f"error: {path} is not an MCAP trace file\n"
    assert "Traceback" not in result.stdout + result.stderr


def test_help(runner: CliRunner) -> None:
    result = runner.invoke(app, ["trace", "--help"])
    assert result.exit_code == 0
    assert all(command in result.stdout for command in ("view", "predictors", "summary"))


@pytest.mark.parametrize("command", ["view", "summary", "predictors"])
def test_dev_zero_is_a_worded_error(runner: CliRunner, command: str) -> None:
    if not Path("/dev/zero").exists():
        pytest.skip("no /dev/zero here")
    result = runner.invoke(app, ["trace", command, "/dev/zero"])
    assert result.exit_code == 1
    assert result.stderr == "error: /dev/zero is a character device, not a trace file\n"


def test_a_fifo_is_a_worded_error(runner: CliRunner, tmp_path: Path) -> None:
    if not hasattr(os, "mkfifo"):
        pytest.skip("no FIFOs here")
    fifo = tmp_path / "run.mcap"
    os.mkfifo(fifo)  # opening it to read would wait for a writer forever
    result = runner.invoke(app, ["trace", "view", str(fifo)])
    assert result.exit_code == 1
    assert result.stderr == f"error: {fifo} is a pipe (FIFO), not a trace file\n"


def test_the_trace_commands_import_the_trace_modules_only_when_run() -> None:
    """``skinnerlab --help`` must not pay for mcap and pydantic: cli/trace.py imports them inside its commands."""
    import ast

    import skinnerlab.cli.trace as module

    tree = ast.parse(Path(module.__file__).read_text())
    top = [node for node in tree.body if isinstance(node, ast.Import | ast.ImportFrom)]
    names = [alias.name for node in top if isinstance(node, ast.Import) for alias in node.names]
    names += [node.module or "" for node in top if isinstance(node, ast.ImportFrom)]
    assert not [name for name in names if name.startswith(("skinnerlab.trace", "mcap", "pydantic"))], names
