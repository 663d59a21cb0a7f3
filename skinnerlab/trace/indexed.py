"""Read a finished trace through its MCAP summary and chunk indexes, decoding only what is asked for.

:func:`open_trace` reads the footer, the summary, the metadata, the attachments and the event
chunks (trials, stages, predictors, reinforcers, the run's end: see :mod:`skinnerlab.trace.layout`),
and leaves the steps on disk: :class:`~skinnerlab.trace.stored_records.Steps` finds a range of
steps, or a trial's, from the chunk indexes' times and decompresses only those chunks
(:mod:`~skinnerlab.trace.chunks` reads them), so the time and memory a command takes do not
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
from collections.abc import Callable
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any, TypeVar, cast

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
    ComponentRecord,
    MeasuresRecord,
    PredictorRecord,
    Record,
    ReinforcerRecord,
    RunRecord,
    StageRecord,
    StepRecord,
    TrainerRecord,
    TrialRecord,
)
from skinnerlab.trace.chunks import MAX_CHUNK_BYTES, ChunkFile, ChunkRef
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
from skinnerlab.trace.stored_records import Records, Steps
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

CHECKED_BYTES = 16 * 1024 * 1024
"""A trace up to this size has its whole data section checked against its CRC when opened (a few
milliseconds), so that damage even to its metadata is noticed; a larger one is checked chunk by chunk
as it is read (the chunks', the summary's and the attachments' own CRCs), so that opening it does
not take time in proportion to its size. Damage outside them (the header, the metadata records) is
then not noticed: ``read_trace`` checks every byte."""

_MAX_HEADER_BYTES = 1024 * 1024
"""The largest header record believed: a header holds two short strings."""

# A named tuple of exception classes, not ``except (*_DAMAGE, ...)``, which mypy cannot read.
_NO_USABLE_INDEX: tuple[type[BaseException], ...] = (*_DAMAGE, DamagedTraceError)

T = TypeVar("T")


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
    measures: list[MeasuresRecord] = field(default_factory=list)
    """Each ended stage's response measures (one per StageRecord, just before it)."""
    components: list[ComponentRecord] = field(default_factory=list)
    """The schedule components in force, each from its ``t`` on."""
    trainer: list[TrainerRecord] = field(default_factory=list)
    """What a human trainer did (``skinnerlab train``), each just before its step."""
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


_EAGER = frozenset(
    cls.topic
    for cls in (
        StageRecord,
        PredictorRecord,
        ReinforcerRecord,
        MeasuresRecord,
        ComponentRecord,
        TrainerRecord,
        RunRecord,
    )
)
"""The topics read whole when a trace is opened (steps and trials are read when asked for)."""


def _open_indexed(path: Path, size: int) -> IndexedTrace:
    """Read the summary, metadata, attachments and events; raise one of ``_DAMAGE`` or DamagedTraceError if off."""
    file = ChunkFile(path, size)
    try:
        return _read_index(file)
    except BaseException:
        file.close()
        raise


def _check_data_crc(file: ChunkFile, summary_start: int) -> None:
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


def _read_index(file: ChunkFile) -> IndexedTrace:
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
            ChunkRef(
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
        file,
        [ref for ref in refs if step_channel in ref.channels],
        step_channel,
        counts.get(step_channel, 0),
        _ns_per_step(path, metadata),
    )
    trial_channel = by_topic.get(TrialRecord.topic, 0)
    trials = Records(
        file,
        [ref for ref in refs if trial_channel in ref.channels],
        trial_channel,
        counts.get(trial_channel, 0),
        TrialRecord,
        _ns_per_step(path, metadata),
    )
    trace = IndexedTrace(
        path=path, metadata=metadata, attachments=attachments, steps=steps, trials=trials, library=header.library
    )
    lists: dict[type[Record], list[Any]] = {
        StageRecord: trace.stages,
        PredictorRecord: trace.predictors,
        ReinforcerRecord: trace.reinforcers,
        MeasuresRecord: trace.measures,
        ComponentRecord: trace.components,
        TrainerRecord: trace.trainer,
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


def _ns_per_step(path: Path, metadata: dict[str, dict[str, str]]) -> int:
    """The log time of one step in the trace (its ``run`` metadata's ``step_ns``; one second if absent)."""
    text = metadata.get("run", {}).get("step_ns")
    if text is None:
        return NS_PER_STEP
    if not (text.isascii() and text.isdigit()) or int(text) <= 0 or len(text) > 30:
        raise DamagedTraceError(f"{path}: the run metadata's step_ns is not a positive whole number: {text[:40]!r}")
    return int(text)
