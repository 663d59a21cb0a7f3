"""Traces read through their index: the same tables as the whole-file reader, from only the chunks needed.

Real runs (DMTS, the random subject and the skinnerbot) are rewritten with small chunks, so a few
thousand steps span dozens of chunks and a read that touched more than it needs would show.
"""

from __future__ import annotations

import os
import threading
from collections.abc import Callable
from pathlib import Path

import pytest
from hypothesis import given, settings
from hypothesis import strategies as st
from mcap.reader import make_reader

from skinnerlab.errors import TraceError
from skinnerlab.records import Record, RunRecord, StageRecord, StepRecord, TrialRecord
from skinnerlab.run import run_protocol
from skinnerlab.trace import (
    IndexedTrace,
    Trace,
    TraceWriter,
    figure5,
    figure6,
    indexed,
    iter_records,
    open_trace,
    predictors_table,
    read_trace,
    summary,
    with_trace,
)
from skinnerlab.trace.across import summarize_traces
from skinnerlab.trace.tables import accuracy, last_scored_trials

DMTS = Path(__file__).resolve().parents[2] / "protocols" / "dmts.yaml"
SHORT = [
    "stages.magazine.trials=3",
    "stages.switch-press.trials=4",
    "stages.light-poke.trials=4",
    "stages.delayed-match.trials=12",
]
CHUNK = 2048
"""Small chunks: about five steps each."""


def rewrite(source: Path, records: list[Record], out: Path, chunk_size: int = CHUNK) -> Path:
    """The records of a run written again, with the run's metadata and attachments, in small chunks."""
    original = read_trace(source)
    attachments = [(name, "application/octet-stream", data) for name, data in original.attachments.items()]
    with TraceWriter(out, metadata=original.metadata, attachments=attachments, chunk_size=chunk_size) as writer:
        writer.write_all(records)
    return out


@pytest.fixture(scope="module")
def random_run(tmp_path_factory: pytest.TempPathFactory) -> Path:
    """3,000 steps of the random subject in DMTS (stopped by max_steps), in small chunks."""
    folder = tmp_path_factory.mktemp("random")
    result = run_protocol(
        DMTS,
        seed=4,
        subject="random",
        overrides=["stages.delayed-match.trials=100000"],
        max_steps=3000,
        out=folder / "run.mcap",
        keep_records=True,
    )
    assert result.records is not None and result.trace is not None
    return rewrite(result.trace, result.records, folder / "small-chunks.mcap")


@pytest.fixture(scope="module")
def learner_run(tmp_path_factory: pytest.TempPathFactory) -> Path:
    """A short complete DMTS run of the skinnerbot (predictors created and deleted), in small chunks."""
    folder = tmp_path_factory.mktemp("learner")
    result = run_protocol(DMTS, seed=0, overrides=SHORT, out=folder / "run.mcap", keep_records=True)
    assert result.records is not None and result.trace is not None
    return rewrite(result.trace, result.records, folder / "small-chunks.mcap")


@pytest.fixture(scope="module", params=["barpress", "superstition", "toysort", "extinction"])
def other_run(request: pytest.FixtureRequest, tmp_path_factory: pytest.TempPathFactory) -> Path:
    """Other protocols run by the random subject: stages gone back to (barpress), no trials (superstition)..."""
    folder = tmp_path_factory.mktemp(request.param)
    result = run_protocol(
        DMTS.parent / f"{request.param}.yaml",
        seed=2,
        subject="random",
        max_steps=2500,
        out=folder / "run.mcap",
        keep_records=True,
    )
    assert result.records is not None and result.trace is not None
    return rewrite(result.trace, result.records, folder / "small-chunks.mcap")


def both(path: Path) -> tuple[Trace, IndexedTrace]:
    """The trace read whole and opened through its index."""
    whole, indexed = read_trace(path), open_trace(path)
    assert isinstance(indexed, IndexedTrace)
    return whole, indexed


@pytest.mark.parametrize("name", ["random_run", "learner_run"])
def test_the_same_tables_as_the_whole_file_reader(name: str, request: pytest.FixtureRequest) -> None:
    check_same_tables(request.getfixturevalue(name))


def test_other_protocols_give_the_same_tables(other_run: Path) -> None:
    check_same_tables(other_run)


def check_same_tables(path: Path) -> None:
    """Every table and record from the index is what the whole-file reader gives."""
    whole, indexed = both(path)
    assert indexed.metadata == whole.metadata and indexed.attachments == whole.attachments
    assert indexed.library == whole.library and indexed.complete == whole.complete
    assert indexed.stages == whole.stages and indexed.predictors == whole.predictors
    assert indexed.reinforcers == whole.reinforcers and indexed.run == whole.run
    assert list(indexed.trials) == whole.trials and len(indexed.trials) == len(whole.trials)
    assert list(indexed.steps) == whole.steps and len(indexed.steps) == len(whole.steps)
    assert indexed.steps[0] == whole.steps[0] and indexed.steps[-1] == whole.steps[-1]
    assert summary(indexed) == summary(whole)
    assert figure5(indexed) == figure5(whole) and figure6(indexed) == figure6(whole)
    assert predictors_table(indexed) == predictors_table(whole)
    numbers = {whole.steps[0].trial, whole.steps[-1].trial, *(record.trial for record in whole.trials[::7])}
    for trial in numbers:
        assert figure5(indexed, trial=trial) == figure5(whole, trial=trial), trial
    for stage in {stage.stage for stage in whole.stages}:
        assert last_scored_trials(indexed, stage) == last_scored_trials(whole, stage)


@settings(max_examples=60, deadline=None)
@given(first=st.integers(0, 3100), length=st.integers(0, 60))
def test_any_range_of_steps_reads_as_from_the_whole_file(random_run: Path, first: int, length: int) -> None:
    whole, indexed = both(random_run)
    bounds = (first, first + length)
    expected: str | type[TraceError]
    try:
        expected = figure5(whole, steps=bounds) + figure6(whole, steps=bounds)
    except TraceError as error:
        with pytest.raises(TraceError) as raised:
            figure5(indexed, steps=bounds)
        assert str(raised.value) == str(error)
        return
    assert figure5(indexed, steps=bounds) + figure6(indexed, steps=bounds) == expected


@settings(max_examples=40, deadline=None)
@given(trial=st.integers(-1, 80))
def test_any_trial_reads_as_from_the_whole_file(random_run: Path, trial: int) -> None:
    whole, indexed = both(random_run)
    try:
        expected = figure5(whole, trial=trial)
    except TraceError as error:
        with pytest.raises(TraceError) as raised:
            figure5(indexed, trial=trial)
        assert str(raised.value) == str(error)
        return
    assert figure5(indexed, trial=trial) == expected


def step_chunks(path: Path) -> int:
    """How many chunks of the file hold steps."""
    with path.open("rb") as stream:
        summary = make_reader(stream).get_summary()
    assert summary is not None
    step = next(channel.id for channel in summary.channels.values() if channel.topic == StepRecord.topic)
    return sum(step in index.message_index_offsets for index in summary.chunk_indexes)


def test_a_range_of_steps_decodes_only_the_chunks_that_hold_it(random_run: Path) -> None:
    assert step_chunks(random_run) > 200
    trace = open_trace(random_run)
    assert isinstance(trace, IndexedTrace)
    opened = trace.chunks_read
    steps = trace.steps.between(1500, 1519)
    assert [step.t for step in steps] == list(range(1500, 1520))
    assert trace.chunks_read - opened == trace.steps.decoded <= 6  # 20 steps of about five a chunk, and the ends


def test_opening_and_summarizing_decode_no_steps(random_run: Path) -> None:
    trace = open_trace(random_run)
    assert isinstance(trace, IndexedTrace)
    assert trace.chunks_read < 10  # the stage and run records: not the hundreds of chunks of steps
    figures = summary(trace)
    assert figures == summary(read_trace(random_run)) and figures["steps"] == 3000
    assert trace.steps.decoded == 0  # the run ended by max_steps: no stage still running to count from steps


def test_a_summary_decodes_no_steps_and_each_trial_chunk_once(tmp_path: Path) -> None:
    """1,000 trials in one stage, a trial record in every chunk of events: the summary reads the trials (for
    the outcomes by variable) once each, and no step."""
    records: list[Record] = []
    for t in range(4000):
        records.append(
            StepRecord(t=t, stage="s", trial=1 + t // 4, phase=None, percepts=[], available=[], action=None, devices={})
        )
        if t % 4 == 3:
            outcome = "correct" if t % 3 else "incorrect"
            records.append(
                TrialRecord(t=t, stage="s", trial=1 + t // 4, index=1 + t // 4, start=t - 3, outcome=outcome)
            )
    records.append(
        StageRecord(
            t=3999,
            stage="s",
            index=0,
            start=0,
            reason="trials",
            trials=1000,
            steps=4000,
            reinforcers=0,
            correct=667,
            incorrect=333,
            omissions=0,
        )
    )
    records.append(RunRecord(t=3999, reason="completed", steps=4000, stages_completed=1))
    path = tmp_path / "run.mcap"
    with TraceWriter(path, metadata={"run": {"protocol": "p"}}, chunk_size=512) as writer:
        writer.write_all(records)
    trace = open_trace(path)
    assert isinstance(trace, IndexedTrace)
    figures = summary(trace)
    assert figures == summary(read_trace(path))
    assert trace.steps.decoded == 0
    assert trace.trials.decoded == len(trace.trials._chunks)


def test_the_last_trial_decodes_only_its_chunks(random_run: Path) -> None:
    whole, trace = both(random_run)
    last = whole.trials[-1]
    before = trace.chunks_read
    text = figure5(trace)
    assert text == figure5(whole)
    steps = [step for step in whole.steps if step.trial == last.trial]
    # The chunks of its steps (about five a chunk), the first step's (initial devices), the last trial record's.
    assert trace.chunks_read - before <= len(steps) // 3 + 4 < step_chunks(random_run) // 10


def test_the_stock_mcap_reader_reads_the_layout(random_run: Path) -> None:
    """Every message, in log-time order, with summary, statistics and indexes; steps in chunks of their own."""
    written = list(iter_records(random_run))
    with random_run.open("rb") as stream:
        reader = make_reader(stream, validate_crcs=True)
        summary_ = reader.get_summary()
        messages = list(reader.iter_messages(log_time_order=True))
    assert summary_ is not None and summary_.statistics is not None
    assert summary_.statistics.message_count == len(messages) == len(written)
    assert summary_.statistics.chunk_count == len(summary_.chunk_indexes) > 200
    assert [message.log_time for _, _, message in messages] == sorted(message.log_time for _, _, message in messages)
    ordered = sorted(messages, key=lambda item: (item[2].log_time, item[2].sequence))
    assert [(channel.topic, message.data) for _, channel, message in ordered] == [
        (record.topic, record.__pydantic_serializer__.to_json(record)) for record in written
    ]
    step = next(channel.id for channel in summary_.channels.values() if channel.topic == StepRecord.topic)
    for index in summary_.chunk_indexes:
        assert index.message_index_offsets  # message indexes written for every chunk
        assert set(index.message_index_offsets) == {step} or step not in index.message_index_offsets


def test_the_layout_is_deterministic(random_run: Path, tmp_path: Path) -> None:
    records = list(iter_records(random_run))
    first = rewrite(random_run, records, tmp_path / "a.mcap")
    second = rewrite(random_run, records, tmp_path / "b.mcap")
    assert first.read_bytes() == second.read_bytes() == random_run.read_bytes()


def test_a_truncated_trace_falls_back_to_the_tolerant_reader(random_run: Path, tmp_path: Path) -> None:
    cut = tmp_path / "cut.mcap"
    cut.write_bytes(random_run.read_bytes()[: random_run.stat().st_size // 2])
    trace = open_trace(cut)
    assert isinstance(trace, Trace) and not trace.complete
    assert trace.warnings[0].startswith("trace is truncated (the run was killed?): recovered ")
    assert trace.steps == read_trace(random_run).steps[: len(trace.steps)]


@pytest.fixture
def unchecked(monkeypatch: pytest.MonkeyPatch) -> None:
    """Open every trace as a large one: no check of the whole data section's CRC, only of each chunk read."""
    monkeypatch.setattr(indexed, "CHECKED_BYTES", 0)


def test_a_small_damaged_trace_is_noticed_when_opened(random_run: Path, tmp_path: Path) -> None:
    """Up to CHECKED_BYTES the whole file is checked: damage to the metadata, which has no CRC of its own."""
    data = bytearray(random_run.read_bytes())
    data[data.index(b"devices_initial") + 2] ^= 0x01  # a key of the run metadata
    damaged = tmp_path / "damaged.mcap"
    damaged.write_bytes(bytes(data))
    trace = open_trace(damaged)
    assert isinstance(trace, Trace)  # read whole by the tolerant reader, which says so
    assert trace.warnings == [
        "trace failed its checksum (damaged on disk?): the records read passed their own checks,"
        " but metadata and attachments may be wrong"
    ]


@pytest.mark.usefixtures("unchecked")
def test_a_damaged_chunk_of_steps_falls_back_when_it_is_read(random_run: Path, tmp_path: Path) -> None:
    with random_run.open("rb") as stream:
        summary_ = make_reader(stream).get_summary()
    assert summary_ is not None
    step = next(channel.id for channel in summary_.channels.values() if channel.topic == StepRecord.topic)
    chunks = [index for index in summary_.chunk_indexes if step in index.message_index_offsets]
    middle = chunks[len(chunks) // 2]
    data = bytearray(random_run.read_bytes())
    data[middle.chunk_start_offset + middle.chunk_length - 3] ^= 0x55  # inside its compressed records
    damaged = tmp_path / "damaged.mcap"
    damaged.write_bytes(bytes(data))
    first = middle.message_start_time // 1_000_000_000

    opened = open_trace(damaged)
    assert isinstance(opened, IndexedTrace)  # nothing wrong is seen until the chunk is read
    reported: list[str] = []
    with pytest.raises(TraceError, match=rf"^no steps in {first}:{first + 1}: the trace has steps 0 to {first - 1}$"):
        with_trace(damaged, lambda trace: figure5(trace, steps=(first, first + 1)), report=reported.extend)
    assert reported == [f"trace is damaged after byte {middle.chunk_start_offset} of {len(data)}: recovered {first}"
                        f" steps up to step {first - 1}"]  # fmt: skip
    # Steps before the damage read as ever: the lazy reader does not look at chunks it does not need.
    text, _ = with_trace(damaged, lambda trace: figure5(trace, steps=(first - 3, first - 1)))
    assert text == figure5(read_trace(random_run), steps=(first - 3, first - 1))


def test_summarize_traces_through_the_index_matches(random_run: Path, learner_run: Path) -> None:
    data = summarize_traces([random_run, learner_run])
    wholes = [read_trace(random_run), read_trace(learner_run)]
    for stage in data["stages"]:
        expected = []
        for whole in wholes:
            reached = any(entry["name"] == stage["name"] for entry in summary(whole)["stages"])
            expected.append(accuracy(last_scored_trials(whole, stage["name"])) if reached else None)
        assert stage["accuracy_last_20"]["values"] == expected


def finishes(call: Callable[[], object]) -> BaseException | None:
    """Run ``call`` in a thread; the exception it raised, or fail if it is still running after 20 s (a hang)."""
    outcome: list[BaseException | None] = []

    def target() -> None:
        try:
            call()
        except BaseException as error:
            outcome.append(error)
        else:
            outcome.append(None)

    thread = threading.Thread(target=target, daemon=True)
    thread.start()
    thread.join(20)
    assert outcome, "still reading: it hangs"
    return outcome[0]


@pytest.mark.parametrize("read", [read_trace, open_trace], ids=["read_trace", "open_trace"])
def test_dev_zero_is_refused_unread(read: Callable[[Path], object]) -> None:
    if not Path("/dev/zero").exists():
        pytest.skip("no /dev/zero here")
    error = finishes(lambda: read(Path("/dev/zero")))
    assert isinstance(error, TraceError)
    assert str(error) == "/dev/zero is a character device, not a trace file"


@pytest.mark.parametrize("read", [read_trace, open_trace], ids=["read_trace", "open_trace"])
def test_a_fifo_is_refused_without_waiting_for_a_writer(read: Callable[[Path], object], tmp_path: Path) -> None:
    if not hasattr(os, "mkfifo"):
        pytest.skip("no FIFOs here")
    fifo = tmp_path / "run.mcap"
    os.mkfifo(fifo)
    error = finishes(lambda: read(fifo))
    assert isinstance(error, TraceError)
    assert str(error) == f"{fifo} is a pipe (FIFO), not a trace file"


@pytest.mark.parametrize("read", [read_trace, open_trace], ids=["read_trace", "open_trace"])
def test_a_huge_file_of_something_else_is_not_read_whole(read: Callable[[Path], object], tmp_path: Path) -> None:
    huge = tmp_path / "huge.mcap"
    with huge.open("wb") as stream:
        stream.truncate(64 * 1024**3)  # 64 GiB, sparse: reading it whole would exhaust memory
    error = finishes(lambda: read(huge))
    assert isinstance(error, TraceError) and str(error) == f"{huge} is not an MCAP trace file"


@pytest.mark.usefixtures("unchecked")
def test_a_huge_chunk_claim_is_taken_for_damage(random_run: Path, tmp_path: Path) -> None:
    """A chunk whose index claims an absurd size is not decompressed: the tolerant reader takes over."""
    records = [record for record in iter_records(random_run) if isinstance(record, StepRecord | TrialRecord)]
    path = rewrite(random_run, records[:50], tmp_path / "short.mcap")
    with path.open("rb") as stream:
        summary_ = make_reader(stream).get_summary()
    assert summary_ is not None
    step = next(channel.id for channel in summary_.channels.values() if channel.topic == StepRecord.topic)
    index = [index for index in summary_.chunk_indexes if step in index.message_index_offsets][-1]
    data = bytearray(path.read_bytes())
    size_at = index.chunk_start_offset + 9 + 16  # opcode, length, start and end times, then the size
    data[size_at : size_at + 8] = (2**40).to_bytes(8, "little")
    path.write_bytes(bytes(data))
    _, used = with_trace(path, lambda trace: list(trace.steps))
    assert isinstance(used, Trace) and used.warnings


def test_a_stage_still_running_is_counted_from_the_steps(random_run: Path, tmp_path: Path) -> None:
    """No StageRecord for the last stage (a run that did not say it ended it): counted from the steps streamed."""
    records = list(iter_records(random_run))
    last_stage = max(index for index, record in enumerate(records) if isinstance(record, StageRecord))
    path = rewrite(random_run, records[:last_stage] + records[last_stage + 1 :], tmp_path / "running.mcap")
    whole, indexed = both(path)
    figures = summary(indexed)
    assert figures == summary(whole)
    assert figures["stages"][-1]["reason"] == "running" and figures["stages"][-1]["steps"] > 1000


def everything(trace: IndexedTrace | Trace) -> tuple[object, ...]:
    """What the trace commands compute: the summary, the last trial, a range of steps, the predictors."""
    return summary(trace), figure5(trace), figure6(trace, steps=(40, 60)), predictors_table(trace)


@pytest.mark.parametrize("checked", [True, False], ids=["small", "large"])
def test_flipped_bytes_through_the_index_never_raise_anything_but_trace_error(
    tmp_path: Path, monkeypatch: pytest.MonkeyPatch, checked: bool
) -> None:
    """Damage anywhere: the commands' reading path gives the tables or a TraceError, never a traceback;
    in a trace small enough to be checked whole, the index is trusted only when nothing is damaged."""
    import random

    if not checked:
        monkeypatch.setattr(indexed, "CHECKED_BYTES", 0)

    records: list[Record] = []
    for t in range(150):
        records.append(
            StepRecord(
                t=t,
                stage="s",
                trial=1 + t // 10,
                phase=None,
                percepts=["SEE(x)"],
                available=[],
                action=None,
                devices={},
            )
        )
        if t % 10 == 9:
            records.append(
                TrialRecord(t=t, stage="s", trial=1 + t // 10, index=1 + t // 10, start=t - 9, outcome="correct")
            )
    records.append(RunRecord(t=149, reason="completed", steps=150, stages_completed=0))
    path = tmp_path / "run.mcap"
    with TraceWriter(path, metadata={"run": {"protocol": "p", "seed": "1"}}, chunk_size=1024) as writer:
        writer.write_all(records)
    data = path.read_bytes()
    expected = everything(read_trace(path))
    rng = random.Random(10)
    damaged = tmp_path / "damaged.mcap"
    outcomes = {"same": 0, "other": 0, "error": 0}
    for offset in [*range(0, 120), *(rng.randrange(len(data)) for _ in range(300)), *range(len(data) - 200, len(data))]:
        copy = bytearray(data)
        copy[offset] ^= 1 << rng.randrange(8)
        damaged.write_bytes(bytes(copy))
        try:
            result, used = with_trace(damaged, everything)
        except TraceError as error:
            assert str(error)
            outcomes["error"] += 1
            continue
        if checked and isinstance(used, IndexedTrace):
            assert result == expected  # damage is never read silently
        outcomes["same" if result == expected else "other"] += 1
    assert outcomes["same"] > outcomes["error"]


def test_a_trial_longer_than_a_view_shows_its_last_steps_reading_only_their_chunks(tmp_path: Path) -> None:
    """A free-operant session is one long trial: the view gives its last MAX_VIEW_STEPS steps, with a note."""
    from skinnerlab.trace.tables import MAX_VIEW_STEPS, figure5, select_steps

    out = tmp_path / "superstition.mcap"
    protocol = Path(__file__).resolve().parents[2] / "protocols" / "superstition.yaml"
    run_protocol(protocol, seed=1, subject="random", out=out)
    whole = read_trace(out)
    assert len({step.trial for step in whole.steps}) == 1 and len(whole.steps) > 2 * MAX_VIEW_STEPS
    trace = open_trace(out)
    shown = select_steps(trace)
    assert shown == whole.steps[-MAX_VIEW_STEPS:]
    assert trace.chunks_read < len(trace.steps._chunks)  # not every chunk was read
    assert figure5(trace).startswith(f"(trial 1 is longer than {MAX_VIEW_STEPS:,} steps: its last")
    with pytest.raises(TraceError, match=f"holds {MAX_VIEW_STEPS + 1:,} steps; a view shows at most"):
        select_steps(trace, steps=(0, MAX_VIEW_STEPS))
    assert len(select_steps(trace, steps=(whole.steps[-1].t - 10, whole.steps[-1].t + 10**9))) == 11
