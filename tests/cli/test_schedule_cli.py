"""`skinnerlab schedule fmt`: canonical lines, located errors with a caret, exit codes, no tracebacks."""

from __future__ import annotations

import json
import subprocess
import sys

from typer.testing import CliRunner

from skinnerlab.cli import app
from skinnerlab.language.schedule_grammar import parse_schedule

FMT = ["schedule", "fmt"]


def test_arguments_are_printed_canonically_one_a_line(runner: CliRunner) -> None:
    result = runner.invoke(app, [*FMT, "FR 5", "FI 30-s LH10", "conc(vi30, vi60, cod=2)", "PR 5", "FR5(FI30)"])
    assert result.exit_code == 0, result.stderr
    assert result.stdout.splitlines() == [
        "FR5",
        "FI30s LH10s",
        "Conc(VI30s, VI60s, COD=2s)",
        "PR(linear, start=5, increment=5)",
        "FR5(FI30s)",
    ]
    assert result.stderr == ""


def test_a_multi_line_argument_is_one_schedule(runner: CliRunner) -> None:
    result = runner.invoke(app, [*FMT, "Chain(\n  FR5,\n  FI 30-s\n)"])
    assert (result.exit_code, result.stdout) == (0, "Chain(FR5, FI30s)\n")


STDIN = """\
# Ferster & Skinner's schedules, as the literature writes them

FR 5
   VI 60-s
\t
# a concurrent pair
CONC(VI 30-s, VI 1-min, COD=2-s)
"""


def test_stdin_skips_blank_and_comment_lines(runner: CliRunner) -> None:
    result = runner.invoke(app, FMT, input=STDIN)
    assert result.exit_code == 0, result.stderr
    assert result.stdout.splitlines() == ["FR5", "VI60s", "Conc(VI30s, VI1min, COD=2s)"]
    assert result.stderr == ""


def test_empty_or_comment_only_stdin_prints_nothing(runner: CliRunner) -> None:
    result = runner.invoke(app, FMT, input="\n# nothing here\n\n")
    assert (result.exit_code, result.stdout, result.stderr) == (0, "", "")


def test_stdin_errors_are_located_on_their_line_and_good_lines_still_print(runner: CliRunner) -> None:
    text = "# two good, two bad\nFR5\n  Mix(FR5 FR10)\nVI30s\nFX5\n"
    result = runner.invoke(app, FMT, input=text)
    assert result.exit_code == 1
    assert result.stdout == "FR5\nVI30s\n"
    assert result.stderr == (
        "<stdin>:3:11: expected ',' or ')' to close 'Mix(', found 'FR'\n"
        "    Mix(FR5 FR10)\n"
        "            ^\n"
        "<stdin>:5:1: unknown schedule 'FX'; did you mean 'FR5', 'FI5' or 'FT5'?\n"
        "  FX5\n"
        "  ^\n"
    )
    assert "Traceback" not in result.stderr + result.stdout
    assert isinstance(result.exception, SystemExit)


def test_an_argument_error_names_the_argument(runner: CliRunner) -> None:
    result = runner.invoke(app, [*FMT, "FR5", "Conc(FR5)", "Mult(FR5, EXT,\n COD=2s)"])
    assert result.exit_code == 1
    assert result.stdout == "FR5\n"
    assert result.stderr == (
        "argument 2:1:1: Conc needs at least two components, not 1\n"
        "  Conc(FR5)\n"
        "  ^\n"
        "argument 3:2:2: COD belongs to Conc, not to Mult\n"
        "   COD=2s)\n"
        "   ^\n"
    )


def test_every_printed_line_parses_back_to_the_same_schedule(runner: CliRunner) -> None:
    texts = ["fi 5 min", "Tand(VR20, DRL5s)", "Mult(FR5, EXT, BO=5s)", "VI3000ms", "PR(exponential)"]
    result = runner.invoke(app, [*FMT, *texts])
    assert result.exit_code == 0, result.stderr
    for text, line in zip(texts, result.stdout.splitlines(), strict=True):
        assert parse_schedule(line) == parse_schedule(text)
        assert str(parse_schedule(line)) == line


def test_help_lists_the_schedule_command_and_fmt(runner: CliRunner) -> None:
    root = runner.invoke(app, ["--help"])
    assert root.exit_code == 0
    assert "schedule" in root.stdout and "Format and check schedules of reinforcement" in root.stdout
    group = runner.invoke(app, ["schedule", "--help"])
    assert group.exit_code == 0
    assert "fmt" in group.stdout and "Print each schedule in canonical form" in group.stdout


def test_a_wrong_flag_is_a_usage_error(runner: CliRunner) -> None:
    result = runner.invoke(app, [*FMT, "--bogus", "FR5"])
    assert result.exit_code == 2
    assert "No such option: --bogus" in result.stderr
    assert result.stdout == ""


def test_schedule_help_loads_no_parser() -> None:
    """The command imports lark and the language only when it runs (``skinnerlab --help`` stays fast)."""
    probe = (
        "import contextlib, io, json, sys\n"
        "from skinnerlab.cli import app\n"
        "with contextlib.redirect_stdout(io.StringIO()), contextlib.suppress(SystemExit):\n"
        "    app(['schedule', 'fmt', '--help'], prog_name='skinnerlab')\n"
        "print(json.dumps(sorted(sys.modules)))\n"
    )
    done = subprocess.run([sys.executable, "-c", probe], capture_output=True, text=True, check=True)
    loaded = json.loads(done.stdout)
    assert [name for name in loaded if name.startswith(("lark", "skinnerlab.language"))] == []


def test_python_dash_m_skinnerlab_schedule_fmt() -> None:
    done = subprocess.run(
        [sys.executable, "-m", "skinnerlab", *FMT, "Alt(FR10, FI5min)", "FI -5s"],
        capture_output=True,
        text=True,
        encoding="utf-8",
        timeout=60,
    )
    assert done.returncode == 1
    assert done.stdout == "Alt(FR10, FI5min)\n"
    assert done.stderr.startswith("argument 2:1:4: the interval of FI cannot be negative, not -5s\n")
    assert "Traceback" not in done.stderr


def test_endless_stdin_is_read_only_up_to_its_limit() -> None:
    """``schedule fmt < /dev/zero``: the real device, which never ends and never breaks a line."""
    import subprocess
    import sys

    with open("/dev/zero", "rb") as zeros:
        done = subprocess.run(
            [sys.executable, "-m", "skinnerlab", "schedule", "fmt"],
            stdin=zeros,
            capture_output=True,
            text=True,
            timeout=60,
        )
    assert done.returncode == 1
    assert "<stdin>:1: the line is longer than 10,000 characters; skipped" in done.stderr
    assert "<stdin>: more than 5,242,880 characters; the rest is not read" in done.stderr
    assert "Traceback" not in done.stderr
