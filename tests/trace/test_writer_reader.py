"""TraceWriter and read_trace: every record type round-trips, files are deterministic and Foxglove-ready."""

from __future__ import annotations

import json
import time
from pathlib import Path

import pytest
from mcap.reader import make_reader
from mcap.records import Attachment, Chunk, Metadata
from mcap.stream_reader import StreamReader
from mcap.writer import Writer

from skinnerlab import __version__
from skinnerlab.errors import TraceError
from skinnerlab.records import (
    RECORD_TYPES,
    PredictorRecord,
    Record,
    ReinforcerRecord,
    RunRecord,
    StageRecord,
    StepRecord,
    TrainerRecord,
    TrialRecord,
)
from skinnerlab.trace import TraceWriter, iter_records, read_trace

DEVICES = {"switch1": "retracted", "switch2": "retracted", "light": "off", "pump": "off"}
METADATA = {
    "run": {"protocol": "dmts", "seed": "7", "subject": "skinnerbot", "devices_initial": json.dumps(DEVICES)},
    "versions": {"skinnerlab": __version__, "python": "3.11"},
}
ATTACHMENTS = [("protocol.yaml", "application/yaml", b"name: dmts\nstages: []\n"), ("empty.bin", "", b"")]


def step(t: int, **changes: object) -> StepRecord:
    """A plausible StepRecord at step ``t``; keyword arguments replace fields."""
    fields: dict[str, object] = {
        "t": t,
        "stage": "dmts",
        "trial": 1 + t // 10,
        "phase": "sample" if t % 10 else None,
        "internal": ["NOT(reinforced)"],
        "percepts": ["SEE(light)", "AT(port-loc)"],
        "available": ["GOTO(sw1-loc)", "POKE(poke-port)"],
        "action": "POKE(poke-port)",
        "predictor": 299 if t % 3 else None,
        "requested_by": 211 if t % 5 == 0 else None,
        "devices": {**DEVICES, "light": "on" if t % 2 else "off"},
        "received": ["water"] if t % 7 == 0 else [],
    }
    fields.update(changes)
    return StepRecord.model_validate(fields)


def every_record_type() -> list[Record]:
    """At least one record of each type, with non-default values, in nondecreasing t."""
    return [
        PredictorRecord(
            t=0, event="created", id=1, text="RECEIVE(water) ← HEAR(pump)", consequent="RECEIVE(water)", reason="new"
        ),
        step(0, phase=None, action=None, internal=[], predictor=None, requested_by=None),
        step(1),
        ReinforcerRecord(t=1, event="acquired", reinforcer="HEAR(pump)", level=1, reason="predicts water"),
        step(2, percepts=["AT(ß-corner)", 'SEE("odd" \\ name)']),
        TrainerRecord(t=2, action="set", arguments=["light", "on"]),
        TrialRecord(
            t=2, stage="dmts", trial=1, index=1, start=0, outcome="correct", choice="switch1", variables={"s": "1"}
        ),
        PredictorRecord(
            t=3,
            event="snapshot",
            id=1,
            text="RECEIVE(water) ← HEAR(pump)",
            consequent="RECEIVE(water)",
            applications=10,
            successes=9,
            merit=0.9,
            demerit=0.125,
        ),
        TrialRecord(t=3, stage="dmts", trial=2, index=2, start=3, outcome=None, correction=True),
        StageRecord(
            t=3,
            stage="dmts",
            index=0,
            start=0,
            reason="criterion",
            trials=2,
            steps=4,
            reinforcers=1,
            correct=1,
            incorrect=0,
            omissions=0,
        ),
        PredictorRecord(t=3, event="deleted", id=1, text="x", consequent="y", reason="demerit"),
        ReinforcerRecord(t=3, event="reset", reinforcer="HEAR(pump)"),
        RunRecord(t=3, reason="completed", steps=4, stages_completed=1),
    ]


def write(path: Path, records: list[Record], **options: object) -> Path:
    """Write ``records`` to a trace at ``path`` with the test metadata and attachments."""
    options.setdefault("metadata", METADATA)
    options.setdefault("attachments", ATTACHMENTS)
    with TraceWriter(path, **options) as writer:  # type: ignore[arg-type]
        for record in records:
            writer.write(record)
    return path


def test_every_record_type_round_trips(tmp_path: Path) -> None:
    records = every_record_type()
    path = write(tmp_path / "run.mcap", records)
    assert list(iter_records(path)) == records
    trace = read_trace(path)
    assert trace.steps == [r for r in records if isinstance(r, StepRecord)]
    assert trace.trials == [r for r in records if isinstance(r, TrialRecord)]
    assert trace.stages == [r for r in records if isinstance(r, StageRecord)]
    assert trace.predictors == [r for r in records if isinstance(r, PredictorRecord)]
    assert trace.reinforcers == [r for r in records if isinstance(r, ReinforcerRecord)]
    assert trace.run == records[-1]
    assert trace.complete
    assert trace.warnings == []
    assert trace.library == f"skinnerlab {__version__}"


def test_metadata_and_attachments_round_trip(tmp_path: Path) -> None:
    trace = read_trace(write(tmp_path / "run.mcap", [step(0)]))
    assert trace.metadata == METADATA
    assert trace.attachments == {name: data for name, _, data in ATTACHMENTS}
    assert trace.run_metadata["seed"] == "7"
    assert not trace.complete  # no RunRecord: the run did not say it ended


def test_identical_input_gives_identical_bytes(tmp_path: Path) -> None:
    records = [step(t) for t in range(500)] + every_record_type()[-1:]
    records[-1] = RunRecord(t=499, reason="completed", steps=500, stages_completed=0)
    first = write(tmp_path / "a.mcap", records, chunk_size=4096)
    # The same metadata built in another order: the file must not depend on dict order.
    shuffled = {name: dict(reversed(values.items())) for name, values in reversed(METADATA.items())}
    second = write(tmp_path / "b.mcap", records, chunk_size=4096, metadata=shuffled)
    assert first.read_bytes() == second.read_bytes()
    time.sleep(0.01)  # and no wall-clock time is in it
    third = write(tmp_path / "c.mcap", records, chunk_size=4096)
    assert third.read_bytes() == first.read_bytes()


def test_existing_file_is_not_overwritten_without_overwrite(tmp_path: Path) -> None:
    path = write(tmp_path / "deep" / "er" / "run.mcap", [step(0)])  # parent directories are created
    before = path.read_bytes()
    with pytest.raises(TraceError, match="already exists; pass --force to overwrite it or choose another --out"):
        TraceWriter(path, metadata=METADATA)
    assert path.read_bytes() == before
    write(path, [step(0), step(1)], overwrite=True)
    assert len(read_trace(path).steps) == 2


def test_records_must_come_in_nondecreasing_t(tmp_path: Path) -> None:
    path = tmp_path / "run.mcap"
    with TraceWriter(path, metadata=METADATA) as writer:
        writer.write(step(5))
        writer.write(TrialRecord(t=5, stage="dmts", trial=1, index=1, start=0, outcome="correct"))  # equal t is fine
        with pytest.raises(ValueError, match="nondecreasing t"):
            writer.write(step(4))
        with pytest.raises(ValueError, match="cannot be negative"):
            writer.write(step(-1))
        with pytest.raises(TypeError, match="not a record type"):
            writer.write(Record(t=6))
    assert [r.t for r in iter_records(path)] == [5, 5]


def test_close_is_idempotent_and_final(tmp_path: Path) -> None:
    writer = TraceWriter(tmp_path / "run.mcap", metadata=METADATA)
    writer.write(step(0))
    writer.close()
    writer.close()
    assert writer.closed and writer.count == 1
    with pytest.raises(ValueError, match="closed"):
        writer.write(step(1))


def test_a_failing_run_still_leaves_a_finished_file(tmp_path: Path) -> None:
    path = tmp_path / "run.mcap"
    with pytest.raises(RuntimeError), TraceWriter(path, metadata=METADATA) as writer:
        writer.write(step(0))
        raise RuntimeError("the engine broke")
    trace = read_trace(path)
    assert len(trace.steps) == 1 and trace.warnings == [] and not trace.complete


def test_metadata_values_must_be_strings(tmp_path: Path) -> None:
    with pytest.raises(TypeError, match="JSON-encode"):
        TraceWriter(tmp_path / "run.mcap", metadata={"run": {"seed": 7}})  # type: ignore[dict-item]
    assert not (tmp_path / "run.mcap").exists()


def test_foxglove_facts(tmp_path: Path) -> None:
    """JSON messages with jsonschema object schemas, one channel per record type, t in seconds."""
    records = every_record_type()
    path = write(tmp_path / "run.mcap", records)
    with path.open("rb") as stream:
        reader = make_reader(stream)
        header = reader.get_header()
        summary = reader.get_summary()
        assert summary is not None
        messages = list(reader.iter_messages(log_time_order=False))
    assert header.profile == "" and header.library == f"skinnerlab {__version__}"
    channels = {channel.topic: channel for channel in summary.channels.values()}
    assert set(channels) == {cls.topic for cls in RECORD_TYPES}
    for cls in RECORD_TYPES:
        channel = channels[cls.topic]
        schema = summary.schemas[channel.schema_id]
        assert channel.message_encoding == "json"
        assert schema.encoding == "jsonschema"
        assert schema.name == f"skinnerlab.{cls.__name__}"
        document = json.loads(schema.data)
        assert document["type"] == "object"
        assert document == cls.model_json_schema()
    # Steps and events sit in separate chunks; the sequence is the file-wide order written.
    messages.sort(key=lambda item: (item[2].log_time, item[2].sequence))
    for number, ((_, channel, message), record) in enumerate(zip(messages, records, strict=True)):
        assert channel.topic == type(record).topic
        assert message.log_time == message.publish_time == record.t * 1_000_000_000
        assert message.sequence == number
        payload = json.loads(message.data)
        assert list(payload) == list(type(record).model_fields)  # keys in field order
        assert payload["t"] == record.t


def test_metadata_and_attachments_come_first_outside_chunks(tmp_path: Path) -> None:
    path = write(tmp_path / "run.mcap", [step(t) for t in range(50)])
    with path.open("rb") as stream:
        kinds = [type(record) for record in StreamReader(stream, emit_chunks=True).records]
    first_chunk = kinds.index(Chunk)
    assert kinds[:first_chunk].count(Metadata) == len(METADATA)
    assert kinds[:first_chunk].count(Attachment) == len(ATTACHMENTS)


def test_an_empty_run_reads_as_empty(tmp_path: Path) -> None:
    trace = read_trace(write(tmp_path / "run.mcap", []))
    assert trace.steps == [] and trace.run is None and not trace.complete and trace.warnings == []


def test_unknown_topics_are_skipped_with_one_warning_each(tmp_path: Path) -> None:
    path = tmp_path / "foreign.mcap"
    writer = Writer(str(path))
    writer.start()
    writer.add_metadata("run", METADATA["run"])
    known = writer.register_channel("/step", "json", 0)
    odd = writer.register_channel("/camera", "json", 0)
    for t in range(3):
        writer.add_message(odd, t, b"{}", t)
        writer.add_message(known, t * 1_000_000_000, step(t).model_dump_json().encode(), t)
    writer.add_message(known, 4_000_000_000, b'{"t": "not a step"}', 4)
    writer.finish()
    trace = read_trace(path)
    assert [s.t for s in trace.steps] == [0, 1, 2]
    assert trace.warnings == [
        "skipped 3 messages on unknown topic /camera",
        "skipped 1 message on /step that could not be decoded",
    ]


def test_reading_is_fast_enough(tmp_path: Path) -> None:
    """About 100k steps/s on a small VM; a loose bound that still catches an accidental 10x slowdown."""
    records = [step(t) for t in range(20_000)]
    start = time.perf_counter()
    path = write(tmp_path / "run.mcap", records)
    written = time.perf_counter()
    trace = read_trace(path)
    read = time.perf_counter()
    assert len(trace.steps) == len(records)
    assert written - start < 2.0 and read - written < 2.0
