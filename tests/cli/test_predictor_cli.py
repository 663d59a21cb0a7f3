"""`skinnerlab predictor fmt` and the root command: output, located errors, exit codes, no tracebacks."""

from __future__ import annotations

import os
import subprocess
import sys

import pytest
from typer.testing import CliRunner

from skinnerlab import __version__
from skinnerlab.cli import app

FMT = ["predictor", "fmt"]


def test_arguments_are_printed_canonically(runner: CliRunner) -> None:
    result = runner.invoke(
        app, [*FMT, "RECEIVE(water)<-HEAR(pump)&GOTO(dispenser)", "# 3:  HEAR(pump) ← PRESS(bar)   [1]"]
    )
    assert result.exit_code == 0, result.stderr
    assert result.stdout.splitlines() == [
        "RECEIVE(water) ← HEAR(pump) & GOTO(dispenser)",
        "3: HEAR(pump) ← PRESS(bar) [1.0]",
    ]
    assert result.stderr == ""


def test_ascii_arrow(runner: CliRunner) -> None:
    result = runner.invoke(app, [*FMT, "--ascii", "CAN(PRESS(bar)) ← AT(ne-corner):fut [1.0]"])
    assert result.exit_code == 0, result.stderr
    assert result.stdout == "CAN(PRESS(bar)) <- AT(ne-corner):fut [1.0]\n"


def test_now_tag_is_dropped(runner: CliRunner) -> None:
    result = runner.invoke(app, [*FMT, "HEAR(pump) <- PRESS(switch1):past & PRESS(switch1):now"])
    assert result.stdout == "HEAR(pump) ← PRESS(switch1):past & PRESS(switch1)\n"


STDIN = """\
# Magazine training (§2.3), as printed in the paper:

# 1: RECEIVE(water) ← GOTO(dispenser) [0.154]
# 2: RECEIVE(water) ← HEAR(pump) [0.3]
#3:RECEIVE(water) ← HEAR(pump) & GOTO(dispenser) [1.0]
#
#: not a numbered line either

    HEAR(pump)   <-   PRESS(bar)
\t
# 3 is a comment too, as no colon follows the number
"""


def test_stdin_skips_blank_and_comment_lines(runner: CliRunner) -> None:
    result = runner.invoke(app, FMT, input=STDIN)
    assert result.exit_code == 0, result.stderr
    assert result.stdout.splitlines() == [
        "1: RECEIVE(water) ← GOTO(dispenser) [0.154]",
        "2: RECEIVE(water) ← HEAR(pump) [0.3]",
        "3: RECEIVE(water) ← HEAR(pump) & GOTO(dispenser) [1.0]",
        "HEAR(pump) ← PRESS(bar)",
    ]
    assert result.stderr == ""


def test_stdin_with_ascii(runner: CliRunner) -> None:
    result = runner.invoke(app, [*FMT, "--ascii"], input="# 2: RECEIVE(water) ← HEAR(pump) [0.3]\n")
    assert result.stdout == "2: RECEIVE(water) <- HEAR(pump) [0.3]\n"


def test_empty_or_comment_only_stdin_prints_nothing(runner: CliRunner) -> None:
    result = runner.invoke(app, FMT, input="\n# nothing here\n\n")
    assert (result.exit_code, result.stdout, result.stderr) == (0, "", "")


def test_stdin_error_is_located_and_good_lines_still_print(runner: CliRunner) -> None:
    text = (
        "\n"
        "# first a good one\n"
        "RECEIVE(water) ← HEAR(pump)\n"
        "  SEE(light) <- NOT(reinforced):past &\n"
        "HEAR(pump) <- PRESS(bar)\n"
    )
    result = runner.invoke(app, FMT, input=text)
    assert result.exit_code == 1
    assert result.stdout == "RECEIVE(water) ← HEAR(pump)\nHEAR(pump) ← PRESS(bar)\n"
    assert result.stderr == (
        "<stdin>:4:39: expected a term after '&', found the end of the text\n"
        "    SEE(light) <- NOT(reinforced):past &\n"
        "                                        ^\n"
    )
    assert "Traceback" not in result.stderr + result.stdout
    assert isinstance(result.exception, SystemExit)


def test_every_bad_stdin_line_is_reported(runner: CliRunner) -> None:
    text = "X(a) <- Y(b):future\nX(a) <- Y(b)\nX(a) <- Y(b) [1.5]\n"
    result = runner.invoke(app, FMT, input=text)
    assert result.exit_code == 1
    assert result.stdout == "X(a) ← Y(b)\n"
    reported = [line for line in result.stderr.splitlines() if line.startswith("<stdin>")]
    tags = ":fut, :now, :prev, :past"
    assert reported == [
        f"<stdin>:1:13: unknown temporal tag ':future'; expected one of {tags}; did you mean ':fut'?",
        "<stdin>:3:15: reward rate 1.5 is outside 0..1",
    ]


def test_argument_error_names_the_argument(runner: CliRunner) -> None:
    result = runner.invoke(app, [*FMT, "X(a) <- Y(b)", "RECEIVE(water) <- HEAR(pump) &"])
    assert result.exit_code == 1
    assert result.stdout == "X(a) ← Y(b)\n"
    assert result.stderr == (
        "argument 2:1:31: expected a term after '&', found the end of the text\n"
        "  RECEIVE(water) <- HEAR(pump) &\n"
        "                                ^\n"
    )
    assert "Traceback" not in result.stderr


def test_multi_line_argument_error_has_its_line(runner: CliRunner) -> None:
    result = runner.invoke(app, [*FMT, "RECEIVE(water) <-\n  HEAR(pump) HEAR(pump)"])
    assert result.exit_code == 1
    assert result.stdout == ""
    first = result.stderr.splitlines()[0]
    assert first == "argument 1:2:14: expected '&' between terms, found 'HEAR'"


def test_wrong_flag_is_a_usage_error(runner: CliRunner) -> None:
    result = runner.invoke(app, [*FMT, "--bogus", "X(a) <- Y(b)"])
    assert result.exit_code == 2
    assert "No such option: --bogus" in result.stderr
    assert result.stdout == ""


def test_root_help_lists_the_predictor_command(runner: CliRunner) -> None:
    result = runner.invoke(app, ["--help"])
    assert result.exit_code == 0
    assert "predictor" in result.stdout
    assert "Format and check predictors" in result.stdout
    assert "--version" in result.stdout


def test_predictor_help_lists_fmt_and_fmt_help_lists_ascii(runner: CliRunner) -> None:
    group = runner.invoke(app, ["predictor", "--help"])
    assert group.exit_code == 0
    assert "fmt" in group.stdout
    assert "Print each predictor in canonical form" in group.stdout
    fmt = runner.invoke(app, [*FMT, "--help"])
    assert fmt.exit_code == 0
    assert "--ascii" in fmt.stdout
    assert "Print the arrow as '<-'" in fmt.stdout


def test_version(runner: CliRunner) -> None:
    result = runner.invoke(app, ["--version"])
    assert result.exit_code == 0
    assert result.stdout == f"skinnerlab {__version__}\n"
    assert __version__ == "0.1.0"


@pytest.mark.parametrize(
    ("arguments", "code", "stdout", "stderr_start"),
    [
        (["--help"], 0, "predictor", ""),
        (["predictor", "fmt", "X(a) <- Y(b):prev"], 0, "X(a) ← Y(b):prev\n", ""),
        (["predictor", "fmt", "X(a) <-"], 1, "", "argument 1:1:8: expected a term after '<-'"),
    ],
    ids=["help", "fmt", "error"],
)
def test_python_dash_m_skinnerlab(arguments: list[str], code: int, stdout: str, stderr_start: str) -> None:
    done = subprocess.run(
        [sys.executable, "-m", "skinnerlab", *arguments],
        capture_output=True,
        text=True,
        encoding="utf-8",
        timeout=60,
        env={**os.environ, "PYTHONIOENCODING": "utf-8"},
    )
    assert done.returncode == code, done.stderr
    assert stdout in done.stdout
    assert done.stderr.startswith(stderr_start)
    assert "Traceback" not in done.stderr


def test_an_over_long_stdin_line_is_skipped_and_reading_goes_on(runner: CliRunner) -> None:
    text = "A" * 30_000 + "\nSEE(light) <- PRESS(bar)\n"
    result = runner.invoke(app, ["predictor", "fmt"], input=text)
    assert result.exit_code == 1
    assert result.stdout == "SEE(light) ← PRESS(bar)\n"
    assert result.stderr == "<stdin>:1: the line is longer than 10,000 characters; skipped\n"


def test_endless_stdin_is_read_only_up_to_its_limit() -> None:
    """``predictor fmt < /dev/zero``: the real device, which never ends and never breaks a line."""
    import subprocess
    import sys

    with open("/dev/zero", "rb") as zeros:
        done = subprocess.run(
            [sys.executable, "-m", "skinnerlab", "predictor", "fmt"],
            stdin=zeros,
            capture_output=True,
            text=True,
            timeout=60,
        )
    assert done.returncode == 1
    assert "<stdin>:1: the line is longer than 10,000 characters; skipped" in done.stderr
    assert "<stdin>: more than 5,242,880 characters; the rest is not read" in done.stderr
    assert "Traceback" not in done.stderr
