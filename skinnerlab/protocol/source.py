"""Reading hand-written YAML and reporting every fault in it as ``FILE:LINE:COL: message``.

The document is composed once into a node tree and kept, so that a pydantic error ``loc`` (or an
offset inside a scalar value) can be traced back to the line and column the user wrote. The
loader follows the YAML 1.2 core schema (``on``/``off``/``yes``/``no`` stay strings, ``1e3`` is a
float, ``10:30`` is a string) and rejects duplicate keys. Nothing here knows about protocols.

Limits, so that no text can make loading hang or exhaust memory:

- :data:`MAX_NODES` (50,000): the values, lists and mappings of a document once its aliases are
  expanded, counted while composing (an alias counts the whole node it names, at every use), so
  that an alias bomb ("billion laughs") or a merge-key bomb (``<<: [*a, *a]`` nested) is refused
  at the alias that crosses the limit, before anything is constructed;
- :data:`MAX_DEPTH` (100): lists and mappings nested inside each other (``[[[[...``);
- ``MAX_FILE_BYTES`` (5 MiB, from :mod:`skinnerlab.protocol.textfile`): the size of the text;
- an alias inside the very node it names (a recursive document) is refused.

Characters that look like a space but are not one to YAML (a no-break space, U+2007, U+202F,
U+3000, zero-width spaces...) are named at their line and column when they indent a line, sit
in a plain key, or follow a ':' or '-' where YAML needs a real space, rather than reported a
line later as whatever YAML made of them.
"""

from __future__ import annotations

import re
import types
import unicodedata
from collections import defaultdict
from collections.abc import Iterator, Mapping, Sequence
from dataclasses import dataclass
from difflib import get_close_matches
from typing import Annotated, Any, Literal, NamedTuple, TypeVar, Union, get_args, get_origin

import pydantic
import yaml
from pydantic.fields import FieldInfo
from yaml.constructor import ConstructorError
from yaml.reader import ReaderError
from yaml.scanner import Scanner

from skinnerlab.errors import Problem, ProtocolError, did_you_mean
from skinnerlab.protocol.textfile import LINE_BREAK, MAX_FILE_BYTES, text_position

__all__ = [
    "YamlDocument",
    "load_model",
    "load_yaml",
    "scalar_position",
    "validation_problems",
]

M = TypeVar("M", bound=pydantic.BaseModel)

Loc = Sequence[str | int]

#: The most nodes (scalars, lists and mappings) a document may have once its aliases are expanded:
#: an alias counts as many nodes as the node it names, at every use. The largest shipped protocol
#: (dmts) has 435; this bounds the time and memory that validating a file can take.
MAX_NODES = 50_000
#: The deepest nesting of lists and mappings in a document (a protocol needs about ten).
MAX_DEPTH = 100

_MAX_LISTED_KEYS = 12
_TAG_PREFIX = "tag:yaml.org,2002:"
_MAPPING_ERRORS = frozenset({"model_type", "dict_type", "model_attributes_type", "mapping_type"})
_MISSING_ERRORS = frozenset({"missing", "missing_argument", "missing_keyword_only_argument"})
_QUOTED = re.compile(r"'((?:[^'\\]|\\.)*)'")
#: Characters that show as nothing (zero-width spaces and joiners, a byte-order mark inside the text).
_INVISIBLE = frozenset("\u200b\u200c\u200d\u2060\ufeff\u180e")
#: A line's indentation, with the '- ' and '? ' indicators that indent what follows them.
_INDENT = re.compile(r"[ \t]*(?:[-?][ \t]+)*")


# --------------------------------------------------------------------------------------------------
# The loader: YAML 1.2 core schema on top of PyYAML's safe loader
# --------------------------------------------------------------------------------------------------


class _LimitError(yaml.composer.ComposerError):
    """A document past one of the loader's limits (its size with aliases expanded, or its depth)."""


class _CoreSchemaLoader(yaml.SafeLoader):
    """A safe loader whose implicit types are those of the YAML 1.2 core schema, not YAML 1.1's.

    It also counts the nodes of the document as aliases expand it (an alias counts as many nodes
    as the node it names, at every use) and the nesting depth, and stops at :data:`MAX_NODES` and
    :data:`MAX_DEPTH`, before anything is constructed: neither an alias bomb nor a merge-key bomb
    (``<<: [*a, *a]``, nested) nor ``[[[[...`` can take more than a moment or much memory.
    """

    yaml_implicit_resolvers: dict[str | None, list[tuple[str, re.Pattern[str]]]] = {}  # noqa: RUF012
    yaml_constructors: dict[str | None, Any] = {}  # noqa: RUF012

    def __init__(self, stream: str) -> None:
        super().__init__(stream)
        self._expanded = 0  # nodes so far, aliases expanded
        self._depth = 0  # collections open around the node being composed
        self._sizes: dict[int, int] = {}  # id(node) -> its size with aliases expanded, once complete

    def compose_node(self, parent: yaml.Node | None, index: Any) -> yaml.Node:
        event = self.peek_event()
        if isinstance(event, yaml.AliasEvent):
            node = super().compose_node(parent, index)
            size = self._sizes.get(id(node))
            if size is None:  # the anchored collection is still open: the alias is inside it
                raise _LimitError(
                    None, None, f"the alias '*{event.anchor}' is inside the very node it names", event.start_mark
                )
            self._count(size, event, f"the alias '*{event.anchor}' ({size:,} nodes)")
            return node
        if isinstance(event, yaml.CollectionStartEvent) and self._depth >= MAX_DEPTH:
            message = f"nested too deeply: more than {MAX_DEPTH} lists and mappings inside each other (MAX_DEPTH)"
            raise _LimitError(None, None, message, event.start_mark)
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
            raise _LimitError(
                None,
                None,
                f"the document is too large: with {what} it has more than {MAX_NODES:,} values, lists and "
                "mappings, aliases counted at every use (MAX_NODES)",
                event.start_mark,
            )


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
    _CoreSchemaLoader.add_implicit_resolver(_TAG_PREFIX + _name, re.compile(_pattern), _firsts)
del _name, _pattern, _first, _firsts


def _scalar_error(node: yaml.ScalarNode, what: str) -> ConstructorError:
    return ConstructorError(None, None, f"cannot read {node.value!r} as {what}", node.start_mark)


def _construct_bool(loader: _CoreSchemaLoader, node: yaml.ScalarNode) -> bool:
    value = loader.construct_scalar(node)
    if value.lower() == "true":
        return True
    if value.lower() == "false":
        return False
    raise _scalar_error(node, "a boolean (true or false)")


def _construct_int(loader: _CoreSchemaLoader, node: yaml.ScalarNode) -> int:
    value = loader.construct_scalar(node)
    try:
        if value[:2] in ("0o", "0O"):
            return int(value[2:], 8)
        if value[:2] in ("0x", "0X"):
            return int(value[2:], 16)
        return int(value, 10)
    except ValueError:
        raise _scalar_error(node, "an integer") from None


def _construct_float(loader: _CoreSchemaLoader, node: yaml.ScalarNode) -> float:
    value = loader.construct_scalar(node)
    special = {".inf": float("inf"), "+.inf": float("inf"), "-.inf": float("-inf"), ".nan": float("nan")}
    if value.lower() in special:
        return special[value.lower()]
    try:
        return float(value)
    except ValueError:
        raise _scalar_error(node, "a number") from None


def _construct_null(loader: _CoreSchemaLoader, node: yaml.ScalarNode) -> None:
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
    _CoreSchemaLoader.add_constructor(_TAG_PREFIX + _tag, _constructor)
del _tag, _constructor
# Timestamps, binary, sets, ordered maps and custom tags would not be plain data: refuse them.
_CoreSchemaLoader.add_constructor(None, yaml.SafeLoader.construct_undefined)


# --------------------------------------------------------------------------------------------------
# The document
# --------------------------------------------------------------------------------------------------


class _Step(NamedTuple):
    """One segment of a ``loc`` found in the document: its index, the key node (if any), the node."""

    index: int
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
            return _mark_position(self.root.start_mark)
        last = steps[-1]
        if last.key is not None:
            at_key = key and last.index == len(loc) - 1
            bad_key = last.index == len(loc) - 2 and loc[-1] == "[key]"
            empty = isinstance(last.node, yaml.ScalarNode) and last.node.value == "" and not last.node.style
            if at_key or bad_key or empty:
                return _mark_position(last.key.start_mark)
        return _mark_position(last.node.start_mark)

    def path(self, loc: Loc) -> str:
        """The dotted path (``box.inputs.0.name``) of the segments of ``loc`` found in the document."""
        return ".".join(str(step.segment) for step in self._walk(loc))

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


def _mark_position(mark: yaml.Mark) -> tuple[int, int]:
    return mark.line + 1, mark.column + 1


# --------------------------------------------------------------------------------------------------
# load_yaml
# --------------------------------------------------------------------------------------------------


def load_yaml(text: str, filename: str) -> YamlDocument:
    """Parse ``text`` (the contents of ``filename``) into a :class:`YamlDocument` whose root is a mapping.

    Raises :class:`ProtocolError` for a syntax error, duplicate keys, an empty file or a top
    level that is not a mapping; never a YAML exception.
    """
    if len(text) > MAX_FILE_BYTES or len(text.encode("utf-8", "surrogatepass")) > MAX_FILE_BYTES:
        message = f"the text is larger than {MAX_FILE_BYTES // 2**20} MiB, the limit for a protocol (MAX_FILE_BYTES)"
        raise ProtocolError([Problem(filename, 0, 0, message)])
    indentation = _look_alike_indentation(text, filename)
    loader: _CoreSchemaLoader | None = None
    try:
        loader = _CoreSchemaLoader(text)
        root = loader.get_single_node()
        if indentation and root is not None:  # the text of a block or quoted value may hold anything
            inside = _continuation_lines(root)
            indentation = [problem for problem in indentation if problem.line not in inside]
        if indentation:
            raise ProtocolError(indentation)
        if root is None or (isinstance(root, yaml.ScalarNode) and root.value == "" and not root.style):
            raise ProtocolError(
                [Problem(filename, 1, 1, "the file is empty; expected a mapping of keys such as 'name: ...'")]
            )
        if not isinstance(root, yaml.MappingNode):
            line, column = _mark_position(root.start_mark)
            found = "a list" if isinstance(root, yaml.SequenceNode) else f"{root.value!r}"
            raise ProtocolError(
                [Problem(filename, line, column, f"expected a mapping of keys at the top level, found {found}")]
            )
        faults = [*_duplicate_keys(loader, root, filename), *_look_alike_separators(root, filename)]
        if faults:
            raise ProtocolError(sorted(faults, key=lambda p: (p.line, p.column)))
        data = loader.construct_document(root)
    except yaml.MarkedYAMLError as error:
        if indentation and not isinstance(error, _LimitError):  # the likely cause of the error
            raise ProtocolError(indentation) from None
        problem = _syntax_problem(error, filename)
        if not isinstance(error, _LimitError):
            problem = _look_alike_cause(text, error, problem) or problem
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


def _duplicate_keys(loader: _CoreSchemaLoader, root: yaml.Node, filename: str) -> Iterator[Problem]:
    """A problem at the second (third, ...) occurrence of every key repeated in any mapping."""
    seen_nodes: set[int] = set()
    stack = [root]
    while stack:
        node = stack.pop()
        if id(node) in seen_nodes:  # an alias: already checked, and may be recursive
            continue
        seen_nodes.add(id(node))
        if isinstance(node, yaml.SequenceNode):
            stack.extend(reversed(node.value))
        elif isinstance(node, yaml.MappingNode):
            first: dict[Any, yaml.Node] = {}
            for key, value in node.value:
                stack.append(value)
                if not isinstance(key, yaml.ScalarNode) or key.tag == _TAG_PREFIX + "merge":
                    continue
                identity = loader.construct_object(key)
                if identity in first:
                    line, column = _mark_position(key.start_mark)
                    earlier = first[identity].start_mark.line + 1
                    yield Problem(
                        filename,
                        line,
                        column,
                        f"duplicate key '{key.value}' (first defined at line {earlier})",
                    )
                else:
                    first[identity] = key


def _look_alike(character: str) -> bool:
    """True for a character that looks like a space, or like nothing, but is not one to YAML."""
    return character in _INVISIBLE or (unicodedata.category(character) == "Zs" and character != " ")


def _character_name(character: str) -> str:
    """``a no-break space (U+00A0)``: the character's Unicode name and code, with an article."""
    name = unicodedata.name(character, "invisible character").lower()
    return f"{'an' if name[0] in 'aeiou' else 'a'} {name} (U+{ord(character):04X})"


def _look_alike_indentation(text: str, filename: str) -> list[Problem]:
    """A problem at the first look-alike of a space (no-break, zero-width, ideographic...) that
    indents a line, or follows a list item's '- ': YAML would read it as text, and report the
    fault a line later as a mystery."""
    problems = []
    for number, line in enumerate(LINE_BREAK.split(text.removeprefix("\ufeff")), start=1):
        match = _INDENT.match(line)
        if match and match.end() < len(line) and _look_alike(line[match.end()]):
            character = _character_name(line[match.end()])
            message = f"{character} in the indentation: YAML indents with ordinary spaces only; replace it"
            problems.append(Problem(filename, number, match.end() + 1, message))
    return problems


def _continuation_lines(root: yaml.Node) -> set[int]:
    """The 1-based lines that continue a scalar begun on an earlier line (block, quoted or plain)."""
    lines: set[int] = set()
    seen: set[int] = set()
    stack = [root]
    while stack:
        node = stack.pop()
        if id(node) in seen:
            continue
        seen.add(id(node))
        if isinstance(node, yaml.SequenceNode):
            stack.extend(node.value)
        elif isinstance(node, yaml.MappingNode):
            stack.extend(child for pair in node.value for child in pair)
        elif node.end_mark.line > node.start_mark.line:
            last = node.end_mark.line + (1 if node.end_mark.column > 0 else 0)
            lines.update(range(node.start_mark.line + 2, last + 1))
    return lines


def _look_alike_cause(text: str, error: yaml.MarkedYAMLError, problem: Problem) -> Problem | None:
    """A problem at a look-alike of a space after a ':' (or indenting a line) on the lines of a
    syntax error, from its context to its problem: the likely cause, which YAML read as text and
    so reported as something else. Not for errors inside quotes, where any character is text."""
    marks = [mark for mark in (error.context_mark, error.problem_mark) if mark is not None]
    if not marks or "quoted scalar" in (error.context or ""):  # inside quotes, any character is text
        return None
    first, last = min(mark.line for mark in marks), max(mark.line for mark in marks)
    lines = LINE_BREAK.split(text.removeprefix("\ufeff"))
    for number in range(first, min(last, len(lines) - 1) + 1):
        line = lines[number]
        indent = _INDENT.match(line)
        for column, character in enumerate(line):
            separator = column > 0 and line[column - 1] == ":"
            if _look_alike(character) and (separator or (indent is not None and column == indent.end())):
                name = _character_name(character)
                message = f"{name}, which YAML does not read as a space (it reports: {problem.message})"
                return Problem(problem.file, number + 1, column + 1, message)
    return None


def _look_alike_separators(root: yaml.Node, filename: str) -> Iterator[Problem]:
    """A problem at each look-alike of a space where YAML needs a real one, in plain (unquoted)
    scalars: anywhere in a key (a key is a name), and after a ':' or a leading '-' in a value
    (``color:\u00a0red`` is one string to YAML, not a key and its value)."""
    seen: set[int] = set()
    stack = [root]
    while stack:
        node = stack.pop()
        if id(node) in seen:
            continue
        seen.add(id(node))
        if isinstance(node, yaml.SequenceNode):
            stack.extend(node.value)
            scalars = [(item, False) for item in node.value]
        elif isinstance(node, yaml.MappingNode):
            stack.extend(value for _key, value in node.value)
            scalars = [pair for key, value in node.value for pair in ((key, True), (value, False))]
        else:
            continue
        for scalar, is_key in scalars:
            if isinstance(scalar, yaml.ScalarNode) and scalar.style is None and id(scalar) not in seen:
                seen.add(id(scalar))
                problem = _look_alike_in(scalar, is_key, filename)
                if problem is not None:
                    yield problem


def _look_alike_in(node: yaml.ScalarNode, is_key: bool, filename: str) -> Problem | None:
    """The problem of a look-alike space in a plain scalar (see :func:`_look_alike_separators`)."""
    value: str = node.value
    for offset, character in enumerate(value):
        if not _look_alike(character):
            continue
        after = value[offset - 1] if offset else ""
        if after == ":" or (after == "-" and offset == 1):
            message = f"{_character_name(character)} after '{after}': YAML needs an ordinary space there"
        elif is_key:
            message = f"{_character_name(character)} in the key {value!r}: replace it with a space, or delete it"
        else:
            continue
        before = value[:offset]
        line, column = scalar_position(node, before.count("\n") + 1, offset - before.rfind("\n"))
        return Problem(filename, line, column, message)
    return None


def _token(found: str) -> str:
    """PyYAML's name for a token, in words."""
    words = {
        "<stream end>": "the end of the file",
        "<block end>": "the end of the block",
        "<block mapping start>": "a more indented mapping",
        "<block sequence start>": "a more indented list",
        "?": "a key",
        "-": "a list item '-'",
    }
    bare = found.strip("'")
    return words.get(bare, f"'{bare}'")


def _syntax_problem(error: yaml.MarkedYAMLError, filename: str) -> Problem:
    """A YAML syntax (or composition, or construction) error as a located problem in plain words."""
    mark = error.problem_mark or error.context_mark
    problem = (error.problem or "").strip()
    if isinstance(error, _LimitError) and mark is not None:
        return Problem(filename, *_mark_position(mark), problem)
    context = (error.context or "").strip()
    where = ""
    if error.context_mark is not None:
        where = f"line {error.context_mark.line + 1}, column {error.context_mark.column + 1}"

    message = f"YAML syntax error: {problem}"
    if context and where:
        message += f" ({context} at {where})"
    if match := re.fullmatch(r"expected <block end>, but found (.*)", problem):
        in_list = "collection" in context or "sequence" in context
        if match[1] == "'<scalar>'":
            message = "unexpected text after the value (if it belongs to the value, quote all of it)"
        elif in_list and match[1] == "'?'":
            message = (
                f"a key cannot follow the items of the list that starts at {where} "
                "(a missing '- ', or wrong indentation)"
            )
        elif in_list:
            message = f"bad indentation: this line does not line up with the list that starts at {where}"
        else:
            message = f"bad indentation: this line does not line up with the keys of the mapping that starts at {where}"
    elif match := re.fullmatch(r"expected ',' or '([\]}])', but got (.*)", problem):
        opener = "[" if match[1] == "]" else "{"
        found = match[2].strip("'")
        same_line = mark is not None and error.context_mark is not None and mark.line == error.context_mark.line
        if found == ":" and same_line:  # on a later line, more likely a bracket left open
            message = f"unexpected ':' inside the '{opener}' at {where} (a value that contains ': ' must be quoted)"
        elif found in ("]", "}"):
            message = f"a '{found}' closes the '{opener}' at {where}: expected ',' or '{match[1]}'"
        else:
            message = f"the '{opener}' at {where} is not closed: expected ',' or '{match[1]}', found {_token(match[2])}"
    elif match := re.fullmatch(r"expected the node content, but found (.*)", problem):
        message = f"expected a value, found {_token(match[1])}"
    elif match := re.fullmatch(r"expected '<document start>', but found (.*)", problem):
        message = f"unexpected {_token(match[1])} after the end of the document (one bracket too many?)"
    elif problem == "sequence entries are not allowed here":
        message = "a list item '- ' cannot start on the line of its key; start the list on the next line"
    elif problem == "mapping values are not allowed here":
        message = "unexpected ':' (a value that contains ': ' must be quoted, or the line is indented too far)"
    elif match := re.fullmatch(r"found character '(.*)' that cannot start any token", problem):
        if match[1] == "\\t":
            message = "a tab character: YAML indentation must use spaces, not tabs"
        else:
            message = f"a value cannot start with '{match[1]}'; put the value in quotes"
    elif problem == "could not find expected ':'" and error.context_mark is not None:
        mark = error.context_mark
        message = "expected ':' after this key (every line of a mapping is 'key: value')"
    elif context == "while scanning a quoted scalar" and error.context_mark is not None:
        mark = error.context_mark
        ending = "before the end of the file" if "end of stream" in problem else f"({problem})"
        message = f"this quoted string is not closed {ending}"
    elif problem.startswith("cannot read "):  # from our own constructors
        message = problem
    elif context == "expected a single document in the stream":
        message = "the file holds more than one YAML document ('---'); expected exactly one"
    elif match := re.fullmatch(r"found duplicate anchor '(.*)'; first occurrence", context):
        message = f"the anchor '&{match[1]}' is defined twice (first at {where}); give each anchor its own name"
    elif match := re.fullmatch(r"found undefined alias '(.*)'", problem):
        message = f"unknown alias '*{match[1]}': no anchor '&{match[1]}' is defined before it"
    elif match := re.fullmatch(r"could not determine a constructor for the tag '(.*)'", problem):
        tag = match[1].replace(_TAG_PREFIX, "!!")
        message = f"unsupported tag '{tag}' (only plain strings, numbers, booleans, null, lists and mappings)"
    elif match := re.fullmatch(r"found unhashable key", problem):
        message = "a key must be a plain value, not a list or a mapping"
    if mark is None:
        return Problem(filename, 1, 1, message)
    line, column = _mark_position(mark)
    return Problem(filename, line, column, message)


# --------------------------------------------------------------------------------------------------
# Positions inside scalar values
# --------------------------------------------------------------------------------------------------


def scalar_position(node: yaml.ScalarNode, line: int, column: int) -> tuple[int, int]:
    """The 1-based file (line, column) of the 1-based (line, column) inside ``node``'s string value.

    Exact for plain, single- and double-quoted scalars (escapes and line folding included) and for
    literal ``|`` and folded ``>`` block scalars; a column just past the end of the value maps to
    just past its last character. Used to locate errors inside expressions written as values.
    """
    value: str = node.value
    if not value:
        return _mark_position(node.start_mark)
    lines = value.split("\n")
    line = min(max(line, 1), len(lines))
    offset = sum(len(text) + 1 for text in lines[: line - 1]) + max(column, 1) - 1
    offset = min(offset, len(value))
    spots = _value_spots(node)
    if spots is None:
        return _approximate_position(node, line, column)
    if offset < len(spots):
        spot_line, spot_column = spots[offset]
        return spot_line + 1, spot_column + 1
    spot_line, spot_column = spots[-1]
    return spot_line + 1, spot_column + 2


def _approximate_position(node: yaml.ScalarNode, line: int, column: int) -> tuple[int, int]:
    """Arithmetic from the start mark, for nodes whose source text is not at hand."""
    start = node.start_mark
    if node.style in ("|", ">"):
        return start.line + 1 + line, start.column + column
    if line == 1:
        return start.line + 1, start.column + (1 if node.style in ("'", '"') else 0) + column
    return start.line + line, column


class _Char(NamedTuple):
    """One character of the source text with its 0-based position; breaks are normalised to '\\n'."""

    char: str
    line: int
    column: int


def _source_chars(node: yaml.ScalarNode) -> list[_Char] | None:
    """The characters of the node's source text with their positions (None if the text is gone)."""
    start, end = node.start_mark, node.end_mark
    buffer = start.buffer
    if buffer is None or start.pointer is None or end.pointer is None:
        return None
    chars: list[_Char] = []
    line, column = start.line, start.column
    index, stop = start.pointer, end.pointer
    while index < stop:
        char = buffer[index]
        if char == "\r" and index + 1 < stop and buffer[index + 1] == "\n":
            index += 1
        if char in "\r\n\x85":
            chars.append(_Char("\n", line, column))
            line, column = line + 1, 0
        else:
            chars.append(_Char(char, line, column))
            column += 1
        index += 1
    return chars


def _split_lines(chars: list[_Char]) -> list[tuple[list[_Char], _Char | None]]:
    """Source lines as (characters, the break that ends the line or None for the last one)."""
    result: list[tuple[list[_Char], _Char | None]] = []
    current: list[_Char] = []
    for char in chars:
        if char.char == "\n":
            result.append((current, char))
            current = []
        else:
            current.append(char)
    result.append((current, None))
    return result


def _value_spots(node: yaml.ScalarNode) -> list[tuple[int, int]] | None:
    """The 0-based source position of each character of the value, or None if unknown."""
    chars = _source_chars(node)
    if chars is None:
        return None
    if node.style in ("|", ">"):
        spots = _block_spots(node, chars)
    elif node.style in ("'", '"'):
        spots = _flow_spots(node.value, chars[1:-1], quote=node.style)
    else:
        spots = _flow_spots(node.value, chars, quote=None)
    return spots


def _flow_spots(value: str, chars: list[_Char], *, quote: str | None) -> list[tuple[int, int]] | None:
    """Spots for a plain or quoted scalar: escapes decoded, then lines folded as YAML does."""
    # items: (character of the value, its spot, literal?) where literal whitespace may be folded
    items: list[tuple[str, tuple[int, int], bool]] = []
    breaks: list[tuple[tuple[int, int], bool]] = []  # per line end: (spot, escaped?)
    lines: list[list[tuple[str, tuple[int, int], bool]]] = [items]
    index = 0
    while index < len(chars):
        char = chars[index]
        spot = (char.line, char.column)
        if char.char == "\n":
            breaks.append((spot, False))
            items = []
            lines.append(items)
        elif quote == '"' and char.char == "\\" and index + 1 < len(chars):
            code = chars[index + 1].char
            if code == "\n":
                breaks.append((spot, True))
                items = []
                lines.append(items)
                index += 2
                continue
            width = {"x": 2, "u": 4, "U": 8}.get(code)
            if width is not None:
                digits = "".join(c.char for c in chars[index + 2 : index + 2 + width])
                try:
                    items.append((chr(int(digits, 16)), spot, False))
                except ValueError:
                    return None
                index += 2 + width
                continue
            replacement = Scanner.ESCAPE_REPLACEMENTS.get(code)
            if replacement is None:
                return None
            items.append((replacement, spot, False))
            index += 2
            continue
        elif quote == "'" and char.char == "'" and index + 1 < len(chars) and chars[index + 1].char == "'":
            items.append(("'", spot, False))
            index += 2
            continue
        else:
            items.append((char.char, spot, True))
        index += 1

    def stripped(number: int) -> list[tuple[str, tuple[int, int], bool]]:
        line = lines[number]
        begin, end = 0, len(line)
        if number > 0:
            while begin < end and line[begin][2] and line[begin][0] in " \t":
                begin += 1
        if number < len(lines) - 1 and not breaks[number][1]:
            while end > begin and line[end - 1][2] and line[end - 1][0] in " \t":
                end -= 1
        return line[begin:end]

    result: list[tuple[int, int]] = []
    text: list[str] = []

    def emit(char: str, spot: tuple[int, int]) -> None:
        text.append(char)
        result.append(spot)

    for char, spot, _literal in stripped(0):
        emit(char, spot)
    number = 1
    while number < len(lines):
        if breaks[number - 1][1]:  # an escaped line break joins the lines with nothing
            for char, spot, _literal in stripped(number):
                emit(char, spot)
            number += 1
            continue
        empty = 0
        while number < len(lines) - 1 and not stripped(number):
            empty += 1
            number += 1
        if empty:
            for extra in range(empty):
                emit("\n", breaks[number - empty + extra][0])
        else:
            emit(" ", breaks[number - 1][0])
        for char, spot, _literal in stripped(number):
            emit(char, spot)
        number += 1
    return result if "".join(text) == value else None


def _block_spots(node: yaml.ScalarNode, chars: list[_Char]) -> list[tuple[int, int]] | None:
    """Spots for a literal or folded block scalar, whose content starts on the line after ``|``/``>``."""
    value: str = node.value
    source_lines = _split_lines(chars)[1:]  # the first line is the header
    content_lines = [line for line, _ in source_lines]
    if not value.strip():
        return None
    first_source = next(line for line in content_lines if "".join(c.char for c in line).strip())
    first_value = next(line for line in value.split("\n") if line.strip())
    indent = _leading_spaces(first_source) - (len(first_value) - len(first_value.lstrip(" ")))
    if indent < 0:
        return None
    lines = [line[indent:] for line in content_lines]
    ends = [brk if brk is not None else (line[-1] if line else None) for line, brk in source_lines]

    def end_spot(number: int) -> tuple[int, int]:
        brk = ends[number]
        if brk is None:
            return node.end_mark.line, node.end_mark.column
        if brk.char == "\n":
            return brk.line, brk.column
        return brk.line, brk.column + 1

    text: list[str] = []
    result: list[tuple[int, int]] = []
    if node.style == "|":
        for number, line in enumerate(lines):
            if number:
                text.append("\n")
                result.append(end_spot(number - 1))
            text.extend(c.char for c in line)
            result.extend((c.line, c.column) for c in line)
    else:
        previous: int | None = None
        empty = 0
        for number, line in enumerate(lines):
            if not line:
                empty += 1
                continue
            if previous is None:
                joins = ["\n"] * empty
            elif lines[previous][0].char in " \t" or line[0].char in " \t":
                joins = ["\n"] * (empty + 1)
            else:
                joins = ["\n"] * empty if empty else [" "]
            for extra, join in enumerate(joins):
                text.append(join)
                result.append(end_spot(number - len(joins) + extra))
            text.extend(c.char for c in line)
            result.extend((c.line, c.column) for c in line)
            previous, empty = number, 0
    body = "".join(text).rstrip("\n")
    if body != value.rstrip("\n"):
        return None
    result = result[: len(body)]
    last_content = max(number for number, line in enumerate(lines) if line)
    for extra in range(len(value) - len(body)):  # the final line breaks that chomping kept
        result.append(end_spot(min(last_content + extra, len(lines) - 1)))
    return result


def _leading_spaces(line: list[_Char]) -> int:
    count = 0
    while count < len(line) and line[count].char == " ":
        count += 1
    return count


# --------------------------------------------------------------------------------------------------
# Validation errors
# --------------------------------------------------------------------------------------------------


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
    return {step.index for step in document._walk(error.loc)}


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
        allowed = _allowed_keys(model, loc[:-1]) if model is not None else None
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


# --------------------------------------------------------------------------------------------------
# Allowed keys: walking a model's fields along a loc
# --------------------------------------------------------------------------------------------------


def _allowed_keys(model: type[pydantic.BaseModel], loc: Loc) -> list[str] | None:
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


# --------------------------------------------------------------------------------------------------
# load_model
# --------------------------------------------------------------------------------------------------


def load_model(text: str, filename: str, model: type[M]) -> tuple[M, YamlDocument]:
    """Load ``text`` as YAML and validate it as ``model``; every fault becomes a :class:`ProtocolError`.

    Returns the model instance and the document (to locate later checks in the same file).
    """
    document = load_yaml(text, filename)
    try:
        instance = model.model_validate(document.data)
    except pydantic.ValidationError as error:
        raise ProtocolError(validation_problems(document, error, model)) from None
    return instance, document
