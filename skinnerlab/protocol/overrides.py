"""``--set key=value`` overrides: parsing one, applying it to a protocol's data before validation, and
finding the override that set a faulty value, so that the error names the override, not the file.

A key path may skip ``subject`` (``--set exploration=0.2`` sets ``subject.exploration``) and may name
a stage instead of numbering it (``--set stages.shaping.trials=50``).
"""

from __future__ import annotations

import copy
from collections.abc import Iterable, Sequence
from dataclasses import dataclass
from typing import Any, get_args

from skinnerlab.errors import Problem, ProtocolError, did_you_mean
from skinnerlab.parameters import SubjectParameters
from skinnerlab.protocol.model import Protocol
from skinnerlab.protocol.yaml_document import parse_yaml

__all__ = ["Override", "apply_override", "overridden", "override_problem", "parse_override"]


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
        value = parse_yaml(f"value: {raw}\n", where).data["value"] if raw.strip() else ""
    except ProtocolError:
        value = raw
    return Override(path, value, where)


def apply_override(data: dict[str, Any], override: Override) -> list[Problem]:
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
        node[index] = copy.deepcopy(override.value)
    elif isinstance(node, dict):
        node[last] = copy.deepcopy(override.value)  # a copy: later overrides edit the data, never the Override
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


def overridden(loc: Sequence[str | int], overrides: Iterable[Override], data: dict[str, Any]) -> Override | None:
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


def override_problem(override: Override, loc: Sequence[str | int], message: str) -> Problem:
    """A fault in a value that ``override`` set, named by the override (``--set a.b=c: a.b: message``)."""
    return Problem(override.source, 0, 0, f"{_dotted(loc)}: {message}")


def _dotted(loc: Sequence[str | int]) -> str:
    return ".".join(str(part) for part in loc)
