"""``skinnerlab run``: runs a protocol, prints each stage's figures, writes and protects its trace."""

from __future__ import annotations

import hashlib
import json
import os
import signal
import struct
from pathlib import Path

import pytest
from typer.testing import CliRunner

import skinnerlab.run as run_module
from skinnerlab.cli import app
from skinnerlab.errors import SkinnerlabError, TraceError
from skinnerlab.run import run_protocol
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
    assert "stopped after 400 steps (--max-steps) before the last stage ended" in result.stderr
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


# --- what --force may replace (issue 10, item 1) ------------------------------------------------


def test_the_protocol_file_is_never_the_output(runner: CliRunner, in_tmp: Path) -> None:
    protocol = in_tmp / "my.yaml"
    protocol.write_text(Path(DMTS).read_text())
    before = protocol.read_bytes()
    for out in ("my.yaml", str(protocol), "./sub/../my.yaml"):
        result = runner.invoke(app, ["run", "my.yaml", "--max-steps", "20", "--out", out, "--force"])
        assert result.exit_code == 1
        assert "is the protocol file of this command" in result.stderr and "Traceback" not in result.stderr
        assert protocol.read_bytes() == before
    (in_tmp / "sub").mkdir()
    assert runner.invoke(app, ["run", "my.yaml", "--out", "./sub/../my.yaml", "--force"]).exit_code == 1
    (in_tmp / "hard.yaml").hardlink_to(protocol)  # the same file under another name
    result = runner.invoke(app, ["run", "my.yaml", "--max-steps", "20", "--out", "hard.yaml", "--force"])
    assert result.exit_code == 1 and "is the protocol file" in result.stderr
    assert protocol.read_bytes() == before


@pytest.mark.parametrize("force", [[], ["--force"]])
def test_a_file_that_is_not_a_trace_is_never_replaced(runner: CliRunner, in_tmp: Path, force: list[str]) -> None:
    notes = in_tmp / "notes.txt"
    notes.write_text("a week of lab notes\n")
    result = runner.invoke(app, ["run", DMTS, "--max-steps", "20", "--out", "notes.txt", *force])
    assert result.exit_code == 1
    assert "notes.txt exists and is not a trace written by skinnerlab; it is never replaced" in result.stderr
    assert "Traceback" not in result.stderr
    assert notes.read_text() == "a week of lab notes\n"
    assert sorted(p.name for p in in_tmp.iterdir()) == ["notes.txt"]  # no .partial, nothing run


def test_other_odd_targets_are_refused(runner: CliRunner, in_tmp: Path) -> None:
    run = ["run", DMTS, "--max-steps", "20", "--force", "--out"]
    (in_tmp / "folder.mcap").mkdir()
    result = runner.invoke(app, [*run, "folder.mcap"])
    assert result.exit_code == 1 and "folder.mcap is a directory" in result.stderr
    assert runner.invoke(app, ["run", DMTS, "--max-steps", "20", "--out", "real.mcap"]).exit_code == 0
    real = (in_tmp / "real.mcap").read_bytes()
    (in_tmp / "link.mcap").symlink_to("real.mcap")  # a link to a trace: neither it nor the link is replaced
    result = runner.invoke(app, [*run, "link.mcap"])
    assert result.exit_code == 1 and "link.mcap is a symbolic link (to real.mcap)" in result.stderr
    assert (in_tmp / "link.mcap").is_symlink() and (in_tmp / "real.mcap").read_bytes() == real
    os.mkfifo(in_tmp / "pipe.mcap")  # must not block
    result = runner.invoke(app, [*run, "pipe.mcap"])
    assert result.exit_code == 1 and "pipe.mcap is not a regular file" in result.stderr


def test_force_replaces_a_trace_cut_short_by_a_killed_run(runner: CliRunner, in_tmp: Path) -> None:
    arguments = ["run", DMTS, "--subject", "random", "--max-steps", "300", "--out", "run.mcap"]
    assert runner.invoke(app, arguments).exit_code == 0
    whole = (in_tmp / "run.mcap").read_bytes()
    (in_tmp / "run.mcap").write_bytes(whole[: len(whole) // 3])  # as a SIGKILL leaves it
    without = runner.invoke(app, arguments)
    assert without.exit_code == 1 and "already exists; pass --force" in without.stderr
    assert runner.invoke(app, [*arguments, "--force"]).exit_code == 0
    assert (in_tmp / "run.mcap").read_bytes() == whole


# --- a failed run keeps the old trace (item 2) --------------------------------------------------


class _BrokenError(Exception):
    pass


def _failing_after(monkeypatch: pytest.MonkeyPatch, records: int, error: Exception) -> None:
    """Make every run fail with ``error`` once ``records`` records have been written (a sink that raises)."""
    real = run_module.simulate

    def simulate(protocol, sink, **options):  # type: ignore[no-untyped-def]
        written = 0

        class Failing:
            def write(self, record: object) -> None:
                nonlocal written
                written += 1
                if written > records:
                    raise error
                sink.write(record)

        return real(protocol, Failing(), **options)

    monkeypatch.setattr(run_module, "simulate", simulate)


@pytest.mark.parametrize("error", [SkinnerlabError("the subject broke"), _BrokenError("a bug")])
def test_a_run_that_fails_leaves_the_old_trace_untouched(
    runner: CliRunner, in_tmp: Path, monkeypatch: pytest.MonkeyPatch, error: Exception
) -> None:
    arguments = ["run", DMTS, "--subject", "random", "--max-steps", "2000", "--out", "run.mcap", "--force"]
    assert runner.invoke(app, arguments).exit_code == 0
    before = (in_tmp / "run.mcap").read_bytes()
    _failing_after(monkeypatch, 1500, error)
    result = runner.invoke(app, [*arguments[:-3], "--seed", "9", *arguments[-3:]])
    assert result.exit_code == 1
    if isinstance(error, SkinnerlabError):
        assert "error: the subject broke" in result.stderr
    assert (in_tmp / "run.mcap").read_bytes() == before
    assert sorted(p.name for p in in_tmp.iterdir()) == ["run.mcap"]  # the partial trace is gone


def test_ctrl_c_keeps_a_complete_trace_of_the_steps_so_far_under_the_final_name(tmp_path: Path) -> None:
    out = tmp_path / "run.mcap"
    run_protocol(DMTS, subject="random", max_steps=400, out=out)
    count = 0

    def press_ctrl_c(record: object) -> None:
        nonlocal count
        count += 1
        if count == 700:
            os.kill(os.getpid(), signal.SIGINT)  # a real Ctrl-C

    result = run_protocol(DMTS, subject="random", seed=5, out=out, force=True, progress=press_ctrl_c)
    assert result.reason == "interrupted"
    trace = read_trace(out)
    assert trace.complete and trace.run is not None and trace.run.reason == "interrupted"
    assert trace.run_metadata["seed"] == "5" and trace.run.steps == result.steps > 0 and trace.steps
    assert sorted(p.name for p in tmp_path.iterdir()) == ["run.mcap"]


def test_without_force_nothing_runs_when_the_target_exists(in_tmp: Path, monkeypatch: pytest.MonkeyPatch) -> None:
    run_protocol(DMTS, subject="random", max_steps=30, out="run.mcap")
    monkeypatch.setattr(run_module, "simulate", lambda *a, **k: pytest.fail("the run started"))
    with pytest.raises(TraceError, match="already exists"):
        run_protocol(DMTS, subject="random", max_steps=30, out="run.mcap")


# --- --max-steps above the protocol's (item 15) and traces independent of the directory (item 16) ---


def test_max_steps_above_the_protocols_limit_wins_and_is_recorded(runner: CliRunner, in_tmp: Path) -> None:
    capped = ["run", DMTS, "--subject", "random", "--set", "max_steps=100"]
    result = runner.invoke(app, [*capped, "--max-steps", "250", "--out", "above.mcap"])
    assert result.exit_code == 0, result.stderr
    above = read_trace(in_tmp / "above.mcap")
    assert above.run is not None and (above.run.reason, above.run.steps) == ("max_steps", 250)
    assert above.run_metadata["max_steps"] == "250"
    assert runner.invoke(app, [*capped, "--out", "default.mcap"]).exit_code == 0
    default = read_trace(in_tmp / "default.mcap")
    assert default.run is not None and default.run.steps == 100
    assert default.run_metadata["max_steps"] == "100"  # what applied: the protocol's, not ""
    assert "stopped after 250 steps (--max-steps)" in result.stderr


def test_the_same_run_from_another_directory_gives_the_same_bytes(
    runner: CliRunner, tmp_path: Path, monkeypatch: pytest.MonkeyPatch
) -> None:
    text = Path(DMTS).read_text()
    (tmp_path / "a").mkdir()
    (tmp_path / "b" / "deep").mkdir(parents=True)
    (tmp_path / "a" / "dmts.yaml").write_text(text)
    (tmp_path / "b" / "deep" / "dmts.yaml").write_text(text)
    monkeypatch.chdir(tmp_path / "a")
    first = runner.invoke(app, ["run", "dmts.yaml", "--seed", "2", "--max-steps", "300", "--out", "../one.mcap"])
    monkeypatch.chdir(tmp_path / "b")
    out = str(tmp_path / "two.mcap")
    second = runner.invoke(app, ["run", "./deep/dmts.yaml", "--seed", "2", "--max-steps", "300", "--out", out])
    assert first.exit_code == 0 and second.exit_code == 0, first.stderr + second.stderr
    assert (tmp_path / "one.mcap").read_bytes() == (tmp_path / "two.mcap").read_bytes()
    run = read_trace(tmp_path / "one.mcap").run_metadata
    assert run["protocol_file"] == "dmts.yaml"
    assert run["protocol_sha256"] == hashlib.sha256(text.encode()).hexdigest()
    assert str(tmp_path) not in json.dumps(read_trace(tmp_path / "two.mcap").metadata)


@pytest.mark.parametrize("cut", ["half", "header"])
def test_a_partial_trace_left_by_a_killed_run_is_replaced_and_anything_else_in_its_place_refused(
    runner: CliRunner, in_tmp: Path, cut: str
) -> None:
    """A partial left by a killed run is replaced, wherever the kill cut it: half written, or just past the MCAP
    header (skinnerlab's, naming its writer), before the run's metadata was whole (a sweep's worker killed at
    the start of a run, its run then retried)."""
    arguments = ["run", DMTS, "--subject", "random", "--max-steps", "200", "--out", "run.mcap"]
    assert runner.invoke(app, arguments).exit_code == 0
    whole = (in_tmp / "run.mcap").read_bytes()
    _, header_length = struct.unpack("<BQ", whole[8:17])  # the magic, then the Header record
    end = len(whole) // 2 if cut == "half" else 17 + header_length + 5
    (in_tmp / "run.mcap").rename(in_tmp / "run.mcap.partial")
    (in_tmp / "run.mcap.partial").write_bytes(whole[:end])  # as a SIGKILL leaves it
    assert runner.invoke(app, arguments).exit_code == 0
    assert sorted(p.name for p in in_tmp.iterdir()) == ["run.mcap"] and (in_tmp / "run.mcap").read_bytes() == whole
    (in_tmp / "other.mcap.partial").write_text("my notes, by chance so named\n")
    result = runner.invoke(app, [*arguments[:-1], "other.mcap"])
    assert result.exit_code == 1 and "other.mcap.partial is in the way" in result.stderr
    assert (in_tmp / "other.mcap.partial").read_text() == "my notes, by chance so named\n"
    assert not (in_tmp / "other.mcap").exists()


@pytest.mark.parametrize("limit", [0, -3, True, 2.5])
def test_a_bad_max_steps_from_python_is_an_error_before_anything_runs(tmp_path: Path, limit: object) -> None:
    from skinnerlab.batch import run_batch

    with pytest.raises(SkinnerlabError, match="max_steps is a whole number"):
        run_protocol(DMTS, max_steps=limit, out=tmp_path / "run.mcap")  # type: ignore[arg-type]
    with pytest.raises(SkinnerlabError, match="max_steps is a whole number"):
        run_batch(DMTS, [0], max_steps=limit, out=tmp_path / "batch")  # type: ignore[arg-type]
    assert list(tmp_path.iterdir()) == []


def test_a_seed_too_large_for_a_trace_is_a_worded_error(runner: CliRunner, in_tmp: Path) -> None:
    result = runner.invoke(app, ["run", str(DMTS), "--seed", str(2**63), "--max-steps", "5"])
    assert result.exit_code == 1
    assert (
        result.stderr
        == "error: a seed is a whole number from 0 to 9,223,372,036,854,775,807, not 9223372036854775808\n"
    )
    assert not (in_tmp / "runs").exists() or not any((in_tmp / "runs").iterdir())
    result = runner.invoke(app, ["run", str(DMTS), "--seed", "9" * 5000])  # past what the option parser reads
    assert result.exit_code == 2 and "Invalid value for '--seed'" in result.stderr
    assert "Traceback" not in result.stderr and len(result.stderr) < 2000
