"""Characters that look like a space but are not one to YAML, named where they are.

A no-break space, U+2007, U+202F, U+3000 or a zero-width space is text to YAML: one that indents a
line, sits in a plain key, or follows a ':' or '-' where YAML needs a real space would be reported
a line later as whatever YAML made of it. These checks name the character at its line and column.
"""

from __future__ import annotations

import re
import unicodedata
from collections.abc import Iterator

import yaml

from skinnerlab.errors import Problem
from skinnerlab.protocol.scalar_positions import scalar_position
from skinnerlab.protocol.textfile import LINE_BREAK
from skinnerlab.protocol.yaml_loader import distinct_nodes

__all__ = ["continuation_lines", "look_alike_cause", "look_alike_indentation", "look_alike_separators"]

#: Characters that show as nothing (zero-width spaces and joiners, a byte-order mark inside the text).
_INVISIBLE = frozenset("\u200b\u200c\u200d\u2060\ufeff\u180e")
#: A line's indentation, with the '- ' and '? ' indicators that indent what follows them.
_INDENT = re.compile(r"[ \t]*(?:[-?][ \t]+)*")


def _look_alike(character: str) -> bool:
    """True for a character that looks like a space, or like nothing, but is not one to YAML."""
    return character in _INVISIBLE or (unicodedata.category(character) == "Zs" and character != " ")


def _character_name(character: str) -> str:
    """``a no-break space (U+00A0)``: the character's Unicode name and code, with an article."""
    name = unicodedata.name(character, "invisible character").lower()
    return f"{'an' if name[0] in 'aeiou' else 'a'} {name} (U+{ord(character):04X})"


def look_alike_indentation(text: str, filename: str) -> list[Problem]:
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


def continuation_lines(root: yaml.Node) -> set[int]:
    """The 1-based lines that continue a scalar begun on an earlier line (block, quoted or plain)."""
    lines: set[int] = set()
    for node in distinct_nodes(root):
        if isinstance(node, yaml.ScalarNode) and node.end_mark.line > node.start_mark.line:
            last = node.end_mark.line + (1 if node.end_mark.column > 0 else 0)
            lines.update(range(node.start_mark.line + 2, last + 1))
    return lines


def look_alike_cause(text: str, error: yaml.MarkedYAMLError, problem: Problem) -> Problem | None:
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


def look_alike_separators(root: yaml.Node, filename: str) -> Iterator[Problem]:
    """A problem at each look-alike of a space where YAML needs a real one, in plain (unquoted)
    scalars: anywhere in a key (a key is a name), and after a ':' or a leading '-' in a value
    (``color:\u00a0red`` is one string to YAML, not a key and its value)."""
    checked: set[int] = set()
    for node in distinct_nodes(root):
        if isinstance(node, yaml.SequenceNode):
            scalars = [(item, False) for item in node.value]
        elif isinstance(node, yaml.MappingNode):
            scalars = [pair for key, value in node.value for pair in ((key, True), (value, False))]
        else:
            continue
        for scalar, is_key in scalars:
            if isinstance(scalar, yaml.ScalarNode) and scalar.style is None and id(scalar) not in checked:
                checked.add(id(scalar))
                problem = _look_alike_in(scalar, is_key, filename)
                if problem is not None:
                    yield problem


def _look_alike_in(node: yaml.ScalarNode, is_key: bool, filename: str) -> Problem | None:
    """The problem of a look-alike space in a plain scalar (see :func:`look_alike_separators`)."""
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
