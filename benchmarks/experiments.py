"""Experiment: the paper's other experiments and DMTS's predictor economy, over fresh seeds (issue 13 §4).

    python benchmarks/experiments.py                                  # seeds 100..119, every experiment, 2 jobs
    python benchmarks/experiments.py --seeds 100..104 --experiments magazine extinction
    python benchmarks/experiments.py --write docs/experiments.md      # the report, as docs/experiments.md
    python benchmarks/experiments.py --check docs/experiments.md      # exit 1 when the doc is stale

Each experiment runs its protocol (``protocols/NAME.yaml``) on every seed with each variant of the subject: the
defaults, ``--set subject.preset=paper`` (every literal reading of the paper at once), and the proposals of this
report (``PROPOSALS``). A run's records are read from the engine's ``ListSink`` and sorted into the outcomes the
paper describes (``classify_*``, tested on hand-made records in tests/test_experiments.py); the report gives, per
experiment, how many seeds show each outcome under each variant, the medians of its figures, and what the paper
says, the cause of each shortfall and what was changed. Runs are deterministic per seed: ``--jobs`` only changes
the time taken, and ``--check`` reruns everything and compares the text.
"""

from __future__ import annotations

import argparse
import statistics
import subprocess
import sys
import time
from collections import Counter
from collections.abc import Callable, Iterable, Sequence
from concurrent.futures import ProcessPoolExecutor
from dataclasses import dataclass
from pathlib import Path

from departures import ROOT, seeds_text

from skinnerlab.batch import parse_seeds
from skinnerlab.engine import ListSink, simulate
from skinnerlab.protocol import parse_protocol
from skinnerlab.records import (
    PredictorRecord,
    Record,
    ReinforcerRecord,
    StageRecord,
    StepRecord,
    TrialRecord,
)
from skinnerlab.trace.tables import LAST_TRIALS

Figures = dict[str, bool | float]
"""One run's outcomes (``bool``: counted over the seeds) and figures (``float``: their median), by name."""

# -- reading predictors ----------------------------------------------------------------------------------------


def rule(text: str) -> tuple[str, frozenset[str]]:
    """A predictor's text as (consequent, set of antecedent terms): ``A ← B & C`` and ``A ← C & B`` are one rule."""
    consequent, _, antecedent = text.partition(" ← ")
    return consequent.strip(), frozenset(term.strip() for term in antecedent.split(" & ") if term.strip())


def live_rules(records: Iterable[Record]) -> set[tuple[str, frozenset[str]]]:
    """The rules of the predictors alive at the end: created and not deleted."""
    alive: dict[int, str] = {}
    for r in records:
        if isinstance(r, PredictorRecord):
            if r.event == "created":
                alive[r.id] = r.text
            elif r.event == "deleted":
                alive.pop(r.id, None)
    return {rule(text) for text in alive.values()}


def first_created(records: Iterable[Record]) -> dict[tuple[str, frozenset[str]], int]:
    """Each rule's first creation step."""
    out: dict[tuple[str, frozenset[str]], int] = {}
    for r in records:
        if isinstance(r, PredictorRecord) and r.event == "created":
            out.setdefault(rule(r.text), r.t)
    return out


def last_accuracy(trials: Sequence[TrialRecord]) -> float:
    """Correct / judged over the last 20 judged-or-not trials given, 0 when none was judged."""
    outcomes = [t.outcome for t in trials][-LAST_TRIALS:]
    judged = outcomes.count("correct") + outcomes.count("incorrect")
    return outcomes.count("correct") / judged if judged else 0.0


def stage_span(records: Iterable[Record], stage: str) -> tuple[int, int] | None:
    """The first and last step of a stage that ended, or None."""
    for r in records:
        if isinstance(r, StageRecord) and r.stage == stage:
            return r.start, r.t
    return None


# -- magazine training (§2.3) ----------------------------------------------------------------------------------

WATER = "RECEIVE(water)"
MAGAZINE_1 = rule("RECEIVE(water) ← GOTO(dispenser)")
MAGAZINE_2 = rule("RECEIVE(water) ← HEAR(pump)")
MAGAZINE_3 = rule("RECEIVE(water) ← HEAR(pump) & GOTO(dispenser)")
DISPENSER = "GOTO(dispenser)"
EARLY_VISITS = 3
"""The first water is early when it comes before the rat's third GOTO(dispenser): only then can GOTO(dispenser),
rewarded once in n <= 3 tries (M(1, 2) = 0.206, M(1, 3) = 0.203), outrank HEAR(pump) at its first pump (M(1, 1) =
0.2) by merit at creation (§2.6)."""
MAGAZINE_3_FUT = rule("RECEIVE(water) ← HEAR(pump) & AT(dispenser):fut")
"""§4.1's equivalent of #3, learned "at nearly the same time"."""


def classify_magazine(records: Sequence[Record]) -> Figures:
    """§2.3: #1 RECEIVE(water) ← GOTO(dispenser), #2 ← HEAR(pump), #3 ← HEAR(pump) & GOTO(dispenser), in that order."""
    first = first_created(records)
    alive = live_rules(records)
    water = sorted((t, r) for r, t in first.items() if r[0] == WATER)
    steps = [s for s in records if isinstance(s, StepRecord)]
    drunk = next((s.t for s in steps if WATER in s.received), None)
    visits = sum(1 for s in steps if drunk is not None and s.t < drunk - 1 and s.action == DISPENSER)
    early = drunk is not None and visits < EARLY_VISITS
    made = [first.get(p) for p in (MAGAZINE_1, MAGAZINE_2, MAGAZINE_3)]
    ordered = all(t is not None for t in made) and made == sorted(t for t in made if t is not None)
    return {
        "#3 alive at the end": MAGAZINE_3 in alive,
        "#3 or §4.1's AT(dispenser):fut form alive at the end": bool({MAGAZINE_3, MAGAZINE_3_FUT} & alive),
        "#1 created": made[0] is not None,
        "#2 created": made[1] is not None,
        "#3 created": made[2] is not None,
        "#1, #2, #3 created in the paper's order": ordered,
        "the first water predictor is #1": bool(water) and water[0][1] == MAGAZINE_1,
        "the first water came before the third GOTO(dispenser)": early,
        "the first water predictor is #1, the first water early": bool(water) and water[0][1] == MAGAZINE_1 and early,
        "water predictors created": float(len([p for p in records if _created(p, WATER)])),
    }


def _created(record: Record, consequent: str) -> bool:
    return isinstance(record, PredictorRecord) and record.event == "created" and record.consequent == consequent


# -- bar pressing (§2.4, §2.5) ---------------------------------------------------------------------------------

SHUTTLE = 0.9
"""The shuttle of §2.5, and the sorting of §4.2: at least this accuracy over the last 20 trials."""
PUMP_PRESS = rule("HEAR(pump) ← PRESS(bar)")
CAN_PRESS = rule("CAN(PRESS(bar)) ← AT(ne-corner):fut")


def classify_barpress(records: Sequence[Record]) -> Figures:
    """§2.4-§2.5: HEAR(pump) ← PRESS(bar), CAN(PRESS(bar)) ← AT(ne-corner):fut, magazine #3, and the shuttle."""
    alive = live_rules(records)
    stages = [r for r in records if isinstance(r, StageRecord)]
    pump_rules = [r for r in alive if r[0] == "HEAR(pump)" and "PRESS(bar)" in r[1]]
    trials = [t for t in records if isinstance(t, TrialRecord) and t.stage == "bar-press"]
    shuttle = len(trials) >= LAST_TRIALS and last_accuracy(trials) >= SHUTTLE
    full = {PUMP_PRESS, CAN_PRESS, MAGAZINE_3} <= alive and shuttle
    return {
        "HEAR(pump) ← PRESS(bar) alive at the end": PUMP_PRESS in alive,
        "a HEAR(pump) rule with PRESS(bar) alive at the end": bool(pump_rules),
        "CAN(PRESS(bar)) ← AT(ne-corner):fut alive at the end": CAN_PRESS in alive,
        "magazine #3 alive at the end": MAGAZINE_3 in alive,
        "shuttle: 18 of the last 20 presses followed by drinking": shuttle,
        "the full §2.5 outcome (the three rules and the shuttle)": full,
        "bar-press trials": float(len(trials)),
        "last-20 bar-press accuracy": last_accuracy(trials),
        "regressions to magazine training": float(sum(1 for r in stages if r.reason == "regress")),
    }


# -- toy sorting (§4.2) ----------------------------------------------------------------------------------------

PINK = rule("SENSE(reward) ← HOLDING(pink-toy) & DROP-AT(loc1)")
GREEN = rule("SENSE(reward) ← HOLDING(green-toy) & DROP-AT(loc3)")


def classify_toysort(records: Sequence[Record]) -> Figures:
    """§4.2: SENSE(reward) ← HOLDING(pink-toy) & DROP-AT(loc1), the green one, and the sorting."""
    alive = live_rules(records)
    trials = [t for t in records if isinstance(t, TrialRecord) and t.stage == "sort"]
    can_drop = [r for r in alive if r[0].startswith("CAN(DROP-AT(") and any(t.startswith("HOLDING(") for t in r[1])]
    return {
        "the pink rule alive at the end": PINK in alive,
        "the green rule alive at the end": GREEN in alive,
        "both alive at the end": {PINK, GREEN} <= alive,
        "a CAN(DROP-AT(..)) rule with HOLDING(..) alive at the end": bool(can_drop),
        "sorting: 18 of the last 20 toys sorted": len(trials) >= LAST_TRIALS and last_accuracy(trials) >= SHUTTLE,
        "sort trials": float(len(trials)),
        "last-20 sort accuracy": last_accuracy(trials),
    }


# -- extinction (§2.1.2) ---------------------------------------------------------------------------------------

LEVER = "PRESS(lever)"
EXTINCTION = "extinction"
WINDOW = 200
"""Steps over which the press rate is taken: before extinction, at its start and at its end."""
BIN = 50
"""A burst is a bin of this many steps, early in extinction, with more presses than the bins before it had."""


def press_rate(steps: Sequence[StepRecord]) -> float:
    """Presses per 100 steps."""
    return 100.0 * sum(1 for s in steps if s.action == LEVER) / len(steps) if steps else 0.0


def classify_extinction(records: Sequence[Record]) -> Figures:
    """§2.1.2: pressing rises at first (a burst), then falls; the nonstationarity reset fires."""
    span = stage_span(records, EXTINCTION)
    steps = [s for s in records if isinstance(s, StepRecord)]
    during = [s for s in steps if s.stage == EXTINCTION]
    before = [s for s in steps if span is not None and s.t < span[0]][-WINDOW:]
    pre, start, end = press_rate(before), press_rate(during[:WINDOW]), press_rate(during[-WINDOW:])
    early = max((press_rate(during[i : i + BIN]) for i in range(0, min(WINDOW, len(during)), BIN)), default=0.0)
    resets = [
        r
        for r in records
        if isinstance(r, ReinforcerRecord) and r.event == "reset" and span is not None and span[0] <= r.t <= span[1]
    ]
    pump_reset = any(r.reinforcer == "HEAR(pump)" for r in resets)
    spent = any(
        isinstance(r, ReinforcerRecord)
        and r.event == "reset"
        and r.reinforcer == "HEAR(pump)"
        and span is not None
        and r.t < span[0]
        for r in records
    )
    burst, falls = early > pre, end < pre / 2
    return {
        "a burst: a 50-step bin of the first 200 steps pressed faster than the last 200 before": burst,
        "responding falls: under half the rate before, in the last 200 steps": falls,
        "a nonstationarity reset of HEAR(pump) in extinction": pump_reset,
        "any nonstationarity reset in extinction": bool(resets),
        "a HEAR(pump) reset already before extinction": spent,
        "burst, fall and HEAR(pump) reset": burst and falls and pump_reset,
        "fall and HEAR(pump) reset": falls and pump_reset,
        "presses per 100 steps, last 200 before": pre,
        "presses per 100 steps, fastest 50-step bin of the first 200 of extinction": early,
        "presses per 100 steps, first 200 of extinction": start,
        "presses per 100 steps, last 200 of extinction": end,
    }


# -- DMTS's predictor economy (§4.1) ---------------------------------------------------------------------------

SWITCHES = ("SEE(switch1)", "SEE(switch2)")
KINDS = ("SEE(light)", "CAN(PRESS(..))", "HEAR(pump)", "RECEIVE(water)", "CAN(POKE(poke-port))")
"""The other consequents of DMTS, CAN(PRESS(switch1)) and CAN(PRESS(switch2)) as one."""


def _kind(consequent: str) -> str:
    return "CAN(PRESS(..))" if consequent.startswith("CAN(PRESS(") else consequent


def classify_dmts(records: Sequence[Record]) -> Figures:
    """§4.1: about 300 predictors created, nearly 200 for SEE(switch1)/SEE(switch2); accuracy on two-switch trials."""
    created = [r for r in records if isinstance(r, PredictorRecord) and r.event == "created"]
    stages = [r for r in records if isinstance(r, StageRecord)]
    final = stages[-1].stage if stages else None
    choice = [t for t in records if isinstance(t, TrialRecord) and t.stage == final and not t.correction]
    seen: set[tuple[str, frozenset[str]]] = set()
    again = 0
    for r in created:
        again += rule(r.text) in seen
        seen.add(rule(r.text))
    switch = sum(1 for r in created if r.consequent in SWITCHES)
    accuracy = last_accuracy(choice)
    kinds = Counter(_kind(r.consequent) for r in created)
    unexpected = sum(1 for r in created if r.consequent in SWITCHES and r.reason == "unexpected reward")
    return {
        "last-20 accuracy ≥ 0.8 (non-correction trials)": accuracy >= 0.8,
        "last-20 accuracy (non-correction trials)": accuracy,
        "predictors created": float(len(created)),
        "for SEE(switch1)/SEE(switch2)": float(switch),
        "share for SEE(switch1)/SEE(switch2)": switch / len(created) if created else 0.0,
        "for SEE(switch1)/SEE(switch2), at an unexpected one": float(unexpected),
        "for SEE(switch1)/SEE(switch2), after a false alarm": float(switch - unexpected),
        **{f"for {kind}": float(kinds[kind]) for kind in KINDS},
        "in the final stage": float(sum(1 for r in created if stages and r.t >= stages[-1].start)),
        "re-created (a rule created before)": float(again),
        "trials": float(sum(1 for t in records if isinstance(t, TrialRecord))),
    }


# -- the experiments, their variants, and the runs -------------------------------------------------------------

BEFORE = "eab4f97685b6bd61d318736644f353745d6a4a70"
"""The commit before this report changed barpress.yaml, toysort.yaml and extinction.yaml (issue 13 §4)."""


@dataclass(frozen=True)
class Variant:
    """A named set of ``--set`` overrides; ``revision``: the protocol as it was at that commit (else the tree's)."""

    name: str
    overrides: tuple[str, ...] = ()
    revision: str | None = None


@dataclass(frozen=True)
class Experiment:
    """A protocol, how its runs are sorted into the paper's outcomes, and whether this report changed it."""

    name: str
    protocol: str
    classify: Callable[[Sequence[Record]], Figures]
    changed: bool = False
    extra: tuple[Variant, ...] = ()


EXPERIMENTS = {
    e.name: e
    for e in (
        Experiment("magazine", "magazine", classify_magazine),
        Experiment(
            "barpress",
            "barpress",
            classify_barpress,
            changed=True,
            extra=tuple(
                Variant(f"magazine ends at {n} waters", (f"stages.magazine.criterion.reinforcers={n}",))
                for n in (20, 40)
            ),
        ),
        Experiment("toysort", "toysort", classify_toysort, changed=True),
        Experiment("extinction", "extinction", classify_extinction, changed=True),
        Experiment("dmts", "dmts", classify_dmts),
    )
}


PRESETS = (Variant("default"), Variant("preset=paper", ("subject.preset=paper",)))
OLD = Variant("default, protocol before", (), BEFORE)
PROPOSALS = (
    Variant("creation_min_merit=0.201", ("subject.creation_min_merit=0.201",)),
    Variant("creation_min_merit=0.25", ("subject.creation_min_merit=0.25",)),
    Variant(
        "deletion.cooldown=300, cooldown_rule_1=true",
        ("subject.deletion.cooldown=300", "subject.deletion.cooldown_rule_1=true"),
    ),
)
"""Readings measured beside the presets for DMTS's predictor economy, and what they cost elsewhere."""


def variants_of(experiment: Experiment) -> list[Variant]:
    """The presets, the protocol before this report's change (if it changed), its own extra variants, the proposals."""
    return [*PRESETS, *([OLD] if experiment.changed else []), *experiment.extra, *PROPOSALS]


@dataclass(frozen=True)
class Result:
    """One run's figures."""

    experiment: str
    variant: str
    seed: int
    figures: Figures


Job = tuple[str, Variant, int]


def protocol_text(name: str, revision: str | None) -> str:
    """``protocols/NAME.yaml``, from the work tree or as it was at ``revision``."""
    if revision is None:
        return (ROOT / "protocols" / f"{name}.yaml").read_text(encoding="utf-8")
    shown = subprocess.run(
        ["git", "show", f"{revision}:protocols/{name}.yaml"], cwd=ROOT, capture_output=True, text=True, check=True
    )
    return shown.stdout


def run_one(job: Job) -> Result:
    """Run one experiment with one variant on one seed, and classify its records."""
    name, variant, seed = job
    experiment = EXPERIMENTS[name]
    text = protocol_text(experiment.protocol, variant.revision)
    protocol = parse_protocol(text, f"protocols/{experiment.protocol}.yaml", variant.overrides).protocol
    sink = ListSink()
    simulate(protocol, sink, seed=seed)
    return Result(name, variant.name, seed, experiment.classify(sink.records))


def jobs_for(names: Sequence[str], seeds: Sequence[int]) -> list[Job]:
    """Every run: each experiment under each of its variants on every seed."""
    return [(n, v, s) for n in names for v in variants_of(EXPERIMENTS[n]) for s in seeds]


def summary_table(results: Sequence[Result], variants: Sequence[str]) -> str:
    """A row per outcome or figure: seeds showing it (outcomes), or the median (figures), per variant."""
    by: dict[str, list[Result]] = {}
    for r in results:
        by.setdefault(r.variant, []).append(r)
    names: list[str] = []
    for r in results:
        names += [k for k in r.figures if k not in names]
    columns = [v for v in variants if v in by]
    lines = ["| | " + " | ".join(f"`{v}`" for v in columns) + " |", "|:---|" + "---:|" * len(columns)]
    for name in names:
        cells = []
        for v in columns:
            values = [r.figures[name] for r in by[v] if name in r.figures]
            if all(isinstance(x, bool) for x in values):
                cells.append(f"{sum(values)}/{len(values)}")
            else:
                cells.append(_median(values))
        lines.append(f"| {name} | " + " | ".join(cells) + " |")
    return "\n".join(lines)


def _median(values: Sequence[float]) -> str:
    if not values:
        return "—"
    m = statistics.median(values)
    return f"{m:.0f}" if m == int(m) and m >= 2 else f"{m:.3f}"


@dataclass(frozen=True)
class Account:
    """What the report says of one experiment beside its table: the paper, the cause of each shortfall, the change."""

    title: str
    paper: str
    why: str
    changed: str


ACCOUNTS = {
    "magazine": Account(
        "Magazine training (§2.3), `protocols/magazine.yaml`",
        "A typical sequence of learned predictors: #1 `RECEIVE(water) ← GOTO(dispenser)` [0.154], #2 "
        "`RECEIVE(water) ← HEAR(pump)` [0.3], #3 `RECEIVE(water) ← HEAR(pump) & GOTO(dispenser)` [1.0]. #1 gives many "
        "false expectations and is soon dropped; #2 cannot be satisfied by the rat's own actions; #3 drives behaviour.",
        "The end is the paper's: #3 (or its §4.1 twin with `AT(dispenser):fut`) is alive at the end in nearly every "
        "seed. The order is the model's, not the protocol's. A new predictor is the candidate of top *merit* (§2.6), "
        "and at the first water every term that held has been rewarded once, so the rarest wins: M(1, n) is largest "
        "for n = 2 or 3 (0.206, 0.203), then M(1, 1) = 0.2, and it falls with n after that. `HEAR(pump)` has been "
        "true once per pump. `GOTO(dispenser)` has been done on about a quarter of all steps, so it tops the list "
        "only when the first water comes before the rat's third `GOTO(dispenser)`. The table shows that the seeds "
        "whose first water predictor is #1 are exactly seeds of that kind. After that first water, #1's reward rate "
        "is lower than #2's, as the paper's own figures say (0.154 against 0.3), so no merit ranking will choose it. "
        "`HEAR(pump):prev` and `:past` (water stays 3 steps) and `AT(dispenser):fut` (the place `GOTO(dispenser)` "
        "leads to) are as good as the terms the paper names, and they share the wins.",
        "Nothing. The paper gives no detail of its magazine training that would make the order more likely, and "
        "making the first pump come at once would stage the result rather than reproduce it.",
    ),
    "barpress": Account(
        "Bar pressing (§2.4-§2.5), `protocols/barpress.yaml`",
        "After magazine training the trainer stops the free pumps ('at about this point', once `HEAR(pump)` is a "
        "secondary reinforcer) and only bar presses run the pump. The rat learns `HEAR(pump) ← PRESS(bar)` [1.0]. "
        "Since `PRESS(bar)` cannot be done at the dispenser, it also learns `CAN(PRESS(bar)) ← AT(ne-corner):fut` "
        "[1.0]. It then shuttles between the bar and the dispenser.",
        "Before the change the cause was the protocol. Magazine training ran a fixed 600 steps (some 50 waters), "
        "long after `HEAR(pump)` had been acquired (§2.4: after a few waters), and every idle press in that time "
        "counted against `PRESS(bar)` in `HEAR(pump)`'s table (counts run from the reinforcer's acquisition, §2.3). "
        "At the first real press, a conjunction grown later with fresh counts, such as `NOT(reinforced):past & "
        "PRESS(bar)`, outranked `PRESS(bar)` by merit. Being right, it was never replaced: §2.6 creates no "
        "predictor once there are no false alarms and no unexpected rewards. The shorter the magazine training, the "
        "more seeds learn the minimal rule: compare the columns `magazine ends at 20 waters` and `… 40 waters` "
        "with `default` (30) and the protocol before. 30 rather than 20 because the tabular learners need the "
        "longer magazine training to finish bar pressing (tests/subjects/tabular_support.py: SARSA, seed 2, "
        "regresses without end at 20). What is left is §2.6 itself ('a strictly "
        "minimal set of predictors is not always attained'). A right rule with extra terms (`GOTO(ne-corner):prev "
        "& PRESS(bar)`) is kept when the minimal one was never made, and a rule with `GOTO(ne-corner)` is never "
        "blocked at the dispenser, so it raises no CAN goal.",
        "`barpress.yaml`: the free pumps stop after 30 waters, or at 600 steps as before.",
    ),
    "toysort": Account(
        "Toy sorting (§4.2), `protocols/toysort.yaml`",
        "In stage 1, pink toys go into a bin on the left; in stage 2, green toys into a bin on the right. 'At this "
        "point Amelia had learned that dropping objects in bins produced rewards, but had not learned to make "
        "discriminations based on color or location.' In stage 3, with both bins, 'correct behavior was quickly "
        "obtained by constructing these predictors: `SENSE(reward) ← HOLDING(pink-toy) & DROP-AT(loc1)` and "
        "`SENSE(reward) ← HOLDING(green-toy) & DROP-AT(loc3)`.'",
        "Before the change there were two protocol causes. (1) `DROP-AT(loc1)` could be done only *at* loc1. The "
        "impasse at the platform made `CAN(DROP-AT(loc1))` a goal, and in stage 1, where every toy is pink, it was "
        "learned as `CAN(DROP-AT(loc1)) ← GOTO(loc1) & HOLDING(pink-toy)`. So the robot came to stage 3 already "
        "sorting by colour through its CAN goals. Its `SENSE(reward) ← DROP-AT(..)` rules were seldom wrong, so they "
        "were seldom refined (§2.6 creates only after a false alarm or an unexpected reward). In §4.2 the robot "
        "'decides at time t to lower its gripper and drop a pink toy in the bin to its left': dropping into a bin is "
        "one action taken from where it stands. (2) The sorting stage ended at its first 18 of 20, after 20 trials, "
        "before most of the errors that create new predictors had happened. What is left: equivalent terms share the "
        "wins (`SEE(pink-toy):past` for `HOLDING(pink-toy)`, the toy having been seen on the platform), and the "
        "stage-1 rule `SENSE(reward) ← DROP-AT(loc1)` can survive beside the discriminating one, since rule 2 "
        "displaces only after its minimum of applications. The protocol before sorted 18 of its last 20 in every "
        "seed by construction (the stage stopped at its first 18 of 20). Now the last 20 of 60 are judged, with "
        "exploration (0.15) still dropping some toys in the wrong bin.",
        "`toysort.yaml`: `DROP-AT(loc1)` and `DROP-AT(loc3)` are available wherever the robot holds a toy and the "
        "bin is there. The sorting stage runs 60 trials, with no early criterion.",
    ),
    "extinction": Account(
        "Extinction (§2.1.2), `protocols/extinction.yaml`",
        "Animals: when reinforcement stops, 'in the short term its activity level actually rises', responses become "
        "more variable, and eventually the animal stops. The model 'detects nonstationarity and uses this "
        "information to trigger changes in its representation': it resets the reinforcer's reward tables and its "
        "predictors' success counts, and becomes 'temporarily more plastic'.",
        "Before the change, the cause was the protocol, as issue 13 found. In one-press trials with a drink phase "
        "and an inter-trial interval, presses outside the lever phase ran no pump, so `HEAR(pump) ← PRESS(lever)` "
        "was often wrong (about two presses in three, in the traces read). No pump predictor was ever "
        "established (merit ≥ 0.7 over ≥ 10 "
        "applications, R11), and the reset could not fire. The fixed-ratio 2 stage that came last had the same "
        "flaw. Under CRF the pump predictors are right nearly every time, so their first false alarms in "
        "extinction trip the reset at once. The burst comes from the model's selection: with no pump and no water "
        "there is no trip to the dispenser, and while a pump predictor lives the rat presses at every step it can. "
        "After a reset the predictors' counts are zero, so rule 1 deletes them after about five false alarms (D(0, "
        "5) = 0.286 < 0.3), which cuts the burst short. A model cause was in the defaults before issue 13: "
        "`nonstationarity.max_resets` = 1 (R11). Two presses in a row leave the pump running, so its onset (R23) "
        "does not come again, the second press is a false alarm, and that one miss of a near-perfect predictor "
        "spent the reinforcer's only reset during CRF, so the reset in extinction was missing in about half the "
        "seeds. The default is now the paper's (no limit; docs/model.md R11): a reset during CRF (see 'a HEAR(pump) "
        "reset already before extinction') no longer keeps the one in extinction from firing.",
        "`extinction.yaml`: magazine training, then a free-operant CRF stage (every press runs the pump, 600 steps), "
        "then the same CRF schedule with the pump withheld for 2000 steps. The one-press trials and the FR 2 stage "
        "are gone.",
    ),
    "dmts": Account(
        "DMTS's predictor economy (§4.1), `protocols/dmts.yaml` (unchanged)",
        "'In a typical run, the program experienced 170 trials … It created a total of 300 predictors, nearly 200 of "
        "which were for the SEE(switch1) and SEE(switch2) goals, since when these occur at the start of a trial "
        "they are not predictable from preceding stimuli. (As long as its predictions for a goal are less than "
        "perfect, the program keeps trying new predictors.)'",
        "The extra predictors come from *creation*, not from churn. Each trigger of §2.6 (an unexpected reward, or "
        "a reward after a false alarm) makes one predictor (`picks_on_tie` = 1) whenever any candidate is left, and "
        "most are made in the final stage. Re-creations of a rule made before are about two fifths. A cooldown of "
        "300 steps that rule 1's deletions go on too (`deletion.cooldown`, `deletion.cooldown_rule_1`) cuts the "
        "re-creations but barely changes the total, because another candidate takes each cooled one's place. "
        "What makes the triggers "
        "fruitful is the candidates of merit M(1, n) ≤ 0.206: conjunctions rewarded once. Growth (§2.3) adds "
        "conjunctions that count from zero at "
        "each trigger, and at the next unexpected `SEE(switch1)` at a trial's start the freshest of them is the top "
        "candidate, rewarded once in one or two samples. A floor on the candidate's merit at creation "
        "(`creation_min_merit`, a reading the paper does not have) refuses those. At 0.201 it refuses a "
        "conjunction seen once and rewarded once. At 0.25 it refuses any conjunction rewarded only once (the best "
        "M(1, n) is 0.206), so a rule needs a second reward before it is made. The cost: the share for "
        "`SEE(switch1)`/`SEE(switch2)` falls below the paper's two thirds, since those are the goals whose "
        "candidates are poorest. The tables of the other experiments show what the floor does there.",
        "Nothing in the protocol. Two parameters were added, both off by default as §2.6 has neither: "
        "`creation_min_merit` (0.0) and `deletion.cooldown_rule_1` (false). `creation_min_merit` = 0.201 is the "
        "reading to take for the paper's economy: it brings the count near 300 at the costs shown.",
    ),
}


def report(results: Sequence[Result], names: Sequence[str], seeds: Sequence[int]) -> str:
    """The markdown report: per experiment, the paper, the table of outcomes over the seeds, the cause, the change."""
    variants = ", ".join(f"`{v.name}`" for v in (*PRESETS, OLD, *PROPOSALS))
    parts = [
        "# The paper's other experiments, measured (issue 13 §4)",
        "Generated by `python benchmarks/experiments.py --write docs/experiments.md`; "
        "`python benchmarks/experiments.py --check docs/experiments.md` reruns every run and fails when this page "
        "is stale. Do not edit it by hand: the text is in `ACCOUNTS` in the script.",
        f"Every experiment runs its protocol on seeds {seeds_text(seeds)} under each variant ({variants}). "
        "`default` is today's parameters. `preset=paper` is `--set subject.preset=paper`, every literal reading of "
        "the paper at once (docs/model.md, 'Departures'). `default, protocol before` is the protocol as it was "
        f"before this report changed it (commit `{BEFORE[:7]}`), for the three protocols it changed. The other "
        "columns are the readings measured for DMTS's predictor economy (`--set subject.KEY=VALUE`). An outcome's "
        "cell counts the seeds that show it, and a figure's cell is the median over the seeds. A predictor is "
        "*alive at the end* if it was created and not deleted, and two predictors with the same terms in another "
        "order are one rule. DMTS accuracy is judged on non-correction trials only, since a correction trial "
        "offers just the correct switch (§4.1).",
    ]
    for name in names:
        account = ACCOUNTS[name]
        mine = [r for r in results if r.experiment == name]
        parts += [
            f"## {account.title}",
            f"**The paper.** {account.paper}",
            summary_table(mine, [v.name for v in variants_of(EXPERIMENTS[name])]),
            f"**Why.** {account.why}",
            f"**Changed.** {account.changed}",
        ]
    return "\n\n".join(parts) + "\n"


def measure(names: Sequence[str], seeds: Sequence[int], jobs: int) -> list[Result]:
    work = jobs_for(names, seeds)
    with ProcessPoolExecutor(max_workers=jobs) as pool:
        return list(pool.map(run_one, work, chunksize=1))


def main(argv: Sequence[str] | None = None) -> int:
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("--seeds", default="100..119", help="seeds (e.g. 100..119 or 1,5,9)")
    parser.add_argument("--experiments", nargs="*", choices=list(EXPERIMENTS), help="a part of the experiments")
    parser.add_argument("--jobs", type=int, default=2)
    parser.add_argument("--write", type=Path, help="write the report to this file")
    parser.add_argument("--check", type=Path, help="exit 1 when this file differs from the report")
    args = parser.parse_args(argv)
    seeds = parse_seeds(args.seeds)
    names = args.experiments or list(EXPERIMENTS)
    start = time.perf_counter()
    text = report(measure(names, seeds, args.jobs), names, seeds)
    seconds = time.perf_counter() - start
    if args.check is not None:
        same = args.check.exists() and args.check.read_text(encoding="utf-8") == text
        print(f"{args.check}: {'up to date' if same else 'stale'} ({seconds:.0f} s)")
        return 0 if same else 1
    if args.write is not None:
        args.write.write_text(text, encoding="utf-8")
        print(f"wrote {args.write} ({seconds:.0f} s)")
        return 0
    print(text)
    print(f"({seconds:.0f} s on {args.jobs} processes)", file=sys.stderr)
    return 0


if __name__ == "__main__":
    sys.exit(main())
