"""Benchmark: the ``trace`` commands on a short and a very long run, and the command line's start-up.

Writes two traces of the DMTS protocol run by the random subject (by default 4,000 and 1,000,000
steps; the long one takes a minute or two to write and is cached under the temp directory, keyed
by the trace-writing code, so another version of skinnerlab writes its own), then times each
command as a whole process: ``trace view`` (the last trial), ``trace view --steps A:B`` (20 steps
from the middle) and ``trace summary``. For each it prints the median wall time over ``--repeat``
runs and the peak resident memory of the process (``ru_maxrss`` from ``os.wait4``), for both sizes,
and the ratio. The goals (issue 10, item 13): the long run at most 1.5x the short one's time, and at
most 250 MB. Start-up (item 14): ``skinnerlab --version`` and ``trace view`` of the short trace
against ``python -c "import typer"``, goal at most 2x, beside a bare typer app with ``trace view``'s
parameters that does nothing (typer's own floor for a command with parameters).

    .venv/bin/python benchmarks/trace_read.py [--big 1000000] [--small 4000] [--repeat 5]

To compare with another checkout, run it with that checkout first on ``PYTHONPATH`` (e.g.
``PYTHONPATH=/work/main .venv/bin/python benchmarks/trace_read.py``): every command runs with the
same interpreter and path as the benchmark itself.
"""

from __future__ import annotations

import argparse
import hashlib
import json
import os
import statistics
import subprocess
import sys
import tempfile
import time
from pathlib import Path

DMTS = Path(__file__).resolve().parents[1] / "protocols" / "dmts.yaml"
TIME_GOAL = 1.5
"""The long run's time may be at most this multiple of the short run's."""
MEMORY_GOAL_MB = 250
"""And its peak memory at most this many megabytes."""
STARTUP_GOAL = 2.0
"""Start-up may take at most this multiple of ``python -c "import typer"``."""


BARE_TYPER_VIEW = """
from pathlib import Path
from typing import Annotated

import typer

app = typer.Typer()


@app.command()
def view(
    path: Annotated[Path | None, typer.Argument()] = None,
    trial: Annotated[int | None, typer.Option()] = None,
    steps: Annotated[str | None, typer.Option()] = None,
) -> None:
    print(path)


@app.command()
def other() -> None:
    pass


app()
"""
"""A typer app with ``trace view``'s parameters that does nothing: the floor of any such command, since
typer (from 0.28) coerces a command's parameters through pydantic, which it imports for the purpose."""


def writer_key() -> str:
    """A hash of the code that writes traces (the trace writer, its layout, the records): traces
    written by other code are cached apart, and a change to the readers does not rewrite them."""
    import skinnerlab.records
    import skinnerlab.trace

    package = Path(skinnerlab.trace.__file__).parent
    digest = hashlib.sha256()
    for path in [package / "writer.py", package / "layout.py", Path(skinnerlab.records.__file__)]:
        if path.exists():
            digest.update(path.name.encode() + path.read_bytes())
    return digest.hexdigest()[:12]


def make_trace(steps: int, cache: Path) -> Path:
    """The trace of a random subject doing DMTS for ``steps`` steps, written once and cached."""
    from skinnerlab.run import run_protocol

    path = cache / f"dmts-random-{steps}.mcap"
    if path.exists():
        return path
    partial = path.with_suffix(".writing")
    started = time.perf_counter()
    print(f"writing a trace of {steps:,} steps to {path} ...", file=sys.stderr, flush=True)
    run_protocol(
        DMTS,
        seed=0,
        subject="random",
        overrides=[f"max_steps={steps}", "stages.delayed-match.trials=100000000"],
        max_steps=steps,
        out=partial,
        force=True,
    )
    partial.rename(path)
    print(f"  {time.perf_counter() - started:.0f} s, {path.stat().st_size / 1e6:.1f} MB", file=sys.stderr)
    return path


def run_once(command: list[str]) -> tuple[float, float]:
    """The wall time (s) of one run of ``command`` and its peak RSS (MB); a failure ends the benchmark.

    It runs in the temp directory, so that ``python -m skinnerlab`` imports the skinnerlab on the
    path (``PYTHONPATH``, the installed one), not a checkout that happens to be the working directory.
    """
    started = time.perf_counter()
    process = subprocess.Popen(
        command,
        stdout=subprocess.DEVNULL,
        stderr=subprocess.PIPE,
        env={**os.environ, "COLUMNS": "120"},
        cwd=tempfile.gettempdir(),
    )
    error = process.stderr.read().decode() if process.stderr else ""
    _, status, usage = os.wait4(process.pid, 0)
    seconds = time.perf_counter() - started
    if os.waitstatus_to_exitcode(status) != 0:
        raise SystemExit(f"{' '.join(command)} failed:\n{error}")
    return seconds, usage.ru_maxrss / 1024  # kilobytes on Linux


def measure(commands: list[list[str]], repeat: int) -> list[tuple[float, float]]:
    """Per command, the median wall time over ``repeat`` runs and the largest peak RSS (MB).

    The commands take turns, so that a load on the machine that comes and goes falls on all alike.
    """
    runs: list[list[tuple[float, float]]] = [[] for _ in commands]
    for _ in range(repeat):
        for command, found in zip(commands, runs, strict=True):
            found.append(run_once(command))
    return [(statistics.median(t for t, _ in found), max(m for _, m in found)) for found in runs]


IN_PROCESS = """
import json, sys, time
from skinnerlab.trace import figure5, figure6, summary
try:
    from skinnerlab.trace import open_trace
except ImportError:  # a version that reads only whole traces
    from skinnerlab.trace import read_trace as open_trace
path, middle = sys.argv[1], int(sys.argv[2])
started = time.perf_counter()
trace = open_trace(path)
opened = time.perf_counter()
summary(trace)
summarized = time.perf_counter()
figure5(trace) + figure6(trace)
viewed = time.perf_counter()
figure5(trace, steps=(middle, middle + 20))
ranged = time.perf_counter()
print(json.dumps({"open": opened - started, "summary": summarized - opened, "view": viewed - summarized,
                  "range": ranged - viewed}))
"""
"""Times the library calls of the commands inside one process: less noisy than whole commands."""


def in_process(path: Path, steps: int) -> dict[str, float]:
    """Seconds to open the trace, summarize it, take its last trial and a range of steps, in one process."""
    result = subprocess.run(
        [sys.executable, "-c", IN_PROCESS, str(path), str(steps // 2)],
        capture_output=True,
        text=True,
        check=True,
        cwd=tempfile.gettempdir(),
    )
    return json.loads(result.stdout)


def main() -> None:
    """Write (or reuse) the traces, time the commands, print the table and the ratios."""
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--big", type=int, default=1_000_000, help="steps of the long run")
    parser.add_argument("--small", type=int, default=4_000, help="steps of the short run")
    parser.add_argument("--repeat", type=int, default=5, help="runs of each command (the median is kept)")
    parser.add_argument("--cache", type=Path, default=None, help="where the traces are kept")
    parser.add_argument("--json", action="store_true", help="also print the figures as JSON")
    options = parser.parse_args()

    cache = options.cache or Path(tempfile.gettempdir()) / f"skinnerlab-trace-read-{writer_key()}"
    cache.mkdir(parents=True, exist_ok=True)
    small, big = make_trace(options.small, cache), make_trace(options.big, cache)
    cli = [sys.executable, "-m", "skinnerlab"]
    commands = {
        "trace view": lambda path, n: [*cli, "trace", "view", str(path)],
        "trace view --steps": lambda path, n: [*cli, "trace", "view", str(path), "--steps", f"{n // 2}:{n // 2 + 20}"],
        "trace summary": lambda path, n: [*cli, "trace", "summary", str(path)],
    }
    figures: dict[str, dict[str, float]] = {}
    print(f"{'command':<22}{'steps':>10}{'time s':>9}{'peak MB':>9}")
    for name, build in commands.items():
        row = {}
        sizes = (("small", small, options.small), ("big", big, options.big))
        measured = measure([build(path, steps) for _, path, steps in sizes], options.repeat)
        for (label, _, steps), (seconds, megabytes) in zip(sizes, measured, strict=True):
            row[f"{label}_s"], row[f"{label}_mb"] = seconds, megabytes
            print(f"{name:<22}{steps:>10,}{seconds:>9.3f}{megabytes:>9.0f}", flush=True)
        row["ratio"] = row["big_s"] / row["small_s"]
        ok = row["ratio"] <= TIME_GOAL and row["big_mb"] <= MEMORY_GOAL_MB
        print(f"{'':<22}{'ratio':>10}{row['ratio']:>9.2f}{'':>9}  {'meets' if ok else 'MISSES'} the goal", flush=True)
        figures[name] = row

    print(f"\nin one process, s{'open':>13}{'summary':>9}{'last trial':>12}{'steps A:B':>11}")
    for steps, path in ((options.small, small), (options.big, big)):
        times = in_process(path, steps)
        figures[f"in_process_{steps}"] = times
        cells = [
            f"{times[key]:>{width}.4f}" for key, width in (("open", 9), ("summary", 9), ("view", 12), ("range", 11))
        ]
        print(f"{steps:>10,} steps" + "".join(cells))

    floor = cache / "bare_typer_view.py"
    floor.write_text(BARE_TYPER_VIEW, encoding="utf-8")
    startup = [
        [sys.executable, "-c", "import typer"],
        [sys.executable, str(floor), "view", str(small)],
        [*cli, "--version"],
        [*cli, "trace", "view", str(small)],
    ]
    (typer_s, _), (floor_s, _), (version_s, _), (view_s, _) = measure(startup, options.repeat)
    print(f"\nstart-up (median of {options.repeat}):")
    print(f"  python -c 'import typer'   {typer_s:.3f} s")
    print(f"  a bare typer 'view'        {floor_s:.3f} s  {floor_s / typer_s:.2f}x import typer  (typer's own floor)")
    for name, seconds in (("skinnerlab --version", version_s), ("trace view SMALL", view_s)):
        ratio = seconds / typer_s
        verdict = "meets" if ratio <= STARTUP_GOAL else "MISSES"
        print(
            f"  {name:<26} {seconds:.3f} s  {ratio:.2f}x import typer  {verdict} the goal"
            f"  ({seconds / floor_s:.2f}x the bare typer command)"
        )
    figures["startup"] = {
        "import_typer_s": typer_s,
        "bare_typer_view_s": floor_s,
        "version_s": version_s,
        "view_small_s": view_s,
    }
    if options.json:
        print(json.dumps(figures, indent=2))


if __name__ == "__main__":
    main()
