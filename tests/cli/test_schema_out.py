"""``skinnerlab schema --out``: replaces only a schema skinnerlab wrote, and only with --force (issue 10, item 1)."""

from __future__ import annotations

import json
from pathlib import Path

import pytest
from typer.testing import CliRunner

from skinnerlab.cli import app
from skinnerlab.protocol import protocol_schema, protocol_schema_text

PROTOCOLS = Path(__file__).resolve().parents[2] / "protocols"


@pytest.mark.parametrize("force", [[], ["--force"]])
@pytest.mark.parametrize(
    ("name", "data"),
    [
        ("dmts.yaml", (PROTOCOLS / "dmts.yaml").read_bytes()),
        ("other.schema.json", b'{"$schema": "https://json-schema.org/draft/2020-12/schema", "title": "Mine"}'),
        ("notes.txt", b"notes\n"),
    ],
)
def test_a_file_that_is_not_our_schema_is_never_replaced(
    runner: CliRunner, tmp_path: Path, name: str, data: bytes, force: list[str]
) -> None:
    path = tmp_path / name
    path.write_bytes(data)
    result = runner.invoke(app, ["schema", "--out", str(path), *force])
    assert result.exit_code == 1
    assert "is not a protocol schema written by skinnerlab; it is never replaced" in result.stderr
    assert "Traceback" not in result.stderr
    assert path.read_bytes() == data
    assert sorted(p.name for p in tmp_path.iterdir()) == [name]


def test_our_schema_is_replaced_only_with_force(runner: CliRunner, tmp_path: Path) -> None:
    path = tmp_path / "protocol.schema.json"
    path.write_text(json.dumps(protocol_schema()))  # an older schema of ours, written another way
    old = path.read_text()
    again = runner.invoke(app, ["schema", "--out", str(path)])
    assert again.exit_code == 1 and "already exists; pass --force" in again.stderr
    assert path.read_text() == old
    forced = runner.invoke(app, ["schema", "--out", str(path), "--force"])
    assert forced.exit_code == 0, forced.stderr
    assert path.read_text() == protocol_schema_text()
    assert sorted(p.name for p in tmp_path.iterdir()) == ["protocol.schema.json"]


def test_the_committed_schema_counts_as_ours(runner: CliRunner, tmp_path: Path) -> None:
    committed = Path(__file__).resolve().parents[2] / "schemas" / "protocol.schema.json"
    copy = tmp_path / "protocol.schema.json"
    copy.write_bytes(committed.read_bytes())
    assert runner.invoke(app, ["schema", "-o", str(copy), "--force"]).exit_code == 0


def test_deeply_nested_json_in_the_way_is_refused_not_a_crash(runner: CliRunner, tmp_path: Path) -> None:
    path = tmp_path / "deep.json"
    path.write_text("[" * 200_000)
    result = runner.invoke(app, ["schema", "--out", str(path), "--force"])
    assert result.exit_code == 1 and "is not a protocol schema written by skinnerlab" in result.stderr
    assert "Traceback" not in result.stderr
