"""Pydantic's validation errors as located problems in plain words, and :func:`parse_model`, the join
of a located document and a model.

Each error's ``loc`` is found in the document (:class:`~skinnerlab.protocol.yaml_document.YamlDocument`),
an error inside a text value (an expression that does not parse) is placed at its character
(:mod:`skinnerlab.protocol.scalar_positions`), unknown keys get "did you mean" and the allowed keys
(:mod:`skinnerlab.protocol.allowed_keys`), and a failed union is condensed to the member the input
most likely meant. Nothing here knows about protocols.
"""

from __future__ import annotations

import re
from collections import defaultdict
from dataclasses import dataclass
from difflib import get_close_matches
from typing import Any, NamedTuple, TypeVar

import pydantic
import yaml

from skinnerlab.errors import Problem, ProtocolError, did_you_mean
from skinnerlab.protocol.allowed_keys import allowed_keys
from skinnerlab.protocol.scalar_positions import scalar_position
from skinnerlab.protocol.yaml_document import Loc, YamlDocument, parse_yaml

__all__ = ["parse_model", "validation_problems"]

M = TypeVar("M", bound=pydantic.BaseModel)

_MAX_LISTED_KEYS = 12
_MAPPING_ERRORS = frozenset({"model_type", "dict_type", "model_attributes_type", "mapping_type"})
_MISSING_ERRORS = frozenset({"missing", "missing_argument", "missing_keyword_only_argument"})
_QUOTED = re.compile(r"'((?:[^'\\]|\\.)*)'")


@dataclass
class _Error:
    """A pydantic error being reworded; ``start`` is where the search for union tags resumes."""

    type: str
    loc: tuple[str | int, ...]
    msg: str
    input: Any
    ctx: dict[str, Any]
    start: int = 0


def validation_problems(
    document: YamlDocument,
    error: pydantic.ValidationError,
    model: type[pydantic.BaseModel] | None = None,
) -> list[Problem]:
    """One located problem per error of ``error``, in plain words, sorted by line and column.

    Pass the validated ``model`` to get "did you mean" hints and the allowed keys for unknown keys.
    Failed non-discriminated unions are condensed to the most likely member's errors.
    """
    errors = [
        _Error(e["type"], tuple(e["loc"]), e["msg"], e.get("input"), dict(e.get("ctx") or {}))
        for e in error.errors(include_url=False)
    ]
    # one problem per place and message: a faulty value used through aliases is reported once
    places: dict[tuple[int, int, str], list[str]] = {}
    for path, line, column, message in (_problem(document, e, model) for e in _condense(document, errors)):
        paths = places.setdefault((line, column, message), [])
        if path not in paths:
            paths.append(path)
    problems = []
    for (line, column, message), paths in places.items():
        text = f"{paths[0]}: {message}" if paths[0] else message
        if len(paths) > 1:
            others = len(paths) - 1
            text += f" (and at {others:,} other path{'s' * (others > 1)} that use this value through aliases)"
        problems.append(Problem(document.filename, line, column, text))
    return sorted(problems, key=lambda problem: (problem.line, problem.column))


class _Located(NamedTuple):
    """A reworded error: the dotted path it names in the document, where it is, and what it says."""

    path: str
    line: int
    column: int
    message: str


def _in_document(document: YamlDocument, error: _Error) -> set[int]:
    return document.segments_found(error.loc)


def _tag_index(document: YamlDocument, error: _Error) -> int | None:
    """The index of the first segment from ``error.start`` that is a union tag (not in the document).

    The last segment of a "missing" error is a key that is absent, not a tag; ``'[key]'`` is
    pydantic's marker for a dict key.
    """
    present = _in_document(document, error)
    end = len(error.loc) - (1 if error.type in _MISSING_ERRORS else 0)
    for index in range(error.start, end):
        if index not in present and error.loc[index] != "[key]":
            return index
    return None


def _condense(document: YamlDocument, errors: list[_Error]) -> list[_Error]:
    """Keep, for each failed union, only the errors of the member the input most likely meant."""
    result: list[_Error] = []
    groups: dict[tuple[str | int, ...], list[_Error]] = defaultdict(list)
    for error in errors:
        index = _tag_index(document, error)
        if index is None:
            result.append(error)
        else:
            groups[error.loc[:index]].append(error)
    for prefix, group in groups.items():
        depth = len(prefix)
        members: dict[str | int, list[_Error]] = defaultdict(list)
        for error in group:
            members[error.loc[depth]].append(error)
            error.start = depth + 1
        if len(members) == 1:
            result.extend(_condense(document, group))
            continue
        deep = {tag: errs for tag, errs in members.items() if any(len(e.loc) > depth + 1 for e in errs)}
        if deep:
            best = min(deep.values(), key=len)  # the first of the members with fewest errors
            result.extend(_condense(document, best))
            continue
        if any(error.input != group[0].input for error in group):  # not one value tried several ways
            result.extend(group)
            continue
        expected = list(dict.fromkeys(_expected(error) for error in group))
        found = _describe(group[0].input)
        result.append(_Error("union", prefix, f"expected {' or '.join(expected)}, found {found}", group[0].input, {}))
    return result


def _expected(error: _Error) -> str:
    """What a failed union member expected, as a noun phrase ("a valid integer", "a mapping of keys")."""
    if error.type in _MAPPING_ERRORS:
        return "a mapping of keys"
    if error.type == "list_type":
        return "a list"
    if error.type in ("literal_error", "enum") and "expected" in error.ctx:
        return str(error.ctx["expected"])
    if error.msg.startswith("Input should be "):
        return error.msg.removeprefix("Input should be ").split(",")[0]
    return error.msg[:1].lower() + error.msg[1:]


def _describe(value: Any) -> str:
    """The input value in words, for "found ..."."""
    if value is None:
        return "an empty value"
    if isinstance(value, bool):
        return "true" if value else "false"
    if isinstance(value, dict):
        return "a mapping"
    if isinstance(value, list | tuple):
        return "a list"
    text = repr(value)
    return text if len(text) <= 60 else f"{text[:56]}...{text[-1]}"


def _problem(document: YamlDocument, error: _Error, model: type[pydantic.BaseModel] | None) -> _Located:
    """The located, reworded problem for one error."""
    loc = error.loc
    key = False
    kind = error.type
    if kind == "extra_forbidden":
        key = True
        name = str(loc[-1]) if loc else "?"
        message = f"unknown key '{name}'"
        allowed = allowed_keys(model, loc[:-1]) if model is not None else None
        if allowed is not None:
            message += did_you_mean(name, allowed)
            if len(allowed) <= _MAX_LISTED_KEYS:
                message += f"; allowed keys: {', '.join(allowed)}"
    elif kind in _MISSING_ERRORS:
        message = f"missing required key '{loc[-1]}'" if loc else "missing required key"
    elif kind in ("literal_error", "enum"):
        expected = str(error.ctx.get("expected", ""))
        message = f"expected {expected}, found {_describe(error.input)}"
        if isinstance(error.input, str):
            message += did_you_mean(error.input, _QUOTED.findall(expected))
    elif kind == "union_tag_invalid":
        discriminator = str(error.ctx.get("discriminator", "")).strip("'")
        if document.node_at((*loc, discriminator)) is not document.node_at(loc):
            loc = (*loc, discriminator)
        expected = str(error.ctx.get("expected_tags", ""))
        tag = error.ctx.get("tag", "")
        message = f"expected one of {expected}, found {tag!r}" + did_you_mean(str(tag), _QUOTED.findall(expected))
    elif kind == "union_tag_not_found":
        discriminator = str(error.ctx.get("discriminator", "")).strip("'")
        if isinstance(error.input, dict):
            message = f"missing required key '{discriminator}'"
            keys = [k for k in error.input if isinstance(k, str)]
            close = get_close_matches(discriminator, keys, n=1, cutoff=0.6)
            if close:  # point at the misspelt key itself
                loc, key = (*loc, close[0]), True
                message = f"unknown key '{close[0]}'; did you mean '{discriminator}'? ({message})"
        else:
            message = f"expected a mapping of keys, found {_describe(error.input)}"
    elif kind in _MAPPING_ERRORS:
        message = f"expected a mapping of keys, found {_describe(error.input)}"
    elif kind == "list_type":
        message = f"expected a list, found {_describe(error.input)}"
    elif kind == "string_pattern_mismatch":
        message = f"expected a name (letters, digits, '_' and inner '-', e.g. sw1-loc), found {_describe(error.input)}"
    elif kind == "value_error":
        message = error.msg.removeprefix("Value error, ")
    elif kind == "assertion_error":
        message = error.msg.removeprefix("Assertion failed, ")
    else:
        message = error.msg
    if loc and loc[-1] == "[key]":
        message = f"invalid key: {message}"
    path = document.path(loc)
    line, column = document.position(loc, key=key)
    inner = _inner_position(document, loc, error)
    if inner is not None:
        (line, column), hint = inner
        message += hint
    return _Located(path, line, column, message)


def _inner_position(document: YamlDocument, loc: Loc, error: _Error) -> tuple[tuple[int, int], str] | None:
    """For an error raised while parsing a text value (its context carries the ``line`` and
    ``column`` of the fault within the text): that fault's position in the file, and a hint
    when the fault is at the end of the value because YAML cut it short at a ',' in ``{...}``."""
    line, column = error.ctx.get("line"), error.ctx.get("column")
    if not isinstance(line, int) or not isinstance(column, int):
        return None
    is_key = bool(loc) and loc[-1] == "[key]"
    node = _key_node(document, loc[:-1]) if is_key else document.node_at(loc)
    if not isinstance(node, yaml.ScalarNode):
        return None
    hint = ""
    lines = node.value.split("\n")
    at_end = line >= len(lines) and column > len(lines[-1])
    if node.style is None and at_end and _character_after(node) == ",":
        hint = " (a ',' inside {...} or [...] ends the value in YAML: put the value in quotes)"
    return scalar_position(node, line, column), hint


def _key_node(document: YamlDocument, loc: Loc) -> yaml.Node | None:
    """The key node of the last segment of ``loc`` (pydantic appends '[key]' for key errors)."""
    if not loc:
        return None
    parent = document.node_at(loc[:-1])
    if isinstance(parent, yaml.MappingNode):
        for key_node, _value in parent.value:
            if isinstance(key_node, yaml.ScalarNode) and key_node.value == str(loc[-1]):
                return key_node
    return None


def _character_after(node: yaml.Node) -> str:
    """The first character after ``node`` in the source, past spaces and tabs ("" at the end)."""
    mark = node.end_mark
    if mark is None or mark.buffer is None or mark.pointer is None:
        return ""
    index = mark.pointer
    while index < len(mark.buffer) and mark.buffer[index] in " \t":
        index += 1
    return mark.buffer[index : index + 1].strip("\0")


def parse_model(text: str, filename: str, model: type[M]) -> tuple[M, YamlDocument]:
    """Load ``text`` as YAML and validate it as ``model``; every fault becomes a :class:`ProtocolError`.

    Returns the model instance and the document (to locate later checks in the same file).
    """
    document = parse_yaml(text, filename)
    try:
        instance = model.model_validate(document.data)
    except pydantic.ValidationError as error:
        raise ProtocolError(validation_problems(document, error, model)) from None
    return instance, document
