"""The keys a model allows at a ``loc``: a walk through a pydantic model's fields, unions and
containers, for the "allowed keys" and "did you mean" of an unknown key.
"""

from __future__ import annotations

import types
from collections.abc import Mapping, Sequence
from typing import Annotated, Any, Literal, Union, get_args, get_origin

import pydantic
from pydantic.fields import FieldInfo

from skinnerlab.protocol.yaml_document import Loc

__all__ = ["allowed_keys"]


def allowed_keys(model: type[pydantic.BaseModel], loc: Loc) -> list[str] | None:
    """The keys a mapping at ``loc`` may have, if the model says so unambiguously, else None."""
    candidates = _models_at(model, None, tuple(loc))
    keys = list(dict.fromkeys(tuple(_model_keys(candidate)) for candidate in candidates))
    return list(keys[0]) if len(keys) == 1 else None


def _model_keys(model: type[pydantic.BaseModel]) -> list[str]:
    by_name = bool(model.model_config.get("populate_by_name") or model.model_config.get("validate_by_name"))
    keys: list[str] = []
    for name, field in model.model_fields.items():
        alias = field.validation_alias if isinstance(field.validation_alias, str) else field.alias
        if alias:
            keys.append(alias)
        if not alias or by_name:
            keys.append(name)
    return list(dict.fromkeys(keys))


def _is_model(annotation: Any) -> bool:
    return isinstance(annotation, type) and issubclass(annotation, pydantic.BaseModel)


def _unwrap(annotation: Any, discriminator: Any) -> tuple[Any, Any, list[Any]]:
    """Strip ``Annotated``: (the bare type, its discriminator, its metadata)."""
    metadata: list[Any] = []
    while get_origin(annotation) is Annotated:
        annotation, *extra = get_args(annotation)
        metadata.extend(extra)
    for item in metadata:
        if isinstance(item, FieldInfo) and item.discriminator is not None:
            discriminator = item.discriminator
        elif isinstance(item, pydantic.Discriminator):
            discriminator = item
    return annotation, discriminator, metadata


def _member_tags(member: Any, metadata: list[Any], discriminator: Any) -> set[str]:
    """The loc segments by which pydantic may name a union member."""
    tags = {str(item.tag) for item in metadata if isinstance(item, pydantic.Tag)}
    if _is_model(member):
        tags.add(member.__name__)
        if isinstance(discriminator, str):
            field = member.model_fields.get(discriminator) or next(
                (f for f in member.model_fields.values() if f.alias == discriminator), None
            )
            if field is not None and get_origin(field.annotation) is Literal:
                tags.update(str(getattr(v, "value", v)) for v in get_args(field.annotation))
    else:
        tags.add(getattr(member, "__name__", str(member)))
    return tags


def _models_at(annotation: Any, discriminator: Any, loc: tuple[str | int, ...]) -> list[type[pydantic.BaseModel]]:
    """The models that may be at ``loc`` below a value of type ``annotation``."""
    annotation, discriminator, _metadata = _unwrap(annotation, discriminator)
    origin = get_origin(annotation)
    if origin is Union or origin is types.UnionType:
        members = [_unwrap(a, None) for a in get_args(annotation) if a is not type(None)]
        if len(members) == 1:
            member, inner, _ = members[0]
            return _models_at(member, inner or discriminator, loc)
        if loc:
            tagged = [
                (member, inner)
                for member, inner, metadata in members
                if str(loc[0]) in _member_tags(member, metadata, discriminator)
            ]
            if tagged:
                return [m for member, inner in tagged for m in _models_at(member, inner, loc[1:])]
        # an unrecognised tag (a validator's name, say): try every member, skipping it or not
        found = [m for member, inner, _ in members for m in _models_at(member, inner, loc)]
        if loc:
            found += [m for member, inner, _ in members for m in _models_at(member, inner, loc[1:])]
        return list(dict.fromkeys(found))
    if not loc:
        return [annotation] if _is_model(annotation) else []
    segment, rest = loc[0], loc[1:]
    if _is_model(annotation):
        for name, field in annotation.model_fields.items():
            if segment in (name, field.alias, field.validation_alias):
                return _models_at(field.annotation, field.discriminator, rest)
        return []
    args = get_args(annotation)
    if origin in (list, set, frozenset, Sequence) or (origin is tuple and len(args) == 2 and args[1] is ...):
        return _models_at(args[0], None, rest) if args and isinstance(segment, int) else []
    if origin is tuple:
        return _models_at(args[segment], None, rest) if isinstance(segment, int) and segment < len(args) else []
    if origin in (dict, Mapping) or (isinstance(origin, type) and issubclass(origin, dict)):
        return _models_at(args[1], None, rest) if len(args) == 2 else []
    return []
