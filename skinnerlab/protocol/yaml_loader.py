"""The YAML loader: PyYAML's safe loader with the YAML 1.2 core schema, and the limits on a document.

Implicit types are those of the core schema (``on``/``off``/``yes``/``no`` stay strings, ``1e3`` is
a float, ``10:30`` is a string); timestamps, sets and custom tags are refused. While composing, the
loader holds a document to:

- :data:`MAX_NODES` (50,000): the values, lists and mappings of a document once its aliases are
  expanded, counted while composing (an alias counts the whole node it names, at every use), so
  that an alias bomb ("billion laughs") or a merge-key bomb (``<<: [*a, *a]`` nested) is refused
  at the alias that crosses the limit, before anything is constructed;
- :data:`MAX_DEPTH` (100): lists and mappings nested inside each other (``[[[[...``);
- and an alias inside the very node it names (a recursive document) is refused.

Nothing here knows about protocols.
"""

from __future__ import annotations

import re
from collections.abc import Iterator
from typing import TYPE_CHECKING, Any, ClassVar, cast

import yaml
from yaml.constructor import ConstructorError
from yaml.error import Mark

__all__ = ["MAX_DEPTH", "MAX_NODES", "TAG_PREFIX", "CoreSchemaLoader", "LimitError", "distinct_nodes"]

#: The most nodes (scalars, lists and mappings) a document may have once its aliases are expanded:
#: an alias counts as many nodes as the node it names, at every use. The largest shipped protocol
#: (dmts) has 435; this bounds the time and memory that validating a file can take.
MAX_NODES = 50_000
#: The deepest nesting of lists and mappings in a document (a protocol needs about ten).
MAX_DEPTH = 100

#: The prefix of the standard YAML tags (``tag:yaml.org,2002:int`` is ``!!int``).
TAG_PREFIX = "tag:yaml.org,2002:"


class LimitError(yaml.composer.ComposerError):
    """A document past one of the loader's limits (its size with aliases expanded, or its depth)."""


class CoreSchemaLoader(yaml.SafeLoader):
    """A safe loader whose implicit types are those of the YAML 1.2 core schema, not YAML 1.1's.

    It also counts the nodes of the document as aliases expand it (an alias counts as many nodes
    as the node it names, at every use) and the nesting depth, and stops at :data:`MAX_NODES` and
    :data:`MAX_DEPTH`, before anything is constructed: neither an alias bomb nor a merge-key bomb
    (``<<: [*a, *a]``, nested) nor ``[[[[...`` can take more than a moment or much memory.
    """

    yaml_implicit_resolvers: dict[str | None, list[tuple[str, re.Pattern[str]]]] = {}  # noqa: RUF012 (an instance variable in the stubs)
    yaml_constructors: ClassVar[dict[str | None, Any]] = {}

    def __init__(self, stream: str) -> None:
        super().__init__(stream)
        self._expanded = 0  # nodes so far, aliases expanded
        self._depth = 0  # collections open around the node being composed
        self._sizes: dict[int, int] = {}  # id(node) -> its size with aliases expanded, once complete

    if TYPE_CHECKING:  # the stub leaves yaml.parser.Parser.peek_event unannotated

        def peek_event(self) -> yaml.Event: ...

    def compose_node(self, parent: yaml.Node | None, index: Any) -> yaml.Node:
        event = self.peek_event()
        if isinstance(event, yaml.AliasEvent):
            node = super().compose_node(parent, index)
            size = self._sizes.get(id(node))
            if size is None:  # the anchored collection is still open: the alias is inside it
                raise LimitError(
                    None, None, f"the alias '*{event.anchor}' is inside the very node it names", _start(event)
                )
            self._count(size, event, f"the alias '*{event.anchor}' ({size:,} nodes)")
            return node
        if isinstance(event, yaml.CollectionStartEvent) and self._depth >= MAX_DEPTH:
            message = f"nested too deeply: more than {MAX_DEPTH} lists and mappings inside each other (MAX_DEPTH)"
            raise LimitError(None, None, message, _start(event))
        self._count(1, event, "this node")
        before = self._expanded
        self._depth += 1
        try:
            node = super().compose_node(parent, index)
        finally:
            self._depth -= 1
        self._sizes[id(node)] = self._expanded - before + 1
        return node

    def _count(self, nodes: int, event: yaml.Event, what: str) -> None:
        self._expanded += nodes
        if self._expanded > MAX_NODES:
            raise LimitError(
                None,
                None,
                f"the document is too large: with {what} it has more than {MAX_NODES:,} values, lists and "
                "mappings, aliases counted at every use (MAX_NODES)",
                _start(event),
            )


def _start(event: yaml.Event) -> Mark | None:
    """Where ``event`` starts (the pure-Python parser's marks; the stub admits the C parser's too)."""
    return cast(Mark | None, event.start_mark)


_RESOLVERS: list[tuple[str, str, str]] = [
    ("bool", r"^(?:true|True|TRUE|false|False|FALSE)$", "tTfF"),
    ("int", r"^(?:[-+]?[0-9]+|0o[0-7]+|0x[0-9a-fA-F]+)$", "-+0123456789"),
    (
        "float",
        r"^(?:[-+]?(?:\.[0-9]+|[0-9]+(?:\.[0-9]*)?)(?:[eE][-+]?[0-9]+)?"
        r"|[-+]?\.(?:inf|Inf|INF)|\.(?:nan|NaN|NAN))$",
        "-+.0123456789",
    ),
    ("null", r"^(?:~|null|Null|NULL|)$", "~nN"),
    ("merge", r"^(?:<<)$", "<"),  # merge keys work with anchors, which we allow
]
for _name, _pattern, _first in _RESOLVERS:
    _firsts: list[str | None] = [*_first, ""] if _name == "null" else list(_first)  # "": an empty scalar
    CoreSchemaLoader.add_implicit_resolver(TAG_PREFIX + _name, re.compile(_pattern), _firsts)
del _name, _pattern, _first, _firsts


def _scalar_error(node: yaml.ScalarNode, what: str) -> ConstructorError:
    return ConstructorError(None, None, f"cannot read {node.value!r} as {what}", node.start_mark)


def _construct_bool(loader: CoreSchemaLoader, node: yaml.ScalarNode) -> bool:
    value = loader.construct_scalar(node)
    if value.lower() == "true":
        return True
    if value.lower() == "false":
        return False
    raise _scalar_error(node, "a boolean (true or false)")


def _construct_int(loader: CoreSchemaLoader, node: yaml.ScalarNode) -> int:
    value = loader.construct_scalar(node)
    try:
        if value[:2] in ("0o", "0O"):
            return int(value[2:], 8)
        if value[:2] in ("0x", "0X"):
            return int(value[2:], 16)
        return int(value, 10)
    except ValueError:
        raise _scalar_error(node, "an integer") from None


def _construct_float(loader: CoreSchemaLoader, node: yaml.ScalarNode) -> float:
    value = loader.construct_scalar(node)
    special = {".inf": float("inf"), "+.inf": float("inf"), "-.inf": float("-inf"), ".nan": float("nan")}
    if value.lower() in special:
        return special[value.lower()]
    try:
        return float(value)
    except ValueError:
        raise _scalar_error(node, "a number") from None


def _construct_null(loader: CoreSchemaLoader, node: yaml.ScalarNode) -> None:
    loader.construct_scalar(node)


for _tag, _constructor in [
    ("null", _construct_null),
    ("bool", _construct_bool),
    ("int", _construct_int),
    ("float", _construct_float),
    ("str", yaml.SafeLoader.construct_yaml_str),
    ("seq", yaml.SafeLoader.construct_yaml_seq),
    ("map", yaml.SafeLoader.construct_yaml_map),
]:
    CoreSchemaLoader.add_constructor(TAG_PREFIX + _tag, _constructor)
del _tag, _constructor
# Timestamps, binary, sets, ordered maps and custom tags would not be plain data: refuse them.
# The stub bounds a constructor's loader to the Loader classes, which SafeConstructor (defining it) is not.
CoreSchemaLoader.add_constructor(None, yaml.SafeLoader.construct_undefined)  # type: ignore[type-var]


def distinct_nodes(root: yaml.Node) -> Iterator[yaml.Node]:
    """Every node of a composed document once: a node an alias names only at its first use (so a
    recursive document ends), without recursion (so deep nesting does not overflow the stack)."""
    seen: set[int] = set()
    stack = [root]
    while stack:
        node = stack.pop()
        if id(node) in seen:
            continue
        seen.add(id(node))
        yield node
        if isinstance(node, yaml.SequenceNode):
            stack.extend(node.value)
        elif isinstance(node, yaml.MappingNode):
            stack.extend(child for pair in node.value for child in pair)
