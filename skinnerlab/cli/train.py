"""``skinnerlab train PROTOCOL``: train the skinnerbot by hand, live in the terminal (§4.2; Sniffy the Virtual Rat).

The command is thin: it opens the run and its trace (:class:`~skinnerlab.run.LiveRun`, which refuses to
replace a file it did not write before anything is shown), runs the Textual app of
:mod:`skinnerlab.cli.train_app` over it, and saves the trace when the app closes, however it closes.
Textual is the optional extra ``tui``; the rest of the command line works without it.
"""

from __future__ import annotations

from pathlib import Path
from typing import Annotated

import typer

from skinnerlab.cli.app import ProtocolArgument, app, fail, reports_errors

KEYS = """Keys: space run/pause · s one step · - slower · + faster · x as fast as it goes ·
r reinforce now (the protocol's trainer reinforcer, received at the next step: reward the action
you just saw) · d set a device (a picker) · n next stage · q quit (the trace is saved)."""


@app.command(epilog=KEYS)
@reports_errors
def train(
    protocol: ProtocolArgument,
    seed: Annotated[
        int | None, typer.Option(min=0, help="The seed of every random choice (default: the protocol's).")
    ] = None,
    out: Annotated[
        Path | None, typer.Option("--out", "-o", help="The trace file (default: runs/<protocol>-seed<seed>.mcap).")
    ] = None,
    force: Annotated[
        bool, typer.Option("--force", help="Replace an existing trace file (only a skinnerlab trace is ever replaced).")
    ] = False,
) -> None:
    """Train by hand: run PROTOCOL live, reinforce what you see, and keep the trace (replay it with run
    --trainer-script)."""
    try:
        from skinnerlab.cli.train_app import Feed, TrainerApp
    except ImportError as error:
        raise fail(f"error: skinnerlab train needs Textual ({error}): pip install 'skinnerlab[tui]'") from None
    from skinnerlab.run import LiveRun

    feed = Feed()
    live = LiveRun(protocol, seed=seed, out=out, force=force, watch=feed.write)
    try:
        TrainerApp(live, feed).run()
    finally:
        path = live.close()
    ending = live.engine.ending
    steps = ending.steps if ending is not None else live.engine.t
    print(f"{steps} steps; trace: {path}   (replay it: skinnerlab run {protocol} --trainer-script {path})")
