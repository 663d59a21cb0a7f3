"""The located YAML document: text parsed once into data and a node tree, so that any ``loc`` (a path
of keys and indices, as pydantic reports it) leads back to the line and column the user wrote.

:func:`parse_yaml` reads the text with the core-schema loader (:mod:`skinnerlab.protocol.yaml_loader`)
and reports every fault as ``FILE:LINE:COL: message``: syntax errors in words
(:mod:`skinnerlab.protocol.yaml_syntax`), duplicate keys, look-alikes of a space
(:mod:`skinnerlab.protocol.look_alike_spaces`), an empty file, a top level that is not a mapping, and
a text over ``MAX_FILE_BYTES`` (5 MiB, from :mod:`skinnerlab.protocol.textfile`). Nothing here knows
about protocols.
"""

from __future__ import annotations

from collections.abc import Iterator, Sequence
from dataclasses import dataclass
from typing import Any, NamedTuple

import yaml
from yaml.reader import ReaderError

from skinnerlab.errors import Problem, ProtocolError
from skinnerlab.protocol.look_alike_spaces import (
    continuation_lines,
    look_alike_cause,
    look_alike_indentation,
    look_alike_separators,
)
from skinnerlab.protocol.scalar_positions import mark_position
from skinnerlab.protocol.textfile import MAX_FILE_BYTES, text_position
from skinnerlab.protocol.yaml_loader import TAG_PREFIX, CoreSchemaLoader, LimitError, distinct_nodes
from skinnerlab.protocol.yaml_syntax import syntax_problem

__all__ = ["Loc", "YamlDocument", "parse_yaml"]

#: A path into the document's data, as pydantic reports it: keys and list indices.
Loc = Sequence[str | int]


class _Step(NamedTuple):
    """One segment of a ``loc`` found in the document: its index in ``loc``, the key node (if any), the node."""

    at: int
    segment: str | int
    key: yaml.Node | None
    node: yaml.Node


@dataclass(frozen=True, eq=False)
class YamlDocument:
    """A loaded YAML file: its name and text, the plain data, and the node tree that locates it.

    ``data`` is made of dicts (in file order), lists, str, int, float, bool and None.
    """

    filename: str
    text: str
    data: Any
    root: yaml.Node

    def node_at(self, loc: Loc) -> yaml.Node | None:
        """The node at a pydantic ``loc``, or the deepest node on the way if the walk runs out.

        Segments that are not in the document (union tags, validator names) are skipped.
        Returns None only if the document has no root node.
        """
        steps = self._walk(loc)
        return steps[-1].node if steps else self.root

    def position(self, loc: Loc, *, key: bool = False) -> tuple[int, int]:
        """The 1-based (line, column) of the node at ``loc`` (see :meth:`node_at`).

        With ``key=True``, when the last segment of ``loc`` is a key in the document, the position
        of the key itself rather than of its value (for "unknown key" errors). A ``'[key]'``
        segment (pydantic's marker for a bad dict key) always gives the key's position, and so
        does an empty value (``light:`` with nothing after it), which has no text of its own.
        """
        steps = self._walk(loc)
        if not steps:
            return mark_position(self.root.start_mark)
        last = steps[-1]
        if last.key is not None:
            at_key = key and last.at == len(loc) - 1
            bad_key = last.at == len(loc) - 2 and loc[-1] == "[key]"
            empty = isinstance(last.node, yaml.ScalarNode) and last.node.value == "" and not last.node.style
            if at_key or bad_key or empty:
                return mark_position(last.key.start_mark)
        return mark_position(last.node.start_mark)

    def path(self, loc: Loc) -> str:
        """The dotted path (``box.inputs.0.name``) of the segments of ``loc`` found in the document."""
        return ".".join(str(step.segment) for step in self._walk(loc))

    def segments_found(self, loc: Loc) -> set[int]:
        """The indices of the segments of ``loc`` that are in the document (not union tags, say)."""
        return {step.at for step in self._walk(loc)}

    def _walk(self, loc: Loc) -> list[_Step]:
        node = self.root
        steps: list[_Step] = []
        for index, segment in enumerate(loc):
            found = _child(node, segment)
            if found is not None:
                key, node = found
                steps.append(_Step(index, segment, key, node))
        return steps


def _child(node: yaml.Node, segment: str | int) -> tuple[yaml.Node | None, yaml.Node] | None:
    """The (key node, value node) that ``segment`` names inside ``node``, or None."""
    if isinstance(node, yaml.MappingNode):
        wanted = str(segment)
        found = None
        for key, value in node.value:  # the last of equal keys is the one that counts
            if isinstance(key, yaml.ScalarNode) and key.value == wanted:
                found = (key, value)
        return found
    if (
        isinstance(node, yaml.SequenceNode)
        and isinstance(segment, int)
        and not isinstance(segment, bool)
        and 0 <= segment < len(node.value)
    ):
        return None, node.value[segment]
    return None


def parse_yaml(text: str, filename: str) -> YamlDocument:
    """Parse ``text`` (the contents of ``filename``) into a :class:`YamlDocument` whose root is a mapping.

    Raises :class:`ProtocolError` for a syntax error, duplicate keys, an empty file or a top
    level that is not a mapping; never a YAML exception.
    """
    if len(text) > MAX_FILE_BYTES or len(text.encode("utf-8", "surrogatepass")) > MAX_FILE_BYTES:
        message = f"the text is larger than {MAX_FILE_BYTES // 2**20} MiB, the limit for a protocol (MAX_FILE_BYTES)"
        raise ProtocolError([Problem(filename, 0, 0, message)])
    indentation = look_alike_indentation(text, filename)
    loader: CoreSchemaLoader | None = None
    try:
        loader = CoreSchemaLoader(text)
        root = loader.get_single_node()
        if indentation and root is not None:  # the text of a block or quoted value may hold anything
            inside = continuation_lines(root)
            indentation = [problem for problem in indentation if problem.line not in inside]
        if indentation:
            raise ProtocolError(indentation)
        if root is None or (isinstance(root, yaml.ScalarNode) and root.value == "" and not root.style):
            raise ProtocolError(
                [Problem(filename, 1, 1, "the file is empty; expected a mapping of keys such as 'name: ...'")]
            )
        if not isinstance(root, yaml.MappingNode):
            line, column = mark_position(root.start_mark)
            found = "a list" if isinstance(root, yaml.SequenceNode) else f"{root.value!r}"
            raise ProtocolError(
                [Problem(filename, line, column, f"expected a mapping of keys at the top level, found {found}")]
            )
        faults = [*_duplicate_keys(loader, root, filename), *look_alike_separators(root, filename)]
        if faults:
            raise ProtocolError(sorted(faults, key=lambda p: (p.line, p.column)))
        data = loader.construct_document(root)
    except yaml.MarkedYAMLError as error:
        if indentation and not isinstance(error, LimitError):  # the likely cause of the error
            raise ProtocolError(indentation) from None
        problem = syntax_problem(error, filename)
        if not isinstance(error, LimitError):
            problem = look_alike_cause(text, error, problem) or problem
        raise ProtocolError([problem]) from None
    except ReaderError as error:
        line, column = text_position(text, error.position)
        character = f"#x{error.character:04x}" if isinstance(error.character, int) else repr(error.character)
        raise ProtocolError(
            [Problem(filename, line, column, f"the character {character} is not allowed in a YAML file")]
        ) from None
    except yaml.YAMLError as error:  # any other PyYAML error carries no position
        raise ProtocolError([Problem(filename, 1, 1, f"not a readable YAML file: {error}")]) from None
    except RecursionError:
        raise ProtocolError([Problem(filename, 1, 1, "the file is nested too deeply to read")]) from None
    finally:
        if loader is not None:
            loader.dispose()
    return YamlDocument(filename, text, data, root)


def _duplicate_keys(loader: CoreSchemaLoader, root: yaml.Node, filename: str) -> Iterator[Problem]:
    """A problem at the second (third, ...) occurrence of every key repeated in any mapping."""
    for node in distinct_nodes(root):
        if not isinstance(node, yaml.MappingNode):
            continue
        first: dict[Any, yaml.Node] = {}
        for key, _value in node.value:
            if not isinstance(key, yaml.ScalarNode) or key.tag == TAG_PREFIX + "merge":
                continue
            identity = loader.construct_object(key)
            if identity in first:
                line, column = mark_position(key.start_mark)
                earlier = first[identity].start_mark.line + 1
                yield Problem(filename, line, column, f"duplicate key '{key.value}' (first defined at line {earlier})")
            else:
                first[identity] = key
