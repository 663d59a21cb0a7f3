"""The trace's chunk stream in C (``skinnerlab/trace/_stream.c``) and its Python twin
(``layout._Stream``): the same bytes, indexes, span and answers for any messages, and the same
errors, before anything changes, for a value out of its field's range."""

from __future__ import annotations

import struct

import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from skinnerlab.trace import layout

compiled = pytest.importorskip("skinnerlab.trace._stream", reason="the C stream is not built here")

#: (channel, log time, data size, sequence): sizes past the buffer's first size and past the limit
MESSAGES = st.lists(
    st.tuples(
        st.integers(0, 2**16 - 1),
        st.integers(0, 2**64 - 1),
        st.integers(0, 300) | st.sampled_from([1_000, 5_000]),
        st.integers(0, 2**32 - 1),
    ),
    max_size=30,
)


def state(stream: layout._Stream) -> tuple[bytes, dict[int, list[int]], int, int, int]:
    return bytes(stream.records[: stream.size]), stream.indexes, stream.size, stream.start_time, stream.end_time


@settings(max_examples=200, deadline=None)
@given(MESSAGES, st.integers(0, 600), st.integers(0, 3_000), st.data())
def test_the_c_stream_is_its_python_twin(
    messages: list[tuple[int, int, int, int]], first: int, limit: int, data: st.DataObject
) -> None:
    ours, twin = compiled.Stream(first, limit), layout._Stream(first, limit)
    assert state(ours) == state(twin)
    for channel, log_time, size, sequence in messages:
        payload = bytes(range(256)) * (size // 256) + bytes(size % 256)
        publish = data.draw(st.integers(0, 2**64 - 1), label="publish time")
        assert ours.add(channel, log_time, payload, publish, sequence) is twin.add(
            channel, log_time, payload, publish, sequence
        )
        assert state(ours) == state(twin)
        if data.draw(st.integers(0, 9), label="reset") == 0:
            ours.reset()
            twin.reset()
            assert state(ours) == state(twin)
            assert len(ours.records) == len(twin.records)  # the buffer is kept


@pytest.mark.parametrize(
    ("channel", "log_time", "publish", "sequence"),
    [(2**16, 0, 0, 0), (-1, 0, 0, 0), (0, 2**64, 0, 0), (0, -1, 0, 0), (0, 0, 2**64, 0), (0, 0, 0, 2**32)],
)
@pytest.mark.parametrize("kind", ["c", "python"])
def test_a_value_out_of_range_is_a_struct_error(
    kind: str, channel: int, log_time: int, publish: int, sequence: int
) -> None:
    stream = compiled.Stream(64, 1_000) if kind == "c" else layout._Stream(64, 1_000)
    stream.add(1, 5, b"{}", 5, 0)
    before = state(stream)
    with pytest.raises(struct.error):
        stream.add(channel, log_time, b"{}", publish, sequence)
    assert state(stream) == before  # nothing changed


def test_the_c_stream_is_what_the_writer_uses_where_it_is_built() -> None:
    assert layout.STREAM is compiled.Stream and layout.COMPILED


class Index:
    """An integer by ``__index__`` alone, as a NumPy integer is."""

    def __init__(self, value: int) -> None:
        self.value = value

    def __index__(self) -> int:
        return self.value


@pytest.mark.parametrize("kind", ["c", "python"])
def test_fields_are_taken_by_index_as_struct_takes_them(kind: str) -> None:
    """The channel, publish time and sequence as struct takes them (the log time, compared for the
    chunk's span, is an int); a value that is no integer is struct's error in both."""
    stream = compiled.Stream(64, 1_000) if kind == "c" else layout._Stream(64, 1_000)
    plain = compiled.Stream(64, 1_000)
    stream.add(Index(3), 7, b"{}", Index(8), Index(9))
    plain.add(3, 7, b"{}", 8, 9)
    assert bytes(stream.records[: stream.size]) == bytes(plain.records[: plain.size])
    with pytest.raises(struct.error):
        stream.add(3, "7", b"{}", 8, 9)  # type: ignore[arg-type]
