"""Action selection's planner (§2.5): the shortcuts that make it fast give the same plans.

The planner skips alignments ``d`` at which some term can no longer hold (an action only now, a
move also at the next step, a place or a stimulus up to two steps on) and predictors whose
stimuli are absent; both must give exactly the plan a full search gives, on any memory.
"""

from __future__ import annotations

import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from skinnerlab.language import Conjunction, Predicate, TemporalTag, Term
from skinnerlab.parameters import DEFAULT_PERSISTENCE
from skinnerlab.subjects.skinnerbot.selection import Moment, Planner
from skinnerlab.subjects.skinnerbot.working_memory import WorkingMemory

PRESS, POKE = Predicate("PRESS", "bar"), Predicate("POKE", "port")
GOTO_A, GOTO_B = Predicate("GOTO", "a"), Predicate("GOTO", "b")
AT_A, AT_B = Predicate("AT", "a"), Predicate("AT", "b")
LIGHT, TONE = Predicate("SEE", "light"), Predicate("HEAR", "tone")
ACTIONS = (PRESS, POKE, GOTO_A, GOTO_B)
PERCEPTS = (AT_A, AT_B, LIGHT, TONE)

terms = st.builds(Term, st.sampled_from(ACTIONS + PERCEPTS), st.sampled_from(list(TemporalTag)))
conjunctions = st.lists(terms, min_size=1, max_size=3, unique=True).map(Conjunction)
# a few steps of history: where the subject was, what it saw, what it did
steps = st.tuples(st.sampled_from((AT_A, AT_B)), st.sets(st.sampled_from((LIGHT, TONE))), st.sampled_from(ACTIONS))
histories = st.lists(steps, min_size=1, max_size=9)


def _memory(history: list[tuple[Predicate, set[Predicate], Predicate]]) -> WorkingMemory:
    memory = WorkingMemory(DEFAULT_PERSISTENCE, 6)
    for place, seen, action in history[:-1]:
        memory.perceive([place, *seen])
        memory.act(action)
    place, seen, _ = history[-1]
    memory.perceive([place, *seen])  # the present step: no action yet
    return memory


def _full_search(planner: Planner, conjunction: Conjunction, moment: Moment) -> tuple:
    """The plan with every alignment up to the look-ahead tried."""
    reach = planner.reach(conjunction)
    planner._reach[conjunction] = planner.lookahead
    try:
        return planner.plan_checked(conjunction, moment)
    finally:
        planner._reach[conjunction] = reach


@settings(max_examples=400, deadline=None)
@given(conjunction=conjunctions, history=histories, available=st.sets(st.sampled_from(ACTIONS)))
def test_skipping_futile_alignments_and_absent_stimuli_changes_no_plan(
    conjunction: Conjunction, history: list, available: set[Predicate]
) -> None:
    planner = Planner(ACTIONS, lookahead=2)
    memory = _memory(history)
    here = str(history[-1][0].argument)
    moment = Moment.of(memory, here, frozenset(available))
    full = _full_search(planner, conjunction, moment)
    assert planner.plan_checked(conjunction, moment) == full
    needed, recalled = planner.prerequisites(conjunction)
    if not needed <= moment.now or not recalled <= moment.remembered:
        assert full == (None, None, 0)  # the quick test rejects only predictors no plan satisfies
    assert planner.plan(conjunction, memory, here, frozenset(available)) == full


@pytest.mark.parametrize(
    ("terms", "reach"),
    [
        ([Term(PRESS)], 0),  # an action: only now
        ([Term(GOTO_A)], 1),  # a move: now, or at the next step
        ([Term(PRESS, TemporalTag.PREV), Term(LIGHT)], 1),  # the press now fills :prev one step on
        ([Term(GOTO_A, TemporalTag.PREV), Term(AT_A)], 2),
        ([Term(AT_A, TemporalTag.FUT)], 1),
        ([Term(PRESS, TemporalTag.FUT)], -1),  # an action is never planned for after now
        ([Term(LIGHT, TemporalTag.PREV), Term(AT_B, TemporalTag.PREV)], 2),  # capped by the look-ahead
        ([Term(PRESS, TemporalTag.PAST)], 2),
    ],
)
def test_reach_is_the_last_alignment_at_which_every_term_can_hold(terms: list[Term], reach: int) -> None:
    assert Planner(ACTIONS, lookahead=2).reach(Conjunction(terms)) == min(reach, 2)
