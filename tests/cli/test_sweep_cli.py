"""``skinnerlab sweep`` / ``sweep run`` / ``sweep summary`` and ``skinnerlab plot sweep``, through the CLI."""

from __future__ import annotations

from pathlib import Path

import pytest
from typer.testing import CliRunner

from skinnerlab.cli import app
from skinnerlab.plots import is_skinnerlab_plot
from skinnerlab.sweep_results import read_results, sweep_summary

PROTOCOLS = Path(__file__).resolve().parents[2] / "protocols"
MAGAZINE = str(PROTOCOLS / "magazine.yaml")
GRID = ["--grid", "exploration=0.05,0.3", "--grid", "stages.magazine.trials=3..5:2", "--set", "max_steps=300"]


@pytest.fixture(scope="module")
def swept(tmp_path_factory: pytest.TempPathFactory) -> Path:
    directory = tmp_path_factory.mktemp("cli") / "sweep"
    result = CliRunner().invoke(app, ["sweep", MAGAZINE, *GRID, "--seeds", "1..3", "-j", "1", "-o", str(directory)])
    assert result.exit_code == 0, result.stderr
    assert f"results: {directory / 'results.parquet'}   (12 run, 0 skipped, 0 failed of 12 runs)" in result.stdout
    return directory


def test_sweep_protocol_runs_the_grid_and_prints_the_medians(swept: Path) -> None:
    rows, keys, _ = read_results(swept)
    assert keys == ("subject.exploration", "stages.magazine.trials") and len(rows) == 12
    assert len(list((swept / "runs").glob("*.mcap"))) == 12


def test_sweep_run_is_the_same_command_and_resumes(swept: Path, runner: CliRunner) -> None:
    result = runner.invoke(app, ["sweep", "run", MAGAZINE, *GRID, "--seeds", "1..3", "-j", "1", "-o", str(swept)])
    assert result.exit_code == 0, result.stderr
    assert "(0 run, 12 skipped, 0 failed of 12 runs)" in result.stdout


def test_sweep_summary_prints_a_row_per_grid_point(swept: Path, runner: CliRunner) -> None:
    result = runner.invoke(app, ["sweep", "summary", str(swept)])
    assert result.exit_code == 0, result.stderr
    rows, keys, _ = read_results(swept)
    points = sweep_summary(rows, keys)
    assert len(points) == 4 and all(point["runs"] == 3 for point in points)
    lines = [line for line in result.stdout.splitlines() if line.startswith("│")]
    assert len(lines) == 4
    for line, point in zip(lines, points, strict=True):
        cells = [cell.strip() for cell in line.strip("│").split("│")]
        assert cells[:4] == [str(point["subject.exploration"]), str(point["stages.magazine.trials"]), "3", "3"]
        assert cells[5] == f"{point['trials']:.1f}" and cells[6] == f"{point['steps']:.1f}"
    staged = runner.invoke(app, ["sweep", "summary", str(swept), "--stage", "magazine"])
    assert staged.exit_code == 0 and "stage magazine" in staged.stdout


def test_sweep_help_lists_both_commands(runner: CliRunner) -> None:
    result = runner.invoke(app, ["sweep", "--help"])
    assert result.exit_code == 0
    assert "run" in result.stdout and "summary" in result.stdout and "sweep PROTOCOL" in result.stdout


@pytest.mark.parametrize(
    ("x", "y"),
    [(["subject.exploration"], "accuracy"), (["subject.exploration", "stages.magazine.trials"], "steps")],
    ids=["curve", "heatmap"],
)
def test_plot_sweep_draws_the_curve_or_the_heatmap(swept: Path, runner: CliRunner, x: list[str], y: str) -> None:
    out = swept.parent / f"{len(x)}.png"
    arguments = ["plot", "sweep", str(swept), "-o", str(out), "--y", y]
    for key in x:
        arguments += ["--x", key]
    result = runner.invoke(app, arguments)
    assert result.exit_code == 0, result.stderr
    assert is_skinnerlab_plot(out)


@pytest.mark.parametrize(
    ("arguments", "message"),
    [
        (["sweep", MAGAZINE, "--seeds", "1"], "nothing to sweep"),
        (["sweep", MAGAZINE, "--grid", "exploration=0.1"], "no seeds"),
        (["sweep", MAGAZINE, "--grid", "exploraton=0.1", "--seeds", "1"], "did you mean 'exploration'"),
        (["sweep", MAGAZINE, "--grid", "exploration=0.4..0.1", "--seeds", "1"], "runs backwards"),
        (["sweep", MAGAZINE, "--grid", "exploration=0.1,5", "--seeds", "1"], "exploration=5"),
        (["sweep", MAGAZINE, "--grid", "exploration=0.1", "--seeds", "1", "--cluster", "local"], "local:N"),
        (["sweep", "summary", "nowhere"], "has no results.parquet"),
    ],
)
def test_bad_input_is_an_error_not_a_traceback(
    runner: CliRunner, tmp_path: Path, arguments: list[str], message: str
) -> None:
    result = runner.invoke(app, [*arguments, "-o", str(tmp_path / "o")] if arguments[1] != "summary" else arguments)
    assert result.exit_code != 0
    assert message in result.stderr and "Traceback" not in result.stderr


def test_a_sweep_file_runs_its_grid_with_options_added(runner: CliRunner, tmp_path: Path) -> None:
    sweep = tmp_path / "sweep.yaml"
    sweep.write_text("grid:\n  exploration: [0.1, 0.2]\nseeds: 1..2\nset: [max_steps=150]\nsubject: skinnerbot\n")
    arguments = ["sweep", MAGAZINE, "--file", str(sweep), "--grid", "stages.magazine.trials=2,3", "-j", "1"]
    result = runner.invoke(app, [*arguments, "-o", str(tmp_path / "o")])
    assert result.exit_code == 0, result.stderr
    rows, keys, _ = read_results(tmp_path / "o")
    assert keys == ("subject.exploration", "stages.magazine.trials") and len(rows) == 8
    assert {row["subject"] for row in rows} == {"skinnerbot"} and max(row["run_steps"] for row in rows) <= 150


def test_a_bad_sweep_file_is_located(runner: CliRunner, tmp_path: Path) -> None:
    sweep = tmp_path / "sweep.yaml"
    sweep.write_text("grid:\n  exploration: [0.1]\nseeds: 1\nrandon: 2\n")
    result = runner.invoke(app, ["sweep", MAGAZINE, "--file", str(sweep), "-o", str(tmp_path / "o")])
    assert result.exit_code == 1
    assert f"{sweep}:4:1: unknown key 'randon'; did you mean 'random'?" in result.stderr


def test_plot_sweep_names_a_key_the_sweep_did_not_vary(swept: Path, runner: CliRunner) -> None:
    out = swept.parent / "bad.png"
    result = runner.invoke(app, ["plot", "sweep", str(swept), "-o", str(out), "--x", "subject.exploraton"])
    assert result.exit_code == 1 and "did you mean 'subject.exploration'" in result.stderr
    result = runner.invoke(app, ["plot", "sweep", str(swept), "-o", str(out), "--x", "subject.exploration", "--y", "x"])
    assert result.exit_code == 1 and "no figure 'x'" in result.stderr
    assert not out.exists()
