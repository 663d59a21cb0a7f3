"""Tests of skinnerlab.protocol.look_alike_spaces: look-alikes of a space, named where they are."""

from __future__ import annotations

import pytest
from yaml_support import yaml_problems

from skinnerlab.protocol.yaml_document import parse_yaml

# --------------------------------------------------------------------------------------------------
# Look-alikes of a space
# --------------------------------------------------------------------------------------------------


def test_a_no_break_space_indenting_a_line_is_reported_on_that_line() -> None:
    # PyYAML reads the no-break spaces as text and fails only at the next line, with "unexpected ':'"
    (problem,) = yaml_problems("name: x\nlight:\n\u00a0\u00a0color: red\n  level: 2\n")
    assert (problem.line, problem.column) == (3, 1)
    assert problem.message == (
        "a no-break space (U+00A0) in the indentation: YAML indents with ordinary spaces only; replace it"
    )


@pytest.mark.parametrize(
    ("character", "name"),
    [
        ("\u2007", "a figure space (U+2007)"),
        ("\u202f", "a narrow no-break space (U+202F)"),
        ("\u3000", "an ideographic space (U+3000)"),
        ("\u200b", "a zero width space (U+200B)"),
        ("\u2060", "a word joiner (U+2060)"),
        ("\ufeff", "a zero width no-break space (U+FEFF)"),
        ("\u2003", "an em space (U+2003)"),
    ],
)
def test_every_look_alike_of_a_space_in_the_indentation_is_named(character: str, name: str) -> None:
    problems = yaml_problems(f"light:\n  color: red\n {character}level: 2\n")
    assert [(p.line, p.column, p.message.split(" in the")[0]) for p in problems] == [(3, 2, name)]


def test_look_alikes_inside_quoted_and_block_values_are_text() -> None:
    text = "a: \"x\u00a0y\"\nb: x\u00a0y\nc: |\n  one\n  \u00a0two\nd: >\n  one\n  \u3000two\ne: 'p\n  \u00a0q'\n"
    assert parse_yaml(text, "p.yaml").data == {
        "a": "x\u00a0y",
        "b": "x\u00a0y",
        "c": "one\n\u00a0two\n",
        "d": "one \u3000two\n",
        "e": "p \u00a0q",
    }


def test_a_look_alike_in_a_key_or_after_a_separator() -> None:
    (problem,) = yaml_problems("a:\n  b\u200b: 1\n")
    assert (problem.line, problem.column, problem.message) == (
        2,
        4,
        "a zero width space (U+200B) in the key 'b\\u200b': replace it with a space, or delete it",
    )
    (problem,) = yaml_problems("a:\n  - b:\u00a0c\n")
    assert (problem.line, problem.column) == (2, 7)
    assert problem.message == "a no-break space (U+00A0) after ':': YAML needs an ordinary space there"
    (problem,) = yaml_problems("a:\n  -\u00a0c\n")
    assert (problem.line, problem.column) == (2, 4)
    assert "after '-'" in problem.message
