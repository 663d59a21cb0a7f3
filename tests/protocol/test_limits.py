"""Protocols that pass the languages' limits are refused on load with a located error, never a crash.

Issue 10, items 6, 8, 9 and 10 as a user meets them: 1000 ``not``s or a ``CAN(...)`` 1000 deep in a
condition (a RecursionError in ``validate``), a 5,000-digit predictor identifier (a ValueError
traceback), ``geometric(1e-17)`` (validated, then a ZeroDivisionError in ``run``), and NaN or
infinite parameters, in the file or through ``--set``. Each case runs through the library and the CLI.
"""

from __future__ import annotations

from pathlib import Path

import pytest
from typer.testing import CliRunner

from skinnerlab.cli import app
from skinnerlab.errors import Problem, ProtocolError
from skinnerlab.language.limits import MAX_INTEGER, MAX_NESTING
from skinnerlab.protocol import parse_protocol
from skinnerlab.trace import read_trace

BARPRESS = (Path(__file__).resolve().parents[2] / "protocols" / "barpress.yaml").read_text(encoding="utf-8")
STIMULUS = "    HEAR(pump): pump = running\n"  # line 35
WHEN = "when: pump = running, delay: 1"  # line 40
EVERY = "      every: uniform(5, 15)\n"  # line 49
SUBJECT = "  kind: skinnerbot\n"  # line 21


def replaced(old: str, new: str) -> str:
    assert BARPRESS.count(old) == 1, old
    return BARPRESS.replace(old, new)


def problems(text: str, overrides: tuple[str, ...] = ()) -> list[Problem]:
    with pytest.raises(ProtocolError) as caught:
        parse_protocol(text, "p.yaml", overrides)
    return caught.value.problems


def nots(count: int) -> str:
    return replaced(STIMULUS, f"    HEAR(pump): {'not ' * count}pump = running\n")


def predictors_subject(predictor: str) -> str:
    return replaced(
        SUBJECT + "  persistence: {AT: 2, GOTO: 2, HEAR: 6, PRESS: 8}  # the paper's values (§2.2), stated\n"
        "  exploration: 0.1\n",
        f"  kind: predictors\n  predictors: ['{predictor}']\n",
    )


# --- item 9: deep conditions -------------------------------------------------------------------


@pytest.mark.parametrize("count", [MAX_NESTING + 1, 900, 1000])
def test_a_thousand_nots_in_a_condition_are_located(count: int) -> None:
    (problem,) = problems(nots(count))
    column = len("    HEAR(pump): ") + 4 * MAX_NESTING + 1
    assert (problem.file, problem.line, problem.column) == ("p.yaml", 35, column)
    assert f"nested more than {MAX_NESTING} deep" in problem.message


def test_deep_can_in_a_reinforcers_condition_is_located() -> None:
    text = replaced(WHEN, "when: '" + "CAN(" * 1000 + "x" + ")" * 1000 + "', delay: 1")
    (problem,) = problems(text)
    column = BARPRESS.splitlines()[39].index(WHEN) + len("when: '") + 4 * (MAX_NESTING + 1)
    assert (problem.line, problem.column) == (40, column)
    assert "box.reinforcers.RECEIVE(water).when" in problem.message


def test_nots_up_to_the_limit_load_and_run(tmp_path: Path, runner: CliRunner) -> None:
    path = tmp_path / "deep.yaml"
    path.write_text(nots(MAX_NESTING), encoding="utf-8")  # an even count: the same meaning
    out = tmp_path / "deep.mcap"
    result = runner.invoke(app, ["run", str(path), "--max-steps", "200", "--out", str(out)])
    assert result.exit_code == 0, result.stderr
    assert read_trace(out).complete


@pytest.mark.parametrize("command", ["validate", "run"])
def test_a_thousand_nots_through_the_cli_exit_1_with_the_place(command: str, tmp_path: Path, runner: CliRunner) -> None:
    path = tmp_path / "nots.yaml"
    path.write_text(nots(1000), encoding="utf-8")
    arguments = [command, str(path)] + (["--out", str(tmp_path / "t.mcap")] if command == "run" else [])
    result = runner.invoke(app, arguments)
    assert result.exit_code == 1
    assert isinstance(result.exception, SystemExit), result.exception  # no traceback
    column = len("    HEAR(pump): ") + 4 * MAX_NESTING + 1
    assert f"{path}:35:{column}: box.stimuli.HEAR(pump): the condition is nested more than" in result.stderr
    assert "Traceback" not in result.stderr


# --- item 10: huge numbers ---------------------------------------------------------------------


def test_a_5000_digit_predictor_identifier_is_located() -> None:
    (problem,) = problems(predictors_subject("9" * 5000 + ": RECEIVE(water) <- HEAR(pump) & GOTO(dispenser)"))
    assert (problem.line, problem.column) == (22, len("  predictors: ['") + 1)
    assert "identifier" in problem.message and "too large" in problem.message


@pytest.mark.parametrize(
    ("old", "new", "line"),
    [
        (EVERY, f"      every: uniform(5, {10**30})\n", 49),
        (EVERY, f"      every: {'9' * 5000}\n", 49),
        ("after: 300,", f"after: {MAX_INTEGER + 1},", 67),
        ("    steps: 600\n", f"    steps: {10**30}\n", 47),
        (
            "PRESS(bar): {do: [pump := running], next: drink}\n          timeout",
            f"PRESS(bar): {{do: [pump := running], next: drink, times: {10**20}}}\n          timeout",
            66,
        ),
    ],
)
def test_numbers_too_large_to_fit_are_located(old: str, new: str, line: int) -> None:
    found = problems(replaced(old, new))
    assert found[0].line == line, found
    # A YAML integer of 5,000 digits is refused by the YAML reader already ("cannot read ... as an integer").
    assert any(words in found[0].message.replace(",", "") for words in ("9223372036854775807", "cannot read"))


def test_the_largest_numbers_load() -> None:
    text = replaced(EVERY, f"      every: uniform(5, {MAX_INTEGER})\n").replace("after: 300,", f"after: {MAX_INTEGER},")
    assert parse_protocol(text, "p.yaml").protocol.stages[1].trial is not None


# --- item 8: distributions and parameters out of their domain -----------------------------------


@pytest.mark.parametrize("p", ["1e-17", "1e-300", "0", "1.5", "1e400"])
def test_geometric_chances_out_of_range_are_located(p: str) -> None:
    (problem,) = problems(replaced(EVERY, f"      every: geometric({p})\n"))
    assert (problem.line, problem.column) == (49, len("      every: geometric(") + 1)
    assert "0 < p ≤ 1, and at least 1e-09" in problem.message


def test_the_smallest_geometric_chance_runs(tmp_path: Path, runner: CliRunner) -> None:
    path = tmp_path / "rare.yaml"
    path.write_text(replaced(EVERY, "      every: geometric(1e-9)\n"), encoding="utf-8")
    result = runner.invoke(app, ["run", str(path), "--max-steps", "300", "--out", str(tmp_path / "r.mcap")])
    assert result.exit_code == 0, result.stderr


@pytest.mark.parametrize(
    ("old", "new"),
    [
        ("exploration: 0.1", "exploration: .nan"),
        ("exploration: 0.1", "exploration: .inf"),
        ("exploration: 0.1", "exploration: -.inf"),
        ("exploration: 0.1", "best_sd: .inf"),
        ("exploration: 0.1", "deletion: {false_alarm_demerit: .nan}"),
        ("persistence: {AT: 2,", "persistence: {AT: -1,"),
        ("exploration: 0.1", f"default_persistence: {10**20}"),
        ("accuracy: 0.9,", "accuracy: .nan,"),
        ("accuracy_below: 0.3,", "accuracy_below: .inf,"),
    ],
)
def test_parameters_out_of_their_domain_are_located(old: str, new: str) -> None:
    found = problems(replaced(old, new))
    line = next(i for i, text in enumerate(replaced(old, new).splitlines(), 1) if new.split(":")[0] in text)
    assert found[0].line == line, found
    assert any(word in found[0].message for word in ("finite number", "greater than", "less than")), found


@pytest.mark.parametrize(
    "override",
    [
        "subject.exploration=nan",
        "subject.exploration=.nan",
        "subject.best_sd=inf",
        "subject.request_discount=-inf",
        "stages.bar-press.criterion.accuracy=nan",
        f"stages.0.steps={10**30}",
        f"seed={10**30}",
        "stages.0.free_reinforcement.every=geometric(1e-17)",
    ],
)
def test_overrides_out_of_their_domain_name_the_override(override: str, tmp_path: Path, runner: CliRunner) -> None:
    (problem,) = problems(BARPRESS, (override,))
    assert problem.file == f"--set {override}" and problem.line == 0
    path = tmp_path / "barpress.yaml"
    path.write_text(BARPRESS, encoding="utf-8")
    result = runner.invoke(app, ["run", str(path), "--out", str(tmp_path / "o.mcap"), "--set", override])
    assert result.exit_code == 1 and isinstance(result.exception, SystemExit), result.exception
    assert result.stderr.startswith(f"error: --set {override}: ")


def test_a_predictors_subjects_levels_are_checked_on_load() -> None:
    text = predictors_subject("RECEIVE(water) <- HEAR(pump) & GOTO(dispenser)").replace(
        "  predictors: [",
        "  levels: {'HEAR(pump)': 1, 'SEE(lite)': 2, '" + "CAN(" * 70 + "x" + ")" * 70 + "': 3}\n  predictors: [",
    )
    found = problems(text)
    assert [problem.line for problem in found] == [22, 22]
    assert "unknown predicate 'SEE(lite)'" in found[0].message
    assert "nested more than" in found[1].message
