"""skinnerlab.trace.layout: whatever the sizes of the messages, mcap's own reader reads back every
one, with its chunk's CRC, its index and the file's statistics; its packing and CRCs are MCAP's."""

from __future__ import annotations

import io
import struct
import zlib

from hypothesis import given, settings
from hypothesis import strategies as st
from mcap.reader import make_reader

from skinnerlab.trace import layout
from skinnerlab.trace.layout import SplitWriter

#: (a step's channel or an event's, the message's size): sizes up to past a chunk buffer's first
#: 64 KiB and past the chunk size, so that a buffer grows, with a chunk in it or just after one
MESSAGES = st.lists(
    st.tuples(st.booleans(), st.integers(0, 600) | st.sampled_from([65_000, 70_000, 140_000, 300_000])),
    max_size=40,
)


def written(messages: list[tuple[bool, int]], chunk_size: int) -> bytes:
    out = io.BytesIO()
    writer = SplitWriter(out, chunk_size=chunk_size, bulk_topics={"/step"})
    writer.start(profile="", library="test")
    schema = writer.register_schema(name="s", encoding="jsonschema", data=b"{}")
    steps = writer.register_channel(topic="/step", message_encoding="json", schema_id=schema)
    events = writer.register_channel(topic="/event", message_encoding="json", schema_id=schema)
    for number, (bulk, size) in enumerate(messages):
        data = bytes([number % 251]) * size
        writer.add_message(steps if bulk else events, number * 10, data, number * 10, number)
    writer.finish()
    return out.getvalue()


@settings(max_examples=40)
@given(messages=MESSAGES, chunk_size=st.sampled_from([1, 1_000, 100_000, 256 * 1024]))
def test_every_message_is_read_back_by_mcap_in_its_chunk(messages: list[tuple[bool, int]], chunk_size: int) -> None:
    reader = make_reader(io.BytesIO(written(messages, chunk_size)), validate_crcs=True)
    summary = reader.get_summary()
    read = sorted(reader.iter_messages(), key=lambda item: item[2].sequence)
    assert [(channel.topic == "/step", len(message.data)) for _, channel, message in read] == messages
    assert all(message.data == bytes([message.sequence % 251]) * len(message.data) for _, _, message in read)
    assert summary is not None and summary.statistics is not None
    statistics = summary.statistics
    assert statistics.message_count == len(messages)
    counts = {channel.id: sum(1 for _, c, _ in read if c.id == channel.id) for channel in summary.channels.values()}
    assert statistics.channel_message_counts == {number: count for number, count in counts.items() if count}
    if messages:
        assert (statistics.message_start_time, statistics.message_end_time) == (0, (len(messages) - 1) * 10)
    step = next(channel.id for channel in summary.channels.values() if channel.topic == "/step")
    for index in summary.chunk_indexes:  # each chunk holds one stream: steps, or events
        assert set(index.message_index_offsets) == {step} or step not in index.message_index_offsets


FIELDS = st.tuples(
    st.integers(0, 255),
    st.integers(0, 2**64 - 1),
    st.integers(0, 2**16 - 1),
    st.integers(0, 2**32 - 1),
    st.integers(0, 2**64 - 1),
    st.integers(0, 2**64 - 1),
)


@given(FIELDS)
def test_a_message_head_and_index_are_mcaps_layout(fields: tuple[int, ...]) -> None:
    """A message's head and a message index, as MCAP lays them out: little-endian, no padding."""
    assert layout._MESSAGE_HEAD.pack(*fields) == struct.pack("<BQHIQQ", *fields)
    entries = list(fields)
    assert layout._message_index(7, entries) == struct.pack(
        f"<BQHI{len(entries)}Q", 0x07, 6 + 8 * len(entries), 7, 8 * len(entries), *entries
    )


@given(st.binary(max_size=5000), st.integers(0, 2**32 - 1))
def test_the_crcs_are_zlibs(data: bytes, start: int) -> None:
    """zlib-ng's CRC-32, which the writer uses, gives zlib's values, from any running value."""
    assert layout.crc32(data, start) == zlib.crc32(data, start)
