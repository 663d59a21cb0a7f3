"""The conjunction registry and a reinforcer's two tables (§2.3, §2.6; docs/model.md R5)."""

from __future__ import annotations

import pytest
from bot_support import WATER, C, Driver, P, make_bot
from hypothesis import given, settings
from hypothesis import strategies as st

from skinnerlab.language import parse_term
from skinnerlab.language.conjunction import Conjunction
from skinnerlab.language.term import Term
from skinnerlab.subjects.skinnerbot.conjunctions import NULL, ConjunctionRegistry, term_order
from skinnerlab.subjects.skinnerbot.reinforcer import ReinforcerState

A, B, D, E = (parse_term(t) for t in ("SEE(light)", "PRESS(bar)", "HEAR(pump):past", "AT(a):fut"))


def test_each_satisfied_conjunction_is_counted_once_per_step() -> None:
    registry = ConjunctionRegistry()
    pair = registry.joined(registry.single(A), B)
    triple = registry.joined(pair, D)
    assert registry.add(pair)
    assert registry.add(triple)
    assert not registry.add(pair)  # kept once
    singles = registry.count({A, B, D})
    larger = registry.larger_satisfied()
    assert sorted(map(str, singles)) == sorted(map(str, (A, B, D)))
    assert sorted(larger, key=str) == sorted([pair, triple], key=str)
    assert [registry.satisfied_count[c] for c in (NULL, registry.single(A), pair, triple)] == [1, 1, 1, 1]
    # A and B hold, D does not: the pair counts, the triple does not.
    singles = registry.count({A, B, E})
    larger = registry.larger_satisfied()
    assert larger == [pair]
    assert registry.satisfied_count[pair] == 2
    assert registry.satisfied_count[triple] == 1
    assert registry.satisfied_count[registry.single(E)] == 1


def test_the_null_conjunction_counts_every_step() -> None:
    registry = ConjunctionRegistry()
    assert registry.satisfied_count[NULL] == 0
    for step, terms in enumerate([set(), {A}, set(), {A, B}], start=1):
        registry.count(terms)
        assert registry.satisfied_count[NULL] == step
    assert str(NULL) == "(null conjunction)"
    assert len(NULL) == 0


def test_a_larger_conjunction_counts_only_when_all_its_terms_held() -> None:
    registry = ConjunctionRegistry()
    pair = registry.joined(registry.single(A), B)
    registry.add(pair)
    for terms in ({A}, {B}, {D, E}, set(), {A, D}):
        registry.count(terms)
        assert registry.larger_satisfied() == []
    assert registry.satisfied_count[pair] == 0
    registry.count({A, B, D, E})
    assert registry.satisfied_count[pair] == 1


def test_each_count_lists_the_watched_conjunctions_it_satisfied_in_its_order() -> None:
    """The conjunctions predictors use are watched, kept or not yet (a fixed set's may be met later):
    each count lists those it satisfied, in its order (null, singles, larger), and no others."""
    registry = ConjunctionRegistry()
    pair = registry.joined(registry.single(A), B)
    registry.add(pair)
    registry.watch(pair)
    registry.watch(Conjunction((E,)))  # not kept yet: E has never held
    registry.watch(NULL)
    registry.count({A, B})
    larger = registry.larger_satisfied()
    assert larger == [pair] and registry.watched_now() == [NULL, pair]
    registry.count({A, B, E})
    assert registry.watched_now() == [NULL, registry.single(E), pair]
    registry.watch(pair, False)
    registry.watch(Conjunction((D,)))
    registry.watch(Conjunction((D,)), False)  # no longer used before it was ever kept
    registry.count({A, B, D, E})
    assert registry.watched_now() == [NULL, registry.single(E)]
    assert registry.numbers == {c: n for n, c in enumerate(registry.kept)}  # numbered as kept


TERMS = [parse_term(t) for t in ("SEE(light)", "PRESS(bar)", "HEAR(pump)", "AT(a):fut", "GOTO(a):prev", "AT(b):past")]
_subsets = st.sets(st.sampled_from(TERMS))
_operations = st.lists(
    st.one_of(
        st.tuples(st.just("add"), st.sets(st.sampled_from(TERMS), min_size=2, max_size=4)),
        st.tuples(st.just("step"), _subsets),
    ),
    max_size=60,
)


def _names(terms: frozenset) -> list[str]:
    return sorted(map(str, terms))


@settings(max_examples=150, deadline=None)
@given(_operations)
def test_the_index_never_misses_a_conjunction(operations: list[tuple[str, set]]) -> None:
    """Whatever term a conjunction is indexed under, it counts at exactly the steps at which all
    of its terms held after it was added (against a brute-force scan)."""
    registry = ConjunctionRegistry()
    kept: dict[frozenset, Conjunction] = {}
    expected: dict[frozenset, int] = {}
    steps = 0
    for kind, terms in operations:
        key = frozenset(terms)
        if kind == "add":
            conjunction = Conjunction(sorted(key, key=term_order))
            assert registry.add(conjunction) is (key not in kept)
            kept.setdefault(key, conjunction)
            expected.setdefault(key, 0)
            continue
        steps += 1
        singles = registry.count(set(terms))
        larger = registry.larger_satisfied()
        satisfied = {k for k in kept if k <= key}
        for k in satisfied:
            expected[k] += 1
        assert sorted(_names(c.term_set) for c in larger) == sorted(_names(k) for k in satisfied)
        assert {c.terms[0] for c in singles} == key
    assert registry.satisfied_count[NULL] == steps
    for key, conjunction in kept.items():
        assert registry.satisfied_count[conjunction] == expected[key]


def test_joined_gives_the_same_object_in_the_papers_order() -> None:
    registry = ConjunctionRegistry()
    press, press_past = parse_term("PRESS(bar)"), parse_term("PRESS(bar):past")
    first = registry.joined(registry.single(press), press_past)
    assert registry.joined(registry.single(press), press_past) is first
    assert registry.joined(registry.single(press_past), press) is first
    assert str(first) == "PRESS(bar):past & PRESS(bar)"  # §2.2's match relation
    mixed = registry.joined(
        registry.joined(registry.joined(registry.single(parse_term("AT(a):fut")), parse_term("HEAR(pump)")), D),
        parse_term("GOTO(b):prev"),
    )
    assert str(mixed) == "HEAR(pump):past & GOTO(b):prev & HEAR(pump) & AT(a):fut"
    assert registry.single(press) is registry.single(press)
    assert [str(t) for t in sorted(mixed.terms, key=term_order)] == [str(t) for t in mixed.terms]


@settings(max_examples=100, deadline=None)
@given(st.lists(st.permutations(TERMS), min_size=1, max_size=4), st.integers(1, len(TERMS)))
def test_joins_in_any_order_are_one_conjunction_in_the_papers_order(orders: list[list[Term]], size: int) -> None:
    """However a conjunction is grown, term by term (from a single, or from a conjunction made
    elsewhere in another order), it is one object, its terms in the paper's order."""
    registry = ConjunctionRegistry()
    made = []
    for order in orders:
        grown = registry.single(order[0])
        for term in order[1:size]:
            grown = registry.joined(grown, term)
        made.append(grown)
        assert list(grown.terms) == sorted(order[:size], key=term_order)
    assert len({id(c) for c in made if c.term_set == made[0].term_set}) == 1
    elsewhere = Conjunction(sorted(TERMS[:2], key=str, reverse=True))  # not in the paper's order
    assert list(registry.joined(elsewhere, TERMS[2]).terms) == sorted(TERMS[:3], key=term_order)


# -- a reinforcer's tables ------------------------------------------------------------------------


def _state(registry: ConjunctionRegistry, text: str = "HEAR(pump)") -> ReinforcerState:
    predicate = P(text)
    own = frozenset({parse_term(text), parse_term(f"{text}:fut")})
    state = ReinforcerState(predicate, 1, "stimulus", 0, own)
    state.start_counting(registry)
    return state


def test_samples_count_from_acquisition_or_reset() -> None:
    registry = ConjunctionRegistry()
    single_a = registry.single(A)
    for _ in range(5):
        registry.count({A})
    state = _state(registry)
    assert state.baseline == registry.satisfied_count
    assert state.samples(registry, NULL) == 0
    assert state.samples(registry, single_a) == 0
    for _ in range(3):
        registry.count({A, B})
    registry.count(set())
    assert state.samples(registry, NULL) == 4
    assert state.samples(registry, single_a) == 3
    assert state.samples(registry, registry.single(B)) == 3  # first seen after acquisition
    state.rewarded[single_a] = 2
    assert state.merit_of(registry, single_a) == pytest.approx((2 / 3) * (1 - 1.175 / 3))
    state.start_counting(registry)  # a reset: a new baseline, rewards cleared
    assert state.rewarded == {}
    assert state.samples(registry, single_a) == 0
    assert state.merit_of(registry, single_a) == 0.0
    registry.count({A})
    assert state.samples(registry, single_a) == 1
    assert registry.satisfied_count[single_a] == 9  # the global count goes on


def test_a_larger_conjunction_counts_from_zero_when_added_to_a_table() -> None:
    registry = ConjunctionRegistry()
    pair = registry.joined(registry.single(A), B)
    registry.add(pair)  # kept already, for another reinforcer
    for _ in range(4):
        registry.count({A, B})
    state = _state(registry, "SEE(switch1)")
    registry.count({A, B})
    assert not state.holds_in_table(pair)
    assert state.add_larger(registry, pair)
    assert not state.add_larger(registry, pair)
    assert state.holds_in_table(pair)
    assert state.samples(registry, pair) == 0
    registry.count({A, B})
    assert state.samples(registry, pair) == 1
    assert registry.satisfied_count[pair] == 6


@pytest.mark.usefixtures("picks_on_tie")
def test_a_reinforcers_own_now_and_fut_terms_are_excluded() -> None:
    registry = ConjunctionRegistry()
    state = _state(registry, "HEAR(pump)")
    for text in ("HEAR(pump)", "HEAR(pump):fut"):
        assert not state.holds_in_table(registry.single(parse_term(text)))
    for text in ("HEAR(pump):prev", "HEAR(pump):past", "PRESS(bar)", "AT(a):fut"):
        assert state.holds_in_table(registry.single(parse_term(text)))
    assert state.holds_in_table(NULL)
    bot = make_bot()
    assert bot.reinforcers[WATER].excluded == {parse_term("RECEIVE(water)"), parse_term("RECEIVE(water):fut")}


@pytest.mark.usefixtures("picks_on_tie")
def test_the_learners_tables_count_from_acquisition() -> None:
    """A primary reinforcer is acquired at t = 0; every step after that counts."""
    driver = Driver(make_bot(quiet=True))
    for _ in range(5):
        driver.step("SEE(light)", "GOTO(a)")
    state, registry = driver.state(), driver.bot.registry
    assert state.acquired == 0
    assert state.samples(registry, NULL) == 4  # steps 1..4 each counted step 0..3
    assert state.samples(registry, registry.single(A)) == 4
    assert state.rewarded == {}


@pytest.mark.usefixtures("picks_on_tie")
def test_growth_does_not_lose_a_single_terms_counts() -> None:
    driver = Driver(make_bot(quiet=True))
    driver.step("SEE(light)", "PRESS(bar)")
    driver.step("", "GOTO(a)", reward=True)  # unexpected: creation and growth
    driver.idle(10)
    driver.step("", "PRESS(bar)")
    driver.step("", "GOTO(a)")  # a false alarm
    driver.idle(10)
    state, registry = driver.state(), driver.bot.registry
    press = registry.single(B)
    # PRESS(bar) held at steps 0 and 12 (each counted at the next step); one reward followed.
    assert (state.rewarded.get(press, 0), state.samples(registry, press)) == (1, 2)
    for conjunction in [NULL, *registry.singles(), *state.larger]:
        if state.holds_in_table(conjunction):
            assert state.rewarded.get(conjunction, 0) <= state.samples(registry, conjunction), conjunction


def test_the_parsed_and_the_joined_conjunction_are_equal() -> None:
    registry = ConjunctionRegistry()
    assert registry.joined(registry.single(A), B) == C("SEE(light) & PRESS(bar)")
    assert hash(registry.joined(registry.single(A), B)) == hash(C("PRESS(bar) & SEE(light)"))
