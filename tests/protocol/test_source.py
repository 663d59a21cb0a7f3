"""Tests of skinnerlab.protocol.source: YAML 1.2 loading, duplicate keys, and located, worded errors."""

from __future__ import annotations

import math
from typing import Annotated, Any, Literal

import pydantic
import pytest
import yaml
from hypothesis import given, settings
from hypothesis import strategies as st
from pydantic import BaseModel, ConfigDict, Discriminator, Field, Tag, field_validator

from skinnerlab.errors import Problem, ProtocolError
from skinnerlab.protocol import source
from skinnerlab.protocol.source import (
    MAX_DEPTH,
    YamlDocument,
    load_model,
    load_yaml,
    scalar_position,
    validation_problems,
)
from skinnerlab.protocol.textfile import LINE_BREAK

# --------------------------------------------------------------------------------------------------
# Tiny models: nested, list of models, dict of models, discriminated and plain unions, a validator
# --------------------------------------------------------------------------------------------------


class Strict(BaseModel):
    model_config = ConfigDict(extra="forbid", frozen=True)


class Light(Strict):
    color: str
    level: int = 0

    @field_validator("level")
    @classmethod
    def _level_in_range(cls, level: int) -> int:
        if not 0 <= level <= 10:
            raise ValueError("level must be between 0 and 10")
        return level


class Lever(Strict):
    kind: Literal["lever"]
    name: str
    force: float = 1.0


class NosePoke(Strict):
    kind: Literal["nosepoke"]
    name: str
    depth: int = 1


Input = Annotated[Lever | NosePoke, Field(discriminator="kind")]


class Stage(Strict):
    name: str
    trials: int
    mode: Literal["fixed", "random"] = "fixed"


class Box(Strict):
    name: str
    light: Light
    inputs: list[Input] = []
    lights: dict[str, Light] = {}
    stages: list[Stage] = []
    duration: int | list[int] | None = None
    spare: Lever | Light | None = None


def problems_of(text: str, model: type[BaseModel] = Box) -> list[Problem]:
    """The problems ``load_model`` reports for ``text`` (which must be faulty)."""
    with pytest.raises(ProtocolError) as caught:
        load_model(text, "box.yaml", model)
    return caught.value.problems


def one_problem(text: str, model: type[BaseModel] = Box) -> Problem:
    problems = problems_of(text, model)
    assert len(problems) == 1, problems
    return problems[0]


def yaml_problems(text: str) -> list[Problem]:
    with pytest.raises(ProtocolError) as caught:
        load_yaml(text, "p.yaml")
    return caught.value.problems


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
    value = load_yaml(f"light: {written}\n", "p.yaml").data["light"]
    assert value == expected
    assert type(value) is type(expected)


def test_infinity_and_nan() -> None:
    data = load_yaml("a: .inf\nb: -.Inf\nc: .nan\n", "p.yaml").data
    assert data["a"] == math.inf and data["b"] == -math.inf and math.isnan(data["c"])


def test_document_keeps_key_order_text_and_root() -> None:
    text = "zeta: 1\nalpha: [on, off]\nmid: {b: 2, a: 1}\n"
    document = load_yaml(text, "p.yaml")
    assert list(document.data) == ["zeta", "alpha", "mid"]
    assert list(document.data["mid"]) == ["b", "a"]
    assert document.data["alpha"] == ["on", "off"]
    assert (document.filename, document.text) == ("p.yaml", text)
    assert isinstance(document.root, yaml.MappingNode)


def test_anchors_aliases_and_merge_keys_are_allowed() -> None:
    text = "base: &base {color: red, level: 2}\nlight:\n  <<: *base\n  level: 3\nsame: *base\n"
    data = load_yaml(text, "p.yaml").data
    assert data["light"] == {"color": "red", "level": 3}
    assert data["same"] == {"color": "red", "level": 2}


def test_unsupported_tags_are_problems() -> None:
    (problem,) = yaml_problems("a: 1\nblob: !!binary aGVsbG8=\n")
    assert (problem.line, problem.column) == (2, 7)
    assert "unsupported tag '!!binary'" in problem.message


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
    data = load_yaml("a: &a {k: 1}\nb:\n  <<: *a\n  k: 2\n", "p.yaml").data
    assert data["b"] == {"k": 2}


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
    monkeypatch.setattr(source, "MAX_FILE_BYTES", 2 * 2**20)
    assert load_yaml("a: " + "x" * (2 * 2**20 - 4) + "\n", "p.yaml").data["a"].startswith("x")
    (problem,) = yaml_problems("a: " + "é" * 2**20 + "\n")  # fewer characters than the limit, more bytes
    assert (problem.line, problem.message) == (
        0,
        "the text is larger than 2 MiB, the limit for a protocol (MAX_FILE_BYTES)",
    )


def test_a_byte_order_mark_at_the_start_of_the_text_is_no_fault() -> None:
    assert load_yaml("\ufeffa: 1\n", "p.yaml").data == {"a": 1}
    (problem,) = yaml_problems("\ufeffa: 1\nb: c: d\n")
    assert (problem.line, problem.column) == (2, 5)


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
    assert load_yaml(text, "p.yaml").data == {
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
    return load_yaml(BOX, "box.yaml")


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
    document = load_yaml(SCALARS, "s.yaml")
    node = document.node_at((key,))
    assert isinstance(node, yaml.ScalarNode)
    offset = node.value.index("extnded")
    line = node.value[:offset].count("\n") + 1
    column = offset - (node.value[:offset].rfind("\n") + 1) + 1
    file_line, file_column = scalar_position(node, line, column)
    source = SCALARS.splitlines()[file_line - 1]
    assert source[file_column - 1 :].startswith("extnded")


def test_scalar_position_exact_numbers() -> None:
    document = load_yaml(SCALARS, "s.yaml")
    assert scalar_position(document.node_at(("plain",)), 1, 1) == (1, 8)
    assert scalar_position(document.node_at(("single",)), 1, 1) == (2, 10)  # the quote adds 1
    assert scalar_position(document.node_at(("single",)), 1, 4) == (2, 14)  # '' is one character
    assert scalar_position(document.node_at(("literal",)), 2, 3) == (6, 5)
    assert scalar_position(document.node_at(("folded",)), 1, 13) == (9, 3)


def test_scalar_position_just_past_the_end() -> None:
    document = load_yaml(SCALARS, "s.yaml")
    node = document.node_at(("plain",))
    assert scalar_position(node, 1, len(node.value) + 1) == (1, len(SCALARS.splitlines()[0]) + 1)


def test_scalar_position_with_windows_line_endings() -> None:
    document = load_yaml("a: 1\r\nwhen: |\r\n  x\r\n  & y = zz\r\n", "w.yaml")
    assert scalar_position(document.node_at(("when",)), 2, 7) == (4, 9)


# --------------------------------------------------------------------------------------------------
# validation_problems and load_model
# --------------------------------------------------------------------------------------------------


def test_unknown_key_with_did_you_mean_and_allowed_keys() -> None:
    problem = one_problem("name: b\nlight:\n  color: red\n  colour: red\n")
    assert (problem.line, problem.column) == (4, 3)
    assert problem.message == ("light.colour: unknown key 'colour'; did you mean 'color'?; allowed keys: color, level")


def test_unknown_key_without_the_model_has_no_hint() -> None:
    document = load_yaml("name: b\nlight: {color: red, colour: red}\n", "b.yaml")
    with pytest.raises(pydantic.ValidationError) as caught:
        Box.model_validate(document.data)
    (problem,) = validation_problems(document, caught.value)
    assert problem == Problem("b.yaml", 2, 21, "light.colour: unknown key 'colour'")


def test_unknown_key_in_a_discriminated_union_member_and_in_a_dict_value() -> None:
    text = "name: b\nlight: {color: red}\ninputs:\n  - {kind: nosepoke, name: h, dept: 2}\nlights:\n  a: {colr: x}\n"
    problems = problems_of(text)
    messages = [p.message for p in problems]
    assert messages[0] == ("inputs.0.dept: unknown key 'dept'; did you mean 'depth'?; allowed keys: kind, name, depth")
    assert (problems[0].line, problems[0].column) == (4, 31)
    assert any(m.startswith("lights.a.colr: unknown key 'colr'; did you mean 'color'?") for m in messages)


def test_missing_key_is_located_at_the_parent_mapping() -> None:
    problem = one_problem("name: b\nlight:\n  level: 2\n")
    assert (problem.line, problem.column) == (3, 3)
    assert problem.message == "light: missing required key 'color'"


def test_missing_key_at_top_level_has_no_path() -> None:
    problem = one_problem("# a comment\nname: b\n")
    assert (problem.line, problem.column) == (2, 1)
    assert problem.message == "missing required key 'light'"


def test_wrong_type_is_located_at_the_value() -> None:
    problem = one_problem("name: b\nlight: {color: red}\nstages:\n  - name: s1\n    trials: ten\n")
    assert (problem.line, problem.column) == (5, 13)
    assert problem.message.startswith("stages.0.trials: Input should be a valid integer")


def test_a_mapping_expected_but_a_string_or_nothing_found() -> None:
    assert one_problem("name: b\nlight: bright\n").message == "light: expected a mapping of keys, found 'bright'"
    problem = one_problem("name: b\nlight:\n")
    assert (problem.line, problem.column, problem.message) == (
        2,
        1,
        "light: expected a mapping of keys, found an empty value",
    )


def test_literal_error_keeps_the_choices_and_suggests_one() -> None:
    problem = one_problem("name: b\nlight: {color: red}\nstages:\n  - {name: s, trials: 3, mode: randm}\n")
    assert (problem.line, problem.column) == (4, 32)
    assert problem.message == ("stages.0.mode: expected 'fixed' or 'random', found 'randm'; did you mean 'random'?")


def test_unknown_discriminator_value_is_located_at_the_kind() -> None:
    problem = one_problem("name: b\nlight: {color: red}\ninputs:\n  - kind: levr\n    name: bar\n")
    assert (problem.line, problem.column) == (4, 11)
    assert problem.message == (
        "inputs.0.kind: expected one of 'lever', 'nosepoke', found 'levr'; did you mean 'lever'?"
    )


def test_missing_discriminator() -> None:
    problem = one_problem("name: b\nlight: {color: red}\ninputs:\n  - name: bar\n")
    assert (problem.line, problem.column) == (4, 5)
    assert problem.message == "inputs.0: missing required key 'kind'"


def test_validator_message_has_no_value_error_prefix() -> None:
    problem = one_problem("name: b\nlight:\n  color: red\n  level: 11\n")
    assert (problem.line, problem.column) == (4, 10)
    assert problem.message == "light.level: level must be between 0 and 10"


def test_union_of_scalars_is_condensed_into_one_problem() -> None:
    problem = one_problem("name: b\nlight: {color: red}\nduration: long\n")
    assert (problem.line, problem.column) == (3, 11)
    assert problem.message == "duration: expected a valid integer or a list, found 'long'"


def test_union_reports_the_member_the_input_resembles() -> None:
    problem = one_problem("name: b\nlight: {color: red}\nduration: [1, x]\n")
    assert (problem.line, problem.column) == (3, 15)
    assert problem.message.startswith("duration.1: Input should be a valid integer")
    problems = problems_of("name: b\nlight: {color: red}\nspare:\n  kind: lever\n  nme: bar\n")
    assert [p.message for p in problems] == [
        "spare: missing required key 'name'",
        "spare.nme: unknown key 'nme'; did you mean 'name'?; allowed keys: kind, name, force",
    ]


def test_problems_are_sorted_by_position_and_deduplicated() -> None:
    text = "stages:\n  - {name: s, trials: x}\nname: 3\nlight:\n  level: 99\n"
    problems = problems_of(text)
    positions = [(p.line, p.column) for p in problems]
    assert positions == sorted(positions)
    assert len(set(problems)) == len(problems) == 4


def test_protocol_error_str_is_one_file_line_col_message_per_line() -> None:
    with pytest.raises(ProtocolError) as caught:
        load_model("name: b\nlight:\n  colour: red\n  level: -1\n", "protocols/box.yaml", Box)
    assert str(caught.value).splitlines() == [
        "protocols/box.yaml:3:3: light: missing required key 'color'",
        "protocols/box.yaml:3:3: light.colour: unknown key 'colour'; did you mean 'color'?; allowed keys: color, level",
        "protocols/box.yaml:4:10: light.level: level must be between 0 and 10",
    ]


def test_load_model_returns_the_model_and_the_document() -> None:
    text = "name: b\nlight: {color: red}\ninputs:\n  - {kind: lever, name: bar}\nlights: {on: {color: x}}\n"
    box, document = load_model(text, "b.yaml", Box)
    assert isinstance(box.inputs[0], Lever)
    assert list(box.lights) == ["on"]
    assert document.position(("inputs", 0, "name")) == (4, 25)


@settings(max_examples=150, deadline=None)
@given(st.text(alphabet="ab: -[]{}'\"\n\t#&*!|>,~0.1", max_size=40))
def test_bad_input_never_escapes_as_anything_but_protocol_error(text: str) -> None:
    try:
        load_model(text, "fuzz.yaml", Box)
    except ProtocolError as error:
        assert error.problems
        assert all(p.file == "fuzz.yaml" and p.line >= 1 and p.column >= 1 for p in error.problems)


class Tone(Strict):
    freq: float
    level: int = 1


class Named(Strict):
    name: str = Field(alias="id")


def _stimulus_kind(value: Any) -> str:
    return "named" if isinstance(value, str) or "id" in value else "tone"


Stimulus = Annotated[Annotated[Tone, Tag("tone")] | Annotated[Named, Tag("named")], Discriminator(_stimulus_kind)]


class Stimuli(Strict):
    stimuli: dict[str, Stimulus] = {}


def test_allowed_keys_through_a_callable_discriminator_and_aliases() -> None:
    problems = problems_of("stimuli:\n  a: {freq: 1, levl: 2}\n  b: {id: x, nam: 2}\n", Stimuli)
    assert [(p.line, p.column, p.message) for p in problems] == [
        (2, 16, "stimuli.a.levl: unknown key 'levl'; did you mean 'level'?; allowed keys: freq, level"),
        (3, 14, "stimuli.b.nam: unknown key 'nam'; allowed keys: id"),
    ]


def test_misspelt_discriminator_key_is_pointed_at() -> None:
    problem = one_problem("name: b\nlight: {color: red}\ninputs:\n  - knd: lever\n    name: bar\n")
    assert (problem.line, problem.column) == (4, 5)
    assert problem.message == "inputs.0.knd: unknown key 'knd'; did you mean 'kind'? (missing required key 'kind')"


def test_a_faulty_value_used_through_aliases_is_reported_once() -> None:
    text = "name: b\nlight: {color: red}\ninputs: [&l {kind: lever, name: bar, force: x}, *l, *l]\n"
    problem = one_problem(text)
    assert (problem.line, problem.column) == (3, 45)
    assert problem.message == (
        "inputs.0.force: Input should be a valid number, unable to parse string as a number "
        "(and at 2 other paths that use this value through aliases)"
    )


@settings(max_examples=150, deadline=None)
@given(st.text(alphabet="ab: -[]{}'\"\n#&*|>,\u00a0\u200b\u3000\ufeff\u2028\r", max_size=40))
def test_look_alikes_and_odd_breaks_never_escape_and_are_always_located(text: str) -> None:
    try:
        load_model(text, "fuzz.yaml", Box)
    except ProtocolError as error:
        assert error.problems
        assert all(p.file == "fuzz.yaml" and p.line >= 1 and p.column >= 1 for p in error.problems)
        lines = len(LINE_BREAK.split(text)) + 1  # a problem at the end of the text is on the line after it
        assert all(p.line <= lines for p in error.problems)
