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

import struct
import zlib
from collections import defaultdict
from collections.abc import Collection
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

__all__ = ["MAGIC", "SEQUENCE_MODULUS", "SplitWriter"]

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


def _message_index(channel_id: int, entries: list[int]) -> bytes:
    """A message index record (MCAP spec, "Message Index") from its entries laid flat, each
    message's log time then its offset in the chunk, as ``mcap.records.MessageIndex.write``
    writes them one by one."""
    size = 8 * len(entries)
    return struct.pack(f"<BQHI{len(entries)}Q", _MESSAGE_INDEX, 2 + 4 + size, channel_id, size, *entries)


class _ChunkBuilder:
    """The messages of one chunk in progress, with their per-channel message indexes."""

    def __init__(self) -> None:
        self.records = bytearray()
        self.indexes: dict[int, list[int]] = {}  # per channel: each message's log time and offset, flat
        self.start_time = 0
        self.end_time = 0
        self.messages = 0

    def add(self, channel_id: int, log_time: int, publish_time: int, sequence: int, data: bytes) -> None:
        """Append a message, noting its offset in the chunk under its channel. The record's bytes
        are packed here at once, as ``mcap.records.Message.write`` lays them out field by field
        (the trace's hot path: one a record)."""
        # the first message's time starts the chunk's span; comparisons, not min() and max(), which
        # cost a builtin call each (a message a record)
        if self.messages == 0 or log_time < self.start_time:
            self.start_time = log_time
        if log_time > self.end_time:
            self.end_time = log_time
        records = self.records
        index = self.indexes.get(channel_id)
        if index is None:
            index = self.indexes[channel_id] = []
        index += (log_time, len(records))
        self.messages += 1
        records += _MESSAGE_HEAD.pack(
            _MESSAGE, _MESSAGE_FIELDS + len(data), channel_id, sequence, log_time, publish_time
        )
        records += data

    @property
    def size(self) -> int:
        """Uncompressed bytes so far."""
        return len(self.records)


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
        self._schemas: list[Schema] = []
        self._channels: list[Channel] = []
        self._bulk_channels: set[int] = set()
        self._bulk = _ChunkBuilder()
        self._events = _ChunkBuilder()
        self._chunk_indexes: list[ChunkIndex] = []
        self._attachment_indexes: list[AttachmentIndex] = []
        self._metadata_indexes: list[MetadataIndex] = []
        self._counts: defaultdict[int, int] = defaultdict(int)
        self._messages = 0
        self._start_time = 0
        self._end_time = 0
        self._chunks = 0

    def _emit(self, data: bytes) -> None:
        """Write bytes of the data section, keeping its CRC."""
        if self._data_crc is not None:
            self._data_crc = zlib.crc32(data, self._data_crc)
        self._out.write(data)

    def _emit_record(self, record: McapRecord) -> tuple[int, int]:
        """Write one record at once; its offset and length."""
        builder = RecordBuilder()
        record.write(builder)
        offset = self._out.tell()
        data = builder.end()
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
        schema = Schema(id=len(self._schemas) + 1, name=name, encoding=encoding, data=data)
        self._schemas.append(schema)
        self._emit_record(schema)
        return schema.id

    def register_channel(self, *, topic: str, message_encoding: str, schema_id: int) -> int:
        """A channel, written at once outside chunks; its id (from 1)."""
        channel = Channel(
            id=len(self._channels) + 1, topic=topic, message_encoding=message_encoding, schema_id=schema_id, metadata={}
        )
        self._channels.append(channel)
        if topic in self._bulk_topics:
            self._bulk_channels.add(channel.id)
        self._emit_record(channel)
        return channel.id

    def add_message(self, channel_id: int, log_time: int, data: bytes, publish_time: int, sequence: int) -> None:
        """Append a message to its stream's chunk, finishing chunks that are full (by position or by
        keyword, as ``mcap``'s writer takes them; the trace writer passes them by position, once a
        record)."""
        if self._messages == 0 or log_time < self._start_time:  # as _ChunkBuilder.add keeps its span
            self._start_time = log_time
        if log_time > self._end_time:
            self._end_time = log_time
        self._messages += 1
        self._counts[channel_id] += 1
        if channel_id in self._bulk_channels:
            self._bulk.add(channel_id, log_time, publish_time, sequence, data)
            if self._bulk.size > self._chunk_size:
                self._finish_chunks()
        else:
            self._events.add(channel_id, log_time, publish_time, sequence, data)
            if self._events.size > self._chunk_size:
                self._finish_chunk(self._events)
                self._events = _ChunkBuilder()

    def flush(self) -> None:
        """Finish the chunks being built now (as ``mcap.writer.Writer.flush`` does), so they reach the file."""
        self._finish_chunks()

    def _finish_chunks(self) -> None:
        """Finish the event chunk, then the step chunk (either may be empty)."""
        self._finish_chunk(self._events)
        self._finish_chunk(self._bulk)
        self._events = _ChunkBuilder()
        self._bulk = _ChunkBuilder()

    def _finish_chunk(self, builder: _ChunkBuilder) -> None:
        """Compress and write a chunk and its message indexes in one write; index it."""
        if builder.messages == 0:
            return
        raw = bytes(builder.records)
        compressed = zstandard.compress(raw)
        chunk = Chunk(
            message_start_time=builder.start_time,
            message_end_time=builder.end_time,
            uncompressed_size=len(raw),
            uncompressed_crc=zlib.crc32(raw),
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
                uncompressed_size=len(raw),
            )
        )

    def finish(self) -> None:
        """Finish the chunks, then write the data end, the summary, the footer and the magic."""
        self._finish_chunks()
        self._emit_record(DataEnd(data_section_crc=self._data_crc or 0))
        summary_start = self._out.tell()
        summary = RecordBuilder()
        offsets: list[SummaryOffset] = []

        def group(opcode: Opcode, records: list[McapRecord]) -> None:
            begin = summary.count
            for record in records:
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
            message_start_time=self._start_time,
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
        crc = zlib.crc32(data)
        crc = zlib.crc32(struct.pack("<BQQQ", Opcode.FOOTER, 8 + 8 + 4, summary_start, summary_offset_start), crc)
        footer = RecordBuilder()
        Footer(summary_start=summary_start, summary_offset_start=summary_offset_start, summary_crc=crc).write(footer)
        self._out.write(data + footer.end() + MAGIC)
