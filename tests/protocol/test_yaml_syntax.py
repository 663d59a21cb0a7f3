"""Tests of parse_yaml's reports: syntax errors in words, empty files, top levels that are not mappings."""

from __future__ import annotations

import pytest
from yaml_support import yaml_problems

from skinnerlab.protocol import yaml_document
from skinnerlab.protocol.yaml_document import parse_yaml
from skinnerlab.protocol.yaml_loader import MAX_DEPTH

# --------------------------------------------------------------------------------------------------
# Syntax errors, empty files, top levels that are not mappings
# --------------------------------------------------------------------------------------------------


def test_bad_indentation_is_located() -> None:
    (problem,) = yaml_problems("light:\n  color: red\n level: 2\n")
    assert (problem.line, problem.column) == (3, 2)
    assert "bad indentation" in problem.message
    assert "line 1, column 1" in problem.message


@pytest.mark.parametrize(
    ("text", "position", "message"),
    [
        (
            "a: {b: 1: 2}\n",
            (1, 9),
            "unexpected ':' inside the '{' at line 1, column 4 (a value that contains ': ' must be quoted)",
        ),
        ("a: {b: 1]\n", (1, 9), "a ']' closes the '{' at line 1, column 4: expected ',' or '}'"),
        ("a: [1, 2}\n", (1, 9), "a '}' closes the '[' at line 1, column 4: expected ',' or ']'"),
    ],
)
def test_a_closed_bracket_is_not_called_unclosed(text: str, position: tuple[int, int], message: str) -> None:
    (problem,) = yaml_problems(text)
    assert ((problem.line, problem.column), problem.message) == (position, message)


def test_unclosed_bracket_names_where_it_opened() -> None:
    (problem,) = yaml_problems("a: [1, 2\nb: 3\n")
    assert problem.line == 2
    assert "the '[' at line 1, column 4 is not closed" in problem.message


def test_tab_indentation_is_located() -> None:
    (problem,) = yaml_problems("light:\n\tcolor: red\n")
    assert (problem.line, problem.column) == (2, 1)
    assert "tab" in problem.message and "spaces" in problem.message


def test_unclosed_quote_points_at_the_opening_quote() -> None:
    (problem,) = yaml_problems("a: 1\nb: 'never closed\nc: 2\n")
    assert (problem.line, problem.column) == (2, 4)
    assert "not closed" in problem.message


@pytest.mark.parametrize(
    ("text", "position", "words"),
    [
        ("a: b: c\n", (1, 5), "unexpected ':'"),
        ("a: 1\n---\nb: 2\n", (2, 1), "more than one YAML document"),
        ("a: *nowhere\n", (1, 4), "unknown alias '*nowhere'"),
        ("a: ok\nb: \x07\n", (2, 4), "#x0007 is not allowed"),
        ("a: !!int ten\n", (1, 4), "cannot read 'ten' as an integer"),
    ],
)
def test_other_yaml_errors_are_located_and_worded(text: str, position: tuple[int, int], words: str) -> None:
    (problem,) = yaml_problems(text)
    assert (problem.line, problem.column) == position
    assert words in problem.message


@pytest.mark.parametrize("text", ["", "\n\n", "# only a comment\n", "---\n"])
def test_empty_file(text: str) -> None:
    (problem,) = yaml_problems(text)
    assert (problem.line, problem.column) == (1, 1)
    assert problem.message.startswith("the file is empty; expected a mapping")


@pytest.mark.parametrize(("text", "found"), [("# hi\n- a\n- b\n", "a list"), ("just text\n", "'just text'")])
def test_top_level_must_be_a_mapping(text: str, found: str) -> None:
    (problem,) = yaml_problems(text)
    assert problem.message == f"expected a mapping of keys at the top level, found {found}"
    assert problem.line == (2 if text.startswith("#") else 1)


def test_deep_nesting_is_a_problem_not_a_recursion_error() -> None:
    (problem,) = yaml_problems("a: " + "[" * 900 + "\n")
    assert problem.file == "p.yaml"
    assert (problem.line, problem.column) == (1, 3 + MAX_DEPTH)  # the first '[' past the limit
    assert problem.message.startswith("nested too deeply")


def test_a_duplicate_anchor_is_worded_and_located() -> None:
    (problem,) = yaml_problems("a: &x 1\nb: &x 2\n")
    assert (problem.line, problem.column) == (2, 4)
    assert (
        problem.message == "the anchor '&x' is defined twice (first at line 1, column 4); give each anchor its own name"
    )


def test_a_text_over_the_size_limit_is_refused(monkeypatch: pytest.MonkeyPatch) -> None:
    monkeypatch.setattr(yaml_document, "MAX_FILE_BYTES", 2 * 2**20)
    assert parse_yaml("a: " + "x" * (2 * 2**20 - 4) + "\n", "p.yaml").data["a"].startswith("x")
    (problem,) = yaml_problems("a: " + "é" * 2**20 + "\n")  # fewer characters than the limit, more bytes
    assert (problem.line, problem.message) == (
        0,
        "the text is larger than 2 MiB, the limit for a protocol (MAX_FILE_BYTES)",
    )


def test_a_byte_order_mark_at_the_start_of_the_text_is_no_fault() -> None:
    assert parse_yaml("\ufeffa: 1\n", "p.yaml").data == {"a": 1}
    (problem,) = yaml_problems("\ufeffa: 1\nb: c: d\n")
    assert (problem.line, problem.column) == (2, 5)
