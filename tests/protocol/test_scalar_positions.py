"""Tests of skinnerlab.protocol.scalar_positions: positions inside scalar values."""

from __future__ import annotations

import pytest
import yaml

from skinnerlab.protocol.scalar_positions import scalar_position
from skinnerlab.protocol.yaml_document import parse_yaml

# --------------------------------------------------------------------------------------------------
# scalar_position
# --------------------------------------------------------------------------------------------------

SCALARS = """\
plain: AT(sw1-loc) & switch1 = extnded
single: 'it''s & switch1 = extnded'
double: "a\\tb & switch1 = extnded"
literal: |
  AT(sw1-loc)
    & switch1 = extnded
folded: >
  AT(sw1-loc)
  & switch1 = extnded
wrapped: AT(sw1-loc)
  & switch1 = extnded
"""


@pytest.mark.parametrize("key", ["plain", "single", "double", "literal", "folded", "wrapped"])
def test_scalar_position_finds_the_word_in_the_file(key: str) -> None:
    document = parse_yaml(SCALARS, "s.yaml")
    node = document.node_at((key,))
    assert isinstance(node, yaml.ScalarNode)
    offset = node.value.index("extnded")
    line = node.value[:offset].count("\n") + 1
    column = offset - (node.value[:offset].rfind("\n") + 1) + 1
    file_line, file_column = scalar_position(node, line, column)
    source = SCALARS.splitlines()[file_line - 1]
    assert source[file_column - 1 :].startswith("extnded")


def test_scalar_position_exact_numbers() -> None:
    document = parse_yaml(SCALARS, "s.yaml")
    assert scalar_position(document.node_at(("plain",)), 1, 1) == (1, 8)
    assert scalar_position(document.node_at(("single",)), 1, 1) == (2, 10)  # the quote adds 1
    assert scalar_position(document.node_at(("single",)), 1, 4) == (2, 14)  # '' is one character
    assert scalar_position(document.node_at(("literal",)), 2, 3) == (6, 5)
    assert scalar_position(document.node_at(("folded",)), 1, 13) == (9, 3)


def test_scalar_position_just_past_the_end() -> None:
    document = parse_yaml(SCALARS, "s.yaml")
    node = document.node_at(("plain",))
    assert scalar_position(node, 1, len(node.value) + 1) == (1, len(SCALARS.splitlines()[0]) + 1)


def test_scalar_position_with_windows_line_endings() -> None:
    document = parse_yaml("a: 1\r\nwhen: |\r\n  x\r\n  & y = zz\r\n", "w.yaml")
    assert scalar_position(document.node_at(("when",)), 2, 7) == (4, 9)
