"""How fast the predictor language parses: predictors (and conjunctions) parsed per second.

A benchmark, not a test (speed is never asserted in the suite). It parses a mix of the predictors
printed in Touretzky & Saksida (1997) — Figures 4 and 6, the magazine listing of §2.3, and the
examples of §2.4, §3.1, §4.1 and §4.2 — over and over for ``--seconds`` seconds, after warming the
parser (building the LALR tables and interning the values), and reports the median of
``--repeat`` runs. The README's target is at least 5,000 predictors a second.

    python benchmarks/parse_rate.py                  # 5 repeats of 1 s each
    python benchmarks/parse_rate.py --seconds 3 --repeat 7
"""

from __future__ import annotations

import argparse
import statistics
import sys
import time
from collections.abc import Callable
from typing import Any

from skinnerlab.language import parse_conjunction, parse_predictor

PAPER_PREDICTORS = [
    # Figure 4
    "RECEIVE(water)  ←  HEAR(pump) & GOTO(dispenser)",
    "HEAR(pump)  ←  PRESS(switch1):past & PRESS(switch1)",
    "HEAR(pump)  ←  PRESS(switch2):past & PRESS(switch2)",
    "SEE(light)  ←  NOT(reinforced):past & PRESS(switch1)",
    "SEE(light)  ←  NOT(reinforced):past & PRESS(switch2)",
    "SEE(switch1)  ←  SEE(light) & POKE(poke-port)",
    "SEE(switch2)  ←  SEE(light) & POKE(poke-port)",
    "CAN(PRESS(switch1))  ←  SEE(switch1) & GOTO(sw1-loc)",
    "CAN(PRESS(switch2))  ←  SEE(switch2) & GOTO(sw2-loc)",
    "CAN(POKE(poke-port))  ←  AT(port-loc):fut",
    # Figure 6
    "293: SEE(switch1)  ←  AT(port-loc):past & NOT(reinforced):prev & GOTO(sw1-loc):prev",
    "148: SEE(light)  ←  NOT(reinforced):past & SEE(switch2):prev & GOTO(sw2-loc):prev",
    "107: SEE(light)  ←  NOT(reinforced):past & PRESS(switch2)",
    "230: SEE(switch1)  ←  AT(sw1-loc):past & SEE(light):prev & GOTO(port-loc):prev",
    "299: SEE(switch2)  ←  SEE(light):prev & POKE(poke-port)",
    "44: CAN(PRESS(switch2))  ←  SEE(switch2) & GOTO(sw2-loc)",
    "211: HEAR(pump)  ←  PRESS(switch2):past & SEE(switch1) & PRESS(switch2)",
    "25: RECEIVE(water)  ←  HEAR(PUMP) & AT(A2):fut",
    # §2.3, §2.4
    "# 1: RECEIVE(water) ← GOTO(dispenser) [0.154]",
    "# 2: RECEIVE(water) ← HEAR(pump) [0.3]",
    "# 3: RECEIVE(water) ← HEAR(pump) & GOTO(dispenser) [1.0]",
    "HEAR(pump) ← PRESS(bar) [1.0]",
    "CAN(PRESS(bar)) ← AT(ne-corner):fut [1.0]",
    # §3.1, §4.1, §4.2 (with the ASCII arrow for some, as protocol files may write it)
    "HEAR(pump)  <-  PRESSS(switch1):past & PRESS(switch1)",
    "RECEIVE(water) <- HEAR(pump) & AT(dispenser):fut",
    "HEAR(pump) <- PRESS(switch1):past & SEE(switch2) & PRESS(switch1)",
    "SEE(switch1) <- AT(sw1-loc):prev & SEE(light):prev & POKE(poke-port)",
    "SEE(switch2) ← NOT(reinforced):past & SEE(light):past & POKE(poke-port)",
    "SENSE(reward) ← HOLDING(pink-toy) & DROP-AT(loc1)",
    "SENSE(reward) ← HOLDING(green-toy) & DROP-AT(loc3)",
]


def antecedent(text: str) -> str:
    """The conjunction of a predictor's text: what lies between the arrow and the rate."""
    after_arrow = text.replace("<-", "←").split("←", 1)[1]
    return after_arrow.split("[", 1)[0].strip()


# The antecedents alone, for parse_conjunction.
PAPER_CONJUNCTIONS = [antecedent(text) for text in PAPER_PREDICTORS]


def rate(parse: Callable[[str], Any], texts: list[str], seconds: float) -> float:
    """Texts parsed per second, parsing ``texts`` round after round for about ``seconds``."""
    count = 0
    start = time.perf_counter()
    deadline = start + seconds
    while True:
        for text in texts:
            parse(text)
        count += len(texts)
        now = time.perf_counter()
        if now >= deadline:
            return count / (now - start)


def measure(name: str, parse: Callable[[str], Any], texts: list[str], seconds: float, repeat: int) -> float:
    """Warm up, run ``repeat`` timed rounds, print and return the median rate."""
    for text in texts:  # build the parser and intern every value before timing
        parse(text)
    rates = [rate(parse, texts, seconds) for _ in range(repeat)]
    median = statistics.median(rates)
    print(
        f"{name:<18} {median:>10,.0f} /s  {1e6 / median:7.1f} µs each"
        f"  (median of {repeat}; min {min(rates):,.0f}, max {max(rates):,.0f})"
    )
    return median


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--seconds", type=float, default=1.0, help="length of each timed run (default 1)")
    parser.add_argument("--repeat", type=int, default=5, help="number of timed runs (default 5)")
    options = parser.parse_args(argv)
    if options.seconds <= 0 or options.repeat < 1:
        parser.error("--seconds must be positive and --repeat at least 1")
    print(
        f"python {sys.version.split()[0]}; {len(PAPER_PREDICTORS)} predictors from the paper; "
        f"{options.repeat} × {options.seconds:g} s"
    )
    measure("parse_predictor", parse_predictor, PAPER_PREDICTORS, options.seconds, options.repeat)
    measure("parse_conjunction", parse_conjunction, PAPER_CONJUNCTIONS, options.seconds, options.repeat)
    return 0


if __name__ == "__main__":
    sys.exit(main())
