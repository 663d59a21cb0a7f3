"""Reading a hand-written text file safely: bounded in size, decoded as UTF-8, every fault located.

A protocol file is read with at most :data:`MAX_FILE_BYTES` + 1 bytes, and only if it is a regular
file (``/dev/zero``, a FIFO or a socket never end, or block the reader: they are refused before
anything is read). The bytes must be UTF-8 text: a UTF-8 byte-order mark is accepted and dropped;
UTF-16 and UTF-32 files (with or without a byte-order mark) are named as such; NUL bytes mean the
file is not text at all; any other byte that is not UTF-8 is reported at its line and column.
"""

from __future__ import annotations

import codecs
import os
import re
import stat
from pathlib import Path

from skinnerlab.errors import Problem, ProtocolError

__all__ = ["LINE_BREAK", "MAX_FILE_BYTES", "decode_text", "read_text_file", "text_position"]

#: The largest protocol file read, in bytes (5 MiB, a thousand times the largest shipped protocol).
#: Larger files, and texts passed to the loader directly, are refused with a worded error.
MAX_FILE_BYTES = 5 * 1024 * 1024

#: Line breaks as PyYAML counts them (so positions agree with those of YAML errors).
LINE_BREAK = re.compile(r"\r\n|[\r\n\x85\u2028\u2029]")
#: How many leading bytes are looked at to recognise UTF-16 or UTF-32 without a byte-order mark.
_SNIFF_BYTES = 4096
_MEBIBYTE = 1024 * 1024


def text_position(text: str, offset: int) -> tuple[int, int]:
    """The 1-based (line, column) of character ``offset`` in ``text``, counting lines as PyYAML does."""
    line, start = 1, 0
    for match in LINE_BREAK.finditer(text, 0, offset):
        line, start = line + 1, match.end()
    return line, offset - start + 1


def _kind(mode: int) -> str:
    """A file that is not regular, in words."""
    if stat.S_ISDIR(mode):
        return "is a directory, not a protocol file"
    kinds = [
        (stat.S_ISFIFO, "a named pipe (FIFO)"),
        (stat.S_ISCHR, "a character device"),
        (stat.S_ISBLK, "a block device"),
        (stat.S_ISSOCK, "a socket"),
    ]
    what = next((words for test, words in kinds if test(mode)), "not a regular file")
    return f"is {what}, not a regular file; a protocol must be a file on disk"


def _too_large(limit: int) -> str:
    size = f"{limit // _MEBIBYTE} MiB" if limit % _MEBIBYTE == 0 else f"{limit:,} bytes"
    return f"is larger than {size}, the limit for a protocol file (MAX_FILE_BYTES); is it really a protocol?"


def read_text_file(path: str | Path, *, limit: int = MAX_FILE_BYTES) -> str:
    """The text of the file at ``path``, read with at most ``limit`` + 1 bytes; raises ProtocolError.

    The file is opened without blocking and checked to be a regular file before anything is read,
    so a FIFO or a device never hangs the reader. See :func:`decode_text` for the encodings.
    """
    name = str(path)
    flags = os.O_RDONLY | getattr(os, "O_NONBLOCK", 0) | getattr(os, "O_BINARY", 0)
    try:
        descriptor = os.open(path, flags)
    except FileNotFoundError:
        raise ProtocolError([Problem(name, 0, 0, "no such file")]) from None
    except IsADirectoryError:
        raise ProtocolError([Problem(name, 0, 0, "is a directory, not a protocol file")]) from None
    except OSError as error:
        raise ProtocolError([Problem(name, 0, 0, f"cannot be read: {error.strerror}")]) from None
    try:
        mode = os.fstat(descriptor).st_mode
        if not stat.S_ISREG(mode):
            raise ProtocolError([Problem(name, 0, 0, _kind(mode))])
        with os.fdopen(descriptor, "rb", closefd=False) as file:
            data = file.read(limit + 1)
    except OSError as error:
        raise ProtocolError([Problem(name, 0, 0, f"cannot be read: {error.strerror}")]) from None
    finally:
        os.close(descriptor)
    if len(data) > limit:
        raise ProtocolError([Problem(name, 0, 0, _too_large(limit))])
    return decode_text(data, name)


def _wide_encoding(data: bytes) -> str | None:
    """'UTF-16' or 'UTF-32' when ``data`` looks like mostly-ASCII text in one (NULs in fixed places)."""
    sample = data[: _SNIFF_BYTES - _SNIFF_BYTES % 4]
    if len(sample) < 4:
        return None
    for width, name in ((4, "UTF-32"), (2, "UTF-16")):
        lanes = [sample[lane::width] for lane in range(width)]
        zero = [lane.count(0) / len(lane) for lane in lanes if lane]
        mostly_zero = sum(share >= 0.9 for share in zero)
        if mostly_zero == width - 1 and min(zero) < 0.1:
            return name
    return None


def _single_byte_hint(byte: int) -> str:
    """What a byte that is not UTF-8 would be in Windows-1252 (a superset of Latin-1's letters)."""
    try:
        character = bytes([byte]).decode("cp1252")
    except UnicodeDecodeError:
        return ""
    return f" (in Latin-1 or Windows-1252 it would be {character!r})" if character.isprintable() else ""


def decode_text(data: bytes, filename: str) -> str:
    """``data`` decoded as UTF-8 (a leading byte-order mark dropped); raises ProtocolError if it is not.

    UTF-16 and UTF-32 are recognised by their byte-order marks, or by NUL bytes in alternate
    places, and named; other NUL bytes mean binary content; an invalid UTF-8 byte is located by
    line and column (counted in characters of the valid text before it).
    """
    boms = [
        (codecs.BOM_UTF32_LE, "UTF-32"),
        (codecs.BOM_UTF32_BE, "UTF-32"),
        (codecs.BOM_UTF16_LE, "UTF-16"),
        (codecs.BOM_UTF16_BE, "UTF-16"),
    ]
    wide = next((name for bom, name in boms if data.startswith(bom)), None)
    if wide is None and b"\x00" in data:
        wide = _wide_encoding(data)
    if wide is not None:
        raise ProtocolError([Problem(filename, 0, 0, f"is {wide} text; save it as UTF-8")])
    data = data.removeprefix(codecs.BOM_UTF8)
    nul = data.find(b"\x00")
    valid = data[:nul] if nul >= 0 else data
    try:
        text = valid.decode("utf-8")
    except UnicodeDecodeError as error:
        before = valid[: error.start].decode("utf-8")
        line, column = text_position(before, len(before))
        byte = valid[error.start]
        if nul >= 0:  # bytes that are not UTF-8, and NULs: binary content, not text in another encoding
            message = f"the byte 0x{byte:02X} is not UTF-8, and the file holds NUL bytes: this is not a text file"
        else:
            message = f"the byte 0x{byte:02X} is not UTF-8 text{_single_byte_hint(byte)}; save the file as UTF-8"
        raise ProtocolError([Problem(filename, line, column, message)]) from None
    if nul >= 0:
        line, column = text_position(text, len(text))
        message = "a NUL byte (0x00): this is not a text file, and a protocol is YAML text"
        raise ProtocolError([Problem(filename, line, column, message)])
    return text
