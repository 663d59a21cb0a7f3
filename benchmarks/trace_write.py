"""Benchmark: µs a message in the trace's MCAP writer (skinnerlab/trace/layout.py), with the file's digest.

    python benchmarks/trace_write.py                   # this checkout's writer
    python benchmarks/trace_write.py --layout OTHER/skinnerlab/trace/layout.py   # another checkout's

Writes the same messages as a run's trace would (two channels, steps and events, in chunks of 256
KiB) into memory, ``--repeat`` times, and prints the fastest µs a message (the writer alone: no
record encoding, no file system) and the sha256 of the bytes. Two checkouts' writers, run in turn
in one sitting, are compared by their times, and must print the same digest (the same file).
"""

from __future__ import annotations

import argparse
import hashlib
import importlib.util
import io
import time
from pathlib import Path
from types import ModuleType

LAYOUT = Path(__file__).resolve().parents[1] / "skinnerlab" / "trace" / "layout.py"


def load_layout(path: Path) -> ModuleType:
    """The layout module at ``path``, loaded on its own (another checkout's, to compare)."""
    spec = importlib.util.spec_from_file_location("measured_layout", path)
    if spec is None or spec.loader is None:
        raise SystemExit(f"{path}: not a Python module")
    module = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(module)
    return module


def write_trace(layout: ModuleType, messages: int) -> tuple[float, bytes]:
    """Seconds a message, and the file, for ``messages`` messages of 300-350 bytes (a step's size)."""
    payloads = [bytes(300 + i % 50) for i in range(100)]
    out = io.BytesIO()
    writer = layout.SplitWriter(out, chunk_size=256 * 1024, bulk_topics={"steps"})
    writer.start(profile="", library="benchmark")
    schema = writer.register_schema(name="record", encoding="jsonschema", data=b"{}")
    steps = writer.register_channel(topic="steps", message_encoding="json", schema_id=schema)
    events = writer.register_channel(topic="events", message_encoding="json", schema_id=schema)
    start = time.perf_counter()
    for i in range(messages):
        channel = steps if i % 3 else events
        writer.add_message(
            channel_id=channel, log_time=i * 1000, data=payloads[i % 100], publish_time=i * 1000, sequence=i
        )
    writer.finish()
    return (time.perf_counter() - start) / messages, out.getvalue()


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("--layout", type=Path, default=LAYOUT, help="the layout.py to time")
    parser.add_argument("--messages", type=int, default=20_000)
    parser.add_argument("--repeat", type=int, default=5, help="writes; the fastest is kept")
    args = parser.parse_args()
    layout = load_layout(args.layout)
    timings = [write_trace(layout, args.messages) for _ in range(args.repeat)]
    fastest = min(seconds for seconds, _ in timings)
    data = timings[0][1]
    digest = hashlib.sha256(data).hexdigest()[:12]
    print(f"{args.layout}: {fastest * 1e6:.2f} µs a message ({len(data):,} bytes, sha256 {digest})")


if __name__ == "__main__":
    main()
