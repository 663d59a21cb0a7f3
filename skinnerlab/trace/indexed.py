"""Read a finished trace through its MCAP summary and chunk indexes, decoding only what is asked for.

:func:`open_trace` reads the footer, the summary, the metadata, the attachments and the event
chunks (trials, stages, predictors, reinforcers, the run's end: see :mod:`skinnerlab.trace.layout`),
and leaves the steps on disk: :class:`Steps` finds a range of steps, or a trial's, from the chunk
indexes' times and decompresses only those chunks, so the time and memory a command takes do not
grow with the length of the run. A file without a usable summary (truncated, damaged) is read
whole by :func:`~skinnerlab.trace.reader.read_trace` instead, with its warnings; damage found later,
in a chunk of steps, raises :class:`DamagedTraceError`, and :func:`with_trace` then does the same.

The lazy reader checks the summary's CRC and each chunk's as it reads it; the CRC of the whole
data section only for files up to :data:`CHECKED_BYTES` (it means reading every byte), as
:func:`~skinnerlab.trace.reader.read_trace` always does.
"""

from __future__ import annotations

import struct
import zlib
from collections import Counter
from collections.abc import Callable, Iterator, Sequence
from dataclasses import dataclass, field
from pathlib import Path
from typing import IO, Any, TypeVar, cast, overload

import zstandard  # the compression library mcap itself uses
from mcap.opcode import Opcode
from mcap.records import (
    Attachment,
    AttachmentIndex,
    Channel,
    ChunkIndex,
    Header,
    Metadata,
    MetadataIndex,
    Statistics,
)

from skinnerlab.errors import DamagedTraceError, TraceError
from skinnerlab.records import (
    PredictorRecord,
    Record,
    ReinforcerRecord,
    RunRecord,
    StageRecord,
    StepRecord,
    TrialRecord,
)
from skinnerlab.trace.layout import MAGIC
from skinnerlab.trace.reader import (
    _BY_TOPIC,
    _DAMAGE,
    _DATA_END_SIZE,
    _FOOTER_SIZE,
    Trace,
    _gc_paused,
    _parse_record,
    check_trace_file,
    read_trace,
)
from skinnerlab.trace.writer import NS_PER_STEP

__all__ = [
    "CHECKED_BYTES",
    "MAX_CHUNK_BYTES",
    "DamagedTraceError",
    "IndexedTrace",
    "Steps",
    "TraceLike",
    "open_trace",
    "with_trace",
]

MAX_CHUNK_BYTES = 64 * 1024 * 1024
"""The largest chunk (uncompressed) the lazy reader decompresses; skinnerlab writes 256 KiB chunks.
A larger one is taken for damage, and the file is read by the tolerant reader instead."""

CHECKED_BYTES = 16 * 1024 * 1024
"""A trace up to this size has its whole data section checked against its CRC when opened (a few
milliseconds), so that damage even to its metadata is noticed; a larger one is checked chunk by chunk
as it is read (the chunks', the summary's and the attachments' own CRCs), so that opening it does
not take time in proportion to its size. Damage outside them (the header, the metadata records) is
then not noticed: ``read_trace`` checks every byte."""

_MAX_HEADER_BYTES = 1024 * 1024
"""The largest header record believed: a header holds two short strings."""

# Named tuples of exception classes, not ``except (*_DAMAGE, ...)``, which mypy cannot read.
_DAMAGED_OR_UNREADABLE: tuple[type[BaseException], ...] = (*_DAMAGE, OSError)
_NO_USABLE_INDEX: tuple[type[BaseException], ...] = (*_DAMAGE, DamagedTraceError)

T = TypeVar("T")


@dataclass(frozen=True)
class _ChunkRef:
    """Where one chunk is, what it spans and which channels it holds (from its ChunkIndex)."""

    start: int
    end: int
    offset: int
    length: int
    channels: frozenset[int]


class _File:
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

    def messages(self, ref: _ChunkRef, channels: frozenset[int]) -> list[tuple[int, int, int, bytes]]:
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

    def _chunk_records(self, ref: _ChunkRef) -> bytes:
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

R = TypeVar("R", bound=Record)


class Records(Sequence[R]):
    """The records of one channel, left on disk: a sequence that decodes a chunk only when a record in it is wanted.

    ``t`` grows along the sequence (the writer refuses records that go back in time), so
    :meth:`between` and :meth:`last_between` read only the chunks that can hold the steps asked
    for; iterating reads every chunk once, one at a time, so memory stays bounded by a chunk.
    """

    _CACHED = 8
    """How many chunks' decoded records are kept."""

    def __init__(self, file: _File, chunks: list[_ChunkRef], channel: int, count: int, kind: type[R]) -> None:
        self._file = file
        self._chunks = chunks
        self._channel = frozenset({channel})
        self._count = count
        self._decode = cast("Callable[[bytes], R]", _BY_TOPIC[kind.topic])
        self._cache: dict[int, list[R]] = {}
        self.decoded = 0
        """How many chunks this sequence has decoded so far."""

    def __len__(self) -> int:
        return self._count

    def _chunk(self, number: int) -> list[R]:
        """Every record of chunk ``number`` on the channel, decoded; the last few chunks are kept."""
        records = self._cache.get(number)
        if records is None:
            messages = self._file.messages(self._chunks[number], self._channel)
            messages.sort(key=lambda message: (message[1], message[2]))
            try:
                with _gc_paused():
                    records = [self._decode(payload) for _, _, _, payload in messages]
            except ValueError:
                raise DamagedTraceError(f"{self._file.path}: a record could not be decoded") from None
            if len(self._cache) >= self._CACHED:
                self._cache.pop(next(iter(self._cache)))
            self._cache[number] = records
            self.decoded += 1
        return records

    @overload
    def __getitem__(self, index: int) -> R: ...

    @overload
    def __getitem__(self, index: slice) -> list[R]: ...

    def __getitem__(self, index: int | slice) -> R | list[R]:
        if isinstance(index, slice):
            return list(self)[index]
        if not -self._count <= index < self._count:
            raise IndexError("record index out of range")
        if index < 0:
            for number in reversed(range(len(self._chunks))):
                records = self._chunk(number)
                if -index <= len(records):
                    return records[index]
                index += len(records)
        else:
            for number in range(len(self._chunks)):
                records = self._chunk(number)
                if index < len(records):
                    return records[index]
                index -= len(records)
        raise DamagedTraceError(f"{self._file.path}: fewer records in the chunks than the statistics say")

    def __iter__(self) -> Iterator[R]:
        for number in range(len(self._chunks)):
            yield from self._chunk(number)

    def _overlapping(self, first: int, last: int) -> range:
        """The chunks holding records whose t may fall in [first, last]."""
        low, high = first * NS_PER_STEP, last * NS_PER_STEP
        numbers = [n for n, ref in enumerate(self._chunks) if ref.start <= high and ref.end >= low]
        return range(numbers[0], numbers[-1] + 1) if numbers else range(0)

    def between(self, first: int, last: int) -> list[R]:
        """The records with ``first <= t <= last``, reading only the chunks that hold them."""
        return [
            record for n in self._overlapping(first, last) for record in self._chunk(n) if first <= record.t <= last
        ]

    def iter_between(self, first: int, last: int) -> Iterator[R]:
        """The records with ``first <= t <= last``, one chunk at a time (for long stretches)."""
        for number in self._overlapping(first, last):
            for record in self._chunk(number):
                if first <= record.t <= last:
                    yield record

    def last_between(self, first: int, last: int, count: int, keep: Callable[[R], bool]) -> list[R]:
        """The last ``count`` records with ``first <= t <= last`` for which ``keep`` holds, in order,
        reading chunks backwards from ``last`` only until there are enough."""
        found: list[R] = []
        for number in reversed(self._overlapping(first, last)):
            found[:0] = [record for record in self._chunk(number) if first <= record.t <= last and keep(record)]
            if len(found) >= count:
                break
        return found[-count:] if count else []

    def find(self, key: Callable[[R], int], value: int) -> R | None:
        """The first record whose ``key`` is ``value``, for a key that never decreases along the
        records (a trial's number): a binary search over the chunks, then a look in one or two."""
        low, high = 0, len(self._chunks)
        while low < high:  # the first chunk whose last record's key reaches value
            middle = (low + high) // 2
            records = self._chunk(middle)
            if records and key(records[-1]) < value:
                low = middle + 1
            else:
                high = middle
        for number in range(low, min(low + 2, len(self._chunks))):
            for record in self._chunk(number):
                if key(record) == value:
                    return record
                if key(record) > value:
                    return None
        return None

    @property
    def chunks_read(self) -> int:
        """How many chunks of the file have been decompressed so far (of steps and events alike)."""
        return self._file.chunks_read


class Steps(Records[StepRecord]):
    """The trace's steps, left on disk (see :class:`Records`), and the steps of a trial."""

    def __init__(self, file: _File, chunks: list[_ChunkRef], channel: int, count: int) -> None:
        super().__init__(file, chunks, channel, count, StepRecord)

    def of_trial(self, trial: int, *, around: tuple[int, int] | None = None) -> list[StepRecord]:
        """The steps of trial ``trial`` (with the inter-trial steps before it).

        ``around`` is where they should be, ``(first, last)`` steps (from the trial's record); the
        search reads the chunks there and goes on into the neighbours while the trial goes on. With
        no hint every chunk is read, one at a time.
        """
        if not self._chunks:
            return []
        numbers = self._overlapping(*around) if around is not None else range(0)
        if not numbers:
            return [step for step in self if step.trial == trial]
        low, high = numbers.start, numbers.stop - 1
        while low > 0 and self._chunk(low) and self._chunk(low)[0].trial == trial:
            low -= 1
        while high < len(self._chunks) - 1 and self._chunk(high) and self._chunk(high)[-1].trial == trial:
            high += 1
        return [step for n in range(low, high + 1) for step in self._chunk(n) if step.trial == trial]


@dataclass
class IndexedTrace:
    """A finished trace opened through its index: like :class:`~skinnerlab.trace.reader.Trace`, but
    ``steps`` and ``trials`` are :class:`Records` left on disk; the other records (stages,
    predictors, reinforcers, the run's end) are read whole when it is opened."""

    path: Path
    metadata: dict[str, dict[str, str]]
    attachments: dict[str, bytes]
    steps: Steps
    trials: Records[TrialRecord]
    stages: list[StageRecord] = field(default_factory=list)
    predictors: list[PredictorRecord] = field(default_factory=list)
    reinforcers: list[ReinforcerRecord] = field(default_factory=list)
    run: RunRecord | None = None
    complete: bool = False
    warnings: list[str] = field(default_factory=list)
    library: str = ""

    @property
    def run_metadata(self) -> dict[str, str]:
        """The ``run`` metadata record (protocol, seed, subject, devices_initial...), or ``{}``."""
        return self.metadata.get("run", {})

    @property
    def chunks_read(self) -> int:
        """How many chunks have been decompressed since it was opened."""
        return self.steps.chunks_read

    def close(self) -> None:
        """Close the file (it is reopened if more is read)."""
        self.steps._file.close()


TraceLike = Trace | IndexedTrace
"""What the table functions take: a trace read whole, or one opened through its index."""


def open_trace(path: Path | str) -> TraceLike:
    """Open a trace through its index; a file without a usable one is read whole, with warnings."""
    path = Path(path)
    size = check_trace_file(path)
    try:
        trace = _open_indexed(path, size)
    except _NO_USABLE_INDEX:
        return read_trace(path)
    return trace


def with_trace(
    path: Path | str, compute: Callable[[TraceLike], T], *, report: Callable[[list[str]], None] | None = None
) -> tuple[T, TraceLike]:
    """``compute`` on the trace opened through its index, or on the whole file read (with warnings) if
    a damaged chunk turns up on the way; the result and the trace it came from.

    ``report`` gets the warnings of the trace before ``compute`` runs on it, so that they are seen
    even when ``compute`` then fails (no such trial in what could be recovered, say).
    """
    trace = open_trace(path)
    try:
        if report is not None and trace.warnings:
            report(trace.warnings)
        return compute(trace), trace
    except DamagedTraceError:
        trace = read_trace(path)
        if report is not None and trace.warnings:
            report(trace.warnings)
        return compute(trace), trace
    finally:
        if isinstance(trace, IndexedTrace):
            trace.close()


_EAGER = frozenset(cls.topic for cls in (StageRecord, PredictorRecord, ReinforcerRecord, RunRecord))
"""The topics read whole when a trace is opened (steps and trials are read when asked for)."""


def _open_indexed(path: Path, size: int) -> IndexedTrace:
    """Read the summary, metadata, attachments and events; raise one of ``_DAMAGE`` or DamagedTraceError if off."""
    file = _File(path, size)
    try:
        return _read_index(file)
    except BaseException:
        file.close()
        raise


def _check_data_crc(file: _File, summary_start: int) -> None:
    """Check the data section against the CRC in its DataEnd record (zero: none was written)."""
    data_end = summary_start - _DATA_END_SIZE
    record = file.read(data_end, _DATA_END_SIZE)
    if data_end < len(MAGIC) or record[0] != Opcode.DATA_END:
        raise DamagedTraceError("no data end record")
    (expected,) = struct.unpack_from("<I", record, 9)
    crc = 0
    for start in range(0, data_end, 1024 * 1024):
        crc = zlib.crc32(file.read(start, min(1024 * 1024, data_end - start)), crc)
    if expected and crc != expected:
        raise DamagedTraceError("data section CRC mismatch")


def _read_index(file: _File) -> IndexedTrace:
    """The work of :func:`_open_indexed`."""
    path, size = file.path, file.size
    footer_start = size - len(MAGIC) - _FOOTER_SIZE
    if footer_start < len(MAGIC):
        raise DamagedTraceError("too short for a footer")
    tail = file.read(footer_start, _FOOTER_SIZE + len(MAGIC))
    if tail[-len(MAGIC) :] != MAGIC or tail[0] != Opcode.FOOTER:
        raise DamagedTraceError("no footer")
    summary_start, _, summary_crc = struct.unpack_from("<QQI", tail, 9)
    if not len(MAGIC) < summary_start <= footer_start:
        raise DamagedTraceError("no summary")
    summary = file.read(summary_start, footer_start - summary_start)
    if summary_crc and zlib.crc32(tail[: -4 - len(MAGIC)], zlib.crc32(summary)) != summary_crc:
        raise DamagedTraceError("summary CRC mismatch")
    if size <= CHECKED_BYTES:
        _check_data_crc(file, summary_start)
    channels: dict[int, Channel] = {}
    chunk_indexes: list[ChunkIndex] = []
    attachment_indexes: list[AttachmentIndex] = []
    metadata_indexes: list[MetadataIndex] = []
    statistics: Statistics | None = None
    position = 0
    while position < len(summary):
        opcode = summary[position]
        (length,) = struct.unpack_from("<Q", summary, position + 1)
        end = position + 9 + length
        if end > len(summary):
            raise DamagedTraceError("summary record past its end")
        record = _parse_record(opcode, summary[position + 9 : end])
        if isinstance(record, Channel):
            channels[record.id] = record
        elif isinstance(record, ChunkIndex):
            chunk_indexes.append(record)
        elif isinstance(record, AttachmentIndex):
            attachment_indexes.append(record)
        elif isinstance(record, MetadataIndex):
            metadata_indexes.append(record)
        elif isinstance(record, Statistics):
            statistics = record
        position = end
    if statistics is None:
        raise DamagedTraceError("no statistics")

    head = file.read(len(MAGIC), min(9, size - len(MAGIC)))
    (header_length,) = struct.unpack_from("<Q", head, 1)
    if head[0] != Opcode.HEADER or header_length > _MAX_HEADER_BYTES:
        raise DamagedTraceError("no header")
    header = file.record(len(MAGIC), 9 + header_length, Opcode.HEADER)
    metadata: dict[str, dict[str, str]] = {}
    for index in metadata_indexes:
        item = file.record(index.offset, index.length, Opcode.METADATA)
        assert isinstance(item, Metadata)
        metadata[item.name] = dict(item.metadata)
    attachments: dict[str, bytes] = {}
    for entry in attachment_indexes:
        item = file.record(entry.offset, entry.length, Opcode.ATTACHMENT)
        assert isinstance(item, Attachment)
        attachments[item.name] = item.data
    assert isinstance(header, Header)

    by_topic = {channel.topic: channel.id for channel in channels.values()}
    if "run" not in metadata and StepRecord.topic not in by_topic:
        raise TraceError(f"{path} is an MCAP file but not a skinnerlab trace (no 'run' metadata, no /step topic)")
    step_channel = by_topic.get(StepRecord.topic, 0)
    refs = sorted(
        (
            _ChunkRef(
                index.message_start_time,
                index.message_end_time,
                index.chunk_start_offset,
                index.chunk_length,
                frozenset(index.message_index_offsets),
            )
            for index in chunk_indexes
        ),
        key=lambda ref: (ref.start, ref.offset),
    )
    eager = frozenset(channel.id for channel in channels.values() if channel.topic in _EAGER)
    messages = [message for ref in refs if ref.channels & eager for message in file.messages(ref, eager)]
    messages.sort(key=lambda message: (message[1], message[2]))
    counts = statistics.channel_message_counts
    steps = Steps(
        file, [ref for ref in refs if step_channel in ref.channels], step_channel, counts.get(step_channel, 0)
    )
    trial_channel = by_topic.get(TrialRecord.topic, 0)
    trials = Records(
        file,
        [ref for ref in refs if trial_channel in ref.channels],
        trial_channel,
        counts.get(trial_channel, 0),
        TrialRecord,
    )
    trace = IndexedTrace(
        path=path, metadata=metadata, attachments=attachments, steps=steps, trials=trials, library=header.library
    )
    lists: dict[type[Record], list[Any]] = {
        StageRecord: trace.stages,
        PredictorRecord: trace.predictors,
        ReinforcerRecord: trace.reinforcers,
    }
    topics = {channel.id: channel.topic for channel in channels.values()}
    with _gc_paused():
        for channel, _, _, payload in messages:
            decoded = _BY_TOPIC[topics[channel]](payload)
            kind = lists.get(type(decoded))
            if kind is not None:
                kind.append(decoded)
            else:  # the one eager kind without a list
                trace.run = cast(RunRecord, decoded)
    found = Counter(message[0] for message in messages)
    if any(found[channel] != counts.get(channel, 0) for channel in eager):
        raise DamagedTraceError("message counts do not match the statistics")
    unknown = {channel.topic for channel in channels.values() if channel.topic not in _BY_TOPIC}
    if unknown:  # the tolerant reader words these warnings
        raise DamagedTraceError("unknown topics")
    trace.complete = trace.run is not None
    return trace
