"""The /trainer topic: its channel exists only in traces with a person's actions, and both readers return them."""

from __future__ import annotations

from pathlib import Path

from mcap.reader import make_reader

from skinnerlab.run import run_protocol
from skinnerlab.trace import open_trace, read_trace
from skinnerlab.trace.indexed import IndexedTrace

SHAPING = Path(__file__).resolve().parents[2] / "protocols" / "shaping.yaml"


def topics(path: Path) -> set[str]:
    with path.open("rb") as stream:
        summary = make_reader(stream).get_summary()
    assert summary is not None
    return {channel.topic for channel in summary.channels.values()}


def test_a_run_without_a_person_has_no_trainer_channel(tmp_path: Path) -> None:
    result = run_protocol(SHAPING, out=tmp_path / "run.mcap", max_steps=20)
    assert result.trace is not None and "/trainer" not in topics(result.trace)
    assert read_trace(result.trace).trainer == []


def test_a_person_s_actions_are_read_back_whole_and_through_the_index(tmp_path: Path) -> None:
    script = tmp_path / "s.txt"
    script.write_text("1: reinforce\n4: set button reward\n6: next-stage\n")
    result = run_protocol(SHAPING, out=tmp_path / "run.mcap", max_steps=20, trainer_script=script)
    assert result.trace is not None and "/trainer" in topics(result.trace)
    whole = read_trace(result.trace)
    assert [(r.t, r.action, r.arguments) for r in whole.trainer] == [
        (1, "reinforce", []),
        (4, "set", ["button", "reward"]),
        (6, "next-stage", []),
    ]
    indexed = open_trace(result.trace)
    assert isinstance(indexed, IndexedTrace) and indexed.trainer == whole.trainer and indexed.warnings == []
    indexed.close()
    assert whole.complete and whole.warnings == []
