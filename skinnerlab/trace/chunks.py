"""The chunks of a trace file read through their index: byte ranges, records, and a chunk's messages.

:class:`ChunkFile` reads what the MCAP summary points at through one open handle: a record at an
offset, or a chunk's messages on chosen channels, decompressed and checked against the chunk's CRC.
Anything that does not match what the index says is :class:`~skinnerlab.errors.DamagedTraceError`.
"""

from __future__ import annotations

import struct
import zlib
from dataclasses import dataclass
from pathlib import Path
from typing import IO

import zstandard  # the compression library mcap itself uses
from mcap.opcode import Opcode

from skinnerlab.errors import DamagedTraceError
from skinnerlab.trace.reader import _DAMAGE, _parse_record

__all__ = ["MAX_CHUNK_BYTES", "ChunkFile", "ChunkRef"]

MAX_CHUNK_BYTES = 64 * 1024 * 1024
"""The largest chunk (uncompressed) the lazy reader decompresses; skinnerlab writes 256 KiB chunks.
A larger one is taken for damage, and the file is read by the tolerant reader instead."""

_DAMAGED_OR_UNREADABLE: tuple[type[BaseException], ...] = (*_DAMAGE, OSError)
"""What reading a damaged chunk can raise (a named tuple, not ``except (*_DAMAGE, ...)``, which mypy cannot read)."""


@dataclass(frozen=True)
class ChunkRef:
    """Where one chunk is, what it spans and which channels it holds (from its ChunkIndex)."""

    start: int
    end: int
    offset: int
    length: int
    channels: frozenset[int]


class ChunkFile:
    """Reads byte ranges and chunks of the trace file through one open handle, counting the chunks decompressed."""

    def __init__(self, path: Path, size: int) -> None:
        self.path = path
        self.size = size
        self.chunks_read = 0
        self._stream: IO[bytes] | None = None
        self._decompressor = zstandard.ZstdDecompressor()

    def read(self, offset: int, length: int) -> bytes:
        """``length`` bytes at ``offset``, all of them, or damage."""
        if offset < 0 or length < 0 or offset + length > self.size:
            raise DamagedTraceError(f"{self.path}: an index points past the end of the file")
        if self._stream is None:
            self._stream = self.path.open("rb")
        self._stream.seek(offset)
        data = self._stream.read(length)
        if len(data) != length:
            raise DamagedTraceError(f"{self.path}: the file is shorter than its index says")
        return data

    def close(self) -> None:
        """Close the handle (reading again reopens it)."""
        if self._stream is not None:
            self._stream.close()
            self._stream = None

    def record(self, offset: int, length: int, opcode: int) -> object:
        """The record of ``opcode`` that fills ``length`` bytes at ``offset``."""
        data = self.read(offset, length)
        if length < 9 or data[0] != opcode or struct.unpack_from("<Q", data, 1)[0] != length - 9:
            raise DamagedTraceError(f"{self.path}: no record of opcode {opcode:#x} where the index says")
        return _parse_record(opcode, data[9:])

    def messages(self, ref: ChunkRef, channels: frozenset[int]) -> list[tuple[int, int, int, bytes]]:
        """``(channel, log_time, sequence, payload)`` of the chunk's messages on ``channels``, in chunk order."""
        try:
            raw = self._chunk_records(ref)
            found = []
            position, size = 0, len(raw)
            while position < size:
                opcode = raw[position]
                (length,) = struct.unpack_from("<Q", raw, position + 1)
                body = position + 9
                end = body + length
                if end > size:
                    raise DamagedTraceError(f"{self.path}: a chunk's record runs past its end")
                if opcode == Opcode.MESSAGE:
                    channel, sequence, log_time = struct.unpack_from("<HIQ", raw, body)
                    if channel in channels:
                        found.append((channel, log_time, sequence, raw[body + 22 : end]))
                position = end
        except DamagedTraceError:
            raise
        except _DAMAGED_OR_UNREADABLE as error:
            raise DamagedTraceError(f"{self.path}: a chunk is damaged ({type(error).__name__})") from None
        return found

    def _chunk_records(self, ref: ChunkRef) -> bytes:
        """The chunk's records, decompressed and checked against their CRC."""
        data = self.read(ref.offset, ref.length)
        if ref.length < _CHUNK_HEAD + 9 or data[0] != Opcode.CHUNK:
            raise DamagedTraceError(f"{self.path}: no chunk where the index says")
        _, _, size, crc, name_length = struct.unpack_from("<QQQII", data, 9)
        name_end = 9 + _CHUNK_HEAD + name_length
        compression = data[9 + _CHUNK_HEAD : name_end]
        (records_length,) = struct.unpack_from("<Q", data, name_end)
        if struct.unpack_from("<Q", data, 1)[0] != ref.length - 9 or name_end + 8 + records_length != ref.length:
            raise DamagedTraceError(f"{self.path}: a chunk's length does not match its index")
        if size > MAX_CHUNK_BYTES:
            raise DamagedTraceError(f"{self.path}: a chunk claims {size} bytes, more than {MAX_CHUNK_BYTES}")
        body = data[name_end + 8 :]
        if compression == b"zstd":
            raw = self._decompressor.decompress(body, max_output_size=size)
        elif compression == b"":
            raw = body
        else:  # lz4 or unknown: mcap's own reader handles it, on the tolerant path
            raise DamagedTraceError(f"{self.path}: chunk compression {compression!r}")
        if len(raw) != size or (crc and zlib.crc32(raw) != crc):
            raise DamagedTraceError(f"{self.path}: a chunk failed its CRC")
        self.chunks_read += 1
        return raw


_CHUNK_HEAD = 8 + 8 + 8 + 4 + 4
"""A chunk's fixed fields before the compression's name: start, end, size, CRC, name length."""
