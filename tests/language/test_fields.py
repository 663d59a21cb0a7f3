"""The pydantic field types: parses remembered by text, errors included, each raised afresh."""

from __future__ import annotations

import pytest

from skinnerlab.errors import PredictorSyntaxError
from skinnerlab.language.fields import _remembered
from skinnerlab.language.grammar import parse_predicate


def test_a_text_is_parsed_once_however_often_it_is_validated() -> None:
    calls: list[str] = []

    def parse(text: str) -> object:
        calls.append(text)
        return parse_predicate(text)

    remembered = _remembered(parse)
    values = [remembered("SEE(light)") for _ in range(1000)]
    assert calls == ["SEE(light)"]
    assert all(value is values[0] for value in values)


def test_a_syntax_error_is_remembered_and_raised_afresh_with_its_place() -> None:
    calls: list[str] = []

    def parse(text: str) -> object:
        calls.append(text)
        return parse_predicate(text)

    remembered = _remembered(parse)
    raised = []
    for _ in range(3):
        with pytest.raises(PredictorSyntaxError) as caught:
            remembered("SEE(light")
        raised.append(caught.value)
    assert calls == ["SEE(light"]
    assert len({id(error) for error in raised}) == 3  # a new exception each time, not one growing traceback
    assert {(error.line, error.column, error.message) for error in raised} == {
        (raised[0].line, raised[0].column, raised[0].message)
    }
