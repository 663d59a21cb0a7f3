"""Write a run's records to an MCAP trace: one JSON channel (with its JSON Schema) per record type.

The file is self-describing for Foxglove and the ``mcap`` CLI, and deterministic: the same records
and metadata give the same bytes (no wall-clock anywhere; one simulated step is one second of log
time). Metadata and attachments are written first, outside chunks, so they survive a crash. Steps
and the other records go in separate chunks (see :mod:`skinnerlab.trace.layout`), and each
message's ``sequence`` is its place in the order written, so readers can restore that order.
"""

from __future__ import annotations

import functools
import json
from collections.abc import Callable, Mapping, Sequence
from pathlib import Path
from types import TracebackType
from typing import IO, cast

import orjson
from mcap.well_known import MessageEncoding, SchemaEncoding

from skinnerlab.errors import TraceError
from skinnerlab.records import RECORD_TYPES, Record, StepRecord, TrainerRecord
from skinnerlab.trace.encoding import encoder, plain
from skinnerlab.trace.layout import SEQUENCE_MODULUS, SplitWriter

__all__ = ["NS_PER_STEP", "ON_FIRST_USE", "SCHEMA_PREFIX", "TraceWriter", "library_name", "schema_bytes"]

NS_PER_STEP = 1_000_000_000
"""Log time of step ``t`` is ``t * NS_PER_STEP`` nanoseconds by default: one simulated step is one second.
A protocol's ``step:`` sets another length (``step: 100ms``), which the trace's ``run`` metadata records
as ``step_ns``, so that any MCAP viewer's time axis is the protocol's."""


_Channel = tuple[Callable[[Record], bytes] | None, Callable[[int, bytes, int, int], None]]
"""A record type's encoder (None: orjson's bytes of its ``__dict__``) and its channel's appender."""
_dumps, _REFUSED = orjson.dumps, orjson.JSONEncodeError

SCHEMA_PREFIX = "skinnerlab."
"""Schema names are ``skinnerlab.<RecordClass>``."""

ON_FIRST_USE: frozenset[type[Record]] = frozenset({TrainerRecord})
"""Record types whose schema and channel are registered when the first such record is written, not
up front: a run without a human trainer has no ``/trainer`` channel, so its trace is the same bytes
as before the trainer's records existed."""


def library_name() -> str:
    """The MCAP header's library string, ``skinnerlab <version>``."""
    from skinnerlab import __version__  # deferred: skinnerlab/__init__ may import this package one day

    return f"skinnerlab {__version__}"


@functools.cache
def schema_bytes(cls: type[Record]) -> bytes:
    """The JSON Schema of a record type as deterministic bytes (sorted keys, compact).

    Made once per record type and process: pydantic builds the schema afresh on every call, and the
    schemas of one trace took about 20 ms, a tenth of a magazine run, for the same bytes every time.
    """
    return json.dumps(cls.model_json_schema(), sort_keys=True, separators=(",", ":")).encode()


class TraceWriter:
    """Append records to a new MCAP trace; use as a context manager (``close()`` finishes the file).

    ``metadata`` maps a record name to string key/values (the engine writes ``run`` with protocol,
    seed, subject and ``devices_initial``); ``attachments`` are ``(name, media_type, data)``.
    Records must come in nondecreasing ``t``. Without ``overwrite`` an existing file is an error.
    ``count`` is the number of records written so far.
    """

    def __init__(
        self,
        path: Path,
        *,
        metadata: Mapping[str, Mapping[str, str]],
        attachments: Sequence[tuple[str, str, bytes]] = (),
        overwrite: bool = False,
        chunk_size: int = 256 * 1024,
        ns_per_step: int = NS_PER_STEP,
    ) -> None:
        self.path = Path(path)
        self._ns_per_step = ns_per_step
        _check_metadata(metadata)
        self._stream = _open(self.path, overwrite)
        self._closed = False
        try:
            self._writer = SplitWriter(
                cast("IO[bytes]", self._stream),
                chunk_size=chunk_size,
                bulk_topics={StepRecord.topic},
                data_crc=True,  # lets the reader notice damaged metadata or attachments
            )
            self._writer.start(profile="", library=library_name())
            for name in sorted(metadata):
                values = metadata[name]
                self._writer.add_metadata(name, {key: values[key] for key in sorted(values)})
            for name, media_type, data in attachments:
                self._writer.add_attachment(create_time=0, log_time=0, name=name, media_type=media_type, data=data)
            self._channels: dict[type[Record], _Channel] = {}
            for cls in RECORD_TYPES:
                if cls not in ON_FIRST_USE:
                    self._register(cls)
        except BaseException:
            self._stream.close()
            raise
        self._last_t = 0
        self.count = 0

    def write(self, record: Record) -> None:
        """Append one record at log time ``record.t`` steps (of ``ns_per_step``); ``t`` must not go backwards."""
        known = self._channels.get(type(record))  # none once closed: close() empties it
        encode, append = self._first_of_its_type(record) if known is None else known
        t = record.t
        if t < self._last_t:  # and so a negative t, since the first record's bound is 0
            raise self._backwards(record)
        self._last_t = t
        ns = t * self._ns_per_step
        if encode is None:  # orjson writes it (plain(); the hot path: a call less than encode's)
            try:
                data = _dumps(record.__dict__)
            except _REFUSED:
                data = encoder(type(record))(record)  # which falls back to pydantic
        else:
            data = encode(record)
        append(ns, data, ns, self.count % SEQUENCE_MODULUS)  # log time, data, publish time, sequence
        self.count += 1

    def _first_of_its_type(self, record: Record) -> _Channel:
        """The channel and encoder of a record type written on first use (:data:`ON_FIRST_USE`),
        registered now; an error for a closed trace or a type that is not a record of the trace."""
        if self._closed:
            raise ValueError(f"{self.path}: the trace is closed")
        cls = type(record)
        if cls not in ON_FIRST_USE:
            raise TypeError(f"not a record type of the trace: {cls.__name__}")
        return self._register(cls)

    def _backwards(self, record: Record) -> ValueError:
        """The error for a record whose ``t`` is negative or before the last record's."""
        name, t = type(record).__name__, record.t
        if t < 0:
            return ValueError(f"a record's t cannot be negative: {name} at t={t}")
        return ValueError(f"records must come in nondecreasing t: {name} at t={t} after t={self._last_t}")

    def _register(self, cls: type[Record]) -> _Channel:
        """Register the schema and channel of a record type; its encoder (None: orjson's bytes of its
        ``__dict__``) and the function that appends its messages to the file's chunks."""
        schema_id = self._writer.register_schema(
            name=SCHEMA_PREFIX + cls.__name__, encoding=SchemaEncoding.JSONSchema, data=schema_bytes(cls)
        )
        channel = self._writer.register_channel(
            topic=cls.topic, message_encoding=MessageEncoding.JSON, schema_id=schema_id
        )
        known = self._channels[cls] = (None if plain(cls) else encoder(cls), self._writer.appender(channel))
        return known

    def write_all(self, records: Sequence[Record]) -> None:
        """Append several records in order."""
        for record in records:
            self.write(record)

    def close(self) -> None:
        """Write the summary and footer and close the file; calling it again does nothing."""
        if self._closed:
            return
        self._closed = True
        self._channels = {}  # write() then finds no channel, and says the trace is closed
        try:
            self._writer.finish()
        finally:
            self._stream.close()

    @property
    def closed(self) -> bool:
        """Whether ``close()`` has been called."""
        return self._closed

    def __enter__(self) -> TraceWriter:
        return self

    def __exit__(
        self, exc_type: type[BaseException] | None, exc: BaseException | None, traceback: TracebackType | None
    ) -> None:
        # Finish the file even when the run failed: it is then readable, just not complete.
        self.close()


def _check_metadata(metadata: Mapping[str, Mapping[str, str]]) -> None:
    """Reject metadata that MCAP cannot store: every name, key and value must be a string."""
    for name, values in metadata.items():
        if not isinstance(name, str):
            raise TypeError(f"metadata names must be strings, not {name!r}")
        for key, value in values.items():
            if not isinstance(key, str) or not isinstance(value, str):
                raise TypeError(
                    f"metadata {name!r}: keys and values must be strings (JSON-encode the rest), not {key!r}: {value!r}"
                )


class _DirectFile:
    """An unbuffered binary file that is not a ``RawIOBase``, so ``mcap.Writer`` does not buffer it.

    The writer hands over whole records (header, metadata, a finished chunk with its indexes), so
    each reaches the operating system at once: a killed run loses at most the chunk being built.
    """

    def __init__(self, raw: IO[bytes]) -> None:
        self._raw = raw

    def write(self, data: bytes) -> int:
        """Write all of ``data`` (a raw write may take only part of it)."""
        view = memoryview(data)
        while view:
            written = self._raw.write(view)
            view = view[written or 0 :]
        return len(data)

    def tell(self) -> int:
        """The current position in the file."""
        return self._raw.tell()

    def flush(self) -> None:
        """Nothing is buffered here; kept for the file protocol."""

    def close(self) -> None:
        """Close the file."""
        self._raw.close()


def _open(path: Path, overwrite: bool) -> _DirectFile:
    """Open ``path`` for writing, creating its directory; exclusively unless ``overwrite``.

    Only a file this writer wrote is ever overwritten (see :mod:`skinnerlab.trace.ownership`); any
    other file, a link, a directory or a device is refused whatever ``overwrite`` says.
    """
    from skinnerlab.outputs import check_output  # needed only when a file is opened
    from skinnerlab.trace.ownership import written_by_skinnerlab

    check_output(path, force=overwrite, what="an MCAP trace", ours=written_by_skinnerlab, error=TraceError)
    try:
        path.parent.mkdir(parents=True, exist_ok=True)
        return _DirectFile(path.open("wb" if overwrite else "xb", buffering=0))
    except FileExistsError:
        raise TraceError(f"{path} already exists; pass --force to overwrite it or choose another --out") from None
    except IsADirectoryError:
        raise TraceError(f"{path} is a directory") from None
    except OSError as error:
        raise TraceError(f"cannot write {path}: {error.strerror or error}") from None
