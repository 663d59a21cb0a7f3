"""Tests of skinnerlab.protocol.yaml_document: duplicate keys, and a loc's node, position and path."""

from __future__ import annotations

import pytest
from yaml_support import yaml_problems

from skinnerlab.protocol.yaml_document import YamlDocument, parse_yaml

# --------------------------------------------------------------------------------------------------
# Duplicate keys
# --------------------------------------------------------------------------------------------------


def test_duplicate_keys_at_top_level_and_nested_are_all_reported() -> None:
    text = "name: a\nlight:\n  color: red\n  level: 1\n  color: blue\nname: b\n"
    problems = yaml_problems(text)
    assert [(p.line, p.column, p.message) for p in problems] == [
        (5, 3, "duplicate key 'color' (first defined at line 3)"),
        (6, 1, "duplicate key 'name' (first defined at line 1)"),
    ]


def test_duplicate_keys_inside_lists_and_flow_mappings() -> None:
    text = "stages:\n  - name: a\n    name: b\nx: {k: 1, k: 2}\n"
    problems = yaml_problems(text)
    assert [(p.line, p.column) for p in problems] == [(3, 5), (4, 11)]
    assert all(p.message.startswith("duplicate key") for p in problems)


def test_a_key_overriding_a_merged_one_is_not_a_duplicate() -> None:
    data = parse_yaml("a: &a {k: 1}\nb:\n  <<: *a\n  k: 2\n", "p.yaml").data
    assert data["b"] == {"k": 2}


# --------------------------------------------------------------------------------------------------
# node_at and position
# --------------------------------------------------------------------------------------------------

BOX = """\
name: box1
light:
  color: red
  colour: blue
inputs:
  - kind: lever
    name: bar
  - kind: nosepoke
    nme: hole
lights:
  house: {color: white}
empty:
"""


@pytest.fixture
def box_document() -> YamlDocument:
    return parse_yaml(BOX, "box.yaml")


def test_position_of_values_and_keys(box_document: YamlDocument) -> None:
    assert box_document.position(("light", "colour")) == (4, 11)
    assert box_document.position(("light", "colour"), key=True) == (4, 3)
    assert box_document.position(("inputs", 1, "nme"), key=True) == (9, 5)
    assert box_document.node_at(("inputs", 0, "name")).value == "bar"


def test_position_skips_segments_not_in_the_document(box_document: YamlDocument) -> None:
    assert box_document.position(("inputs", 1, "nosepoke", "nme")) == (9, 10)
    assert box_document.position(("lights", "function-after[check(), Light]", "house", "color")) == (11, 18)
    assert box_document.path(("inputs", 0, "lever", "name")) == "inputs.0.name"


def test_position_of_a_missing_key_is_the_mapping_that_lacks_it(box_document: YamlDocument) -> None:
    assert box_document.position(("inputs", 1, "name")) == (8, 5)
    assert box_document.position(("light", "level"), key=True) == (3, 3)
    assert box_document.position(("stages",)) == (1, 1)
    assert box_document.position(("inputs", 7)) == (6, 3)  # the list itself


def test_position_of_a_bad_dict_key_and_of_an_empty_value(box_document: YamlDocument) -> None:
    assert box_document.position(("lights", "house", "[key]")) == (11, 3)
    assert box_document.position(("empty",)) == (12, 1)
