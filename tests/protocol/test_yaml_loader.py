"""Tests of skinnerlab.protocol.yaml_loader: the YAML 1.2 core schema, not YAML 1.1."""

from __future__ import annotations

import math
from typing import Any

import pytest
import yaml
from yaml_support import yaml_problems

from skinnerlab.protocol.yaml_document import parse_yaml

# --------------------------------------------------------------------------------------------------
# YAML 1.2 core schema, not YAML 1.1
# --------------------------------------------------------------------------------------------------


@pytest.mark.parametrize(
    ("written", "expected"),
    [
        ("on", "on"),
        ("off", "off"),
        ("yes", "yes"),
        ("no", "no"),
        ("NO", "NO"),
        ("y", "y"),
        ("n", "n"),
        ("10:30", "10:30"),
        ("2024-01-01", "2024-01-01"),
        ("=", "="),
        ("1_000", "1_000"),
        ("true", True),
        ("False", False),
        ("TRUE", True),
        ("1e3", 1000.0),
        ("1.5e-3", 0.0015),
        (".5", 0.5),
        ("-2.5", -2.5),
        ("12", 12),
        ("-7", -7),
        ("010", 10),
        ("0o17", 15),
        ("0x1F", 31),
        ("~", None),
        ("null", None),
        ("NULL", None),
        ("", None),
        ("'on'", "on"),
        ('"12"', "12"),
    ],
)
def test_scalars_follow_the_yaml_1_2_core_schema(written: str, expected: Any) -> None:
    value = parse_yaml(f"light: {written}\n", "p.yaml").data["light"]
    assert value == expected
    assert type(value) is type(expected)


def test_infinity_and_nan() -> None:
    data = parse_yaml("a: .inf\nb: -.Inf\nc: .nan\n", "p.yaml").data
    assert data["a"] == math.inf and data["b"] == -math.inf and math.isnan(data["c"])


def test_document_keeps_key_order_text_and_root() -> None:
    text = "zeta: 1\nalpha: [on, off]\nmid: {b: 2, a: 1}\n"
    document = parse_yaml(text, "p.yaml")
    assert list(document.data) == ["zeta", "alpha", "mid"]
    assert list(document.data["mid"]) == ["b", "a"]
    assert document.data["alpha"] == ["on", "off"]
    assert (document.filename, document.text) == ("p.yaml", text)
    assert isinstance(document.root, yaml.MappingNode)


def test_anchors_aliases_and_merge_keys_are_allowed() -> None:
    text = "base: &base {color: red, level: 2}\nlight:\n  <<: *base\n  level: 3\nsame: *base\n"
    data = parse_yaml(text, "p.yaml").data
    assert data["light"] == {"color": "red", "level": 3}
    assert data["same"] == {"color": "red", "level": 2}


def test_unsupported_tags_are_problems() -> None:
    (problem,) = yaml_problems("a: 1\nblob: !!binary aGVsbG8=\n")
    assert (problem.line, problem.column) == (2, 7)
    assert "unsupported tag '!!binary'" in problem.message
