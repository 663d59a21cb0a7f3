"""`skinnerlab trace summary DIR [--json]`: every *.mcap of a directory summarized across seeds."""

from __future__ import annotations

import json
from pathlib import Path

import pytest
from typer.testing import CliRunner

from skinnerlab.cli import app
from skinnerlab.run import run_protocol
from skinnerlab.trace import summarize_traces, summary_table_across

DMTS = Path(__file__).resolve().parents[2] / "protocols" / "dmts.yaml"
SHORT = [
    "stages.magazine.trials=3",
    "stages.switch-press.trials=4",
    "stages.light-poke.trials=4",
    "stages.delayed-match.trials=10",
]


@pytest.fixture(scope="module")
def runs(tmp_path_factory: pytest.TempPathFactory) -> Path:
    """A directory of three short DMTS runs of the skinnerbot (seed 2 cut short), named out of seed order."""
    folder = tmp_path_factory.mktemp("runs")
    for seed, name, max_steps in [(2, "a.mcap", 500), (0, "b.mcap", None), (1, "c.mcap", None)]:
        run_protocol(DMTS, seed=seed, overrides=SHORT, out=folder / name, max_steps=max_steps)
    (folder / "notes.txt").write_text("not a trace, and not *.mcap")
    return folder


def test_table(runner: CliRunner, runs: Path) -> None:
    result = runner.invoke(app, ["trace", "summary", str(runs)])
    assert result.exit_code == 0, result.stderr
    assert result.stderr == ""
    assert result.stdout == summary_table_across(summarize_traces(sorted(runs.glob("*.mcap")))) + "\n"
    lines = result.stdout.splitlines()
    assert lines[0] == "protocol dmts   traces 3   seeds 2, 0, 1   completed every stage 2/3"
    assert [line.split()[0] for line in lines[2:6]] == ["magazine", "switch-press", "light-poke", "delayed-match"]
    assert "\x1b" not in result.stdout


def test_json(runner: CliRunner, runs: Path) -> None:
    result = runner.invoke(app, ["trace", "summary", str(runs), "--json"])
    assert result.exit_code == 0, result.stderr
    data = json.loads(result.stdout)
    assert data == summarize_traces([runs / "a.mcap", runs / "b.mcap", runs / "c.mcap"])
    assert result.stdout == json.dumps(data, indent=2) + "\n"
    assert data["seeds"] == [2, 0, 1] and data["completed_every_stage"] == 2


def test_unreadable_and_truncated_traces(runner: CliRunner, runs: Path, tmp_path: Path) -> None:
    for name in ("a.mcap", "b.mcap"):
        (tmp_path / name).write_bytes((runs / name).read_bytes())
    (tmp_path / "c.mcap").write_bytes((runs / "c.mcap").read_bytes()[:5000])
    (tmp_path / "d.mcap").write_text("junk")
    result = runner.invoke(app, ["trace", "summary", str(tmp_path)])
    assert result.exit_code == 0, result.stderr
    assert result.stderr.startswith(f"warning: {tmp_path / 'c.mcap'}: trace is truncated (the run was killed?)")
    assert result.stdout.splitlines()[-1] == f"unreadable: {tmp_path / 'd.mcap'} is not an MCAP trace file"
    result = runner.invoke(app, ["trace", "summary", str(tmp_path), "--json"])
    assert json.loads(result.stdout)["unreadable"] == [
        {"path": str(tmp_path / "d.mcap"), "error": f"{tmp_path / 'd.mcap'} is not an MCAP trace file"}
    ]


def test_a_directory_with_nothing_readable(runner: CliRunner, tmp_path: Path) -> None:
    result = runner.invoke(app, ["trace", "summary", str(tmp_path)])
    assert result.exit_code == 1
    assert result.stderr == f"error: {tmp_path} holds no *.mcap traces\n"
    (tmp_path / "x.mcap").write_text("junk")
    result = runner.invoke(app, ["trace", "summary", str(tmp_path), "--json"])
    assert result.exit_code == 1
    assert (
        result.stderr
        == f"error: no trace in {tmp_path} could be read: {tmp_path / 'x.mcap'} is not an MCAP trace file\n"
    )
    assert "Traceback" not in result.stdout + result.stderr


def test_a_file_still_gets_its_own_summary(runner: CliRunner, runs: Path) -> None:
    result = runner.invoke(app, ["trace", "summary", str(runs / "b.mcap"), "--json"])
    assert result.exit_code == 0, result.stderr
    data = json.loads(result.stdout)
    assert data["seed"] == 0 and data["complete"] is True and "reason" in data["stages"][0]


BARPRESS = DMTS.parent / "barpress.yaml"


@pytest.fixture(scope="module")
def mixed(tmp_path_factory: pytest.TempPathFactory, runs: Path) -> Path:
    """Two DMTS traces and one of barpress in one directory."""
    folder = tmp_path_factory.mktemp("mixed")
    for name in ("a.mcap", "b.mcap"):
        (folder / name).write_bytes((runs / name).read_bytes())
    run_protocol(BARPRESS, seed=1, subject="random", out=folder / "c.mcap", max_steps=300)
    return folder


def test_a_mixture_of_protocols_is_refused(runner: CliRunner, mixed: Path) -> None:
    result = runner.invoke(app, ["trace", "summary", str(mixed)])
    assert result.exit_code == 1
    assert result.stdout == ""
    assert result.stderr == (
        "error: the traces are of 2 protocols, barpress (1 trace), dmts (2 traces);"
        " summarize one at a time with --protocol NAME\n"
    )


def test_protocol_picks_one_and_says_what_was_left_out(runner: CliRunner, mixed: Path, runs: Path) -> None:
    result = runner.invoke(app, ["trace", "summary", str(mixed), "--protocol", "dmts"])
    assert result.exit_code == 0, result.stderr
    assert result.stderr == "note: left out the traces of other protocols: c.mcap (barpress)\n"
    lines = result.stdout.splitlines()
    assert lines[0] == "protocol dmts   traces 2   seeds 2, 0   completed every stage 1/2"
    assert lines[-1] == "left out (other protocols): 1 of barpress"
    alone = summarize_traces([mixed / "a.mcap", mixed / "b.mcap"])
    data = json.loads(runner.invoke(app, ["trace", "summary", str(mixed), "--protocol", "dmts", "--json"]).stdout)
    assert data == {**alone, "excluded": [{"path": str(mixed / "c.mcap"), "protocol": "barpress"}]}
    result = runner.invoke(app, ["trace", "summary", str(mixed), "--protocol", "barpress"])
    assert result.exit_code == 0, result.stderr
    assert result.stdout.startswith("protocol barpress   traces 1   seeds 1   ")


def test_a_misspelt_protocol_gets_did_you_mean(runner: CliRunner, mixed: Path) -> None:
    result = runner.invoke(app, ["trace", "summary", str(mixed), "--protocol", "dmst"])
    assert result.exit_code == 1
    assert result.stderr == (
        "error: no trace of protocol 'dmst' (the traces are of: barpress, dmts); did you mean 'dmts'?\n"
    )


def test_a_single_run_names_its_protocol(runner: CliRunner, runs: Path) -> None:
    result = runner.invoke(app, ["trace", "summary", str(runs / "b.mcap")])
    assert result.exit_code == 0, result.stderr
    assert result.stdout.startswith("protocol dmts   seed 0   subject skinnerbot   ")
    result = runner.invoke(app, ["trace", "summary", str(runs / "b.mcap"), "--protocol", "barpress"])
    assert result.exit_code == 1
    assert result.stderr == f"error: {runs / 'b.mcap'} is a trace of protocol 'dmts', not 'barpress'\n"


def test_a_directory_named_like_a_trace_is_skipped_with_why(runner: CliRunner, runs: Path, tmp_path: Path) -> None:
    (tmp_path / "seed1.mcap").write_bytes((runs / "b.mcap").read_bytes())
    (tmp_path / "seed3.mcap").mkdir()
    (tmp_path / "seed3.mcap" / "inside.mcap").write_bytes(b"")
    result = runner.invoke(app, ["trace", "summary", str(tmp_path)])
    assert result.exit_code == 0, result.stderr
    assert result.stderr == f"warning: skipped {tmp_path / 'seed3.mcap'}: a directory, not a trace file\n"
    assert result.stdout.splitlines()[0].startswith("protocol dmts   traces 1   seeds 0   ")
    assert result.stdout.splitlines()[-1] == f"skipped: {tmp_path / 'seed3.mcap'}: a directory, not a trace file"
    data = json.loads(runner.invoke(app, ["trace", "summary", str(tmp_path), "--json"]).stdout)
    assert data["skipped"] == [{"path": str(tmp_path / "seed3.mcap"), "reason": "a directory, not a trace file"}]
    assert sorted(tmp_path.iterdir()) == [tmp_path / "seed1.mcap", tmp_path / "seed3.mcap"]  # nothing left beside


def test_a_directory_of_only_non_files(runner: CliRunner, tmp_path: Path) -> None:
    (tmp_path / "seed3.mcap").mkdir()
    result = runner.invoke(app, ["trace", "summary", str(tmp_path)])
    assert result.exit_code == 1
    assert result.stderr == (
        f"error: {tmp_path} holds no *.mcap traces (skipped {tmp_path / 'seed3.mcap'}: a directory, not a trace file)\n"
    )
