"""Whether a file is a skinnerlab trace, told from its first bytes: the rule behind ``--force``.

``--force`` replaces only a trace this project wrote: an MCAP file whose header names skinnerlab
as its library and whose ``run`` metadata record says ``format: skinnerlab-trace/1``. The writer
puts that record right after the header, outside any chunk, so it is found by reading a few
records from the start (skipping others by seeking): a big trace is never read whole, and a trace
cut short by a killed run still counts as ours. :class:`~skinnerlab.trace.TraceWriter` itself,
which also writes files with other metadata (tests, tools), overwrites only files whose header
names skinnerlab (:func:`written_by_skinnerlab`).
"""

from __future__ import annotations

import stat
import struct
from pathlib import Path
from typing import BinaryIO

__all__ = [
    "LIBRARY_PREFIX",
    "OWNERSHIP_RECORDS",
    "RUN_METADATA_LIMIT",
    "TRACE_FORMAT",
    "is_skinnerlab_trace",
    "written_by_skinnerlab",
]

TRACE_FORMAT = "skinnerlab-trace/1"
"""The ``format`` value of every trace's ``run`` metadata record."""

LIBRARY_PREFIX = "skinnerlab "
"""How the MCAP header's library string of every file TraceWriter writes begins (``skinnerlab <version>``)."""

OWNERSHIP_RECORDS = 64
"""How many records from the start of a file are looked through for the ``run`` metadata."""

RUN_METADATA_LIMIT = 1024 * 1024
"""The largest ``run`` metadata record read (bytes): a larger one is not taken for ours."""

_MAGIC = b"\x89MCAP0\r\n"
_HEADER, _METADATA = 0x01, 0x0C
_DATA_END, _FOOTER = 0x0F, 0x02
_RECORD = struct.Struct("<BQ")
_U32 = struct.Struct("<I")


def is_skinnerlab_trace(path: Path | str) -> bool:
    """Whether ``path`` is a regular file that is a skinnerlab run's trace (complete or cut short)."""
    library, run_format = _identify(Path(path))
    return library is not None and library.startswith(LIBRARY_PREFIX) and run_format == TRACE_FORMAT


def written_by_skinnerlab(path: Path | str) -> bool:
    """Whether ``path`` is a regular MCAP file whose header says skinnerlab's TraceWriter wrote it."""
    library, _ = _identify(Path(path))
    return library is not None and library.startswith(LIBRARY_PREFIX)


def _identify(path: Path) -> tuple[str | None, str | None]:
    """The MCAP header's library and the ``run`` metadata's format, each None when not found."""
    try:
        found = path.stat()
        if not stat.S_ISREG(found.st_mode):  # never open a FIFO or a device: it may block or never end
            return None, None
        with path.open("rb") as stream:
            return _scan(stream, found.st_size)
    except OSError:
        return None, None


def _scan(stream: BinaryIO, size: int) -> tuple[str | None, str | None]:
    """Read the header, then look through the first records for the ``run`` metadata record.

    ``size`` is the file's length: a record said to run past it is where the file was cut short.
    """
    if stream.read(len(_MAGIC)) != _MAGIC:
        return None, None
    head = stream.read(_RECORD.size)
    if len(head) < _RECORD.size:
        return None, None
    opcode, length = _RECORD.unpack(head)
    if opcode != _HEADER or length > min(RUN_METADATA_LIMIT, size):
        return None, None
    body = stream.read(length)
    try:
        _, offset = _string(body, 0)  # the profile
        library, _ = _string(body, offset)
    except (struct.error, UnicodeDecodeError, ValueError):
        return None, None
    for _ in range(OWNERSHIP_RECORDS):
        head = stream.read(_RECORD.size)
        if len(head) < _RECORD.size:
            break
        opcode, length = _RECORD.unpack(head)
        if opcode in (_DATA_END, _FOOTER) or stream.tell() + length > size:
            break
        if opcode != _METADATA:
            stream.seek(length, 1)
            continue
        if length > RUN_METADATA_LIMIT:
            break
        try:
            name, values = _metadata(stream.read(length))
        except (struct.error, UnicodeDecodeError, ValueError):
            break
        if name == "run":
            return library, values.get("format")
    return library, None


def _metadata(body: bytes) -> tuple[str, dict[str, str]]:
    """An MCAP Metadata record's name and key/value map (strings are u32-length-prefixed UTF-8)."""
    name, offset = _string(body, 0)
    (size,) = _U32.unpack_from(body, offset)
    offset += _U32.size
    end = offset + size
    if end > len(body):
        raise ValueError("metadata map runs past its record")
    values: dict[str, str] = {}
    while offset < end:
        key, offset = _string(body, offset)
        value, offset = _string(body, offset)
        values[key] = value
    return name, values


def _string(body: bytes, offset: int) -> tuple[str, int]:
    (size,) = _U32.unpack_from(body, offset)
    start = offset + _U32.size
    if start + size > len(body):
        raise ValueError("string runs past its record")
    return body[start : start + size].decode("utf-8"), start + size
