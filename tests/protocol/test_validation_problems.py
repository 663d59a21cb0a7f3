"""Tests of skinnerlab.protocol.validation_problems: pydantic errors as located, worded problems."""

from __future__ import annotations

import pydantic
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st
from yaml_support import Box, Lever, one_problem, problems_of

from skinnerlab.errors import Problem, ProtocolError
from skinnerlab.protocol.textfile import LINE_BREAK
from skinnerlab.protocol.validation_problems import parse_model, validation_problems
from skinnerlab.protocol.yaml_document import parse_yaml

# --------------------------------------------------------------------------------------------------
# validation_problems and parse_model
# --------------------------------------------------------------------------------------------------


def test_unknown_key_with_did_you_mean_and_allowed_keys() -> None:
    problem = one_problem("name: b\nlight:\n  color: red\n  colour: red\n")
    assert (problem.line, problem.column) == (4, 3)
    assert problem.message == ("light.colour: unknown key 'colour'; did you mean 'color'?; allowed keys: color, level")


def test_unknown_key_without_the_model_has_no_hint() -> None:
    document = parse_yaml("name: b\nlight: {color: red, colour: red}\n", "b.yaml")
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
        parse_model("name: b\nlight:\n  colour: red\n  level: -1\n", "protocols/box.yaml", Box)
    assert str(caught.value).splitlines() == [
        "protocols/box.yaml:3:3: light: missing required key 'color'",
        "protocols/box.yaml:3:3: light.colour: unknown key 'colour'; did you mean 'color'?; allowed keys: color, level",
        "protocols/box.yaml:4:10: light.level: level must be between 0 and 10",
    ]


def test_parse_model_returns_the_model_and_the_document() -> None:
    text = "name: b\nlight: {color: red}\ninputs:\n  - {kind: lever, name: bar}\nlights: {on: {color: x}}\n"
    box, document = parse_model(text, "b.yaml", Box)
    assert isinstance(box.inputs[0], Lever)
    assert list(box.lights) == ["on"]
    assert document.position(("inputs", 0, "name")) == (4, 25)


@settings(max_examples=150, deadline=None)
@given(st.text(alphabet="ab: -[]{}'\"\n\t#&*!|>,~0.1", max_size=40))
def test_bad_input_never_escapes_as_anything_but_protocol_error(text: str) -> None:
    try:
        parse_model(text, "fuzz.yaml", Box)
    except ProtocolError as error:
        assert error.problems
        assert all(p.file == "fuzz.yaml" and p.line >= 1 and p.column >= 1 for p in error.problems)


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
        parse_model(text, "fuzz.yaml", Box)
    except ProtocolError as error:
        assert error.problems
        assert all(p.file == "fuzz.yaml" and p.line >= 1 and p.column >= 1 for p in error.problems)
        lines = len(LINE_BREAK.split(text)) + 1  # a problem at the end of the text is on the line after it
        assert all(p.line <= lines for p in error.problems)
