"""The rule sets Touretzky & Saksida (1997) print, as data: Figure 4's optimal DMTS predictors and
Figure 6's predictors of trial 170, with the goal levels of Figure 4's chain.

Use them as a fixed subject (``PredictorsParameters(predictors=FIGURE_4)``), to check a learner's
final set against the paper, or to replay Figure 5.
"""

from __future__ import annotations

__all__ = ["FIGURE_4", "FIGURE_4_LEVELS", "FIGURE_6"]

#: Figure 4: "Optimal predictors for the DMTS task" (§4.1), ten rules.
FIGURE_4: tuple[str, ...] = (
    "RECEIVE(water) ← HEAR(pump) & GOTO(dispenser)",
    "HEAR(pump) ← PRESS(switch1):past & PRESS(switch1)",
    "HEAR(pump) ← PRESS(switch2):past & PRESS(switch2)",
    "SEE(light) ← NOT(reinforced):past & PRESS(switch1)",
    "SEE(light) ← NOT(reinforced):past & PRESS(switch2)",
    "SEE(switch1) ← SEE(light) & POKE(poke-port)",
    "SEE(switch2) ← SEE(light) & POKE(poke-port)",
    "CAN(PRESS(switch1)) ← SEE(switch1) & GOTO(sw1-loc)",
    "CAN(PRESS(switch2)) ← SEE(switch2) & GOTO(sw2-loc)",
    "CAN(POKE(poke-port)) ← AT(port-loc):fut",
)

#: Figure 6: the predictors behind trial 170, in order of application. Predictor 25 is printed
#: "HEAR(PUMP) & AT(A2):fut"; it is read here as docs/model.md R15, R16 say (the pump, the dispenser).
FIGURE_6: tuple[str, ...] = (
    "293: SEE(switch1) ← AT(port-loc):past & NOT(reinforced):prev & GOTO(sw1-loc):prev",
    "148: SEE(light) ← NOT(reinforced):past & SEE(switch2):prev & GOTO(sw2-loc):prev",
    "107: SEE(light) ← NOT(reinforced):past & PRESS(switch2)",
    "230: SEE(switch1) ← AT(sw1-loc):past & SEE(light):prev & GOTO(port-loc):prev",
    "299: SEE(switch2) ← SEE(light):prev & POKE(poke-port)",
    "44: CAN(PRESS(switch2)) ← SEE(switch2) & GOTO(sw2-loc)",
    "211: HEAR(pump) ← PRESS(switch2):past & SEE(switch1) & PRESS(switch2)",
    "25: RECEIVE(water) ← HEAR(pump) & AT(dispenser):fut",
)

#: The chain of Figure 4's goals (§2.4): water, the pump, the ability to press, the switches, the
#: light, the ability to poke.
FIGURE_4_LEVELS: dict[str, int] = {
    "RECEIVE(water)": 0,
    "HEAR(pump)": 1,
    "CAN(PRESS(switch1))": 2,
    "CAN(PRESS(switch2))": 2,
    "SEE(switch1)": 3,
    "SEE(switch2)": 3,
    "SEE(light)": 4,
    "CAN(POKE(poke-port))": 5,
}
