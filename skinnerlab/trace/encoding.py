"""A record's message bytes: its compact JSON exactly as pydantic writes it, made by orjson where
orjson is sure to give the same bytes.

Encoding is most of what the trace adds to a run (issue 14): pydantic's ``to_json`` takes about
1.4 µs a step record, orjson about a third of that. orjson writes a record's ``__dict__`` in field
order, with the same escapes and the same shortest floats, but it knows nothing of the model, so
it is used only for the record types where the model changes nothing: fields of plain JSON types
(text, whole numbers, booleans, ``None``, literals, lists and text-keyed dicts of those, and floats
at the top level), without aliases, exclusions, computed fields or serializers of their own. Where
a value could come out otherwise, pydantic writes it:

- a float field holding an ``int`` (``model_construct`` keeps what it is given): pydantic writes
  ``3.0``, orjson ``3``;
- a value orjson refuses (a number beyond 64 bits, a lone surrogate, a key that is not text).

TypedDict fields (:class:`~skinnerlab.records.IrtSummary`) are left to pydantic: it writes their
keys in the type's order, orjson in the dict's.
"""

from __future__ import annotations

import functools
import types
import typing
from collections.abc import Callable
from typing import Any, Literal

import orjson

from skinnerlab.records import Record

__all__ = ["encoder", "fast", "plain"]

_PLAIN: frozenset[object] = frozenset({str, int, bool, type(None)})
"""Leaf types whose JSON orjson and pydantic write alike, whatever the value."""


def _plain(annotation: object) -> bool:
    """Whether every value of ``annotation`` comes out of orjson as pydantic writes it (no floats)."""
    if annotation in _PLAIN:
        return True
    origin, arguments = typing.get_origin(annotation), typing.get_args(annotation)
    if origin is Literal:
        return all(type(argument) in _PLAIN for argument in arguments)
    if origin in (types.UnionType, typing.Union):
        return all(_plain(argument) for argument in arguments)
    if origin is list:
        return _plain(arguments[0])
    if origin is dict:
        return arguments[0] is str and _plain(arguments[1])
    return False


def _float_field(annotation: object) -> bool:
    """Whether ``annotation`` is ``float`` or ``float | None``: written alike when the value is a float."""
    if annotation is float:
        return True
    origin, arguments = typing.get_origin(annotation), typing.get_args(annotation)
    return origin in (types.UnionType, typing.Union) and set(arguments) == {float, type(None)}


def fast(cls: type[Record]) -> tuple[str, ...] | None:
    """The float fields of a record type orjson may encode (empty: none), or ``None`` if it may not."""
    decorators = cls.__pydantic_decorators__
    if cls.model_computed_fields or decorators.field_serializers or decorators.model_serializers:
        return None
    config = cls.model_config
    if (
        cls.__pydantic_root_model__
        or config.get("extra") == "allow"
        or config.get("ser_json_inf_nan", "null") != "null"
    ):
        return None  # extra values come after the fields; infinities and NaN: null from both, unless told otherwise
    floats = []
    for name, field in cls.model_fields.items():
        if field.exclude or field.alias not in (None, name) or field.serialization_alias not in (None, name):
            return None
        if _float_field(field.annotation):
            floats.append(name)
        elif not _plain(field.annotation):
            return None
    return tuple(floats)


@functools.cache  # once a record type and process: it reads the model's fields
def plain(cls: type[Record]) -> bool:
    """Whether a record of type ``cls`` is written as orjson writes its ``__dict__`` (when orjson does
    not refuse a value; :func:`encoder`'s function then falls back to pydantic): no float fields."""
    return fast(cls) == ()


@functools.cache  # once a record type and process: it reads the model's fields
def encoder(cls: type[Record]) -> Callable[[Record], bytes]:
    """The function that writes a record of type ``cls`` as its message: pydantic's bytes, made by
    orjson where :func:`fast` allows it and the values are of their fields' types."""
    to_json: Callable[[Any], bytes] = cls.__pydantic_serializer__.to_json
    floats = fast(cls)
    if floats is None:
        return to_json
    dumps, refused = orjson.dumps, orjson.JSONEncodeError
    if not floats:

        def encode(record: Record) -> bytes:
            try:
                return dumps(record.__dict__)
            except refused:
                return to_json(record)

        return encode

    def encode_with_floats(record: Record) -> bytes:
        values = record.__dict__
        for name in floats:
            value = values[name]
            if type(value) is not float and value is not None:  # an int: pydantic writes 3.0, orjson 3
                return to_json(record)
        try:
            return dumps(values)
        except refused:
            return to_json(record)

    return encode_with_floats
