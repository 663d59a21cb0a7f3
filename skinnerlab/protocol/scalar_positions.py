"""Positions in the file: of a node's mark, and of each character inside a scalar value.

An expression written as a YAML value (``if: $sample == switch1``) is parsed from the value's
string, so a fault found in it has a line and column inside that string. :func:`scalar_position`
maps them back to the file, through quotes, escapes, line folding and block scalars.
"""

from __future__ import annotations

from typing import NamedTuple

import yaml
from yaml.scanner import Scanner

__all__ = ["mark_position", "scalar_position"]


def mark_position(mark: yaml.Mark) -> tuple[int, int]:
    """The 1-based (line, column) of a PyYAML mark (which counts from 0)."""
    return mark.line + 1, mark.column + 1


def scalar_position(node: yaml.ScalarNode, line: int, column: int) -> tuple[int, int]:
    """The 1-based file (line, column) of the 1-based (line, column) inside ``node``'s string value.

    Exact for plain, single- and double-quoted scalars (escapes and line folding included) and for
    literal ``|`` and folded ``>`` block scalars; a column just past the end of the value maps to
    just past its last character. Used to locate errors inside expressions written as values.
    """
    value: str = node.value
    if not value:
        return mark_position(node.start_mark)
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

    for decoded, spot, _literal in stripped(0):
        emit(decoded, spot)
    number = 1
    while number < len(lines):
        if breaks[number - 1][1]:  # an escaped line break joins the lines with nothing
            for decoded, spot, _literal in stripped(number):
                emit(decoded, spot)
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
        for decoded, spot, _literal in stripped(number):
            emit(decoded, spot)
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
