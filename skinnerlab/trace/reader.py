"""Read an MCAP trace back into records, tolerating files cut short by a killed run.

A finished file is read through its index (fast); if that fails, a linear scan recovers every
record up to the damage and says so in a warning. Whatever the input, the only error raised is a
:class:`~skinnerlab.errors.TraceError` with a message for people, never a traceback.
"""

from __future__ import annotations

import gc
import io
import os
import stat
import struct
import zlib
from collections import Counter
from collections.abc import Callable, Iterator
from contextlib import contextmanager
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any, cast

from mcap.data_stream import ReadDataStream
from mcap.exceptions import McapError
from mcap.opcode import Opcode
from mcap.reader import make_reader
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
    Message,
    MessageIndex,
    Metadata,
    MetadataIndex,
    Schema,
    Statistics,
    SummaryOffset,
)
from mcap.stream_reader import breakup_chunk
from pydantic import ValidationError
from zstandard import ZstdError  # the compression library mcap itself uses; its errors are not McapErrors

from skinnerlab.errors import TraceError
from skinnerlab.records import (
    RECORD_TYPES,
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
from skinnerlab.trace.layout import MAGIC

__all__ = ["MAGIC", "Trace", "check_trace_file", "iter_records", "read_trace"]

_DAMAGE: tuple[type[BaseException], ...] = (
    McapError,
    struct.error,
    EOFError,
    ValueError,  # also UnicodeDecodeError and mcap's CRCValidationError
    KeyError,
    IndexError,
    OverflowError,
    MemoryError,
    ZstdError,
)
"""What parsing damaged MCAP bytes can raise."""

_FOOTER_SIZE = 1 + 8 + 8 + 8 + 4  # opcode, length, summary_start, summary_offset_start, summary_crc
_DATA_END_SIZE = 1 + 8 + 4  # opcode, length, data_section_crc

_BY_TOPIC: dict[str, Callable[[bytes], Record]] = {
    cls.topic: cls.__pydantic_validator__.validate_json for cls in RECORD_TYPES
}
"""Decoder of each topic: the record model's JSON validator (faster than json.loads + construct)."""


@dataclass
class Trace:
    """Everything in one trace file: its metadata, attachments and records, by kind, in file order.

    ``complete`` means a finished file that ends with a RunRecord; ``warnings`` say what was
    skipped or lost (a truncated file, unknown topics) in words for people.
    """

    path: Path
    metadata: dict[str, dict[str, str]]
    attachments: dict[str, bytes]
    steps: list[StepRecord] = field(default_factory=list)
    trials: list[TrialRecord] = field(default_factory=list)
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
    """The writer named in the MCAP header, e.g. ``skinnerlab 0.1.0``."""

    @property
    def run_metadata(self) -> dict[str, str]:
        """The ``run`` metadata record (protocol, seed, subject, devices_initial...), or ``{}``."""
        return self.metadata.get("run", {})


@dataclass
class _Scan:
    """The raw content of a file: messages still undecoded, and how the reading ended."""

    library: str = ""
    metadata: dict[str, dict[str, str]] = field(default_factory=dict)
    attachments: dict[str, bytes] = field(default_factory=dict)
    topics: set[str] = field(default_factory=set)
    messages: list[tuple[str | None, int, int, bytes]] = field(default_factory=list)
    """``(topic, log_time, sequence, payload)`` in file order."""
    mixed: bool = False
    """Some chunk holds steps and other records (the layout before steps had chunks of their own)."""
    finished: bool = False
    """The footer was reached: nothing was lost."""
    damage: str | None = None
    """Why reading stopped early: "truncated", or "damaged after byte N of M"."""
    checksum: bool = True
    """The summary and data-section checksums match."""


def read_trace(path: Path | str) -> Trace:
    """Read a whole trace; a damaged or truncated file gives what could be recovered, with a warning."""
    path = Path(path)
    scan, records, warnings = _load(path)
    trace = Trace(path=path, metadata=scan.metadata, attachments=scan.attachments, library=scan.library)
    by_kind: dict[type[Record], list[Any]] = {
        StepRecord: trace.steps,
        TrialRecord: trace.trials,
        StageRecord: trace.stages,
        PredictorRecord: trace.predictors,
        ReinforcerRecord: trace.reinforcers,
        MeasuresRecord: trace.measures,
        ComponentRecord: trace.components,
        TrainerRecord: trace.trainer,
    }
    for record in records:
        kind = by_kind.get(type(record))
        if kind is not None:
            kind.append(record)
        elif isinstance(record, RunRecord):
            trace.run = record
    trace.complete = scan.finished and trace.run is not None
    trace.warnings = warnings
    return trace


def iter_records(path: Path | str, *, warnings: list[str] | None = None) -> Iterator[Record]:
    """Every record of a trace in file order; warnings (truncation, skipped topics) go to ``warnings``."""
    _, records, found = _load(Path(path))
    if warnings is not None:
        warnings.extend(found)
    yield from records


def _load(path: Path) -> tuple[_Scan, list[Record], list[str]]:
    """Scan the file, check it is a skinnerlab trace, decode its messages and word the warnings."""
    data = _read_bytes(path)
    if len(data) < len(MAGIC) or not data.startswith(MAGIC):
        raise TraceError(f"{path} is not an MCAP trace file")
    with _gc_paused():
        try:
            scan = _scan_indexed(data)
        except _DAMAGE:
            scan = _scan_linear(data)
    if "run" not in scan.metadata and StepRecord.topic not in scan.topics:
        if scan.damage is not None:
            raise TraceError(f"{path} is a damaged MCAP file: no skinnerlab run could be recovered from it")
        raise TraceError(f"{path} is an MCAP file but not a skinnerlab trace (no 'run' metadata, no /step topic)")

    if not scan.mixed:  # steps and events in separate chunks: log time, then the order written
        scan.messages.sort(key=lambda message: (message[1], message[2]))
    records: list[Record] = []
    unknown: Counter[str] = Counter()
    undecodable: Counter[str] = Counter()
    with _gc_paused():
        for topic, _, _, payload in scan.messages:
            decode = _BY_TOPIC.get(topic) if topic is not None else None
            if decode is None:
                unknown[topic or "(no channel)"] += 1
                continue
            try:
                records.append(decode(payload))
            except (ValidationError, ValueError):
                undecodable[cast(str, topic)] += 1  # a topic: decode came from _BY_TOPIC

    warnings = []
    if scan.damage is not None:
        steps = [record.t for record in records if isinstance(record, StepRecord)]
        recovered = f"recovered {len(steps)} steps" + (f" up to step {steps[-1]}" if steps else "")
        if scan.damage == "truncated":
            warnings.append(f"trace is truncated (the run was killed?): {recovered}")
        else:
            warnings.append(f"trace is {scan.damage}: {recovered}")
    elif not scan.checksum:
        warnings.append(
            "trace failed its checksum (damaged on disk?): the records read passed their own checks,"
            " but metadata and attachments may be wrong"
        )
    for topic, count in unknown.items():
        warnings.append(f"skipped {count} message{'s' * (count != 1)} on unknown topic {topic}")
    for topic, count in undecodable.items():
        warnings.append(f"skipped {count} message{'s' * (count != 1)} on {topic} that could not be decoded")
    return scan, records, warnings


@contextmanager
def _gc_paused() -> Iterator[None]:
    """Pause the cyclic garbage collector: decoding makes many objects and no cycles, and the
    collector's repeated passes over them would triple the time it takes."""
    enabled = gc.isenabled()
    gc.disable()
    try:
        yield
    finally:
        if enabled:
            gc.enable()


def check_trace_file(path: Path) -> int:
    """The size of a regular file that starts with the MCAP magic, or a TraceError saying what it is instead.

    Reads only the first bytes: a FIFO, a device such as /dev/zero or a huge file of something else
    is refused without being read whole (or waited on).
    """
    try:
        info = path.stat()
        if stat.S_ISDIR(info.st_mode):
            raise TraceError(f"{path} is a directory, not a trace file")
        if not stat.S_ISREG(info.st_mode):
            raise TraceError(f"{path} is {file_kind(info.st_mode)}, not a trace file")
        with path.open("rb") as stream:
            start = stream.read(len(MAGIC))
            size = os.fstat(stream.fileno()).st_size
    except FileNotFoundError:
        raise TraceError(f"{path}: no such file") from None
    except OSError as error:
        raise TraceError(f"cannot read {path}: {error.strerror or error}") from None
    if start != MAGIC:
        raise TraceError(f"{path} is not an MCAP trace file")
    return size


def file_kind(mode: int) -> str:
    """What a file that is neither regular nor a directory is, in words."""
    if stat.S_ISFIFO(mode):
        return "a pipe (FIFO)"
    if stat.S_ISCHR(mode):
        return "a character device"
    if stat.S_ISBLK(mode):
        return "a block device"
    if stat.S_ISSOCK(mode):
        return "a socket"
    return "a special file"


def _read_bytes(path: Path) -> bytes:
    """The bytes of a trace file (checked first, see :func:`check_trace_file`), or a TraceError."""
    check_trace_file(path)
    try:
        return path.read_bytes()
    except OSError as error:
        raise TraceError(f"cannot read {path}: {error.strerror or error}") from None


def _scan_indexed(data: bytes) -> _Scan:
    """Read a finished file through its summary; raises one of ``_DAMAGE`` if anything is off."""
    if not _checksums_match(data):
        raise McapError("checksum mismatch")
    reader = make_reader(io.BytesIO(data), validate_crcs=True)
    summary = reader.get_summary()
    if summary is None:
        raise McapError("no summary")
    scan = _Scan(library=reader.get_header().library, finished=True)
    scan.metadata = {record.name: dict(record.metadata) for record in reader.iter_metadata()}
    scan.attachments = {record.name: record.data for record in reader.iter_attachments()}
    scan.topics = {channel.topic for channel in summary.channels.values()}
    steps = {channel.id for channel in summary.channels.values() if channel.topic == StepRecord.topic}
    scan.mixed = any(
        steps & index.message_index_offsets.keys() and index.message_index_offsets.keys() - steps
        for index in summary.chunk_indexes
    )
    scan.messages = [
        (channel.topic, message.log_time, message.sequence, message.data)
        for _, channel, message in reader.iter_messages(log_time_order=False)
    ]
    if summary.statistics is not None and summary.statistics.message_count != len(scan.messages):
        raise McapError("message count does not match the statistics")
    return scan


def _scan_linear(data: bytes) -> _Scan:
    """Read records one after the other up to the footer or the first damage, keeping what came before.

    Stricter than mcap's StreamReader, which skips records it does not know: here every record must
    fill exactly its stated length, and chunks and attachments must match their CRCs, so damage
    stops the scan instead of silently dropping records from the middle.
    """
    scan = _Scan()
    channels: dict[int, str] = {}
    size = len(data)
    position = len(MAGIC)  # the start of the first record not yet read whole
    try:
        while not scan.finished:
            if position + 9 > size:
                raise EOFError
            opcode = data[position]
            (length,) = struct.unpack_from("<Q", data, position + 1)
            end = position + 9 + length
            if end > size:
                raise EOFError
            body = data[position + 9 : end]
            record = _parse_record(opcode, body)
            items = breakup_chunk(record, validate_crc=True) if isinstance(record, Chunk) else (record,)
            topics_in_chunk = set()
            for item in items:
                if isinstance(item, Message):
                    topic = channels.get(item.channel_id)
                    topics_in_chunk.add(topic == StepRecord.topic)
                    scan.messages.append((topic, item.log_time, item.sequence, item.data))
                elif isinstance(item, Channel):
                    channels[item.id] = item.topic
                    scan.topics.add(item.topic)
                elif isinstance(item, Metadata):
                    scan.metadata[item.name] = dict(item.metadata)
                elif isinstance(item, Attachment):
                    scan.attachments[item.name] = item.data
                elif isinstance(item, Header):
                    scan.library = item.library
                elif isinstance(item, Footer):
                    if data[end:] != MAGIC:
                        raise McapError("no magic after the footer")
                    scan.finished = True
            scan.mixed = scan.mixed or len(topics_in_chunk) > 1
            position = end
    except _DAMAGE:
        ended = size > 2 * len(MAGIC) and data.endswith(MAGIC)  # a finished file, damaged since
        scan.damage = f"damaged after byte {position} of {size}" if ended else "truncated"
        return scan
    try:
        scan.checksum = _checksums_match(data)
    except _DAMAGE:
        scan.checksum = False
    return scan


def _parse_record(opcode: int, body: bytes) -> McapRecord:
    """One record from its body; unknown opcodes, leftover bytes and bad attachment CRCs are damage."""
    stream = ReadDataStream(io.BytesIO(body))
    if opcode == Opcode.MESSAGE:
        record: McapRecord = Message.read(stream, len(body))
    else:
        parse = _PARSERS.get(opcode)
        if parse is None:
            raise McapError(f"unknown record opcode {opcode:#x}")
        record = parse(stream)
    if stream.count != len(body):
        raise McapError(f"record of opcode {opcode:#x} is {len(body)} bytes long but holds {stream.count}")
    if opcode == Opcode.ATTACHMENT:
        (crc,) = struct.unpack_from("<I", body, len(body) - 4)
        if crc and zlib.crc32(body[:-4]) != crc:
            raise McapError("attachment CRC mismatch")
    return record


_PARSERS: dict[int, Callable[[ReadDataStream], McapRecord]] = {
    Opcode.HEADER: Header.read,
    Opcode.FOOTER: Footer.read,
    Opcode.SCHEMA: Schema.read,
    Opcode.CHANNEL: Channel.read,
    Opcode.CHUNK: Chunk.read,
    Opcode.MESSAGE_INDEX: MessageIndex.read,
    Opcode.CHUNK_INDEX: ChunkIndex.read,
    Opcode.ATTACHMENT: Attachment.read,
    Opcode.ATTACHMENT_INDEX: AttachmentIndex.read,
    Opcode.STATISTICS: Statistics.read,
    Opcode.METADATA: Metadata.read,
    Opcode.METADATA_INDEX: MetadataIndex.read,
    Opcode.SUMMARY_OFFSET: SummaryOffset.read,
    Opcode.DATA_END: DataEnd.read,
}
"""How to read each record MCAP defines (messages, which need their length, aside)."""


def _checksums_match(data: bytes) -> bool:
    """Check the footer's summary CRC and the data-section CRC (a zero CRC means none was written)."""
    footer_start = len(data) - len(MAGIC) - _FOOTER_SIZE
    if footer_start < len(MAGIC) or not data.endswith(MAGIC) or data[footer_start] != Opcode.FOOTER:
        raise McapError("no footer")
    summary_start, _, summary_crc = struct.unpack_from("<QQI", data, footer_start + 9)
    if summary_start > footer_start:
        raise McapError("summary start past the footer")
    if summary_crc and summary_start and zlib.crc32(data[summary_start : len(data) - len(MAGIC) - 4]) != summary_crc:
        return False
    data_end = (summary_start or footer_start) - _DATA_END_SIZE
    if data_end < len(MAGIC) or data[data_end] != Opcode.DATA_END:
        raise McapError("no data end record")
    (data_crc,) = struct.unpack_from("<I", data, data_end + 9)
    return not data_crc or zlib.crc32(data[:data_end]) == data_crc
