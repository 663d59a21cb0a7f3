"""``skinnerlab train``: the Textual app driven headless by Textual's Pilot, and its replay by ``run --trainer-script``.

The app starts paused, so each test steps it key by key: the run is the same whatever the machine's speed.
"""

from __future__ import annotations

import asyncio
import re
from collections.abc import Awaitable, Callable
from pathlib import Path

import pytest
from typer.testing import CliRunner

from skinnerlab.cli import app
from skinnerlab.cli.train_app import PACES, Feed, TrainerApp
from skinnerlab.run import LiveRun
from skinnerlab.trace import read_trace

PROTOCOLS = Path(__file__).resolve().parents[2] / "protocols"
SHAPING = PROTOCOLS / "shaping.yaml"

Session = Callable[[TrainerApp, object], Awaitable[None]]


def session(out: Path, play: Session, *, seed: int = 0, protocol: Path = SHAPING) -> TrainerApp:
    """Run the app headless in an 80x24 terminal, ``play`` pressing keys, then save the trace as the command does."""
    feed = Feed()
    live = LiveRun(protocol, seed=seed, out=out, watch=feed.write)
    trainer = TrainerApp(live, feed)

    async def main() -> None:
        async with trainer.run_test(size=(80, 24)) as pilot:
            await play(trainer, pilot)

    try:
        asyncio.run(main())
    finally:
        live.close()
    return trainer


async def press(pilot: object, *keys: str) -> None:
    await pilot.press(*keys)  # type: ignore[attr-defined]


def test_a_reinforce_key_delivers_the_reward_at_the_next_step(tmp_path: Path) -> None:
    async def play(trainer: TrainerApp, pilot: object) -> None:
        await press(pilot, "s", "s", "s", "r", "s", "s", "r", "s", "q")

    session(tmp_path / "run.mcap", play)
    trace = read_trace(tmp_path / "run.mcap")
    assert [(record.t, record.action) for record in trace.trainer] == [(2, "reinforce"), (4, "reinforce"), (5, "quit")]
    assert [step.t for step in trace.steps if "SENSE(reward)" in step.received] == [3, 5]


def test_space_runs_and_pauses_and_s_takes_one_step(tmp_path: Path) -> None:
    seen: dict[str, int] = {}

    async def play(trainer: TrainerApp, pilot: object) -> None:
        engine = trainer.live.engine
        await pilot.pause(0.1)  # type: ignore[attr-defined]
        seen["paused at start"] = engine.t
        # 128 steps a second (not as fast as it goes: a fast machine would finish the run before the pause key)
        await press(pilot, *["plus"] * (PACES.index(128) - trainer.pace), "space")
        assert PACES[trainer.pace] == 128
        for _ in range(100):
            await pilot.pause(0.02)  # type: ignore[attr-defined]
            if engine.t > 20:
                break
        await press(pilot, "space")
        seen["running"] = engine.t
        await pilot.pause(0.2)  # type: ignore[attr-defined]
        seen["paused"] = engine.t
        await press(pilot, "s")
        seen["one step"] = engine.t
        await press(pilot, "q")

    session(tmp_path / "run.mcap", play)
    assert seen["paused at start"] == 0
    assert seen["running"] > 20
    assert seen["paused"] == seen["running"]
    assert seen["one step"] == seen["paused"] + 1


def test_the_pace_keys_go_slower_and_faster_within_bounds(tmp_path: Path) -> None:
    paces: list[str] = []

    async def play(trainer: TrainerApp, pilot: object) -> None:
        for key in ["minus"] * 12 + ["plus"] * 3 + ["x"]:
            await press(pilot, key)
            paces.append(trainer.status_text().splitlines()[0].split(" at ")[1].split(" · ")[0])
        await press(pilot, "q")

    session(tmp_path / "run.mcap", play)
    assert paces[11] == "0.5 steps/s" and paces[14] == "4 steps/s" and paces[-1] == "as fast as it goes"


def test_quit_leaves_a_complete_trace_that_ends_where_the_person_quit(tmp_path: Path) -> None:
    async def play(trainer: TrainerApp, pilot: object) -> None:
        await press(pilot, *["s"] * 7, "n", "s", "s", "q")

    session(tmp_path / "run.mcap", play)
    trace = read_trace(tmp_path / "run.mcap")
    assert trace.complete and trace.warnings == []
    assert trace.run is not None and (trace.run.reason, trace.run.steps) == ("interrupted", 9)
    assert [stage.reason for stage in trace.stages] == ["criterion", "interrupted"]
    assert [record.action for record in trace.trainer] == ["next-stage", "quit"]
    assert not (tmp_path / "run.mcap.partial").exists()


def test_the_device_picker_sets_a_device_after_the_step_shown(tmp_path: Path) -> None:
    async def play(trainer: TrainerApp, pilot: object) -> None:
        await press(pilot, "s", "d")
        await pilot.pause()  # type: ignore[attr-defined]
        await press(pilot, "down", "enter")  # button := idle (now), then button := reward
        await press(pilot, "s", "q")

    session(tmp_path / "run.mcap", play)
    trace = read_trace(tmp_path / "run.mcap")
    first = trace.trainer[0]
    assert (first.t, first.action, first.arguments) == (0, "set", ["button", "reward"])
    assert trace.steps[1].devices["button"] == "reward" and trace.steps[1].received == ["SENSE(reward)"]


def test_the_screen_shows_every_panel_and_the_keys_in_80_by_24(tmp_path: Path) -> None:
    shown: dict[str, str] = {}

    async def play(trainer: TrainerApp, pilot: object) -> None:
        await press(pilot, "s", "s", "r", "s", "s")
        await pilot.pause()  # type: ignore[attr-defined]
        shown["svg"] = trainer.export_screenshot()
        for name in ("status", "box", "predictors"):
            shown[name] = str(trainer.query_one(f"#{name}").content)  # type: ignore[attr-defined]
        shown["stream"] = "\n".join(trainer.query_one("#stream").lines)  # type: ignore[attr-defined]
        await press(pilot, "q")

    trainer = session(tmp_path / "run.mcap", play)
    engine = trainer.live.engine
    assert shown["status"].splitlines() == [
        "shaping · seed 0 · step 4 · PAUSED at 2 steps/s · one step",
        "stage 1/2 by-hand (manual): 4/3000 steps, 1 reinforcers",
    ]
    last = read_trace(tmp_path / "run.mcap").steps[3]  # the last step shown: the subject is where it went
    action = last.action or ""
    at = next(percept for percept in last.percepts if percept.startswith("AT("))
    place = action.removeprefix("GOTO(") if action.startswith("GOTO(") else at.removeprefix("AT(")
    place = place.removesuffix(")")
    places = "  ".join(f"[{p}]" if p == place else p for p in ("nest", "centre", "wall", "lever-side"))
    assert shown["box"].splitlines() == [
        f"places: {places}   (the subject is at [{place}])",
        "devices: button = idle   (r gives SENSE(reward))",
    ]
    stream = shown["stream"].splitlines()
    assert stream[0].startswith("0: NOT(reinforced) AT(nest) -") and "  [trainer: reinforce]" in stream
    assert any(line.startswith("2: ") for line in stream) and any(line.startswith("3: ") for line in stream)
    assert "SENSE(reward)" in shown["predictors"] and "merit" in shown["predictors"]
    text = re.sub(r"<[^>]+>", "", shown["svg"]).replace("&#160;", " ")
    for title in ("box", "steps&#160;(Figure&#160;5)", "predictors&#160;(Figure&#160;4)"):
        assert title.replace("&#160;", " ") in text
    for key in ("run", "step", "slow", "fast", "max", "reinforce", "device", "next", "quit"):
        assert key in text
    assert engine.done


def test_a_fault_of_the_person_is_shown_not_raised(tmp_path: Path) -> None:
    messages: list[str] = []

    async def play(trainer: TrainerApp, pilot: object) -> None:
        await press(pilot, "r")
        messages.append(trainer.message)
        await press(pilot, "s", "r")
        messages.append(trainer.message)
        await press(pilot, "q")

    session(tmp_path / "run.mcap", play, protocol=PROTOCOLS / "barpress.yaml")
    assert messages[0].startswith("no step has run yet")
    assert messages[1].startswith("the protocol has no trainer reinforcer")


def test_a_session_replays_byte_identically_from_its_trace_and_from_a_script(tmp_path: Path, runner: CliRunner) -> None:
    async def play(trainer: TrainerApp, pilot: object) -> None:
        await press(pilot, *["s"] * 4, "r", "s", "r", *["s"] * 5, "n", "s", "s", "r", "s", "q")

    session(tmp_path / "live.mcap", play, seed=3)
    live = (tmp_path / "live.mcap").read_bytes()
    result = runner.invoke(
        app, ["run", str(SHAPING), "--trainer-script", str(tmp_path / "live.mcap"), "--out", str(tmp_path / "a.mcap")]
    )
    assert result.exit_code == 0, result.stderr
    assert "the trainer quit after 13 steps" in result.stderr
    assert (tmp_path / "a.mcap").read_bytes() == live
    script = tmp_path / "session.txt"
    script.write_text(
        "# the same presses, by hand\n3: reinforce\n4: reinforce\n9: next-stage\n11: reinforce\n12: quit\n"
    )
    result = runner.invoke(
        app,
        ["run", str(SHAPING), "--seed", "3", "--trainer-script", str(script), "--out", str(tmp_path / "b.mcap")],
    )
    assert result.exit_code == 0, result.stderr
    assert (tmp_path / "b.mcap").read_bytes() == live


def test_a_bad_script_is_refused_with_its_places_and_no_trace(tmp_path: Path, runner: CliRunner) -> None:
    script = tmp_path / "bad.txt"
    script.write_text("3: reinforce\n4: reinforse\n")
    out = tmp_path / "run.mcap"
    result = runner.invoke(app, ["run", str(SHAPING), "--trainer-script", str(script), "--out", str(out)])
    assert result.exit_code == 1
    assert f"{script}:2:4: unknown action 'reinforse'" in result.stderr and "did you mean 'reinforce'?" in result.stderr
    assert "Traceback" not in result.stderr and not out.exists()


def test_trace_view_shows_the_trainer_s_actions_under_their_steps(tmp_path: Path, runner: CliRunner) -> None:
    script = tmp_path / "s.txt"
    script.write_text("2: reinforce\n3: set button reward\n5: quit\n")
    out = tmp_path / "run.mcap"
    assert runner.invoke(app, ["run", str(SHAPING), "--trainer-script", str(script), "--out", str(out)]).exit_code == 0
    view = runner.invoke(app, ["trace", "view", str(out), "--steps", "0:5"])
    assert view.exit_code == 0, view.stderr
    lines = view.stdout.splitlines()
    at = [i for i, line in enumerate(lines) if line.startswith("  [trainer:")]
    assert [lines[i] for i in at] == ["  [trainer: reinforce]", "  [trainer: set button reward]", "  [trainer: quit]"]
    assert (
        lines[at[0] - 1].startswith("2: ")
        and lines[at[0] + 1].startswith("3: ")
        and "SENSE(reward)" in lines[at[0] + 1]
    )


def test_train_will_not_replace_a_file_it_did_not_write(tmp_path: Path, runner: CliRunner) -> None:
    notes = tmp_path / "notes.mcap"
    notes.write_text("my notes")
    result = runner.invoke(app, ["train", str(SHAPING), "--out", str(notes)])
    assert result.exit_code == 1 and "Traceback" not in result.stderr
    assert notes.read_text() == "my notes"


def test_train_help_names_the_keys(runner: CliRunner) -> None:
    result = runner.invoke(app, ["train", "--help"])
    assert result.exit_code == 0
    for words in ("reinforce now", "--seed", "--out", "next stage", "quit"):
        assert words in result.stdout


@pytest.mark.parametrize("name", ["toysort", "dmts"])
def test_any_protocol_can_be_driven_by_hand(tmp_path: Path, name: str) -> None:
    statuses: list[str] = []

    async def play(trainer: TrainerApp, pilot: object) -> None:
        await press(pilot, *["s"] * 5)
        statuses.append(trainer.status_text().splitlines()[1])
        await press(pilot, "n", "s", "s", "q")

    trainer = session(tmp_path / "run.mcap", play, protocol=PROTOCOLS / f"{name}.yaml")
    trace = read_trace(tmp_path / "run.mcap")
    stage = trace.stages[0]
    assert statuses[0].startswith(f"stage 1/{len(trainer.live.engine.protocol.stages)} {stage.stage}: 5 steps")
    if trace.steps[5].phase is not None:  # a trial stage: its trial, phase and figures
        assert f"; trial {trace.steps[5].trial} ({trace.steps[5].phase}): 0 correct, 0 incorrect" in statuses[0]
    assert trace.complete and trace.stages[0].reason == "criterion" and trace.stages[0].t == 5
    assert trainer.live.engine.done
