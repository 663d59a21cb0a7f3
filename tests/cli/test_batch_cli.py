"""``skinnerlab batch``: seeds in parallel, one trace each, a summary across seeds, failures and resuming."""

from __future__ import annotations

from pathlib import Path
from typing import Any

import pytest
from typer.testing import CliRunner

import skinnerlab.batch as batch_module
import skinnerlab.cli.batch as batch_cli
from skinnerlab.batch import BatchInterruptedError, BatchResult
from skinnerlab.cli import app
from skinnerlab.trace import read_trace

PROTOCOLS = Path(__file__).resolve().parents[2] / "protocols"
MAGAZINE = str(PROTOCOLS / "magazine.yaml")
DMTS = str(PROTOCOLS / "dmts.yaml")
SHORT = ["--subject", "random", "--max-steps", "200"]


@pytest.fixture
def in_tmp(tmp_path: Path, monkeypatch: pytest.MonkeyPatch) -> Path:
    monkeypatch.chdir(tmp_path)
    return tmp_path


def test_batch_writes_one_trace_per_seed_and_a_summary(runner: CliRunner, in_tmp: Path) -> None:
    result = runner.invoke(app, ["batch", MAGAZINE, "--seeds", "0..2,7", "--jobs", "2", *SHORT])
    assert result.exit_code == 0, result.stderr
    directory = in_tmp / "runs" / "magazine-random"
    assert sorted(path.name for path in directory.iterdir()) == [f"seed{s}.mcap" for s in (0, 1, 2, 7)]
    for seed in (0, 1, 2, 7):
        run = read_trace(directory / f"seed{seed}.mcap").run_metadata
        assert run["seed"] == str(seed) and run["subject"] == "random" and run["max_steps"] == "200"
    assert "magazine" in result.stdout
    assert f"traces: {Path('runs') / 'magazine-random'}   (4 run, 0 skipped, 0 failed of 4 seeds)" in result.stdout
    assert "Traceback" not in result.stderr


def test_the_summary_is_the_one_across_traces_when_there_is_one(
    runner: CliRunner, in_tmp: Path, monkeypatch: pytest.MonkeyPatch
) -> None:
    seen: list[list[Path]] = []

    def summarize(paths: list[Path]) -> dict[str, Any]:
        seen.append(list(paths))
        return {"traces": len(paths)}

    monkeypatch.setattr(batch_cli, "_across", lambda: (summarize, lambda data: f"ACROSS {data['traces']} traces"))
    result = runner.invoke(app, ["batch", MAGAZINE, "--seeds", "3,1", "-j", "1", "--out", "here", *SHORT])
    assert result.exit_code == 0, result.stderr
    assert "ACROSS 2 traces" in result.stdout
    assert seen == [[Path("here") / "seed3.mcap", Path("here") / "seed1.mcap"]]


def test_without_a_summary_across_traces_a_table_per_seed_is_printed(
    runner: CliRunner, in_tmp: Path, monkeypatch: pytest.MonkeyPatch
) -> None:
    monkeypatch.setattr(batch_cli, "_across", lambda: None)
    arguments = ["batch", DMTS, "--seeds", "4,5", "-j", "2", "--out", "out", "--subject", "random"]
    result = runner.invoke(app, [*arguments, "--max-steps", "800"])
    assert result.exit_code == 0, result.stderr
    for text in ("seed", "status", "ended", "steps", "magazine", "switch-press", "last 20", "done", "max_steps"):
        assert text in result.stdout
    rows = [line for line in result.stdout.splitlines() if line.lstrip("│ ").startswith(("4 ", "5 "))]
    assert len(rows) == 2 and all("done" in row for row in rows)


def test_a_failed_seed_is_named_on_stderr_and_the_batch_exits_1(runner: CliRunner, in_tmp: Path) -> None:
    (in_tmp / "out").mkdir()
    (in_tmp / "out" / "seed1.mcap.partial").mkdir()  # seed 1 cannot write its trace
    result = runner.invoke(app, ["batch", MAGAZINE, "--seeds", "0..2", "-j", "2", "--out", "out", *SHORT])
    assert result.exit_code == 1
    assert "seed 1 failed: out/seed1.mcap.partial is a directory" in result.stderr
    assert "seed 0 failed" not in result.stderr and "seed 2 failed" not in result.stderr
    assert "(2 run, 0 skipped, 1 failed of 3 seeds)" in result.stdout  # the summary is still printed
    assert (in_tmp / "out" / "seed0.mcap").is_file() and (in_tmp / "out" / "seed2.mcap").is_file()
    assert "Traceback" not in result.stderr


def test_running_it_again_skips_the_finished_seeds(runner: CliRunner, in_tmp: Path) -> None:
    arguments = ["batch", MAGAZINE, "--seeds", "0..2", "-j", "1", "--out", "out", *SHORT]
    assert runner.invoke(app, arguments).exit_code == 0
    (in_tmp / "out" / "seed1.mcap").unlink()
    again = runner.invoke(app, arguments)
    assert again.exit_code == 0, again.stderr
    assert "skipped 2 seeds with a complete trace already (0, 2)" in again.stderr
    assert "(1 run, 2 skipped, 0 failed of 3 seeds)" in again.stdout
    forced = runner.invoke(app, [*arguments, "--force"])
    assert "(3 run, 0 skipped, 0 failed of 3 seeds)" in forced.stdout and "skipped" not in forced.stderr


@pytest.mark.parametrize(
    ("seeds", "message"),
    [
        ("5..1", "error: the range '5..1' is empty"),
        ("a..b", "error: bad seeds 'a..b'"),
        ("", "error: no seeds in ''"),
    ],
)
def test_bad_seeds_are_an_error_not_a_traceback(runner: CliRunner, in_tmp: Path, seeds: str, message: str) -> None:
    result = runner.invoke(app, ["batch", MAGAZINE, "--seeds", seeds, *SHORT])
    assert result.exit_code == 1
    assert message in result.stderr and "1..20" in result.stderr
    assert "Traceback" not in result.stderr
    assert not (in_tmp / "runs").exists()


def test_bad_options_and_protocols_fail_before_anything_runs(runner: CliRunner, in_tmp: Path) -> None:
    missing = runner.invoke(app, ["batch", MAGAZINE, *SHORT])
    assert missing.exit_code == 2 and "--seeds" in missing.stderr
    zero = runner.invoke(app, ["batch", MAGAZINE, "--seeds", "1", "--jobs", "0"])
    assert zero.exit_code == 2
    bad = in_tmp / "bad.yaml"
    bad.write_text(Path(DMTS).read_text().replace("start: port-loc", "start: port-lc"))
    invalid = runner.invoke(app, ["batch", str(bad), "--seeds", "1..3"])
    assert invalid.exit_code == 1
    assert f"{bad}:24:10: unknown location 'port-lc'; did you mean 'port-loc'?" in invalid.stderr
    subject = runner.invoke(app, ["batch", MAGAZINE, "--seeds", "1", "--subject", "rnadom"])
    assert subject.exit_code == 1 and "did you mean 'random'?" in subject.stderr
    assert "Traceback" not in invalid.stderr + subject.stderr
    assert not (in_tmp / "runs").exists()


def test_an_interrupted_batch_exits_130_with_how_to_resume(
    runner: CliRunner, in_tmp: Path, monkeypatch: pytest.MonkeyPatch
) -> None:
    def interrupted(*arguments: object, **options: object) -> BatchResult:
        message = "interrupted after 2 of 5 seeds; run the same command again to resume"
        raise BatchInterruptedError(message, BatchResult("magazine", "random", Path("out"), [0, 1, 2, 3, 4]))

    monkeypatch.setattr(batch_module, "run_batch", interrupted)  # the command imports it when it runs
    result = runner.invoke(app, ["batch", MAGAZINE, "--seeds", "0..4"])
    assert result.exit_code == 130
    assert "error: interrupted after 2 of 5 seeds; run the same command again to resume" in result.stderr
    assert "Traceback" not in result.stderr


def test_a_directory_or_a_non_trace_in_a_seeds_place_is_named_and_kept(runner: CliRunner, in_tmp: Path) -> None:
    out = in_tmp / "traces"
    (out / "seed3.mcap").mkdir(parents=True)
    (out / "seed1.mcap").write_text("notes\n")
    result = runner.invoke(app, ["batch", MAGAZINE, "--seeds", "1..3", "--out", str(out), "--force", *SHORT])
    assert result.exit_code == 1
    assert f"seed 3 failed: {out / 'seed3.mcap'} is a directory" in result.stderr
    assert f"seed 1 failed: {out / 'seed1.mcap'} exists and is not a trace written by skinnerlab" in result.stderr
    assert "Traceback" not in result.stderr
    assert sorted(path.name for path in out.iterdir()) == ["seed1.mcap", "seed2.mcap", "seed3.mcap"]
    assert (out / "seed1.mcap").read_text() == "notes\n" and read_trace(out / "seed2.mcap").complete
