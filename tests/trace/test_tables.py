"""The tables of a trace: the paper's trial 170 (Figures 5 and 6) line for line, Figure 4 and the summary."""

from __future__ import annotations

import json
import re
from pathlib import Path

import pytest

from skinnerlab.errors import TraceError
from skinnerlab.records import PredictorRecord, Record, RunRecord, StageRecord, StepRecord, TrialRecord
from skinnerlab.trace import (
    Trace,
    TraceWriter,
    figure5,
    figure6,
    predictors_alive,
    predictors_table,
    read_trace,
    summary,
    summary_table,
)

INITIAL = {"switch1": "retracted", "switch2": "retracted", "light": "off", "pump": "off"}

# Figure 6, as printed (25 keeps the paper's upper-case typo), with the order in which they were created.
FIGURE6 = {
    293: "SEE(switch1) ← AT(port-loc):past & NOT(reinforced):prev & GOTO(sw1-loc):prev",
    148: "SEE(light) ← NOT(reinforced):past & SEE(switch2):prev & GOTO(sw2-loc):prev",
    107: "SEE(light) ← NOT(reinforced):past & PRESS(switch2)",
    230: "SEE(switch1) ← AT(sw1-loc):past & SEE(light):prev & GOTO(port-loc):prev",
    299: "SEE(switch2) ← SEE(light):prev & POKE(poke-port)",
    44: "CAN(PRESS(switch2)) ← SEE(switch2) & GOTO(sw2-loc)",
    211: "HEAR(pump) ← PRESS(switch2):past & SEE(switch1) & PRESS(switch2)",
    25: "RECEIVE(water) ← HEAR(PUMP) & AT(A2):fut",
}
CREATED_AT = {25: 300, 44: 700, 107: 1200, 148: 1900, 211: 2100, 230: 2400, 293: 2960, 299: 2970}

# Trial 170 (Figure 5): internal predicates, percepts, action, predictor, requested by, devices changed.
TRIAL_170 = [
    (2981, ["NOT(reinforced)"], ["AT(sw1-loc)"], "GOTO(port-loc)", 293, None, {}),
    (2982, ["CAN(POKE(poke-port))", "NOT(reinforced)"], ["AT(port-loc)"], "GOTO(sw1-loc)", 293, None, {}),
    (2983, [], ["SEE(switch2)", "AT(sw1-loc)"], "GOTO(sw2-loc)", 148, None, {"switch2": "extended"}),
    (
        2984,
        ["CAN(PRESS(switch2))"],
        ["SEE(switch2)", "AT(sw2-loc)"],
        "PRESS(switch2)",
        107,
        None,
        {"switch2": "extended"},
    ),
    (2985, [], ["SEE(light)", "AT(sw2-loc)"], "GOTO(port-loc)", 230, None, {"light": "on"}),
    (2986, ["CAN(POKE(poke-port))"], ["SEE(light)", "AT(port-loc)"], "POKE(poke-port)", 299, None, {"light": "on"}),
    (
        2987,
        ["CAN(POKE(poke-port))"],
        ["SEE(switch1)", "SEE(switch2)", "AT(port-loc)"],
        "GOTO(sw2-loc)",
        44,
        211,
        {"switch1": "extended", "switch2": "extended"},
    ),
    (
        2988,
        ["CAN(PRESS(switch2))"],
        ["SEE(switch1)", "SEE(switch2)", "AT(sw2-loc)"],
        "PRESS(switch2)",
        211,
        None,
        {"switch1": "extended", "switch2": "extended"},
    ),
    (2989, [], ["HEAR(pump)", "AT(sw2-loc)"], "GOTO(dispenser)", 25, None, {"pump": "running"}),
    (2990, [], ["AT(dispenser)", "RECEIVE(water)"], "GOTO(sw1-loc)", None, None, {}),
]

# The paper's Figure 5, exactly, but for the layout of the device lines: indented two spaces under
# their step, two spaces between devices (the paper's typesetting put them one space apart).
EXPECTED_FIGURE5 = """\
2981: NOT(reinforced) AT(sw1-loc) -293-> GOTO(port-loc)
2982: CAN(POKE(poke-port)) NOT(reinforced) AT(port-loc) -293-> GOTO(sw1-loc)
2983: SEE(switch2) AT(sw1-loc) -148-> GOTO(sw2-loc)
  switch2: extended
2984: CAN(PRESS(switch2)) SEE(switch2) AT(sw2-loc) -107-> PRESS(switch2)
  switch2: extended
2985: SEE(light) AT(sw2-loc) -230-> GOTO(port-loc)
  light: on
2986: CAN(POKE(poke-port)) SEE(light) AT(port-loc) -299-> POKE(poke-port)
  light: on
2987: CAN(POKE(poke-port)) SEE(switch1) SEE(switch2) AT(port-loc) -44-> GOTO(sw2-loc) [req by 211]
  switch1: extended  switch2: extended
2988: CAN(PRESS(switch2)) SEE(switch1) SEE(switch2) AT(sw2-loc) -211-> PRESS(switch2)
  switch1: extended  switch2: extended
2989: HEAR(pump) AT(sw2-loc) -25-> GOTO(dispenser)
  pump: running
2990: AT(dispenser) RECEIVE(water) -C-> GOTO(sw1-loc)"""

EXPECTED_FIGURE6 = """\
293: SEE(switch1) ← AT(port-loc):past & NOT(reinforced):prev & GOTO(sw1-loc):prev
148: SEE(light) ← NOT(reinforced):past & SEE(switch2):prev & GOTO(sw2-loc):prev
107: SEE(light) ← NOT(reinforced):past & PRESS(switch2)
230: SEE(switch1) ← AT(sw1-loc):past & SEE(light):prev & GOTO(port-loc):prev
299: SEE(switch2) ← SEE(light):prev & POKE(poke-port)
44: CAN(PRESS(switch2)) ← SEE(switch2) & GOTO(sw2-loc)
211: HEAR(pump) ← PRESS(switch2):past & SEE(switch1) & PRESS(switch2)
25: RECEIVE(water) ← HEAR(PUMP) & AT(A2):fut"""


def consequent(text: str) -> str:
    """The consequent of a predictor written as ``CONSEQUENT ← ...``."""
    return text.split(" ← ")[0]


def step(t: int, trial: int, **changes: object) -> StepRecord:
    """A DMTS step; by default a clueless one between trials with every device in its initial state."""
    fields: dict[str, object] = {
        "t": t,
        "stage": "dmts",
        "trial": trial,
        "phase": None,
        "internal": ["NOT(reinforced)"],
        "percepts": ["AT(sw1-loc)"],
        "available": ["GOTO(port-loc)", "GOTO(sw1-loc)", "GOTO(sw2-loc)", "GOTO(dispenser)"],
        "action": "GOTO(port-loc)",
        "devices": INITIAL,
    }
    fields.update(changes)
    return StepRecord.model_validate(fields)


def paper_records() -> list[Record]:
    """A shaping stage that ended, then the DMTS stage still running: trials 169, 170 and the start of 171."""
    records: list[Record] = []
    for number in (12, *FIGURE6):  # 12 is a superstition created early and deleted later
        text = FIGURE6.get(number, "SEE(light) ← GOTO(sw1-loc)")
        records.append(
            PredictorRecord(
                t=CREATED_AT.get(number, 50), event="created", id=number, text=text, consequent=consequent(text)
            )
        )
    records.append(
        PredictorRecord(t=2500, event="deleted", id=12, text="SEE(light) ← GOTO(sw1-loc)", consequent="SEE(light)")
    )
    records.append(
        PredictorRecord(
            t=2990,
            event="snapshot",
            id=25,
            text=FIGURE6[25],
            consequent="RECEIVE(water)",
            applications=140,
            successes=133,
            merit=0.95,
            demerit=0.0421,
        )
    )
    # Shaping: 25 trials, the first 5 wrong, ended by its criterion at step 1000.
    for index in range(1, 26):
        records.append(
            TrialRecord(
                t=index * 40 - 1,
                stage="shaping",
                trial=index,
                index=index,
                start=(index - 1) * 40,
                outcome="incorrect" if index <= 5 else "correct",
            )
        )
    records.append(
        StageRecord(
            t=1000,
            stage="shaping",
            index=0,
            start=0,
            reason="criterion",
            trials=25,
            steps=1001,
            reinforcers=20,
            correct=20,
            incorrect=5,
            omissions=0,
        )
    )
    for t in range(2975, 2981):
        records.append(step(t, 169, phase="choice" if t > 2976 else None))
    records.append(TrialRecord(t=2980, stage="dmts", trial=169, index=144, start=2977, outcome="incorrect"))
    for t, internal, percepts, action, predictor, requested_by, changed in TRIAL_170:
        records.append(
            step(
                t,
                170,
                phase=None if t < 2983 else "trial",
                internal=internal,
                percepts=percepts,
                action=action,
                predictor=predictor,
                requested_by=requested_by,
                devices={**INITIAL, **changed},
                received=["water"] if t == 2990 else [],
            )
        )
    records.append(TrialRecord(t=2990, stage="dmts", trial=170, index=145, start=2983, outcome="correct"))
    records.append(step(2991, 171))
    records.sort(key=lambda record: record.t)  # stable: records of one step keep their order
    return records


@pytest.fixture(scope="module")
def trace(tmp_path_factory: pytest.TempPathFactory) -> Trace:
    """The paper's trial 170 and its context, written to a trace and read back."""
    path = tmp_path_factory.mktemp("paper") / "dmts.mcap"
    metadata = {
        "run": {"protocol": "dmts", "seed": "170", "subject": "skinnerbot", "devices_initial": json.dumps(INITIAL)}
    }
    with TraceWriter(path, metadata=metadata) as writer:
        for record in paper_records():
            writer.write(record)
    return read_trace(path)


def test_figure5_is_the_papers_trial_170(trace: Trace) -> None:
    assert figure5(trace, trial=170) == EXPECTED_FIGURE5


def test_the_default_is_the_last_trial_that_ended(trace: Trace) -> None:
    assert figure5(trace) == EXPECTED_FIGURE5
    assert figure6(trace) == EXPECTED_FIGURE6


def test_figure6_lists_the_predictors_in_the_order_applied(trace: Trace) -> None:
    assert figure6(trace, trial=170) == EXPECTED_FIGURE6


def test_a_range_of_steps(trace: Trace) -> None:
    assert figure5(trace, steps=(2987, 2988)).splitlines() == EXPECTED_FIGURE5.splitlines()[10:14]
    assert figure6(trace, steps=(2987, 2988)).splitlines() == [f"44: {FIGURE6[44]}", f"211: {FIGURE6[211]}"]
    assert figure6(trace, steps=(2990, 2991)) == "(no predictors applied)"
    assert figure5(trace, steps=(2990, 5000)).splitlines() == [
        "2990: AT(dispenser) RECEIVE(water) -C-> GOTO(sw1-loc)",
        "2991: NOT(reinforced) AT(sw1-loc) -C-> GOTO(port-loc)",
    ]


def test_the_inter_trial_steps_belong_to_the_next_trial(trace: Trace) -> None:
    assert [line.split(":")[0] for line in figure5(trace, trial=169).splitlines()] == [
        str(t) for t in range(2975, 2981)
    ]
    assert figure5(trace, trial=171) == "2991: NOT(reinforced) AT(sw1-loc) -C-> GOTO(port-loc)"


def test_no_action_prints_none(trace: Trace) -> None:
    idle = Trace(path=Path("x.mcap"), metadata={}, attachments={}, steps=[step(5, 1, action=None, internal=[])])
    assert figure5(idle) == "5: AT(sw1-loc) -C-> (none)"


def test_bad_selections_say_what_is_there(trace: Trace) -> None:
    with pytest.raises(TraceError, match="no trial 999 in this trace: its trials run from 169 to 171"):
        figure5(trace, trial=999)
    with pytest.raises(TraceError, match="no steps in 10:20: the trace has steps 2975 to 2991"):
        figure5(trace, steps=(10, 20))
    with pytest.raises(TraceError, match="empty"):
        figure6(trace, steps=(20, 10))
    with pytest.raises(TraceError, match="not both"):
        figure5(trace, trial=170, steps=(2981, 2990))
    with pytest.raises(TraceError, match="has no steps"):
        figure5(Trace(path=Path("empty.mcap"), metadata={}, attachments={}))


def test_initial_devices_fall_back_to_the_first_step(trace: Trace) -> None:
    """Without devices_initial in the metadata, the first step's devices are taken as initial."""
    bare = Trace(path=trace.path, metadata={"run": {"devices_initial": "not json"}}, attachments={}, steps=trace.steps)
    assert figure5(bare, trial=170) == EXPECTED_FIGURE5
    partial = Trace(path=trace.path, metadata={"run": {"devices_initial": '{"pump": "off"}'}}, attachments={})
    partial.steps = trace.steps
    assert figure5(partial, trial=170) == EXPECTED_FIGURE5


def test_predictors_alive(trace: Trace) -> None:
    alive = predictors_alive(trace)
    assert [p.id for p in alive] == [25, 44, 107, 148, 211, 230, 293, 299]
    assert alive[0].event == "snapshot" and alive[0].applications == 140  # the latest counts
    early = predictors_alive(trace, at=1200)
    assert [p.id for p in early] == [12, 25, 44, 107]
    assert early[1].event == "created" and early[1].applications == 0  # the snapshot came later
    assert predictors_alive(trace, at=10) == []


def test_predictors_table_groups_by_consequent(trace: Trace) -> None:
    lines = predictors_table(trace).splitlines()
    zeros = ["0", "0", "0.000", "1.000"]
    assert [re.split(r"\s{2,}", line.strip()) for line in lines] == [
        ["id", "predictor", "applications", "successes", "merit", "demerit"],
        ["SEE(light)"],  # consequents in the order first created (12, deleted, was the first SEE(light))
        ["107", FIGURE6[107], *zeros],
        ["148", FIGURE6[148], *zeros],
        ["RECEIVE(water)"],
        ["25", FIGURE6[25], "140", "133", "0.950", "0.042"],
        ["CAN(PRESS(switch2))"],
        ["44", FIGURE6[44], *zeros],
        ["HEAR(pump)"],
        ["211", FIGURE6[211], *zeros],
        ["SEE(switch1)"],
        ["230", FIGURE6[230], *zeros],
        ["293", FIGURE6[293], *zeros],
        ["SEE(switch2)"],
        ["299", FIGURE6[299], *zeros],
    ]
    rows = [line for line in lines if line.startswith("  ")]
    assert len({len(row) for row in rows}) == 1  # aligned columns
    assert rows[1].index("SEE(light)") == rows[0].index("predictor")
    assert predictors_table(trace, at=10) == "(no predictors alive at step 10)"


def test_summary_of_a_run_still_going(trace: Trace) -> None:
    figures = summary(trace)
    assert figures == {
        "protocol": "dmts",
        "seed": 170,
        "subject": "skinnerbot",
        "complete": False,
        "steps": 17,
        "stages": [
            {
                "name": "shaping",
                "reason": "criterion",
                "trials": 25,
                "steps": 1001,
                "reinforcers": 20,
                "correct": 20,
                "incorrect": 5,
                "omissions": 0,
                "corrections": 0,
                "accuracy": 0.8,
                "accuracy_last_20": 1.0,
                "measures": None,
                "by_variable": {},
                "detection": None,
            },
            {
                "name": "dmts",
                "reason": "running",
                "trials": 2,
                "steps": 17,
                "reinforcers": 1,
                "correct": 1,
                "incorrect": 1,
                "omissions": 0,
                "corrections": 0,
                "accuracy": 0.5,
                "accuracy_last_20": 0.5,
                "measures": None,
                "by_variable": {},
                "detection": None,
            },
        ],
        "predictors_created": {
            "total": 9,
            "by_consequent": {
                "SEE(light)": 3,
                "RECEIVE(water)": 1,
                "CAN(PRESS(switch2))": 1,
                "HEAR(pump)": 1,
                "SEE(switch1)": 2,
                "SEE(switch2)": 1,
            },
        },
        "predictors_final": [FIGURE6[n] for n in (25, 44, 107, 148, 211, 230, 293, 299)],
        "matching": {"stages": [], "fit": None},
    }
    assert json.loads(json.dumps(figures)) == figures


def test_summary_of_a_finished_run(trace: Trace) -> None:
    last = StageRecord(
        t=2991,
        stage="dmts",
        index=1,
        start=1001,
        reason="max_steps",
        trials=2,
        steps=1991,
        reinforcers=1,
        correct=1,
        incorrect=1,
        omissions=0,
    )
    done = Trace(
        path=trace.path,
        metadata=trace.metadata,
        attachments={},
        steps=trace.steps,
        trials=trace.trials,
        stages=[*trace.stages, last],
        run=RunRecord(t=2991, reason="max_steps", steps=2992, stages_completed=2),
        complete=True,
    )
    figures = summary(done)
    assert figures["complete"] and figures["steps"] == 2992
    assert [(s["name"], s["reason"], s["accuracy_last_20"]) for s in figures["stages"]] == [
        ("shaping", "criterion", 1.0),
        ("dmts", "max_steps", 0.5),
    ]


def test_summary_table(trace: Trace) -> None:
    assert summary_table(summary(trace)).splitlines() == [
        "protocol dmts   seed 170   subject skinnerbot   steps 17   incomplete",
        "stage    ended      trials  steps  reinforcers  correct  incorrect  omissions  accuracy  last 20",
        "shaping  criterion      25   1001           20       20          5          0     0.800    1.000",
        "dmts     running         2     17            1        1          1          0     0.500    0.500",
        "predictors: 9 created (SEE(light) 3, RECEIVE(water) 1, CAN(PRESS(switch2)) 1, HEAR(pump) 1, SEE(switch1) 2,"
        " SEE(switch2) 1), 8 alive at the end",
    ]
    empty = summary(Trace(path=Path("x.mcap"), metadata={}, attachments={}))
    assert summary_table(empty).splitlines()[1:] == ["(no stages)", "predictors: 0 created, 0 alive at the end"]
    assert empty["seed"] is None and empty["stages"] == []
