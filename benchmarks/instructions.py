"""Benchmark: instructions a step, counted by valgrind's callgrind, for a change's before and after.

Seconds on a shared machine swing with whatever else it runs; instructions do not. This runs one
seed of a protocol under ``valgrind --tool=callgrind`` twice in fresh processes, once with one run
and once with two after the same loading, and reports the second run alone (the difference), so the
protocol's loading and the imports cancel out. The garbage collector is off and ``PYTHONHASHSEED``
is fixed in the measured processes, so the count is the same from one try to the next (string
hashing otherwise moves it by about 1%). Instructions are not seconds (docs/model.md, "Speed"):
use this to see whether a change does less work, and ``run_rate.py --versus`` for what it gives.

    python benchmarks/instructions.py                          # the skinnerbot on dmts.yaml, seed 0
    python benchmarks/instructions.py --subject random         # the engine alone
    python benchmarks/instructions.py --trace                  # and what the trace adds to a run

Run it from each install's own Python to compare two commits (each ``pip install .`` in its own
virtual environment): the measured processes import that install's skinnerlab, never a source tree
in the current folder, and the first line says which they ran and what of it is compiled. It needs
valgrind (Debian's ``valgrind`` package), and takes a few minutes.
"""

from __future__ import annotations

import argparse
import os
import re
import shutil
import subprocess
import sys
import tempfile
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]

#: The measured process: load the protocol, turn the collector off, then the runs it is told.
CHILD = """
import sys
sys.path = [entry for entry in sys.path if entry not in ("", ".")]  # the install, not a source tree in the cwd
import gc, tempfile
from pathlib import Path
from skinnerlab.protocol import load_protocol
from skinnerlab.run import run_protocol
protocol, seed, runs = sys.argv[1], int(sys.argv[3]), sys.argv[4:]
overrides = sys.argv[2].split("\\n") if sys.argv[2] else []
loaded = load_protocol(protocol, overrides)
gc.disable()
with tempfile.TemporaryDirectory() as folder:
    out = Path(folder) / "run.mcap"
    for run in runs:
        result = run_protocol(loaded, seed=seed, trace=run == "on", out=out, force=True)
from skinnerlab.subjects.skinnerbot import compiled_modules
print(Path(sys.modules["skinnerlab"].__file__).parent, ", ".join(compiled_modules()) or "none", sep="\\t")
print(result.steps)
"""


def instructions(protocol: str, overrides: list[str], seed: int, runs: list[str]) -> tuple[int, int, str]:
    """Instructions of a process that loads ``protocol`` and does ``runs`` ("off" or "on": the
    trace), the steps of its last run, and the package it ran (its folder and compiled modules)."""
    with tempfile.TemporaryDirectory() as folder:
        command = [
            "valgrind",
            "--tool=callgrind",
            f"--callgrind-out-file={Path(folder) / 'callgrind.out'}",
            sys.executable,
            "-c",
            CHILD,
            protocol,
            "\n".join(overrides),
            str(seed),
            *runs,
        ]
        environment = {**os.environ, "PYTHONHASHSEED": "0"}
        done = subprocess.run(command, capture_output=True, text=True, env=environment, check=False)
    found = re.search(r"Collected : (\d+)", done.stderr)
    if done.returncode != 0 or found is None:
        sys.exit(f"error: the measured run failed:\n{done.stderr[-2000:]}")
    return int(found.group(1)), int(done.stdout.split()[-1]), done.stdout.splitlines()[-2]


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("--protocol", default=str(ROOT / "protocols" / "dmts.yaml"))
    parser.add_argument("--subject", default="skinnerbot", help="a subject kind, or 'protocol' for the protocol's own")
    parser.add_argument("--set", dest="overrides", action="append", default=[], help="a protocol override")
    parser.add_argument("--seed", type=int, default=0)
    parser.add_argument("--trace", action="store_true", help="also count what the trace adds to one run")
    args = parser.parse_args()
    if shutil.which("valgrind") is None:
        sys.exit("error: valgrind is not installed (Debian: apt install valgrind)")
    overrides = list(args.overrides) + ([] if args.subject == "protocol" else [f"subject={{kind: {args.subject}}}"])
    # the trace's caches (schemas, the writer's imports) are warmed by a first run with it on, in every case
    one, steps, package = instructions(args.protocol, overrides, args.seed, ["on"])
    two, _, _ = instructions(args.protocol, overrides, args.seed, ["on", "off"])
    run = two - one
    folder, compiled = package.split("\t", 1)
    print(f"skinnerlab at {folder}; compiled: {compiled}")
    print(f"{args.protocol} · {args.subject} · seed {args.seed} · trace off: {run / 1e6:,.1f} M instructions a run")
    print(f"{steps:,} steps: {run / steps / 1e3:,.1f} k instructions a step")
    if args.trace:
        with_trace, _, _ = instructions(args.protocol, overrides, args.seed, ["on", "on"])
        extra = with_trace - two
        print(f"trace on: {extra / 1e6:,.1f} M more, +{extra / run:.1%} ({extra / steps / 1e3:,.1f} k a step)")


if __name__ == "__main__":
    main()
