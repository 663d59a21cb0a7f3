"""Predicate, Term, Conjunction and Predictor: interning, immutability, stable hashes, pickling, checks."""

from __future__ import annotations

import copy
import dataclasses
import json
import operator
import os
import pickle
import subprocess
import sys
import zlib

import pytest

from skinnerlab.language import (
    Conjunction,
    Predicate,
    Predictor,
    TemporalTag,
    Term,
    parse_conjunction,
    parse_predicate,
    parse_predictor,
    parse_term,
)

PRESS_1 = Predicate("PRESS", "switch1")
SEE_LIGHT = Predicate("SEE", "light")
CAN_PRESS_BAR = Predicate("CAN", Predicate("PRESS", "bar"))
WATER = Predicate("RECEIVE", "water")


# --- interning ---------------------------------------------------------------------------------


def test_predicates_are_interned() -> None:
    assert Predicate("SEE", "light") is SEE_LIGHT
    assert Predicate("CAN", Predicate("PRESS", "bar")) is CAN_PRESS_BAR
    assert parse_predicate("CAN(PRESS(bar))") is CAN_PRESS_BAR
    assert parse_predicate("  SEE( light )") is SEE_LIGHT


def test_predicates_with_different_parts_are_different() -> None:
    assert Predicate("SEE", "Light") is not SEE_LIGHT  # names are case-sensitive
    assert Predicate("HEAR", "light") is not SEE_LIGHT
    # A name argument and a predicate argument that print alike cannot be confused.
    assert Predicate("CAN", "bar") is not Predicate("CAN", Predicate("PRESS", "bar"))
    assert Predicate("SEE", "switch1") != SEE_LIGHT


def test_terms_are_interned() -> None:
    assert Term(PRESS_1) is Term(PRESS_1, TemporalTag.NOW)
    assert Term(PRESS_1, "past") is Term(PRESS_1, TemporalTag.PAST)
    assert parse_term("PRESS(switch1):past") is Term(PRESS_1, TemporalTag.PAST)
    assert parse_term("PRESS(switch1):now") is Term(PRESS_1)
    assert Term(PRESS_1, TemporalTag.PREV) is not Term(PRESS_1, TemporalTag.PAST)


def test_text_forms() -> None:
    assert str(CAN_PRESS_BAR) == "CAN(PRESS(bar))"
    assert repr(CAN_PRESS_BAR) == "Predicate('CAN(PRESS(bar))')"
    assert CAN_PRESS_BAR.innermost == "bar"
    assert SEE_LIGHT.innermost == "light"
    assert str(Term(PRESS_1, TemporalTag.PAST)) == "PRESS(switch1):past"
    assert str(Term(PRESS_1, TemporalTag.NOW)) == "PRESS(switch1)"
    assert repr(Term(PRESS_1, TemporalTag.FUT)) == "Term('PRESS(switch1):fut')"
    assert str(TemporalTag.PREV) == "prev"
    assert TemporalTag.names() == ":fut, :now, :prev, :past"
    conjunction = parse_conjunction("SEE(light) & PRESS(switch1):past")
    assert repr(conjunction) == "Conjunction('SEE(light) & PRESS(switch1):past')"


def test_ordering_is_by_text() -> None:
    names = sorted([Predicate("SEE", "light"), Predicate("AT", "x"), Predicate("HEAR", "pump")])
    assert [str(p) for p in names] == ["AT(x)", "HEAR(pump)", "SEE(light)"]
    terms = sorted([Term(PRESS_1, TemporalTag.PAST), Term(PRESS_1), Term(SEE_LIGHT)])
    assert [str(t) for t in terms] == ["PRESS(switch1)", "PRESS(switch1):past", "SEE(light)"]


def test_copies_are_the_same_object() -> None:
    term = Term(PRESS_1, TemporalTag.PAST)
    assert copy.copy(CAN_PRESS_BAR) is CAN_PRESS_BAR
    assert copy.deepcopy(CAN_PRESS_BAR) is CAN_PRESS_BAR
    assert copy.copy(term) is term
    assert copy.deepcopy(term) is term


def test_bad_constructor_arguments() -> None:
    with pytest.raises(ValueError, match="predicate name"):
        Predicate("", "x")
    with pytest.raises(ValueError, match="predicate name"):
        Predicate("a b", "x")
    with pytest.raises(ValueError, match="predicate argument"):
        Predicate("SEE", "")
    with pytest.raises(ValueError, match="predicate argument"):
        Predicate("SEE", "two words")
    with pytest.raises(TypeError, match="predicate argument"):
        Predicate("SEE", 3)  # type: ignore[arg-type]
    with pytest.raises(TypeError, match="a term needs a Predicate"):
        Term("SEE(light)")  # type: ignore[arg-type]
    with pytest.raises(ValueError, match="future"):
        Term(SEE_LIGHT, "future")  # type: ignore[arg-type]
    with pytest.raises(TypeError, match="a conjunction holds terms"):
        Conjunction([SEE_LIGHT])  # type: ignore[list-item]


# --- immutability ------------------------------------------------------------------------------


@pytest.mark.parametrize(
    ("value", "attribute"),
    [
        (SEE_LIGHT, "name"),
        (SEE_LIGHT, "argument"),
        (SEE_LIGHT, "_hash"),
        (Term(PRESS_1, TemporalTag.PAST), "tag"),
        (Term(PRESS_1, TemporalTag.PAST), "predicate"),
        (Conjunction([Term(SEE_LIGHT)]), "terms"),
        (Conjunction([Term(SEE_LIGHT)]), "_set"),
    ],
    ids=lambda x: type(x).__name__ if not isinstance(x, str) else x,
)
def test_values_are_immutable(value: object, attribute: str) -> None:
    before = str(value)
    with pytest.raises(AttributeError, match="immutable"):
        setattr(value, attribute, "changed")
    with pytest.raises(AttributeError, match="immutable"):
        delattr(value, attribute)
    with pytest.raises(AttributeError):
        value.new_attribute = 1  # type: ignore[attr-defined]
    assert str(value) == before


def test_predictor_is_immutable() -> None:
    predictor = parse_predictor("3: RECEIVE(water) ← HEAR(pump) [1.0]")
    with pytest.raises(dataclasses.FrozenInstanceError):
        predictor.reward_rate = 0.5  # type: ignore[misc]
    with pytest.raises(dataclasses.FrozenInstanceError):
        predictor.identifier = 4  # type: ignore[misc]
    # Frozen slotted dataclasses raise TypeError, not FrozenInstanceError, for a name that is not
    # a field (CPython gh-105936, fixed only in recent releases); either way nothing is added.
    with pytest.raises((AttributeError, TypeError)):
        predictor.extra = 1  # type: ignore[attr-defined]
    assert not hasattr(predictor, "extra")
    assert str(predictor) == "3: RECEIVE(water) ← HEAR(pump) [1.0]"


# --- hashes are the same in every process -------------------------------------------------------

HASHED = {
    "predicate": "parse_predicate('SEE(light)')",
    "nested predicate": "parse_predicate('CAN(PRESS(bar))')",
    "term": "parse_term('PRESS(switch1):past')",
    "now term": "parse_term('PRESS(switch1)')",
    "conjunction": "parse_conjunction('AT(port-loc):past & NOT(reinforced):prev & GOTO(sw1-loc):prev')",
    "null conjunction": "Conjunction()",
    "predictor": "parse_predictor('RECEIVE(water) <- HEAR(pump) & GOTO(dispenser)')",
    "predictor with id and rate": "parse_predictor('3: RECEIVE(water) <- HEAR(pump) [1.0]')",
    "predictor with id": "parse_predictor('293: SEE(switch1) <- AT(port-loc):past')",
    "predictor with rate": "parse_predictor('RECEIVE(water) <- GOTO(dispenser) [0.154]')",
}
# The iteration order of a set of terms follows the hashes: a run that loops over a set must
# visit it in the same order every time.
SET_ORDER = (
    "[str(t) for t in {parse_term(x) for x in ['SEE(light)', 'HEAR(pump)', 'PRESS(switch1):past', "
    "'PRESS(switch2)', 'GOTO(sw1-loc):prev', 'AT(port-loc):fut', 'NOT(reinforced):past', 'POKE(poke-port)']}]"
)
PROGRAM = f"""
import json
from skinnerlab.language import *
hashes = {{name: hash(eval(expr)) for name, expr in {HASHED!r}.items()}}
print(json.dumps({{"hashes": hashes, "order": {SET_ORDER}}}))
"""


def _namespace() -> dict[str, object]:
    import skinnerlab.language as language

    return {name: getattr(language, name) for name in language.__all__}


@pytest.mark.parametrize("seed", ["0", "12345"])
def test_hashes_are_the_same_in_another_process(seed: str) -> None:
    env = {**os.environ, "PYTHONHASHSEED": seed}
    done = subprocess.run(
        [sys.executable, "-c", PROGRAM], env=env, capture_output=True, text=True, check=True, timeout=60
    )
    theirs = json.loads(done.stdout)
    namespace = _namespace()
    ours = {name: hash(eval(expr, namespace)) for name, expr in HASHED.items()}
    assert theirs["hashes"] == ours
    assert theirs["order"] == eval(SET_ORDER, namespace)


def test_equal_values_have_equal_hashes() -> None:
    a = parse_conjunction("HEAR(pump) & GOTO(dispenser)")
    b = parse_conjunction("GOTO(dispenser) & HEAR(pump)")
    assert hash(a) == hash(b)
    p = parse_predictor("5: RECEIVE(water) <- HEAR(pump) & GOTO(dispenser) [0.5]")
    q = parse_predictor("5: RECEIVE(water) <- GOTO(dispenser) & HEAR(pump) [0.5]")
    assert p == q
    assert hash(p) == hash(q)
    assert hash(p.rule) == hash(Predictor(WATER, a))


# --- symbols: hashed in C, nothing else of int ---------------------------------------------------

# Two predicates whose texts share a CRC-32 (found by a search over random names): the hash of
# each, but they are different symbols.
COLLIDING = (Predicate("SEE", "pgsuoskd"), Predicate("SEE", "qzexy"))


def test_a_symbol_hashes_as_its_texts_crc32() -> None:
    assert hash(SEE_LIGHT) == zlib.crc32(b"SEE(light)")
    assert hash(Term(PRESS_1, TemporalTag.PAST)) == zlib.crc32(b"PRESS(switch1):past")
    assert type(SEE_LIGHT).__hash__ is int.__hash__  # the C slot, not a Python method


def test_symbols_sharing_a_crc_stay_distinct() -> None:
    a, b = COLLIDING
    assert hash(a) == hash(b)
    assert a != b and a.__eq__(b) is False and a is not b
    table = {a: "first", b: "second"}
    assert table[a] == "first" and table[b] == "second"
    assert len({a, b, Term(a), Term(b)}) == 4
    assert Term(a) != Term(b)


def test_symbols_are_not_numbers() -> None:
    term = Term(SEE_LIGHT)
    for value in (SEE_LIGHT, term):
        assert value != int(value)  # equality is identity, never the number
        assert bool(value)
        for operation in (
            lambda v: v + 1,
            lambda v: 1 + v,
            lambda v: v - 1,
            lambda v: v * 2,
            lambda v: v // 2,
            lambda v: -v,
            lambda v: v & 1,
            lambda v: v << 1,
            lambda v: v < 3,
            lambda v: operator.lt(3, v),
            lambda v: v >= 0,
        ):
            with pytest.raises(TypeError):
                operation(value)
    assert f"{SEE_LIGHT:>12}|{term:<12}|" == "  SEE(light)|SEE(light)  |"
    assert str(SEE_LIGHT) == "SEE(light)" and repr(SEE_LIGHT) == "Predicate('SEE(light)')"


def test_symbols_order_by_text_against_each_other_only() -> None:
    a, b = Predicate("AT", "x"), Predicate("SEE", "light")
    assert a < b and a <= b and b > a and b >= a and a <= a and a >= a
    assert Term(a) < Term(b) and Term(a, TemporalTag.PAST) > Term(a)
    light = SEE_LIGHT
    assert light < Term(light, TemporalTag.FUT)  # mixed: by text, like sorting their texts
    for other in ("SEE(light)", 3):
        with pytest.raises(TypeError):
            _ = light < other  # type: ignore[operator]


# --- pickling ----------------------------------------------------------------------------------


@pytest.mark.parametrize("protocol", range(pickle.HIGHEST_PROTOCOL + 1))
def test_pickling_keeps_identity(protocol: int) -> None:
    term = Term(PRESS_1, TemporalTag.PAST)
    assert pickle.loads(pickle.dumps(CAN_PRESS_BAR, protocol)) is CAN_PRESS_BAR
    assert pickle.loads(pickle.dumps(term, protocol)) is term
    conjunction = parse_conjunction("PRESS(switch1):past & SEE(switch2) & PRESS(switch1)")
    loaded = pickle.loads(pickle.dumps(conjunction, protocol))
    assert loaded == conjunction
    assert all(a is b for a, b in zip(loaded.terms, conjunction.terms, strict=True))
    assert str(loaded) == str(conjunction)
    predictor = parse_predictor("211: HEAR(pump) ← PRESS(switch2):past & SEE(switch1) & PRESS(switch2) [0.5]")
    loaded_predictor = pickle.loads(pickle.dumps(predictor, protocol))
    assert loaded_predictor == predictor
    assert loaded_predictor.consequent is predictor.consequent
    assert (loaded_predictor.identifier, loaded_predictor.reward_rate) == (211, 0.5)


def test_values_pickled_in_another_process_are_the_local_objects() -> None:
    program = (
        "import pickle, sys\n"
        "from skinnerlab.language import parse_predictor\n"
        "p = parse_predictor('CAN(PRESS(bar)) <- AT(ne-corner):fut [1.0]')\n"
        "sys.stdout.buffer.write(pickle.dumps((p, p.consequent, p.antecedent.terms[0])))\n"
    )
    env = {**os.environ, "PYTHONHASHSEED": "99"}
    command = [sys.executable, "-c", program]
    done = subprocess.run(command, env=env, capture_output=True, check=True, timeout=60)
    predictor, consequent, term = pickle.loads(done.stdout)
    assert consequent is CAN_PRESS_BAR
    assert term is Term(Predicate("AT", "ne-corner"), TemporalTag.FUT)
    assert predictor == parse_predictor("CAN(PRESS(bar)) ← AT(ne-corner):fut [1.0]")


# --- conjunctions ------------------------------------------------------------------------------


def test_conjunction_equality_ignores_order_but_printing_keeps_it() -> None:
    hear, goto = Term(Predicate("HEAR", "pump")), Term(Predicate("GOTO", "dispenser"))
    written = Conjunction([hear, goto])
    reversed_ = Conjunction([goto, hear])
    assert written == reversed_
    assert str(written) == "HEAR(pump) & GOTO(dispenser)"
    assert str(reversed_) == "GOTO(dispenser) & HEAR(pump)"
    assert written.terms == (hear, goto)
    assert list(reversed_) == [goto, hear]
    assert len({written, reversed_}) == 1
    p = parse_predictor("RECEIVE(water) ← HEAR(pump) & GOTO(dispenser)")
    q = parse_predictor("RECEIVE(water) ← GOTO(dispenser) & HEAR(pump)")
    assert p == q
    assert str(p) != str(q)


def test_conjunction_inequality() -> None:
    past = Conjunction([Term(PRESS_1, TemporalTag.PAST)])
    now = Conjunction([Term(PRESS_1)])
    assert past != now
    assert Conjunction([Term(PRESS_1)]) != Conjunction([Term(PRESS_1), Term(SEE_LIGHT)])
    assert now != "PRESS(switch1)"
    assert now != (Term(PRESS_1),)
    assert now == parse_conjunction("PRESS(switch1)")


def test_conjunction_container_behaviour() -> None:
    conjunction = parse_conjunction("PRESS(switch1):past & SEE(switch2) & PRESS(switch1)")
    assert len(conjunction) == 3
    assert Term(PRESS_1, TemporalTag.PAST) in conjunction
    assert Term(PRESS_1) in conjunction
    assert Term(PRESS_1, TemporalTag.PREV) not in conjunction
    assert conjunction.term_set == frozenset(conjunction.terms)
    smaller = parse_conjunction("PRESS(switch1) & PRESS(switch1):past")
    assert smaller.is_strict_subset_of(conjunction)
    assert not conjunction.is_strict_subset_of(conjunction)
    assert not conjunction.is_strict_subset_of(smaller)
    extended = smaller.with_term(Term(Predicate("SEE", "switch2")))
    assert extended == conjunction
    assert str(extended) == "PRESS(switch1) & PRESS(switch1):past & SEE(switch2)"
    assert str(smaller) == "PRESS(switch1) & PRESS(switch1):past"  # unchanged


def test_duplicate_terms_are_rejected() -> None:
    with pytest.raises(ValueError, match=r"term 'PRESS\(switch1\)' appears twice"):
        Conjunction([Term(PRESS_1), Term(SEE_LIGHT), Term(PRESS_1)])
    with pytest.raises(ValueError, match=r"term 'SEE\(light\):prev' appears twice"):
        Conjunction([Term(SEE_LIGHT, TemporalTag.PREV)]).with_term(Term(SEE_LIGHT, "prev"))
    # One predicate with two tags is two terms.
    assert len(Conjunction([Term(PRESS_1, TemporalTag.PAST), Term(PRESS_1)])) == 2


def test_the_null_conjunction() -> None:
    null = Conjunction()
    assert len(null) == 0
    assert not null
    assert null.terms == ()
    assert str(null) == "(null conjunction)"
    assert null == Conjunction([])
    assert hash(null) == hash(Conjunction(()))
    assert null.term_set == frozenset()
    assert null.is_strict_subset_of(parse_conjunction("SEE(light)"))
    assert not null.is_strict_subset_of(Conjunction())
    first = null.with_term(Term(SEE_LIGHT))
    assert str(first) == "SEE(light)"
    assert first == parse_conjunction("SEE(light)")


# --- predictors --------------------------------------------------------------------------------

HEAR_PUMP = Conjunction([Term(Predicate("HEAR", "pump"))])


def test_predictor_fields_and_text() -> None:
    predictor = Predictor(WATER, HEAR_PUMP, 0.3, 2)
    assert (predictor.consequent, predictor.antecedent) == (WATER, HEAR_PUMP)
    assert (predictor.reward_rate, predictor.identifier) == (0.3, 2)
    assert str(predictor) == "2: RECEIVE(water) ← HEAR(pump) [0.3]"
    assert predictor.text(ascii=True) == "2: RECEIVE(water) <- HEAR(pump) [0.3]"
    assert str(Predictor(WATER, HEAR_PUMP)) == "RECEIVE(water) ← HEAR(pump)"
    assert str(Predictor(WATER, HEAR_PUMP, identifier=0)) == "0: RECEIVE(water) ← HEAR(pump)"
    assert predictor == parse_predictor("# 2: RECEIVE(water) ← HEAR(pump) [0.3]")


GOOD_RATES = [(0, "[0.0]"), (1, "[1.0]"), (0.5, "[0.5]"), (1e-05, "[1e-05]")]


@pytest.mark.parametrize(("rate", "printed"), GOOD_RATES)
def test_rates_at_and_inside_the_bounds(rate: float, printed: str) -> None:
    predictor = Predictor(WATER, HEAR_PUMP, rate)
    assert isinstance(predictor.reward_rate, float)
    assert str(predictor).endswith(printed)
    assert parse_predictor(str(predictor)) == predictor


@pytest.mark.parametrize("rate", [1.5, -0.1, 1.0000001, float("nan"), float("inf")])
def test_rate_outside_0_1_is_rejected(rate: float) -> None:
    with pytest.raises(ValueError, match=r"outside 0\.\.1"):
        Predictor(WATER, HEAR_PUMP, rate)


def test_predictor_validation() -> None:
    with pytest.raises(ValueError, match="at least one term"):
        Predictor(WATER, Conjunction())
    with pytest.raises(ValueError, match="identifier -1 is negative"):
        Predictor(WATER, HEAR_PUMP, identifier=-1)
    with pytest.raises(TypeError, match="consequent is a Predicate"):
        Predictor(Term(WATER), HEAR_PUMP)  # type: ignore[arg-type]
    with pytest.raises(TypeError, match="antecedent is a Conjunction"):
        Predictor(WATER, (Term(Predicate("HEAR", "pump")),))  # type: ignore[arg-type]


def test_rule_drops_identifier_and_rate() -> None:
    full = parse_predictor("293: SEE(switch1) ← AT(port-loc):past & NOT(reinforced):prev [0.75]")
    rule = full.rule
    assert (rule.identifier, rule.reward_rate) == (None, None)
    assert rule.consequent is full.consequent
    assert rule.antecedent == full.antecedent
    assert str(rule) == "SEE(switch1) ← AT(port-loc):past & NOT(reinforced):prev"
    assert rule != full
    assert rule.rule is rule
    assert parse_predictor("1: SEE(switch1) ← NOT(reinforced):prev & AT(port-loc):past").rule == rule


def test_predictor_equality_includes_identifier_and_rate() -> None:
    base = Predictor(WATER, HEAR_PUMP)
    assert base == Predictor(WATER, HEAR_PUMP)
    assert base != Predictor(WATER, HEAR_PUMP, 1.0)
    assert base != Predictor(WATER, HEAR_PUMP, identifier=1)
    assert Predictor(WATER, HEAR_PUMP, 1) == Predictor(WATER, HEAR_PUMP, 1.0)
    assert len({base, Predictor(WATER, HEAR_PUMP), Predictor(WATER, HEAR_PUMP, 1.0)}) == 2
