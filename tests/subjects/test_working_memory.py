"""Working memory: per-kind persistence and the temporal terms (§2.2, Tables 1 and 2;
docs/model.md R1-R3, pitfalls P5-P6)."""

from __future__ import annotations

import random

import pytest
from bot_support import CONTEXT, P

from skinnerlab.language import parse_term
from skinnerlab.parameters import DEFAULT_PERSISTENCE, SkinnerbotParameters
from skinnerlab.subjects.skinnerbot import Skinnerbot
from skinnerlab.subjects.skinnerbot.working_memory import WorkingMemory


def _memory(default: int = 6) -> WorkingMemory:
    return WorkingMemory(DEFAULT_PERSISTENCE, default)


def _terms(*texts: str) -> set:
    return {parse_term(text) for text in texts}


# -- persistence --------------------------------------------------------------------------------

PAPER_PERSISTENCE = [("AT", 2), ("GOTO", 2), ("SEE", 6), ("HEAR", 6), ("PRESS", 8)]
EXAMPLES = {"AT": "AT(a)", "GOTO": "GOTO(a)", "SEE": "SEE(light)", "HEAR": "HEAR(pump)", "PRESS": "PRESS(bar)"}


@pytest.mark.parametrize(("kind", "steps"), PAPER_PERSISTENCE)
def test_paper_persistence_per_kind(kind: str, steps: int) -> None:
    """§2.2: 'AT and GOTO predicates last for two time steps, SEE and HEAR for six, and PRESS for
    eight' (docs/model.md P5: not one uniform window)."""
    assert DEFAULT_PERSISTENCE[kind] == steps
    assert _memory().keep(P(EXAMPLES[kind])) == steps


def test_readings_for_kinds_the_paper_does_not_give() -> None:
    """docs/model.md R3: POKE 8 (a specialised action, like PRESS), RECEIVE 6, NOT(reinforced) 4 (the
    Figure 5 trace needs 2-5), CAN 0 (recomputed every step)."""
    assert {kind: DEFAULT_PERSISTENCE[kind] for kind in ("POKE", "RECEIVE", "NOT", "CAN")} == {
        "POKE": 8,
        "RECEIVE": 6,
        "NOT": 4,
        "CAN": 0,
    }


def test_unknown_kinds_use_the_default_persistence() -> None:
    assert "SMELL" not in DEFAULT_PERSISTENCE
    assert _memory(6).keep(P("SMELL(cheese)")) == 6
    assert _memory(3).keep(P("SMELL(cheese)")) == 3
    assert _memory(3).keep(P("PRESS(bar)")) == 8


def test_parameters_keep_the_paper_values_for_kinds_not_given() -> None:
    parameters = SkinnerbotParameters(persistence={"AT": 3}, default_persistence=4)
    assert parameters.persistence == {**DEFAULT_PERSISTENCE, "AT": 3}
    memory = Skinnerbot(CONTEXT, random.Random(0), parameters).memory
    assert memory.keep(P("AT(a)")) == 3
    assert memory.keep(P("GOTO(a)")) == 2
    assert memory.keep(P("PRESS(bar)")) == 8
    assert memory.keep(P("SMELL(cheese)")) == 4


@pytest.mark.parametrize(("kind", "steps"), PAPER_PERSISTENCE)
def test_an_item_is_retrievable_for_its_persistence_after_it_was_true(kind: str, steps: int) -> None:
    """docs/model.md R1: retrievable while its age since it was last true is ≤ k (AT: ages 0, 1, 2; not 3)."""
    item = P(EXAMPLES[kind])
    memory = _memory()
    if kind in ("GOTO", "PRESS"):
        memory.perceive(())
        memory.act(item)
    else:
        memory.perceive({item})
    for age in range(steps + 1):
        assert memory.age_of(item) == age
        assert memory.retrievable(item, age)
        assert item in memory.remembered_now()
        memory.perceive(())
    assert memory.age_of(item) is None
    assert not memory.retrievable(item, steps + 1)
    assert item not in memory.remembered_now()


def test_at_seen_at_ages_0_to_2_but_not_3() -> None:
    memory = _memory()
    memory.perceive({P("AT(a)")})
    ages = []
    for _ in range(4):
        ages.append(memory.age_of(P("AT(a)")))
        memory.perceive(())
    assert ages == [0, 1, 2, None]


def test_persistence_counts_from_the_last_time_the_item_was_true() -> None:
    """An item that stays true stays retrievable; it fades k steps after it was last true, not
    after its onset (docs/model.md R1)."""
    at_a = P("AT(a)")
    memory = _memory()
    for _ in range(10):
        memory.perceive({at_a})
        assert memory.age_of(at_a) == 0
    ages = []
    for _ in range(3):
        memory.perceive(())
        ages.append(memory.age_of(at_a))
    assert ages == [1, 2, None]  # onset was 12 steps ago; last true 1, 2, 3 steps ago


def test_age_of_since_and_retrievable() -> None:
    memory = _memory()
    memory.perceive({P("HEAR(pump)"), P("AT(a)")})  # age 3
    memory.perceive(())  # age 2
    memory.perceive({P("AT(b)")})  # age 1
    memory.perceive({P("HEAR(pump)")})  # age 0
    hear = P("HEAR(pump)")
    assert memory.age_of(hear) == 0
    assert memory.age_of(hear, since=1) == 3
    assert memory.age_of(hear, since=4) is None
    assert memory.retrievable(hear, 3)
    assert not memory.retrievable(hear, 2)
    assert memory.age_of(P("AT(b)")) == 1
    assert memory.age_of(P("AT(a)")) is None  # true at age 3 > 2
    assert not memory.retrievable(P("AT(a)"), 3)
    assert memory.at(1) == frozenset({P("AT(b)")})
    assert memory.at(50) == frozenset()


# -- temporal terms (Table 1 / Table 2) ------------------------------------------------------------


def _table_1() -> WorkingMemory:
    """Table 1: the state of working memory at the moment water is received."""
    memory = _memory()
    memory.perceive({P("AT(ne-corner)")})  # age 2
    memory.act(P("GOTO(se-corner)"))
    memory.perceive({P("AT(se-corner)"), P("HEAR(pump)")})  # age 1
    memory.act(P("GOTO(dispenser)"))
    memory.perceive({P("AT(dispenser)"), P("RECEIVE(water)")})  # age 0
    return memory


def test_table_1_history() -> None:
    memory = _table_1()
    assert memory.at(2) == {P("AT(ne-corner)"), P("GOTO(se-corner)")}
    assert memory.at(1) == {P("AT(se-corner)"), P("HEAR(pump)"), P("GOTO(dispenser)")}
    assert memory.at(0) == {P("AT(dispenser)"), P("RECEIVE(water)")}
    assert list(memory.actions) == [None, P("GOTO(dispenser)"), P("GOTO(se-corner)")]


def test_table_1_retrospective_terms() -> None:
    """At the moment water is received (T), the terms that held at t = T−1 (Table 2, docs/model.md R2):
    age 1 → now, age 2 → :prev and :past, AT at age 0 → :fut."""
    assert _table_1().retrospective_terms() == _terms(
        "HEAR(pump)",
        "GOTO(dispenser)",
        "AT(se-corner)",
        "AT(ne-corner):prev",
        "AT(ne-corner):past",
        "GOTO(se-corner):prev",
        "GOTO(se-corner):past",
        "AT(dispenser):fut",
    )


def test_fut_only_for_at() -> None:
    """:fut is the subject's next place; the reward itself is not a :fut term (docs/model.md P6: all
    four tags exist)."""
    terms = _table_1().retrospective_terms()
    assert {t for t in terms if t.tag.value == "fut"} == _terms("AT(dispenser):fut")
    assert parse_term("RECEIVE(water):fut") not in terms
    assert parse_term("RECEIVE(water)") not in terms
    assert {t.tag.value for t in terms} == {"now", "prev", "past", "fut"}


def test_past_covers_the_prev_step_and_earlier_remembered_steps() -> None:
    """:past is true at some t' < t: the :prev step and every earlier one still retrievable."""
    memory = _memory()
    memory.perceive({P("AT(nw-corner)"), P("SEE(light)")})  # age 4
    memory.act(P("PRESS(bar)"))
    memory.perceive({P("AT(ne-corner)")})  # age 3
    memory.act(P("GOTO(se-corner)"))
    memory.perceive({P("AT(se-corner)")})  # age 2
    memory.act(P("GOTO(dispenser)"))
    memory.perceive({P("AT(dispenser)"), P("HEAR(pump)")})  # age 1
    memory.act(P("GOTO(dispenser)"))
    memory.perceive({P("AT(dispenser)"), P("RECEIVE(water)")})  # age 0
    assert memory.retrospective_terms() == _terms(
        "AT(dispenser)",
        "HEAR(pump)",
        "GOTO(dispenser)",
        "AT(se-corner):prev",
        "AT(se-corner):past",
        "GOTO(dispenser):prev",
        "GOTO(dispenser):past",
        "SEE(light):past",  # age 4 ≤ 6
        "PRESS(bar):past",  # age 4 ≤ 8
        "AT(dispenser):fut",
        # AT(ne-corner), GOTO(se-corner) at age 3 and AT(nw-corner) at age 4: beyond 2 steps
    )


def test_too_little_history_has_no_terms() -> None:
    memory = _memory()
    assert memory.retrospective_terms() == set()
    memory.perceive({P("AT(a)")})
    assert memory.retrospective_terms() == set()
    memory.perceive({P("AT(b)")})
    assert memory.retrospective_terms() == _terms("AT(a)", "AT(b):fut")
