"""skinnerlab.records: ``Record.unchecked`` makes what ``model_construct`` makes, field for field."""

from __future__ import annotations

import typing

import pytest
from hypothesis import given
from hypothesis import strategies as st
from pydantic import PrivateAttr

from skinnerlab.records import RECORD_TYPES, Record, StepRecord

STEP = {
    "t": 3,
    "stage": "magazine",
    "trial": 1,
    "phase": "present",
    "internal": ["NOT(reinforced)"],
    "percepts": ["SEE(light)", "AT(dispenser)"],
    "available": ["GOTO(lever)", "PRESS(lever)"],
    "action": "PRESS(lever)",
    "predictor": 44,
    "requested_by": None,
    "chosen": "predictor",
    "devices": {"light": "on", "pump": "off"},
    "received": [],
}


def _same(made: Record, constructed: Record) -> None:
    """Equal in every way a record is read: its values and their order, what was set, extra and private state."""
    assert type(made) is type(constructed)
    assert list(made.__dict__.items()) == list(constructed.__dict__.items())
    assert made.model_fields_set == constructed.model_fields_set
    assert made.__pydantic_extra__ == constructed.__pydantic_extra__
    assert made.__pydantic_private__ == constructed.__pydantic_private__


def test_a_step_record_is_what_model_construct_makes_and_holds_its_values_as_given() -> None:
    values = dict(STEP)
    made = StepRecord.unchecked(values)
    constructed = StepRecord.model_construct(**STEP)
    _same(made, constructed)
    assert made == constructed and made.model_dump_json() == constructed.model_dump_json()
    assert made.__dict__ is values  # kept, not copied: the point of it


@pytest.mark.parametrize("cls", RECORD_TYPES, ids=lambda cls: cls.__name__)
@given(data=st.data())
def test_values_out_of_order_or_missing_are_left_to_model_construct(cls: type[Record], data: st.DataObject) -> None:
    """Any subset of the fields, in any order: ``model_construct``'s record (defaults filled in, fields ordered)."""
    names = list(cls.model_fields)
    chosen = data.draw(st.permutations(names).flatmap(lambda order: st.lists(st.sampled_from(order), unique=True)))
    values = {name: f"value of {name}" for name in chosen}
    _same(cls.unchecked(dict(values)), cls.model_construct(**values))


def test_a_record_type_with_private_state_is_left_to_model_construct() -> None:
    class Private(Record):
        topic: typing.ClassVar[str] = "/private"
        name: str
        _seen: int = PrivateAttr(default=7)

    made = Private.unchecked({"t": 1, "name": "a"})
    assert made._seen == 7  # model_construct's private defaults, which the fast path would leave out
    _same(made, Private.model_construct(t=1, name="a"))
