"""Loading protocol files: YAML text to a validated, checked :class:`Protocol`, or located errors.

Three passes, each reporting every problem it finds as ``FILE:LINE:COL: message``: the YAML itself
(syntax, duplicate keys), the schema (unknown keys, wrong types, expressions that do not parse),
and the checker (names that do not exist, phases that cannot be reached, stages that cannot end).
``--set key=value`` overrides are applied to the data between the first two.

Before any of them, :func:`load_protocol` reads the file through
:func:`skinnerlab.protocol.textfile.read_text_file`: a regular file (not a FIFO or a device such
as ``/dev/zero``) of at most ``MAX_FILE_BYTES`` (5 MiB) of UTF-8 text, every other encoding named
and every bad byte located. The YAML pass then holds a document to ``MAX_NODES`` (50,000) nodes
with its aliases expanded and ``MAX_DEPTH`` (100) levels of nesting (see
:mod:`skinnerlab.protocol.yaml_loader`), so no protocol file can make loading hang or run out of memory.
"""

from __future__ import annotations

from collections.abc import Iterable, Sequence
from dataclasses import dataclass
from pathlib import Path
from typing import Any, get_args

import pydantic
import yaml

from skinnerlab.errors import Problem, ProtocolError, did_you_mean
from skinnerlab.parameters import SubjectParameters
from skinnerlab.protocol.check import Finding, check_protocol
from skinnerlab.protocol.model import Protocol
from skinnerlab.protocol.scalar_positions import scalar_position
from skinnerlab.protocol.textfile import read_text_file
from skinnerlab.protocol.validation_problems import validation_problems
from skinnerlab.protocol.yaml_document import YamlDocument, load_yaml

__all__ = ["LoadedProtocol", "Override", "load_protocol", "parse_override", "read_protocol"]


@dataclass(frozen=True, slots=True)
class LoadedProtocol:
    """A protocol with the text it came from (stored verbatim in every trace, as pyControl does)."""

    protocol: Protocol
    text: str
    filename: str
    overrides: tuple[Override, ...] = ()


@dataclass(frozen=True, slots=True)
class Override:
    """One ``--set key.path=value`` assignment; ``value`` is parsed as a YAML value."""

    path: tuple[str, ...]
    value: Any
    source: str

    def __str__(self) -> str:
        return self.source


#: Keys of any subject's parameters: ``--set exploration=0.2`` means ``--set subject.exploration=0.2``.
_SUBJECT_KEYS = sorted({key for model in get_args(get_args(SubjectParameters)[0]) for key in model.model_fields})


def parse_override(text: str) -> Override:
    """Parse ``subject.exploration=0.2`` (a path into the protocol, then a YAML value).

    A path that does not start with a top-level key of the protocol is taken to be under
    ``subject``, so ``--set exploration=0.2`` sets the subject's exploration rate.
    """
    key, sep, raw = text.partition("=")
    key = key.strip()
    where = f"--set {text}"
    if not sep or not key:
        raise ProtocolError([Problem(where, 0, 0, "expected key=value, e.g. subject.exploration=0.2")])
    path = tuple(part.strip() for part in key.split("."))
    if any(not part for part in path):
        raise ProtocolError([Problem(where, 0, 0, f"'{key}' has an empty part; write keys as a.b.c")])
    if path[0] not in Protocol.model_fields:
        if path[0] not in _SUBJECT_KEYS:
            known = [*Protocol.model_fields, *_SUBJECT_KEYS]
            raise ProtocolError([Problem(where, 0, 0, f"unknown key '{path[0]}'" + did_you_mean(path[0], known))])
        path = ("subject", *path)
    try:
        value = load_yaml(f"value: {raw}\n", where).data["value"] if raw.strip() else ""
    except ProtocolError:
        value = raw
    return Override(path, value, where)


def _apply(data: dict[str, Any], override: Override) -> list[Problem]:
    """Set ``override`` in ``data`` in place; stages may be named instead of numbered."""
    node: Any = data
    if override.path[0] == "subject" and not isinstance(data.get("subject"), dict):
        data["subject"] = {"kind": "skinnerbot"}  # the default subject, made explicit to be overridden
    for depth, part in enumerate(override.path[:-1]):
        if isinstance(node, list):
            index = _list_index(node, part)
            if index is None:
                names = [item.get("name") for item in node if isinstance(item, dict) and "name" in item]
                hint = did_you_mean(part, [str(n) for n in names])
                return [Problem(override.source, 0, 0, f"no item '{part}' in {'.'.join(override.path[:depth])}{hint}")]
            node = node[index]
        elif isinstance(node, dict):
            node = node.setdefault(part, {})
        else:
            where = ".".join(override.path[: depth + 1])
            return [Problem(override.source, 0, 0, f"'{where}' is not a mapping, so it has no keys to set")]
    last = override.path[-1]
    if isinstance(node, list):
        index = _list_index(node, last)
        if index is None:
            return [Problem(override.source, 0, 0, f"no item '{last}' in {'.'.join(override.path[:-1])}")]
        node[index] = override.value
    elif isinstance(node, dict):
        node[last] = override.value
    else:
        return [Problem(override.source, 0, 0, f"'{'.'.join(override.path[:-1])}' is not a mapping")]
    return []


def _list_index(items: list[Any], part: str) -> int | None:
    if part.isascii() and part.isdigit() and len(part) < 19:  # a list index; no 5,000-digit int()
        return int(part) if int(part) < len(items) else None
    for index, item in enumerate(items):
        if isinstance(item, dict) and item.get("name") == part:
            return index
    return None


def _overridden(loc: Sequence[str | int], overrides: Iterable[Override], data: dict[str, Any]) -> Override | None:
    """The override that set the value at ``loc`` (or above it), if any.

    ``loc`` is a pydantic error location, which may hold segments that are not in the data (union
    tags such as 'skinnerbot'); those are skipped, as the YAML locator skips them.
    """
    present: list[str] = []
    node: Any = data
    for part in loc:
        in_list = isinstance(node, list) and isinstance(part, int) and part < len(node)
        if in_list or (isinstance(node, dict) and part in node):
            present.append(str(part))
            node = node[part]
    for override in reversed(list(overrides)):  # the last override that set a value owns it
        resolved: list[str] = []
        node = data
        for part in override.path:
            if isinstance(node, list):
                index = _list_index(node, part)
                resolved.append(str(index))
                node = node[index] if index is not None else None
            else:
                resolved.append(part)
                node = node.get(part) if isinstance(node, dict) else None
        if present[: len(resolved)] == resolved:
            return override
    return None


def read_protocol(text: str, filename: str, overrides: Iterable[Override | str] = ()) -> LoadedProtocol:
    """Validate and check protocol ``text``; raises ProtocolError listing every problem found."""
    parsed = tuple(parse_override(o) if isinstance(o, str) else o for o in overrides)
    document = load_yaml(text, filename)
    data = document.data
    problems: list[Problem] = []
    for override in parsed:
        problems.extend(_apply(data, override))
    if problems:
        raise ProtocolError(problems)
    try:
        protocol = Protocol.model_validate(data)
    except pydantic.ValidationError as error:
        raise ProtocolError(_schema_problems(document, error, parsed)) from None
    findings = check_protocol(protocol)
    if findings:
        located = []
        for finding in findings:
            override = _overridden(finding.loc, parsed, data)
            if override is not None:
                located.append(Problem(override.source, 0, 0, f"{_dotted(finding.loc)}: {finding.message}"))
            else:
                line, column = _finding_position(document, finding)
                located.append(Problem(filename, line, column, finding.message))
        raise ProtocolError(sorted(set(located), key=lambda p: (p.file, p.line, p.column)))
    return LoadedProtocol(protocol, text, filename, parsed)


def _finding_position(document: YamlDocument, finding: Finding) -> tuple[int, int]:
    """Where a finding points: its key or value, or the faulty fragment inside a value's text."""
    if finding.fragment is not None and not finding.at_key:
        node = document.node_at(finding.loc)
        if isinstance(node, yaml.ScalarNode):
            offset = node.value.find(finding.fragment)
            if offset >= 0:
                before = node.value[:offset]
                return scalar_position(node, before.count("\n") + 1, offset - before.rfind("\n"))
    return document.position(finding.loc, key=finding.at_key)


def _schema_problems(
    document: YamlDocument, error: pydantic.ValidationError, overrides: tuple[Override, ...]
) -> list[Problem]:
    """Schema errors located in the file, except those in values an override set: those name it."""
    from_overrides = []
    for detail in error.errors(include_url=False):
        override = _overridden(detail["loc"], overrides, document.data) if overrides else None
        if override is not None:
            from_overrides.append(Problem(override.source, 0, 0, f"{_dotted(detail['loc'])}: {detail['msg']}"))
    return from_overrides or validation_problems(document, error, Protocol)


def _dotted(loc: Sequence[str | int]) -> str:
    return ".".join(str(part) for part in loc)


def load_protocol(path: str | Path, overrides: Iterable[Override | str] = ()) -> LoadedProtocol:
    """Read, validate and check the protocol file at ``path``; raises ProtocolError.

    The file must be a regular file of at most ``MAX_FILE_BYTES`` (5 MiB) of UTF-8 text; see
    :mod:`skinnerlab.protocol.textfile`.
    """
    path = Path(path)
    text = read_text_file(path)
    return read_protocol(text, str(path), overrides)
