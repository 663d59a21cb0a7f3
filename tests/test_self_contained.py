"""The repository explains itself: no file cites notes that whoever clones it does not have.

The readings of the paper are entries of ``docs/model.md`` (R1 … R24, the pitfalls P1 … P8), cited
as "docs/model.md R7"; a label of the team's notes outside the repository is not a reference.
"""

from __future__ import annotations

import re
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[1]

#: Where the project's own text lives.
SEARCHED = ("skinnerlab", "tests", "docs", "benchmarks", "README.md")

#: Spellings of the notes outside the repository (built from parts, so this file does not match itself).
OUTSIDE = ("model" + "-spec", "Amb" + "-", "shared" + "/notes", "shared" + "/paper")

#: A reading cited by id, e.g. "docs/model.md R7" or "docs/model.md R6, R7", and the pitfalls "P1".
CITED = re.compile(r"docs/model\.md (?:readings |pitfalls? )?([RP]\d+)((?:(?:, |-)[RP]\d+)*)")


def _texts() -> list[tuple[Path, str]]:
    found: list[tuple[Path, str]] = []
    for name in SEARCHED:
        top = ROOT / name
        for path in sorted([top] if top.is_file() else top.rglob("*")):
            if not path.is_file() or "__pycache__" in path.parts:
                continue
            try:
                found.append((path, path.read_text(encoding="utf-8")))
            except UnicodeDecodeError:  # images and other binary files
                continue
    return found


TEXTS = _texts()


def test_the_search_covers_the_code_tests_and_docs() -> None:
    names = {path.relative_to(ROOT).as_posix() for path, _ in TEXTS}
    assert {"README.md", "docs/model.md", "skinnerlab/parameters.py", "tests/test_self_contained.py"} <= names


@pytest.mark.parametrize("spelling", OUTSIDE)
def test_no_file_cites_notes_outside_the_repository(spelling: str) -> None:
    citing = [
        f"{path.relative_to(ROOT)}:{number}"
        for path, text in TEXTS
        for number, line in enumerate(text.splitlines(), start=1)
        if spelling in line
    ]
    assert citing == [], f"{spelling!r} refers outside the repository; cite docs/model.md instead"


def test_every_cited_reading_has_its_entry() -> None:
    """A cited id names an anchor of docs/model.md: ``<a id="r7"></a>`` or ``| P7 |``."""
    model = (ROOT / "docs" / "model.md").read_text(encoding="utf-8")
    anchors = set(re.findall(r'<a id="(r\d+)"></a>', model))
    pitfalls = set(re.findall(r"^\| (P\d+) \|", model, flags=re.MULTILINE))
    cited: set[str] = set()
    for _, text in TEXTS:
        for first, rest in CITED.findall(text):
            cited.add(first)
            cited.update(re.findall(r"[RP]\d+", rest))
    assert cited, "no reading is cited: the pattern no longer matches how the code cites them"
    missing = {label for label in cited if (label.lower() not in anchors if label[0] == "R" else label not in pitfalls)}
    assert missing == set()
