"""`skinnerlab validate` and `skinnerlab schema`: ok lines, located errors, exit codes, no tracebacks."""

from __future__ import annotations

import json
import subprocess
import sys
from pathlib import Path

import pytest
from typer.testing import CliRunner

from skinnerlab.cli import app
from skinnerlab.protocol import protocol_schema, protocol_schema_text

ROOT = Path(__file__).resolve().parents[2]
PROTOCOLS = sorted((ROOT / "protocols").glob("*.yaml"))

BAD = """\
name: bad
box:
  locations: [home, dispenser]
  start: hme
  devices:
    pump: {states: [off, running], at: dispenser, reverts: {after: 1, to: off}}
  stimuli:
    HEAR(pump): pump = running
  actions:
    GOTO(*): always
stages:
  - name: free
    steps: 100
    free_reinforcement: {every: 10, do: [pump := running]}
"""


def no_traceback(result) -> None:
    assert "Traceback" not in result.stdout
    assert "Traceback" not in result.stderr
    assert result.exception is None or isinstance(result.exception, SystemExit), repr(result.exception)


@pytest.fixture
def bad_file(tmp_path: Path) -> Path:
    path = tmp_path / "bad.yaml"
    path.write_text(BAD, encoding="utf-8")
    return path


def test_validate_every_shipped_protocol(runner: CliRunner) -> None:
    assert PROTOCOLS
    result = runner.invoke(app, ["validate", *map(str, PROTOCOLS)])
    assert result.exit_code == 0, result.stderr
    lines = result.stdout.splitlines()
    assert len(lines) == len(PROTOCOLS)
    for path, line in zip(PROTOCOLS, lines, strict=True):
        assert line.startswith(f"{path}: ok"), line
    assert result.stderr == ""
    no_traceback(result)


def test_validate_reports_a_bad_file_and_still_checks_the_others(runner: CliRunner, bad_file: Path) -> None:
    good = PROTOCOLS[0]
    result = runner.invoke(app, ["validate", str(good), str(bad_file), str(PROTOCOLS[-1])])
    assert result.exit_code == 1
    lines = result.stdout.splitlines()
    assert len(lines) == 2
    assert lines[0].startswith(f"{good}: ok")
    assert lines[1].startswith(f"{PROTOCOLS[-1]}: ok")
    assert result.stderr.splitlines() == [f"{bad_file}:4:10: unknown location 'hme'; did you mean 'home'?"]
    no_traceback(result)


def test_validate_lists_every_problem_of_a_file(runner: CliRunner, tmp_path: Path) -> None:
    path = tmp_path / "two.yaml"
    path.write_text(BAD.replace("HEAR(pump): pump = running", "HEAR(pump): pmp = running"), encoding="utf-8")
    result = runner.invoke(app, ["validate", str(path)])
    assert result.exit_code == 1
    assert result.stderr.splitlines() == [
        f"{path}:4:10: unknown location 'hme'; did you mean 'home'?",
        f"{path}:8:17: in 'pmp = running': unknown device 'pmp'; did you mean 'pump'?",
    ]
    assert result.stdout == ""
    no_traceback(result)


def test_validate_a_yaml_syntax_error(runner: CliRunner, tmp_path: Path) -> None:
    path = tmp_path / "syntax.yaml"
    path.write_text(BAD.replace("  start: hme", "\tstart: home"), encoding="utf-8")
    result = runner.invoke(app, ["validate", str(path)])
    assert result.exit_code == 1
    assert result.stderr.startswith(f"{path}:4:1: a tab character")
    no_traceback(result)


def test_validate_a_missing_file(runner: CliRunner, tmp_path: Path) -> None:
    missing = tmp_path / "missing.yaml"
    result = runner.invoke(app, ["validate", str(missing), str(PROTOCOLS[0])])
    assert result.exit_code == 1
    assert result.stderr.splitlines() == [f"{missing}: no such file"]
    assert result.stdout.startswith(f"{PROTOCOLS[0]}: ok")
    no_traceback(result)


def test_validate_a_directory(runner: CliRunner, tmp_path: Path) -> None:
    result = runner.invoke(app, ["validate", str(tmp_path)])
    assert result.exit_code == 1
    assert result.stderr.splitlines() == [f"{tmp_path}: is a directory, not a protocol file"]
    no_traceback(result)


def test_validate_needs_a_file(runner: CliRunner) -> None:
    result = runner.invoke(app, ["validate"])
    assert result.exit_code == 2
    no_traceback(result)


def test_validate_with_an_override(runner: CliRunner) -> None:
    result = runner.invoke(app, ["validate", "--set", "subject.exploration=0.3", *map(str, PROTOCOLS)])
    assert result.exit_code == 0, result.stderr
    assert len(result.stdout.splitlines()) == len(PROTOCOLS)
    no_traceback(result)


def test_validate_with_a_misspelt_override(runner: CliRunner) -> None:
    result = runner.invoke(app, ["validate", "--set", "subject.explortion=0.3", str(PROTOCOLS[0])])
    assert result.exit_code == 1
    assert result.stdout == ""
    lines = result.stderr.splitlines()
    assert lines and all(line.startswith("--set subject.explortion=0.3: ") for line in lines), result.stderr
    assert "explortion" in lines[0].split(": ", 1)[1]
    no_traceback(result)


def test_validate_with_an_override_that_breaks_a_check(runner: CliRunner) -> None:
    magazine = ROOT / "protocols" / "magazine.yaml"
    result = runner.invoke(app, ["validate", "--set", "box.start=hme", str(magazine)])
    assert result.exit_code == 1
    assert result.stderr.splitlines() == ["--set box.start=hme: box.start: unknown location 'hme'"]
    no_traceback(result)


def test_schema_prints_the_json_schema(runner: CliRunner) -> None:
    result = runner.invoke(app, ["schema"])
    assert result.exit_code == 0, result.stderr
    assert json.loads(result.stdout) == protocol_schema()
    assert result.stdout == protocol_schema_text()
    no_traceback(result)


def test_schema_out_writes_the_file(runner: CliRunner, tmp_path: Path) -> None:
    out = tmp_path / "protocol.schema.json"
    result = runner.invoke(app, ["schema", "--out", str(out)])
    assert result.exit_code == 0, result.stderr
    assert result.stdout == ""
    assert out.read_text(encoding="utf-8") == protocol_schema_text()
    assert json.loads(out.read_text(encoding="utf-8")) == protocol_schema()
    no_traceback(result)


def test_schema_out_into_a_missing_directory(runner: CliRunner, tmp_path: Path) -> None:
    out = tmp_path / "no-such-directory" / "protocol.schema.json"
    result = runner.invoke(app, ["schema", "--out", str(out)])
    assert result.exit_code == 1
    assert "no-such-directory" in result.stderr
    no_traceback(result)


# --------------------------------------------------------------------------------------------------
# Files of any shape: encodings, sizes, devices, alias bombs, look-alike spaces (issue 10)
# --------------------------------------------------------------------------------------------------

MAGAZINE = ROOT / "protocols" / "magazine.yaml"


def validate_one(runner: CliRunner, path: Path | str) -> str:
    """The stderr of ``validate PATH`` for a file that must be refused (exit 1, no traceback, no ok line)."""
    result = runner.invoke(app, ["validate", str(path)])
    assert result.exit_code == 1, result.stdout
    assert result.stdout == ""
    no_traceback(result)
    return result.stderr


def test_validate_locates_a_latin_1_byte(runner: CliRunner, tmp_path: Path) -> None:
    lines = MAGAZINE.read_bytes().splitlines(keepends=True)
    lines[2] = "title: Magazine training, for a café rat\n".encode("latin-1")  # é at 3:36
    path = tmp_path / "latin.yaml"
    path.write_bytes(b"".join(lines))
    assert validate_one(runner, path).splitlines() == [
        f"{path}:3:36: the byte 0xE9 is not UTF-8 text (in Latin-1 or Windows-1252 it would be 'é'); "
        "save the file as UTF-8"
    ]


@pytest.mark.parametrize("encoding", ["utf-16", "utf-16-le"])
def test_validate_names_utf_16(runner: CliRunner, tmp_path: Path, encoding: str) -> None:
    path = tmp_path / "wide.yaml"
    path.write_bytes(MAGAZINE.read_text(encoding="utf-8").encode(encoding))
    assert validate_one(runner, path).splitlines() == [f"{path}: is UTF-16 text; save it as UTF-8"]


def test_validate_accepts_a_utf_8_byte_order_mark(runner: CliRunner, tmp_path: Path) -> None:
    path = tmp_path / "bom.yaml"
    path.write_bytes(b"\xef\xbb\xbf" + MAGAZINE.read_bytes())
    result = runner.invoke(app, ["validate", str(path)])
    assert result.exit_code == 0, result.stderr
    assert result.stdout.startswith(f"{path}: ok")


def test_validate_refuses_binary_content(runner: CliRunner, tmp_path: Path) -> None:
    path = tmp_path / "trace.yaml"
    path.write_bytes(b"\x89MCAP0\r\n\x01\x00\x00\x00")
    (line,) = validate_one(runner, path).splitlines()
    assert line == f"{path}:1:1: the byte 0x89 is not UTF-8, and the file holds NUL bytes: this is not a text file"


def test_validate_refuses_a_file_over_the_size_limit(runner: CliRunner, tmp_path: Path) -> None:
    path = tmp_path / "huge.yaml"
    with path.open("wb") as file:
        file.write(MAGAZINE.read_bytes())
        file.write(b"# padding\n" * (5 * 2**20 // 10 + 1))
    assert validate_one(runner, path).splitlines() == [
        f"{path}: is larger than 5 MiB, the limit for a protocol file (MAX_FILE_BYTES); is it really a protocol?"
    ]


@pytest.mark.skipif(not Path("/dev/zero").exists(), reason="no /dev/zero here")
def test_validate_dev_zero_ends_at_once_with_a_message() -> None:
    # in a child process with its memory capped: the old code read /dev/zero until memory ran out
    code = (
        "import resource, sys\n"
        "resource.setrlimit(resource.RLIMIT_AS, (2 * 1024**3, 2 * 1024**3))\n"
        "from skinnerlab.cli import main\n"
        "sys.argv = ['skinnerlab', 'validate', '/dev/zero']\n"
        "main()\n"
    )
    result = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, timeout=120, check=False)
    assert result.returncode == 1, result.stderr
    assert result.stderr == "/dev/zero: is a character device, not a regular file; a protocol must be a file on disk\n"
    assert result.stdout == ""


def test_validate_refuses_an_alias_bomb_at_the_alias(runner: CliRunner, tmp_path: Path) -> None:
    levels = [f"l{level}: &l{level} [{', '.join([f'*l{level - 1}'] * 10)}]" for level in range(1, 10)]
    path = tmp_path / "bomb.yaml"
    path.write_text("\n".join(["l0: &l0 [lol]", *levels]) + "\n", encoding="utf-8")
    (line,) = validate_one(runner, path).splitlines()
    assert line.startswith(f"{path}:6:15: the document is too large: with the alias '*l4' (21,111 nodes)")


def test_validate_names_a_no_break_space_in_the_indentation(runner: CliRunner, tmp_path: Path) -> None:
    text = MAGAZINE.read_text(encoding="utf-8")
    assert text.count("\n        ready:\n") == 1
    line = text[: text.index("\n        ready:\n")].count("\n") + 2
    path = tmp_path / "nbsp.yaml"
    path.write_text(text.replace("\n        ready:\n", "\n\u00a0       ready:\n"), encoding="utf-8")
    assert validate_one(runner, path).splitlines() == [
        f"{path}:{line}:1: a no-break space (U+00A0) in the indentation: YAML indents with ordinary spaces only; "
        "replace it"
    ]
