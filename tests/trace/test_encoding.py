"""skinnerlab.trace.encoding: every record type's message is pydantic's own JSON, byte for byte,
whether orjson or pydantic made it."""

from __future__ import annotations

import types
import typing
from pathlib import Path
from typing import Any, Literal

import pytest
from hypothesis import given
from hypothesis import strategies as st
from pydantic import Field, computed_field, field_serializer
from pydantic_core import PydanticSerializationError
from typing_extensions import is_typeddict

from skinnerlab.records import RECORD_TYPES, MeasuresRecord, PredictorRecord, Record, StepRecord, TrialRecord
from skinnerlab.trace.encoding import encoder, fast, plain

TEXT = st.text(st.characters(codec="utf-8") | st.sampled_from('"\\\n\t\x00\x1f\x7f\u2028\u00e9\U0001f400'))
"""Any text, with more of the characters JSON escapes (or might): quotes, backslashes, controls."""


def values(annotation: object) -> st.SearchStrategy[Any]:
    """Values of a field's annotation, including those orjson refuses (whole numbers beyond 64 bits)."""
    if annotation is str:
        return TEXT
    if annotation is bool:
        return st.booleans()
    if annotation is int:
        return st.integers() | st.integers(min_value=2**63 - 2, max_value=2**64 + 2) | st.integers(max_value=-(2**63))
    if annotation is float:
        # every float, infinities and NaN too; and whole numbers, which model_construct keeps as ints
        return st.floats() | st.integers(-(10**6), 10**6) | st.sampled_from([0.1, 1e-7, 1e16, 123456.789])
    if annotation is type(None):
        return st.none()
    if is_typeddict(annotation):
        hints = typing.get_type_hints(annotation)
        return st.fixed_dictionaries({key: values(hint) for key, hint in reversed(hints.items())})
    origin, arguments = typing.get_origin(annotation), typing.get_args(annotation)
    if origin is Literal:
        return st.sampled_from(arguments)
    if origin in (types.UnionType, typing.Union):
        return st.one_of(*(values(argument) for argument in arguments))
    if origin is list:
        return st.lists(values(arguments[0]), max_size=5)
    if origin is dict:
        return st.dictionaries(values(arguments[0]), values(arguments[1]), max_size=4)
    raise AssertionError(f"no strategy for {annotation!r}: add one")


def records(cls: type[Record]) -> st.SearchStrategy[Record]:
    """Records of ``cls`` as the engine makes them (``model_construct``: values kept as given)."""
    fields = {name: values(field.annotation) for name, field in cls.model_fields.items()}
    return st.fixed_dictionaries(fields).map(lambda given: cls.model_construct(**given))


@pytest.mark.parametrize("cls", RECORD_TYPES, ids=lambda cls: cls.__name__)
@given(data=st.data())
def test_every_record_type_is_written_as_pydantic_writes_it(cls: type[Record], data: st.DataObject) -> None:
    record = data.draw(records(cls))
    assert encoder(cls)(record) == cls.__pydantic_serializer__.to_json(record)


def test_the_frequent_records_are_encoded_by_orjson() -> None:
    """Steps (most of a trace) and predictors (most of the rest) take the fast path; the measures'
    TypedDict fields keep theirs in pydantic's hands."""
    assert fast(StepRecord) == ()
    assert fast(TrialRecord) == ()
    assert fast(PredictorRecord) == ("merit", "demerit")
    assert encoder(StepRecord) is not StepRecord.__pydantic_serializer__.to_json
    from skinnerlab.records import MeasuresRecord

    assert fast(MeasuresRecord) is None


def test_a_whole_number_in_a_float_field_is_written_with_its_point() -> None:
    record = PredictorRecord.model_construct(t=1, event="created", id=3, text="p", consequent="c", merit=1, demerit=0)
    assert b'"merit":1.0,"demerit":0.0' in encoder(PredictorRecord)(record)


def test_values_orjson_refuses_are_written_by_pydantic() -> None:
    big = StepRecord.model_construct(**{**_step(), "t": 2**70})
    assert encoder(StepRecord)(big) == StepRecord.__pydantic_serializer__.to_json(big)
    assert f'"t":{2**70}'.encode() in encoder(StepRecord)(big)
    surrogate = StepRecord.model_construct(**{**_step(), "stage": "a\udc80b"})  # not UTF-8: pydantic's own error
    with pytest.raises(PydanticSerializationError, match="surrogates not allowed"):
        encoder(StepRecord)(surrogate)


def _step() -> dict[str, object]:
    return {
        "t": 0,
        "stage": "s",
        "trial": 1,
        "phase": None,
        "internal": [],
        "percepts": ["SEE(light)"],
        "available": ["PRESS(lever)"],
        "action": "PRESS(lever)",
        "predictor": None,
        "requested_by": None,
        "chosen": "random",
        "devices": {"light": "on"},
        "received": [],
    }


class _Aliased(Record):
    topic: typing.ClassVar[str] = "/aliased"
    name: str = Field(serialization_alias="Name")


class _Serialized(Record):
    topic: typing.ClassVar[str] = "/serialized"
    name: str

    @field_serializer("name")
    def _upper(self, name: str) -> str:
        return name.upper()


class _Computed(Record):
    topic: typing.ClassVar[str] = "/computed"
    name: str

    @computed_field  # type: ignore[prop-decorator]
    @property
    def length(self) -> int:
        return len(self.name)


class _Nested(Record):
    topic: typing.ClassVar[str] = "/nested"
    rates: list[float]


@pytest.mark.parametrize("cls", [_Aliased, _Serialized, _Computed, _Nested], ids=lambda cls: cls.__name__)
def test_a_model_that_changes_its_json_is_left_to_pydantic(cls: type[Record]) -> None:
    """An alias, a serializer, a computed field, a float inside a list: orjson would write otherwise."""
    assert fast(cls) is None
    assert encoder(cls) == cls.__pydantic_serializer__.to_json
    record = cls(t=0, name="ab") if cls is not _Nested else cls(t=0, rates=[1.0, 2])
    assert encoder(cls)(record) == record.model_dump_json().encode()


def test_the_writer_writes_what_the_encoder_writes_even_where_orjson_refuses(tmp_path: Path) -> None:
    """The trace writer encodes a plain record type itself (orjson of its ``__dict__``, a call less);
    a value orjson refuses (an integer past 64 bits) still comes out as pydantic writes it."""
    from mcap.reader import make_reader

    from skinnerlab.trace import TraceWriter

    assert plain(StepRecord) and not plain(MeasuresRecord)
    step = dict(stage="s", trial=1, phase=None, internal=[], percepts=["AT(a)"], available=[], action=None)
    records = [
        StepRecord.model_construct(t=0, **step, predictor=None, devices={"d": "on"}),
        StepRecord.model_construct(t=1, **step, predictor=2**70, devices={}),  # orjson refuses it
        TrialRecord.model_construct(
            t=1, stage="s", trial=1, index=1, start=0, outcome="correct", choice=None, correction=False, variables={}
        ),
    ]
    path = tmp_path / "run.mcap"
    with TraceWriter(path, metadata={}) as writer:
        writer.write_all(records)
    with path.open("rb") as stream:
        data = {message.log_time: message.data for _, _, message in make_reader(stream).iter_messages(topics=["/step"])}
    assert [data[0], data[1_000_000_000]] == [record.model_dump_json().encode() for record in records[:2]]
    assert b'"predictor":1180591620717411303424' in data[1_000_000_000]
