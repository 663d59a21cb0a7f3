"""benchmarks/measured_block.py: a document's measured part written between its markers, and checked."""

from __future__ import annotations

from pathlib import Path

import pytest
from measured_block import BEGIN, END, is_stale, with_measured, write_or_check


def test_write_then_check_a_documents_measured_part(tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    doc = tmp_path / "doc.md"
    doc.write_text(f"# Doc\n\nprose\n{BEGIN}\nold\n{END}\nmore prose\n", encoding="utf-8")
    with pytest.raises(SystemExit) as stale:
        write_or_check(doc, "new\n", check=True)
    assert stale.value.code == 1 and "stale" in capsys.readouterr().out
    write_or_check(doc, "new\n", check=False, also=" and a plot")
    assert doc.read_text(encoding="utf-8") == f"# Doc\n\nprose\n{BEGIN}\nnew\n{END}\nmore prose\n"
    assert capsys.readouterr().out.endswith("and a plot\n")
    with pytest.raises(SystemExit) as current:
        write_or_check(doc, "new\n", check=True)
    assert current.value.code == 0 and "up to date" in capsys.readouterr().out


def test_other_markers_and_a_missing_marker() -> None:
    doc = "<!-- a -->\nx\n<!-- b -->\n"
    assert with_measured(doc, "y\n", "<!-- a -->", "<!-- b -->") == "<!-- a -->\ny\n<!-- b -->\n"
    assert is_stale(doc, "y\n", "<!-- a -->", "<!-- b -->") and not is_stale(doc, "x\n", "<!-- a -->", "<!-- b -->")
    with pytest.raises(SystemExit, match="needs the markers"):
        with_measured("no markers", "y\n")
    with pytest.raises(SystemExit, match="needs the markers"):
        with_measured(f"{END}\n{BEGIN}\n", "y\n")  # in the wrong order
