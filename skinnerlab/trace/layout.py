"""The trace's MCAP layout: steps in chunks of their own, every other record in separate chunks.

A run writes one StepRecord per step and far fewer of everything else (trials, stages,
predictors, reinforcers, the run's end). Keeping the two apart lets a reader take the summary,
the trials or the predictors from the small event chunks without decompressing a single step,
and find any range of steps from the chunk indexes' times. :class:`SplitWriter` has the calls of
``mcap.writer.Writer`` that the trace writer uses, built from mcap's own record classes (but for
messages and their indexes, the hot path, which it packs itself in the same layout), so the file
stays a plain MCAP that any reader takes: schemas and channels first (outside chunks), then
chunks with their message indexes, then the summary (schemas, channels, statistics, chunk,
attachment and metadata indexes, summary offsets) and the footer.

The event chunk is finished whenever the step chunk is (and on its own when it is full), so a
killed run loses the same stretch of steps and events: those of the two chunks being built.
"""

from __future__ import annotations

import functools
import importlib
import os
import struct
import threading
from collections import defaultdict
from collections.abc import Callable, Collection, Sequence
from typing import Protocol

import zstandard
from mcap.data_stream import RecordBuilder
from mcap.opcode import Opcode
from mcap.records import (
    Attachment,
    AttachmentIndex,
    Channel,
    Chunk,
    ChunkIndex,
    DataEnd,
    Footer,
    Header,
    McapRecord,
    Metadata,
    MetadataIndex,
    Schema,
    Statistics,
    SummaryOffset,
)
from zlib_ng.zlib_ng import crc32  # zlib's CRC-32, a tenth of its time (SIMD): the trace's CRCs

__all__ = ["COMPILED", "MAGIC", "SEQUENCE_MODULUS", "STREAM", "SplitWriter"]

MAGIC = b"\x89MCAP0\r\n"
"""The eight bytes every MCAP file starts (and, when finished, ends) with."""

SEQUENCE_MODULUS = 2**32
"""Messages carry the file-wide write order in their (32-bit) ``sequence``, modulo this."""


class _Output(Protocol):
    """What the writer needs of its file: whole writes and the position."""

    def write(self, data: bytes) -> int: ...

    def tell(self) -> int: ...


#: A message record's fixed part (MCAP spec, "Message"): opcode, record length, channel id,
#: sequence, log time, publish time, all little-endian; the message's data follows.
_MESSAGE_HEAD = struct.Struct("<BQHIQQ")
_MESSAGE_FIELDS = _MESSAGE_HEAD.size - 9  # the record length counts what follows opcode and length
_MESSAGE = int(Opcode.MESSAGE)  # a plain int: an enum member costs a descriptor call, and its packing more
_MESSAGE_INDEX = int(Opcode.MESSAGE_INDEX)


_COMPRESSORS = threading.local()


def _compressor() -> zstandard.ZstdCompressor:
    """This thread's zstd compressor (level 3, as ``zstandard.compress``: the same bytes), kept from
    chunk to chunk and trace to trace. ``zstandard.compress`` makes a new one each call, which took
    as long as compressing the chunk, and a new one's tables (about a megabyte) are fresh memory,
    some 250 page faults a trace. One a thread, since a compressor compresses one thing at a time."""
    compressor: zstandard.ZstdCompressor | None = getattr(_COMPRESSORS, "zstd", None)
    if compressor is None:
        compressor = _COMPRESSORS.zstd = zstandard.ZstdCompressor(level=3)
    return compressor


def _record_bytes(record: McapRecord) -> bytes:
    """One record's bytes, as ``mcap``'s writer writes it."""
    builder = RecordBuilder()
    record.write(builder)
    data: bytes = builder.end()
    return data


@functools.lru_cache(maxsize=1024)
def _schema_record(schema_id: int, name: str, encoding: str, data: bytes) -> bytes:
    """A schema record's bytes, made once a process: every trace registers the same schemas, and
    ``mcap``'s records are written field by field in Python (schemas and channels, written twice a
    trace, were about half of what opening and closing a trace cost)."""
    return _record_bytes(Schema(id=schema_id, name=name, encoding=encoding, data=data))


@functools.lru_cache(maxsize=1024)
def _channel_record(channel_id: int, topic: str, message_encoding: str, schema_id: int) -> bytes:
    """A channel record's bytes (no metadata), made once a process."""
    return _record_bytes(
        Channel(id=channel_id, topic=topic, message_encoding=message_encoding, schema_id=schema_id, metadata={})
    )


def _message_index(channel_id: int, entries: list[int]) -> bytes:
    """A message index record (MCAP spec, "Message Index") from its entries laid flat, each
    message's log time then its offset in the chunk, as ``mcap.records.MessageIndex.write``
    writes them one by one."""
    size = 8 * len(entries)
    return struct.pack(f"<BQHI{len(entries)}Q", _MESSAGE_INDEX, 2 + 4 + size, channel_id, size, *entries)


class _Stream:
    """The messages of one chunk stream in progress (the Python twin of ``_stream.Stream``, the C
    one that runs where it was built; the same bytes, state and errors).

    Its messages are packed into one buffer kept from chunk to chunk (``records``, of which the
    first ``size`` bytes are this chunk's): a buffer grown anew for each chunk was fresh memory
    again and again, a page fault for each 4 KiB (a few µs each in a virtual machine). :meth:`add`
    packs a message's record in place, as ``mcap.records.Message.write`` lays it out field by
    field, and notes its log time and offset in its channel's index and the chunk's span; a
    finished chunk's figures go into the file's statistics when it is written, not message by
    message.
    """

    __slots__ = ("end_time", "indexes", "limit", "records", "size", "start_time")

    def __init__(self, first_size: int, limit: int) -> None:
        self.records = bytearray(first_size)
        self.limit = limit  # add() says the chunk is full past this many bytes
        self.reset()

    def reset(self) -> None:
        """Empty, for the next chunk (the buffer is kept)."""
        self.size = 0  # bytes of messages: none but for an empty chunk
        self.indexes: dict[int, list[int]] = {}  # per channel: each message's log time and offset, flat
        self.start_time = _EMPTY  # so that the first message's time is less, or the same
        self.end_time = 0

    def add(self, channel_id: int, log_time: int, data: bytes, publish_time: int, sequence: int) -> bool:
        """Pack one message (``struct.error`` for a value out of its field's range, before anything
        changes but the buffer's room); whether the chunk is now full."""
        start = self.size
        length = len(data)
        head = start + _HEAD
        end = head + length
        records = self.records
        if end > len(records):  # grown to twice its size, at least
            records.extend(bytes(max(end - len(records), len(records))))
        _pack_head(records, start, _MESSAGE, _MESSAGE_FIELDS + length, channel_id, sequence, log_time, publish_time)
        records[head:end] = data
        # the chunk's span: comparisons, not min() and max(), which cost a builtin call each
        if log_time < self.start_time:
            self.start_time = log_time
        if log_time > self.end_time:
            self.end_time = log_time
        index = self.indexes.get(channel_id)
        if index is None:
            index = self.indexes[channel_id] = []
        index += (log_time, start)
        self.size = end
        return end > self.limit


_EMPTY = 2**64 - 1
"""The start time of an empty chunk, and of the file before its first chunk: the latest a log time
can be (64 bits), so that any message's is no later."""


def _compiled_stream() -> type[_Stream] | None:
    """The C stream, unless it was not built or ``SKINNERLAB_PURE_PYTHON`` asks for the Python."""
    if os.environ.get("SKINNERLAB_PURE_PYTHON", "") not in ("", "0"):
        return None
    try:
        module = importlib.import_module("skinnerlab.trace._stream")
    except ImportError:
        return None
    stream: type[_Stream] = module.Stream
    return stream


#: The stream class in use: the C one where it was built, else the Python twin.
STREAM: type[_Stream] = _compiled_stream() or _Stream
#: Whether the C stream is in use.
COMPILED = STREAM is not _Stream


_HEAD = _MESSAGE_HEAD.size
_pack_head = _MESSAGE_HEAD.pack_into

_ROOM = 64 * 1024
"""The room left for a message past the chunk size in the step stream's buffer, made that size at
once (steps fill every chunk); the event stream's buffer starts at this size, and doubles as
needed (its chunks are mostly finished with the steps', far from full). Either grows for a
message that does not fit."""


class SplitWriter:
    """An MCAP writer with two chunk streams: messages on ``bulk_topics`` in one, all others in the other.

    zstd-compressed chunks of about ``chunk_size`` uncompressed bytes, every index, statistics, and
    CRCs of the chunks, the summary and (``data_crc``) the whole data section. Same calls, same bytes.
    """

    def __init__(
        self, output: _Output, *, chunk_size: int, bulk_topics: Collection[str], data_crc: bool = True
    ) -> None:
        self._out = output
        self._chunk_size = chunk_size
        self._bulk_topics = frozenset(bulk_topics)
        self._data_crc: int | None = 0 if data_crc else None
        self._schemas: list[bytes] = []  # each one's record, written again in the summary
        self._channels: list[bytes] = []
        self._bulk_channels: set[int] = set()
        self._appenders: dict[int, Callable[[int, bytes, int, int], None]] = {}
        self._bulk = STREAM(min(chunk_size, 16 * 1024 * 1024) + _ROOM, chunk_size)
        self._events = STREAM(_ROOM, chunk_size)
        self._chunk_indexes: list[ChunkIndex] = []
        self._attachment_indexes: list[AttachmentIndex] = []
        self._metadata_indexes: list[MetadataIndex] = []
        self._counts: defaultdict[int, int] = defaultdict(int)
        self._messages = 0
        self._start_time = _EMPTY  # the file's span, widened by each chunk written
        self._end_time = 0
        self._chunks = 0

    def _emit(self, data: bytes) -> None:
        """Write bytes of the data section, keeping its CRC."""
        if self._data_crc is not None:
            self._data_crc = crc32(data, self._data_crc)
        self._out.write(data)

    def _emit_record(self, record: McapRecord | bytes) -> tuple[int, int]:
        """Write one record (or its bytes) at once; its offset and length."""
        data = record if isinstance(record, bytes) else _record_bytes(record)
        offset = self._out.tell()
        self._emit(data)
        return offset, len(data)

    def start(self, *, profile: str, library: str) -> None:
        """The magic and the header."""
        self._emit(MAGIC)
        self._emit_record(Header(profile=profile, library=library))

    def add_metadata(self, name: str, data: dict[str, str]) -> None:
        """A metadata record, outside chunks, indexed in the summary."""
        offset, length = self._emit_record(Metadata(name=name, metadata=data))
        self._metadata_indexes.append(MetadataIndex(offset=offset, length=length, name=name))

    def add_attachment(self, *, create_time: int, log_time: int, name: str, media_type: str, data: bytes) -> None:
        """An attachment, outside chunks, indexed in the summary."""
        attachment = Attachment(create_time=create_time, log_time=log_time, name=name, media_type=media_type, data=data)
        offset, length = self._emit_record(attachment)
        self._attachment_indexes.append(
            AttachmentIndex(
                offset=offset,
                length=length,
                create_time=create_time,
                log_time=log_time,
                data_size=len(data),
                name=name,
                media_type=media_type,
            )
        )

    def register_schema(self, *, name: str, encoding: str, data: bytes) -> int:
        """A schema, written at once outside chunks; its id (from 1)."""
        schema = _schema_record(len(self._schemas) + 1, name, encoding, data)
        self._schemas.append(schema)
        self._emit_record(schema)
        return len(self._schemas)

    def register_channel(self, *, topic: str, message_encoding: str, schema_id: int) -> int:
        """A channel, written at once outside chunks; its id (from 1)."""
        channel_id = len(self._channels) + 1
        channel = _channel_record(channel_id, topic, message_encoding, schema_id)
        self._channels.append(channel)
        if topic in self._bulk_topics:
            self._bulk_channels.add(channel_id)
        self._appenders[channel_id] = self.appender(channel_id)
        self._emit_record(channel)
        return channel_id

    def add_message(self, channel_id: int, log_time: int, data: bytes, publish_time: int, sequence: int) -> None:
        """Append a message to its channel's stream (by position or by keyword, as ``mcap``'s writer
        takes them): what :meth:`appender`'s function for the channel does."""
        self._appenders[channel_id](log_time, data, publish_time, sequence)

    def appender(self, channel_id: int) -> Callable[[int, bytes, int, int], None]:
        """The function that appends a message on a registered channel to its stream's chunk (its log
        time, data, publish time and sequence), finishing chunks that are full: the trace writer
        calls it once a record, the hot path, and the stream's ``add`` packs the message."""
        chunk = self._bulk if channel_id in self._bulk_channels else self._events
        finish = self._finish_chunks if chunk is self._bulk else self._finish_events
        add = chunk.add

        def append(log_time: int, data: bytes, publish_time: int, sequence: int) -> None:
            if add(channel_id, log_time, data, publish_time, sequence):
                finish()

        return append

    def flush(self) -> None:
        """Finish the chunks being built now (as ``mcap.writer.Writer.flush`` does), so they reach the file."""
        self._finish_chunks()

    def _finish_events(self) -> None:
        """Finish the event chunk alone (it is full; the step chunk goes on)."""
        self._finish_chunk(self._events)
        self._events.reset()

    def _finish_chunks(self) -> None:
        """Finish the event chunk, then the step chunk (either may be empty)."""
        self._finish_chunk(self._events)
        self._finish_chunk(self._bulk)
        self._events.reset()
        self._bulk.reset()

    def _finish_chunk(self, builder: _Stream) -> None:
        """Compress and write a chunk and its message indexes in one write; index it."""
        if builder.size == 0:
            return
        if builder.start_time < self._start_time:
            self._start_time = builder.start_time
        if builder.end_time > self._end_time:
            self._end_time = builder.end_time
        for channel_id, entries in builder.indexes.items():
            messages = len(entries) // 2  # a log time and an offset each
            self._counts[channel_id] += messages
            self._messages += messages
        size = builder.size
        with memoryview(builder.records)[:size] as raw:  # released at once: the buffer may grow later
            compressed = _compressor().compress(raw)
            crc = crc32(raw)
        chunk = Chunk(
            message_start_time=builder.start_time,
            message_end_time=builder.end_time,
            uncompressed_size=size,
            uncompressed_crc=crc,
            compression="zstd",
            data=compressed,
        )
        start = self._out.tell()
        records = RecordBuilder()
        chunk.write(records)
        chunk_length = records.count
        offsets = {}
        for channel_id in sorted(builder.indexes):
            offsets[channel_id] = start + records.count
            records.write(_message_index(channel_id, builder.indexes[channel_id]))
        self._emit(records.end())
        self._chunks += 1
        self._chunk_indexes.append(
            ChunkIndex(
                message_start_time=builder.start_time,
                message_end_time=builder.end_time,
                chunk_start_offset=start,
                chunk_length=chunk_length,
                message_index_offsets=offsets,
                message_index_length=self._out.tell() - start - chunk_length,
                compression="zstd",
                compressed_size=len(compressed),
                uncompressed_size=size,
            )
        )

    def finish(self) -> None:
        """Finish the chunks, then write the data end, the summary, the footer and the magic."""
        self._finish_chunks()
        self._emit_record(DataEnd(data_section_crc=self._data_crc or 0))
        summary_start = self._out.tell()
        summary = RecordBuilder()
        offsets: list[SummaryOffset] = []

        def group(opcode: Opcode, records: Sequence[McapRecord | bytes]) -> None:
            begin = summary.count
            for record in records:
                if isinstance(record, bytes):
                    summary.write(record)
                else:
                    record.write(summary)
            if records:
                offsets.append(SummaryOffset(opcode, summary_start + begin, summary.count - begin))

        group(Opcode.SCHEMA, list(self._schemas))
        group(Opcode.CHANNEL, list(self._channels))
        statistics = Statistics(
            message_count=self._messages,
            schema_count=len(self._schemas),
            channel_count=len(self._channels),
            attachment_count=len(self._attachment_indexes),
            metadata_count=len(self._metadata_indexes),
            chunk_count=self._chunks,
            message_start_time=self._start_time if self._messages else 0,
            message_end_time=self._end_time,
            channel_message_counts=dict(sorted(self._counts.items())),
        )
        group(Opcode.STATISTICS, [statistics])
        group(Opcode.CHUNK_INDEX, list(self._chunk_indexes))
        group(Opcode.ATTACHMENT_INDEX, list(self._attachment_indexes))
        group(Opcode.METADATA_INDEX, list(self._metadata_indexes))
        summary_offset_start = summary_start + summary.count
        for offset in offsets:
            offset.write(summary)
        data = summary.end()
        crc = crc32(data)
        crc = crc32(struct.pack("<BQQQ", Opcode.FOOTER, 8 + 8 + 4, summary_start, summary_offset_start), crc)
        footer = RecordBuilder()
        Footer(summary_start=summary_start, summary_offset_start=summary_offset_start, summary_crc=crc).write(footer)
        self._out.write(data + footer.end() + MAGIC)
