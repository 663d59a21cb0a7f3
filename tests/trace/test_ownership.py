"""Which files count as skinnerlab traces (the rule behind --force), told from a bounded prefix."""

from __future__ import annotations

import io
import os
from pathlib import Path

import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from skinnerlab.errors import TraceError
from skinnerlab.run import run_protocol
from skinnerlab.trace import TraceWriter
from skinnerlab.trace.ownership import RUN_METADATA_LIMIT, TRACE_FORMAT, is_skinnerlab_trace, written_by_skinnerlab

MAGAZINE = str(Path(__file__).resolve().parents[2] / "protocols" / "magazine.yaml")


@pytest.fixture(scope="module")
def trace_bytes(tmp_path_factory: pytest.TempPathFactory) -> bytes:
    path = tmp_path_factory.mktemp("ours") / "run.mcap"
    run_protocol(MAGAZINE, subject="random", max_steps=300, out=path)
    return path.read_bytes()


def _file(tmp_path: Path, data: bytes, name: str = "file.mcap") -> Path:
    path = tmp_path / name
    path.write_bytes(data)
    return path


def test_a_run_trace_is_ours(tmp_path: Path, trace_bytes: bytes) -> None:
    path = _file(tmp_path, trace_bytes)
    assert is_skinnerlab_trace(path) and written_by_skinnerlab(path)


@settings(max_examples=60, deadline=None)
@given(cut=st.integers(min_value=0, max_value=1.0e9))
def test_a_trace_cut_short_is_ours_once_its_run_metadata_is_whole(tmp_path_factory, trace_bytes, cut) -> None:  # type: ignore[no-untyped-def]
    """A killed run leaves a prefix: it is ours from the end of the run metadata record on, and never before."""
    end_of_run_metadata = trace_bytes.index(b"versions")  # the next metadata record's name follows it
    cut = cut % (len(trace_bytes) + 1)
    path = _file(tmp_path_factory.mktemp("cut"), trace_bytes[:cut])
    assert is_skinnerlab_trace(path) == (cut >= end_of_run_metadata - 13)  # 13: opcode, length, name length


@pytest.mark.parametrize(
    "data",
    [
        b"",
        b"name: dmts\nstages: []\n",
        b"\x89MCAP0\r\n",
        b"\x89MCAP0\r\n" + b"\x00" * 100,
        b"\x89PNG\r\n\x1a\n" + b"\x00" * 100,
    ],
)
def test_other_files_are_not_ours(tmp_path: Path, data: bytes) -> None:
    path = _file(tmp_path, data)
    assert not is_skinnerlab_trace(path) and not written_by_skinnerlab(path)


def test_an_mcap_file_of_another_library_is_not_ours(tmp_path: Path, trace_bytes: bytes) -> None:
    library = trace_bytes.index(b"skinnerlab ")
    other = trace_bytes[:library] + b"rosbag2!!!" + trace_bytes[library + 10 :]  # same length, another writer
    assert not is_skinnerlab_trace(_file(tmp_path, other))


def test_a_trace_writer_file_without_run_metadata_is_not_a_run_trace(tmp_path: Path) -> None:
    path = tmp_path / "bare.mcap"
    with TraceWriter(path, metadata={"run": {"protocol": "x"}}):
        pass
    assert written_by_skinnerlab(path) and not is_skinnerlab_trace(path)
    assert TRACE_FORMAT == "skinnerlab-trace/1"


def test_directories_fifos_and_devices_are_not_ours_and_nothing_blocks(tmp_path: Path) -> None:
    fifo = tmp_path / "pipe.mcap"
    os.mkfifo(fifo)  # opening it to read would wait for a writer forever
    assert not is_skinnerlab_trace(fifo)
    assert not is_skinnerlab_trace(tmp_path)
    assert not is_skinnerlab_trace("/dev/zero")
    assert not is_skinnerlab_trace(tmp_path / "missing.mcap")


def test_only_a_prefix_is_read(tmp_path: Path, trace_bytes: bytes, monkeypatch: pytest.MonkeyPatch) -> None:
    """A trace followed by gigabytes (sparse) is recognised after reading a few kilobytes."""
    path = _file(tmp_path, trace_bytes)
    with path.open("r+b") as stream:
        stream.truncate(4 * 1024**3)
    read = 0
    real_open = Path.open

    class Counting(io.BufferedReader):
        def read(self, size: int | None = -1) -> bytes:
            nonlocal read
            data = super().read(size)
            read += len(data)
            return data

    def counting_open(self: Path, mode: str = "r", *args: object, **kwargs: object):  # type: ignore[no-untyped-def]
        stream = real_open(self, mode, *args, **kwargs)  # type: ignore[arg-type]
        return Counting(stream.detach()) if mode == "rb" else stream

    monkeypatch.setattr(Path, "open", counting_open)
    assert is_skinnerlab_trace(path)
    assert 0 < read <= 2 * RUN_METADATA_LIMIT


def test_the_writer_overwrites_only_files_it_wrote(tmp_path: Path) -> None:
    notes = _file(tmp_path, b"my notes\n", "notes.mcap")
    with pytest.raises(TraceError, match=r"notes\.mcap exists and is not an MCAP trace written by skinnerlab"):
        TraceWriter(notes, metadata={"run": {}}, overwrite=True)
    assert notes.read_bytes() == b"my notes\n"
    link = tmp_path / "link.mcap"
    link.symlink_to(notes)
    with pytest.raises(TraceError, match=r"link\.mcap is a symbolic link"):
        TraceWriter(link, metadata={"run": {}}, overwrite=True)
    assert notes.read_bytes() == b"my notes\n"


@settings(max_examples=200, deadline=None)
@given(data=st.binary(max_size=2048), magic=st.booleans())
def test_arbitrary_bytes_are_never_ours_and_never_break_the_check(tmp_path_factory, data: bytes, magic: bool) -> None:  # type: ignore[no-untyped-def]
    path = _file(tmp_path_factory.mktemp("any"), (b"\x89MCAP0\r\n" if magic else b"") + data)
    assert not is_skinnerlab_trace(path)


@settings(max_examples=200, deadline=None)
@given(data=st.binary(max_size=4096))
def test_garbage_after_our_header_is_not_a_run_trace(tmp_path_factory, trace_bytes: bytes, data: bytes) -> None:  # type: ignore[no-untyped-def]
    header_end = 8 + 9 + int.from_bytes(trace_bytes[9:17], "little")  # magic, then the header record
    path = _file(tmp_path_factory.mktemp("garbage"), trace_bytes[:header_end] + data)
    assert written_by_skinnerlab(path)
    assert not is_skinnerlab_trace(path) or b"skinnerlab-trace/1" in data
