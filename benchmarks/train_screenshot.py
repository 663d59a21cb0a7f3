"""The README's picture of ``skinnerlab train`` (docs/img/train.svg), and how fast a hand shapes a lever press.

Runs the live trainer headless in an 80x24 terminal on ``protocols/shaping.yaml`` with Textual's Pilot
pressing the keys a good trainer would: ``s`` to take a step, then ``r`` when the step shown was a press
of the lever (or, in the first 60 steps, going to the lever: successive approximation). It saves the
screen as SVG and prints, for a few seeds, the lever presses per 100 steps as shaping goes on, so the
README's "a few minutes" can be checked: at 2 steps a second, 100 steps are 50 seconds.

    python benchmarks/train_screenshot.py            # writes docs/img/train.svg, prints the table
    python benchmarks/train_screenshot.py --seeds 5  # more seeds in the table
"""

from __future__ import annotations

import argparse
import asyncio
import tempfile
from pathlib import Path

from skinnerlab.cli.train_app import Feed, TrainerApp
from skinnerlab.records import StepRecord
from skinnerlab.run import LiveRun
from skinnerlab.trace import read_trace

ROOT = Path(__file__).resolve().parents[1]
SHAPING = ROOT / "protocols" / "shaping.yaml"
PICTURE = ROOT / "docs" / "img" / "train.svg"
APPROACH = 60  # steps in which going to the lever side is rewarded too


def rewarded(step: StepRecord) -> bool:
    """What the trainer of this script rewards: a press; early on, going to the lever."""
    return step.action == "PRESS(lever)" or (step.t < APPROACH and step.action == "GOTO(lever-side)")


def shape(seed: int, steps: int, out: Path, picture: Path | None) -> list[int]:
    """One session of ``steps`` steps; the lever presses in each 100 steps."""
    feed = Feed()
    live = LiveRun(SHAPING, seed=seed, out=out, force=True, watch=feed.write)
    trainer = TrainerApp(live, feed)

    async def main() -> None:
        async with trainer.run_test(size=(80, 24)) as pilot:
            for _ in range(steps):
                await pilot.press("s")
                if feed.last_step is not None and rewarded(feed.last_step):
                    await pilot.press("r")
            await pilot.pause()
            if picture is not None:
                picture.parent.mkdir(parents=True, exist_ok=True)
                picture.write_text(trainer.export_screenshot(title="skinnerlab train protocols/shaping.yaml"))
            await pilot.press("q")

    try:
        asyncio.run(main())
    finally:
        live.close()
    presses = [0] * ((steps + 99) // 100)
    for step in read_trace(out).steps:
        if step.action == "PRESS(lever)":
            presses[step.t // 100] += 1
    return presses


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--seeds", type=int, default=3)
    parser.add_argument("--steps", type=int, default=400)
    parser.add_argument("--picture-steps", type=int, default=120, help="steps before the screenshot (seed 0)")
    options = parser.parse_args()
    with tempfile.TemporaryDirectory() as folder:
        shape(0, options.picture_steps, Path(folder) / "picture.mcap", PICTURE)
        print(f"wrote {PICTURE.relative_to(ROOT)}")
        print("lever presses per 100 steps, a press (and early on, going to the lever) rewarded by hand:")
        print("seed  " + "  ".join(f"{100 * i:>3}-{100 * i + 99:<3}" for i in range((options.steps + 99) // 100)))
        for seed in range(options.seeds):
            presses = shape(seed, options.steps, Path(folder) / f"seed{seed}.mcap", None)
            print(f"{seed:>4}  " + "  ".join(f"{count:>7}" for count in presses))


if __name__ == "__main__":
    main()
