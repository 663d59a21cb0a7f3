"""Damaged traces: a killed writer, truncated and corrupted files, and files that are no trace at all.

Whatever the bytes, read_trace either returns what it could recover (saying so in a warning when
anything was lost) or raises a TraceError: never any other exception.
"""

from __future__ import annotations

import json
import random
import re
from pathlib import Path

import pytest
from mcap.writer import Writer

from skinnerlab.errors import TraceError
from skinnerlab.records import Record, RunRecord, StepRecord, TrialRecord
from skinnerlab.trace import Trace, TraceWriter, read_trace

DEVICES = {"switch1": "retracted", "light": "off"}
METADATA = {"run": {"protocol": "fr1", "seed": "3", "subject": "random", "devices_initial": json.dumps(DEVICES)}}
ATTACHMENTS = [("protocol.yaml", "application/yaml", b"name: fr1\n")]
STEPS = 1500
FUZZ_STEPS = 150  # small, so that hundreds of damaged copies read in about a second
TRUNCATED = re.compile(r"^trace is truncated \(the run was killed\?\): recovered (\d+) steps( up to step (\d+))?$")


def records(n: int = STEPS) -> list[Record]:
    """``n`` steps with a trial ending every 10 and a RunRecord at the end."""
    out: list[Record] = []
    for t in range(n):
        out.append(
            StepRecord(
                t=t,
                stage="fr1",
                trial=1 + t // 10,
                phase="wait",
                percepts=["SEE(light)"] if t % 4 else ["AT(bar)"],
                available=["PRESS(switch1)", "GOTO(bar)"],
                action="PRESS(switch1)" if t % 2 else None,
                predictor=t % 13 or None,
                devices={**DEVICES, "light": "on" if t % 3 else "off"},
                received=["food"] if t % 10 == 9 else [],
            )
        )
        if t % 10 == 9:
            out.append(
                TrialRecord(t=t, stage="fr1", trial=1 + t // 10, index=1 + t // 10, start=t - 9, outcome="correct")
            )
    out.append(RunRecord(t=n - 1, reason="completed", steps=n, stages_completed=1))
    return out


@pytest.fixture(scope="module")
def original(tmp_path_factory: pytest.TempPathFactory) -> tuple[bytes, list[Record]]:
    """A finished trace with small chunks (so damage can fall in many places) and its records."""
    path = tmp_path_factory.mktemp("trace") / "run.mcap"
    written = records(FUZZ_STEPS)
    with TraceWriter(path, metadata=METADATA, attachments=ATTACHMENTS, chunk_size=1024) as writer:
        for record in written:
            writer.write(record)
    return path.read_bytes(), written


def steps_of(written: list[Record]) -> list[StepRecord]:
    """The StepRecords among ``written``."""
    return [record for record in written if isinstance(record, StepRecord)]


def check_recovered(trace: Trace, written: list[Record]) -> None:
    """What was recovered is the start of what was written, and any loss is reported."""
    expected = steps_of(written)
    assert trace.steps == expected[: len(trace.steps)]
    trials = [r for r in written if isinstance(r, TrialRecord)]
    assert trace.trials == trials[: len(trace.trials)]
    if len(trace.steps) < len(expected) or trace.run is None:
        assert trace.warnings, "records were lost without a warning"
        assert not trace.complete


def test_a_killed_writer_leaves_a_readable_prefix(tmp_path: Path) -> None:
    """Simulate a kill: write records, never close, and read only what reached the disk."""
    path = tmp_path / "run.mcap"
    written = records()[:-1]  # no RunRecord: the run never ended
    writer = TraceWriter(path, metadata=METADATA, attachments=ATTACHMENTS, chunk_size=30_000)
    for record in written:
        writer.write(record)
    killed = tmp_path / "killed.mcap"
    killed.write_bytes(path.read_bytes())  # the bytes on disk now, as a SIGKILL would leave them
    writer.close()

    trace = read_trace(killed)
    assert trace.metadata == METADATA  # written first, outside chunks: they survive
    assert trace.attachments == {"protocol.yaml": b"name: fr1\n"}
    assert 0 < len(trace.steps) < STEPS
    check_recovered(trace, written)
    assert trace.warnings == [
        f"trace is truncated (the run was killed?): recovered {len(trace.steps)} steps up to step {trace.steps[-1].t}"
    ]
    assert not trace.complete and trace.run is None


def test_killed_before_the_first_chunk(tmp_path: Path) -> None:
    path = tmp_path / "run.mcap"
    writer = TraceWriter(path, metadata=METADATA, attachments=ATTACHMENTS)
    writer.write(records(3)[0])
    killed = tmp_path / "killed.mcap"
    killed.write_bytes(path.read_bytes())
    writer.close()
    trace = read_trace(killed)
    assert trace.steps == [] and trace.metadata == METADATA and trace.attachments == {"protocol.yaml": b"name: fr1\n"}
    assert trace.warnings == ["trace is truncated (the run was killed?): recovered 0 steps"]


def test_a_finished_file_cut_short(tmp_path: Path, original: tuple[bytes, list[Record]]) -> None:
    data, written = original
    path = tmp_path / "cut.mcap"
    path.write_bytes(data[: len(data) * 6 // 10])
    trace = read_trace(path)
    match = TRUNCATED.match(trace.warnings[0])
    assert match and int(match[1]) == len(trace.steps) > 0
    check_recovered(trace, written)


def test_truncation_at_any_offset(tmp_path: Path, original: tuple[bytes, list[Record]]) -> None:
    data, written = original
    path = tmp_path / "cut.mcap"
    recovered = []
    for end in [*range(0, 150), *range(150, len(data), 47), *range(len(data) - 60, len(data) + 1)]:
        path.write_bytes(data[:end])
        try:
            trace = read_trace(path)
        except TraceError:
            continue
        check_recovered(trace, written)
        assert any(TRUNCATED.match(w) for w in trace.warnings) or end == len(data)
        recovered.append(len(trace.steps))
    assert recovered == sorted(recovered)  # a longer prefix never recovers less
    assert recovered[-1] == FUZZ_STEPS


def test_flipped_bytes_never_raise_anything_but_trace_error(
    tmp_path: Path, original: tuple[bytes, list[Record]]
) -> None:
    data, written = original
    path = tmp_path / "flipped.mcap"
    rng = random.Random(1997)
    offsets = [*range(0, 150), *(rng.randrange(len(data)) for _ in range(400)), *range(len(data) - 150, len(data))]
    outcomes = {"read": 0, "error": 0}
    for offset in offsets:
        damaged = bytearray(data)
        damaged[offset] ^= 1 << rng.randrange(8)
        path.write_bytes(bytes(damaged))
        try:
            trace = read_trace(path)
        except TraceError as error:
            assert str(error)
            outcomes["error"] += 1
            continue
        check_recovered(trace, written)
        outcomes["read"] += 1
    assert outcomes["read"] > outcomes["error"]  # most damage still leaves something to read


def test_a_damaged_footer_still_reads_everything(tmp_path: Path, original: tuple[bytes, list[Record]]) -> None:
    """A damaged footer sends the reader down the tolerant path, which still reads every record."""
    data, written = original
    path = tmp_path / "run.mcap"
    damaged = bytearray(data)
    damaged[-20] ^= 0xFF  # inside the footer
    path.write_bytes(bytes(damaged))
    trace = read_trace(path)
    assert trace.steps == steps_of(written)


@pytest.mark.parametrize(
    "content", [b"", b"name: fr1\nstages: []\n", b"\x89MCAP", b"\x89PNG\r\n\x1a\n" + bytes(100)], ids=repr
)
def test_not_mcap(tmp_path: Path, content: bytes) -> None:
    path = tmp_path / "protocol.yaml"
    path.write_bytes(content)
    with pytest.raises(TraceError, match=r"protocol\.yaml is not an MCAP trace file$"):
        read_trace(path)


def test_no_such_file(tmp_path: Path) -> None:
    with pytest.raises(TraceError, match=r"nothing\.mcap: no such file"):
        read_trace(tmp_path / "nothing.mcap")
    with pytest.raises(TraceError, match="is a directory"):
        read_trace(tmp_path)


def test_mcap_but_not_skinnerlab(tmp_path: Path) -> None:
    path = tmp_path / "robot.mcap"
    writer = Writer(str(path))
    writer.start()
    writer.add_metadata("robot", {"name": "amelia"})
    channel = writer.register_channel("/odometry", "json", 0)
    writer.add_message(channel, 0, b"{}", 0)
    writer.finish()
    with pytest.raises(TraceError, match=r"robot\.mcap is an MCAP file but not a skinnerlab trace"):
        read_trace(path)


def test_only_the_magic(tmp_path: Path) -> None:
    path = tmp_path / "run.mcap"
    path.write_bytes(b"\x89MCAP0\r\n")
    with pytest.raises(TraceError, match="damaged MCAP file"):
        read_trace(path)


def test_a_kill_loses_steps_and_events_alike(tmp_path: Path) -> None:
    """Steps and events sit in separate chunks, and the event chunk is finished with every step chunk:
    wherever a run is killed, the trials recovered are those that ended before the last step recovered."""
    path = tmp_path / "run.mcap"
    written = records()[:-1]
    writer = TraceWriter(path, metadata=METADATA, attachments=ATTACHMENTS, chunk_size=2000)
    killed = tmp_path / "killed.mcap"
    checked = 0
    for number, record in enumerate(written):
        writer.write(record)
        if number % 97:
            continue
        killed.write_bytes(path.read_bytes())  # what a SIGKILL now would leave
        trace = read_trace(killed)
        check_recovered(trace, written)
        if trace.steps:
            last = trace.steps[-1].t
            ended = [r for r in written if isinstance(r, TrialRecord) and r.t < last]
            assert trace.trials[: len(ended)] == ended and all(trial.t <= last for trial in trace.trials)
            checked += 1
    writer.close()
    assert checked > 10


def test_flush_puts_the_chunks_being_built_on_disk(tmp_path: Path) -> None:
    path = tmp_path / "run.mcap"
    written = records(30)[:-1]
    writer = TraceWriter(path, metadata=METADATA, chunk_size=1_000_000)  # nothing would reach the disk by itself
    writer.write_all(written)
    writer._writer.flush()
    killed = tmp_path / "killed.mcap"
    killed.write_bytes(path.read_bytes())
    writer.close()
    trace = read_trace(killed)
    assert trace.steps == steps_of(written) and len(trace.trials) == 3
