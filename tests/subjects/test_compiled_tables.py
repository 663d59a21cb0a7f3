"""The compiled core and the Python it stands in for give the same results, bit for bit (setup.py).

Where ``pip install`` found a C compiler the learner runs compiled: its table passes in C
(tables.py, against their Python twins), its other modules through mypyc; the Python runs
elsewhere, in an editable install, or (the table passes) with SKINNERLAB_PURE_PYTHON=1. Each pair
of table passes is compared on random tables (hypothesis), and the whole pinned run is repeated in
a fresh process with the Python tables, and with no compiled module at all.
"""

from __future__ import annotations

import gc
import os
import shutil
import subprocess
import sys
import sysconfig
from array import array
from itertools import pairwise
from pathlib import Path
from typing import NamedTuple

import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

import skinnerlab
from skinnerlab.language.conjunction import Conjunction
from skinnerlab.language.predicate import Predicate
from skinnerlab.language.term import TemporalTag, Term
from skinnerlab.subjects.skinnerbot import compiled_modules, tables
from skinnerlab.subjects.skinnerbot.conjunctions import NULL, ConjunctionRegistry
from skinnerlab.subjects.skinnerbot.merit import merit

ROOT = Path(__file__).resolve().parents[2]
TERMS = [Term(Predicate(name, thing), tag) for name in ("SEE", "PRESS") for thing in "abc" for tag in TemporalTag]
COMPILED = tables._compiled()
needs_compiled = pytest.mark.skipif(COMPILED is None, reason="the compiled tables were not built here")


def _compiler() -> str | None:
    """The C compiler this Python builds extensions with, if the machine has it."""
    command = (sysconfig.get_config_var("CC") or "cc").split()
    return shutil.which(command[0]) if command else None


@pytest.mark.skipif(_compiler() is None, reason="no C compiler: the Python twins run")
def test_the_compiled_core_is_built_and_used_where_a_compiler_is() -> None:
    assert COMPILED is not None, "pip install should have built skinnerlab/subjects/skinnerbot/_tables.c"
    learner = sorted(
        path.stem for path in Path(tables.__file__).parent.glob("*.py") if path.name not in ("__init__.py", "tables.py")
    )
    if Path(skinnerlab.__file__).resolve().parent == ROOT / "skinnerlab":
        assert compiled_modules() == ["_tables"]  # an editable install: the learner's .py files run, as edited
    else:
        assert compiled_modules() == ["_tables", *learner]  # mypyc compiled every one of them, or none
    pure = os.environ.get("SKINNERLAB_PURE_PYTHON", "") not in ("", "0")
    assert tables.COMPILED is not pure


# terms drawn by position: hypothesis then shrinks plain ints, and a term refuses to be a number
term_indices = st.integers(0, len(TERMS) - 1)


def term_sets(min_size: int = 0, max_size: int = len(TERMS)) -> st.SearchStrategy[set[Term]]:
    return st.sets(term_indices, min_size=min_size, max_size=max_size).map(lambda found: {TERMS[i] for i in found})


conjunctions = st.lists(term_sets(2, 3), min_size=1, max_size=40)
held = term_sets()


def _registry(groups: list[set[Term]]) -> ConjunctionRegistry:
    registry = ConjunctionRegistry()
    for terms in groups:
        registry.add(Conjunction(sorted(terms, key=str)))
    return registry


def _count_both(registry: ConjunctionRegistry, terms: set[Term], python: array[int], compiled: array[int]) -> None:
    """Count one step with the Python and the compiled count, each in its own copy of the counts,
    and check they found, numbered and counted the same."""
    assert COMPILED is not None
    singles = [registry.single(term) for term in terms]  # kept first, as ConjunctionRegistry.count does
    for counts in (python, compiled):
        counts.extend([0] * (len(registry.counts) - len(counts)))
    parts = (registry._buckets, registry._term_ids, registry.numbers)
    expected = tables.PYTHON["count_satisfied"](terms, singles, *parts, python)
    numbers = COMPILED.count_satisfied(terms, singles, *parts, compiled)
    assert numbers == expected
    assert compiled == python
    counted = array(tables.NUMBER, numbers)
    larger = [c for c in registry.kept if len(c) > 1 and c.term_set <= terms]
    assert sorted(counted[1 + len(singles) :]) == sorted(registry.numbers[c] for c in larger)
    assert list(counted[: 1 + len(singles)]) == [0, *(registry.numbers[c] for c in singles)]


@needs_compiled
@settings(max_examples=150, deadline=None)
@given(conjunctions, st.lists(held, min_size=1, max_size=6))
def test_counting_a_step_is_the_same(groups: list[set[Term]], steps: list[set[Term]]) -> None:
    registry = _registry(groups)
    python, compiled = registry.counts[:], registry.counts[:]
    for terms in steps:
        _count_both(registry, terms, python, compiled)
    # and what the count found is what every conjunction's terms say
    for conjunction, number in registry.numbers.items():
        assert python[number] == sum(1 for terms in steps if conjunction.term_set <= terms)


tables_of_counts = st.lists(
    st.tuples(term_sets(max_size=3), st.integers(0, 400), st.integers(0, 60), st.integers(0, 400)),
    min_size=1,
    max_size=60,
)


class Table(NamedTuple):
    """A reinforcer's table as the passes read it: its conjunctions, their numbers and the counts."""

    order: list[Conjunction]
    numbers: dict[Conjunction, int]
    counts: array[int]
    baseline: array[int]
    rewarded: array[int]


def _table(rows: list[tuple[set[Term], int, int, int]], short: int) -> Table:
    """Conjunctions with counts since a baseline and reward counts, as a reinforcer's table has them;
    the baseline and reward arrays stop ``short`` numbers before the end (those read 0)."""
    numbers: dict[Conjunction, int] = {}
    counts, baseline, rewarded = array("q"), array("q"), array("q")
    for terms, samples, rewards, since in rows:
        c = Conjunction(sorted(terms, key=str)) if terms else NULL
        if c in numbers:
            continue
        numbers[c] = len(counts)
        counts.append(since + samples)
        baseline.append(since)
        rewarded.append(min(rewards, samples))
    cut = max(0, len(counts) - short)
    for n in range(cut, len(counts)):
        counts[n] -= baseline[n]  # what a baseline past the end (0) means
        rewarded[n] = 0
    return Table(list(numbers), numbers, counts, baseline[:cut], rewarded[:cut])


@needs_compiled
@settings(max_examples=200, deadline=None)
@given(tables_of_counts, st.integers(0, 5), st.floats(0, 1), st.floats(0, 80), st.data())
def test_the_table_statistics_are_the_same_bit_for_bit(
    rows: list[tuple[set[Term], int, int, int]], short: int, rate_bar: float, reward_bar: float, data: st.DataObject
) -> None:
    assert COMPILED is not None
    order, numbers, *counts = table = _table(rows, short)
    python = tables.PYTHON
    flags = bytes(data.draw(st.lists(st.integers(0, 2), min_size=len(order), max_size=len(order))))
    excluded = tuple(data.draw(st.lists(st.integers(0, len(order)), max_size=2)))
    sums = COMPILED.table_sums(flags, excluded, *counts)
    assert [x.hex() for x in sums] == [x.hex() for x in python["table_sums"](flags, excluded, *counts)]
    readings = enumerate(zip(_readings(table), flags, strict=True))
    summed = [r for n, ((r, _), flag) in readings if flag and n not in excluded]
    assert sums[2:] == [float(sum(summed)), float(sum(r * r for r in summed))]  # what the arrays say
    # growth's two pools in one scan: the same as the two scans, bit for bit, even where flags overlap
    own = bytes(data.draw(st.lists(st.integers(0, 1), max_size=len(order) + 2)))
    pools = COMPILED.sums_by_pool(flags, excluded, own, *counts)
    assert [x.hex() for x in pools] == [x.hex() for x in python["sums_by_pool"](flags, excluded, own, *counts)]
    assert [x.hex() for x in pools] == [x.hex() for x in [*sums, *python["table_sums"](own, (), *counts)]]
    in_order = array(tables.NUMBER, [numbers[c] for c in order]).tobytes()
    chosen = COMPILED.best(in_order, rate_bar, reward_bar, *counts)
    assert chosen == python["best"](in_order, rate_bar, reward_bar, *counts)
    reaching = [  # what the arrays say: rate (0 if never satisfied) or reward count at its bar
        numbers[c]
        for c, (r, n) in zip(order, _readings(table), strict=True)
        if (r / n if n > 0 else 0.0) >= rate_bar or r >= reward_bar
    ]
    assert list(array(tables.NUMBER, chosen)) == reaching
    scores = COMPILED.merits(in_order, *counts)
    assert [x.hex() for x in scores] == [x.hex() for x in python["merits"](in_order, *counts)]
    assert scores == [merit(r, n) if r else 0.0 for r, n in _readings(table)]


def _readings(table: Table) -> list[tuple[int, int]]:
    """(reward count, samples) of each conjunction of the table, read from the arrays by hand."""
    found = []
    for c in table.order:
        number = table.numbers[c]
        since = table.baseline[number] if number < len(table.baseline) else 0
        found.append((table.rewarded[number] if number < len(table.rewarded) else 0, table.counts[number] - since))
    return found


@needs_compiled
@settings(max_examples=200, deadline=None)
@given(
    st.lists(st.integers(1, 30), max_size=40),
    st.integers(0, 40),
    st.lists(st.integers(1, 30), max_size=2),
    st.lists(st.integers(0, 1), max_size=31),
)
def test_counting_a_reward_and_listing_the_table_are_the_same(
    satisfied: list[int], singles: int, excluded: list[int], own: list[int]
) -> None:
    assert COMPILED is not None
    numbers = array(tables.NUMBER, [0, *satisfied]).tobytes()
    singles = min(singles, len(satisfied))
    python, compiled = array("q", range(31)), array("q", range(31))
    tables.PYTHON["count_rewarded"](python, numbers, singles, tuple(excluded), bytes(own))
    COMPILED.count_rewarded(compiled, numbers, singles, tuple(excluded), bytes(own))
    assert compiled == python
    expected = array("q", range(31))
    expected[0] += 1
    members = [0]
    for at, number in enumerate(satisfied, start=1):
        in_table = number not in excluded if at <= singles else number < len(own) and own[number] == 1
        expected[number] += in_table
        members += [number] * in_table
    assert python == expected
    found = COMPILED.table_numbers(numbers, singles, tuple(excluded), bytes(own))
    assert found == tables.PYTHON["table_numbers"](numbers, singles, tuple(excluded), bytes(own))
    assert list(array(tables.NUMBER, found)) == members


@needs_compiled
@settings(max_examples=100, deadline=None)
@given(st.lists(st.integers(0, 30), max_size=40), st.lists(st.integers(0, 1), max_size=31))
def test_listing_the_flagged_is_the_same(satisfied: list[int], flags: list[int]) -> None:
    assert COMPILED is not None
    kept = [Conjunction((TERMS[n % len(TERMS)],)) for n in range(31)]
    numbers = array(tables.NUMBER, satisfied).tobytes()
    found = COMPILED.flagged(numbers, bytes(flags), kept)
    assert found == tables.PYTHON["flagged"](numbers, bytes(flags), kept)
    assert found == [kept[n] for n in satisfied if n < len(flags) and flags[n]]


CONJUNCTIONS = [NULL, *(Conjunction((term,)) for term in TERMS[:6]), Conjunction(TERMS[:2]), Conjunction(TERMS[2:5])]


@needs_compiled
@settings(max_examples=300, deadline=None)
@given(
    st.lists(st.integers(0, len(CONJUNCTIONS) - 1), max_size=12),
    st.data(),
    st.integers(0, 60),
    st.integers(0, 20),
    st.sampled_from([0.0, 0.3, 0.5, 2.0]),
)
def test_creations_candidates_are_the_same_compiled(
    places: list[int], data: st.DataObject, t: int, cooldown: int, min_merit: float
) -> None:
    """top_candidates in C and in Python: the same top and the same tied conjunctions, in order,
    ties included (scores drawn from a few values, so that they tie often)."""
    assert COMPILED is not None
    numbers = array(tables.NUMBER, [0, *places]).tobytes()
    scores = data.draw(st.lists(st.sampled_from([0.0, 0.25, 0.5, 0.5 + 1e-13, 0.9]), min_size=len(places) + 1))
    taken = set(data.draw(st.lists(st.sampled_from(CONJUNCTIONS), max_size=3)))
    deleted = data.draw(st.dictionaries(st.sampled_from(CONJUNCTIONS), st.integers(0, 60), max_size=3))
    arguments = (numbers, scores, CONJUNCTIONS, taken, deleted, t, cooldown, min_merit)
    top, tied = COMPILED.top_candidates(*arguments)
    python_top, python_tied = tables.PYTHON["top_candidates"](*arguments)
    assert top.hex() == python_top.hex() and tied == python_tied
    candidates = [  # what §2.6 says, read plainly: every candidate's score, then those at the top
        (score, c)
        for score, c in zip(scores[1:], (CONJUNCTIONS[n] for n in places), strict=False)
        if c not in taken and not (c in deleted and t - deleted[c] < cooldown)
    ]
    assert top == max((score for score, _ in candidates), default=-1.0)
    good_enough = top >= 0.0 and not (min_merit and top < min_merit)
    assert tied == ([c for score, c in candidates if score >= top - 1e-12] if good_enough else [])


@needs_compiled
def test_creations_candidates_refuse_wrong_arguments() -> None:
    assert COMPILED is not None
    numbers = array(tables.NUMBER, [0, 1]).tobytes()
    with pytest.raises(IndexError, match="fewer scores"):
        COMPILED.top_candidates(numbers, [0.0], CONJUNCTIONS, set(), {}, 0, 0, 0.0)
    with pytest.raises(IndexError, match="past the end"):
        COMPILED.top_candidates(numbers, [0.0, 1.0], [NULL], set(), {}, 0, 0, 0.0)
    with pytest.raises(TypeError):
        COMPILED.top_candidates(numbers, [0.0, 1.0], CONJUNCTIONS, [], {}, 0, 0, 0.0)
    with pytest.raises(TypeError):
        COMPILED.top_candidates(numbers, [0.0, "a"], CONJUNCTIONS, set(), {}, 0, 0, 0.0)
    with pytest.raises(TypeError):
        COMPILED.top_candidates(numbers, [0.0, 1.0], CONJUNCTIONS, set(), {CONJUNCTIONS[1]: "a"}, 0, 5, 0.0)


def test_kept_conjunctions_are_left_out_of_the_collectors_walks_where_compiled() -> None:
    """A join the registry keeps, and its terms' tuple, are untracked by the compiled core (they can
    be in no cycle) and stay tracked in Python; either way they are what they were."""
    registry = ConjunctionRegistry()
    for term in TERMS[:2]:
        registry.single(term)
    joined = registry.joined(Conjunction((TERMS[0],)), TERMS[1])
    assert joined == Conjunction(TERMS[:2]) and set(joined.terms) == set(TERMS[:2])
    assert gc.is_tracked(joined) is (not tables.COMPILED)
    assert gc.is_tracked(joined.terms) is (not tables.COMPILED)
    gc.collect()  # an untracked object is still freed by reference counting, and nothing breaks
    assert registry.joined(Conjunction((TERMS[1],)), TERMS[0]) is joined
    kept: set[Term] = set(TERMS[:3])
    tables.untrack(kept)
    assert gc.is_tracked(kept) is (not tables.COMPILED)
    tables.untrack(kept)  # again: nothing more happens
    tables.untrack(7)  # an object the collector never tracks: nothing happens
    assert kept == set(TERMS[:3])


@needs_compiled
@settings(max_examples=100, deadline=None)
@given(st.lists(st.tuples(term_indices, st.integers(0, 2**32 - 1), st.lists(st.integers(0, 2**32 - 1), max_size=70))))
def test_indexing_a_conjunction_is_the_same_compiled(records: list[tuple[int, int, list[int]]]) -> None:
    """A record appended to its key term's bucket: the same bytes in the same buckets, made in the
    same order, compiled as in Python (up to 62 other terms on the C stack, more on the heap)."""
    assert COMPILED is not None
    python: dict[Term, bytearray] = {}
    compiled: dict[Term, bytearray] = {}
    for key, number, others in records:
        tables.PYTHON["append_record"](python, TERMS[key], number, others)
        COMPILED.append_record(compiled, TERMS[key], number, others)
    assert list(compiled) == list(python)
    assert compiled == python
    for key, number, others in records[:1]:  # and count_satisfied reads each record back
        words = array(tables.NUMBER, bytes(compiled[TERMS[key]]))
        assert list(words[: 2 + len(others)]) == [number, len(others), *others]


@needs_compiled
def test_making_and_indexing_refuse_wrong_arguments() -> None:
    assert COMPILED is not None
    with pytest.raises(TypeError, match="subclass of frozenset"):
        COMPILED.kept_conjunction(frozenset, (TERMS[0],))
    with pytest.raises(TypeError, match="subclass of frozenset"):
        COMPILED.kept_conjunction(tuple, (TERMS[0],))
    with pytest.raises(TypeError, match="tuple"):
        COMPILED.kept_conjunction(Conjunction, [TERMS[0]])
    with pytest.raises(TypeError):
        COMPILED.kept_conjunction(Conjunction)
    with pytest.raises(TypeError, match="list"):
        COMPILED.append_record({}, TERMS[0], 1, (2, 3))
    with pytest.raises(TypeError, match="dict"):
        COMPILED.append_record([], TERMS[0], 1, [2])
    with pytest.raises(TypeError, match="bytearray"):
        COMPILED.append_record({TERMS[0]: b""}, TERMS[0], 1, [2])
    buckets = {TERMS[0]: bytearray(array(tables.NUMBER, [0, 0]).tobytes())}
    for number, others in ((2**32, [1]), (1, [-1]), (-1, [])):
        with pytest.raises(OverflowError):
            COMPILED.append_record(buckets, TERMS[0], number, others)
        with pytest.raises(OverflowError):
            tables.PYTHON["append_record"](buckets, TERMS[0], number, others)
    assert buckets == {TERMS[0]: bytearray(array(tables.NUMBER, [0, 0]).tobytes())}  # nothing half-written
    with pytest.raises(TypeError):
        COMPILED.append_record(buckets, TERMS[0], "1", [])


def test_a_kept_conjunction_is_of_distinct_terms_in_their_order() -> None:
    """``kept_conjunction`` makes what ``Conjunction.of_distinct`` makes, compiled or not."""
    terms = (TERMS[3], TERMS[0], TERMS[5])
    made = tables.kept_conjunction(Conjunction, terms)
    assert type(made) is Conjunction
    assert made == Conjunction.of_distinct(terms) == Conjunction(terms)
    assert made.terms is terms and str(made) == str(Conjunction(terms))
    assert hash(made) == hash(frozenset(terms))
    with pytest.raises(AttributeError):
        made.terms = ()  # type: ignore[misc]
    assert gc.is_tracked(made) is (not tables.COMPILED)


def test_counts_too_large_for_the_compiled_arithmetic_fall_back_to_python() -> None:
    c = Conjunction((TERMS[0],))
    numbers = {NULL: 0, c: 1}
    counts = (array("q", [0, 3 * 2**40]), array("q", [0, 1]), array("q", [0, 2**40]))
    flags = bytes([1, 1])
    assert tables.table_sums(flags, (), *counts) == tables.PYTHON["table_sums"](flags, (), *counts)
    assert tables.table_sums(flags, (), *counts)[2] == 2**40
    one = array(tables.NUMBER, [numbers[c]]).tobytes()
    assert tables.merits(one, *counts) == tables.PYTHON["merits"](one, *counts)
    assert tables.best(one, 0.3, 1.0, *counts) == one
    for count in (tables.count_rewarded, tables.PYTHON["count_rewarded"]):
        full = array("q", [2**63 - 1])
        with pytest.raises(OverflowError):
            count(full, bytes(4), 0, (), b"")
        assert full[0] == 2**63 - 1


@needs_compiled
def test_wrong_arguments_are_type_errors_not_crashes() -> None:
    assert COMPILED is not None
    counts = array("q", [0])
    with pytest.raises(TypeError):
        COMPILED.count_satisfied(set(), [], {}, {}, {}, counts, None)
    with pytest.raises(TypeError, match="set"):
        COMPILED.count_satisfied([], [], {}, {}, {}, counts)
    with pytest.raises(TypeError, match="array"):
        COMPILED.count_satisfied(set(), [], {}, {}, {}, array("i", [0]))
    with pytest.raises(TypeError, match="array"):
        COMPILED.table_sums(b"", (), [0], counts, counts)
    with pytest.raises(ValueError, match="at most 8"):
        COMPILED.table_sums(b"", tuple(range(9)), counts, counts, counts)
    with pytest.raises(TypeError):
        COMPILED.best((), 0.0, 0.0, counts, counts, counts)
    with pytest.raises(TypeError, match="uint32"):
        COMPILED.merits(b"abc", counts, counts, counts)
    with pytest.raises(IndexError):  # a number past the counts' end
        COMPILED.best(array(tables.NUMBER, [5]).tobytes(), 0.0, 0.0, counts, counts, counts)
    a_bucket = {TERMS[0]: bytearray(array(tables.NUMBER, [0, 1, 0]).tobytes())}
    with pytest.raises(TypeError, match="bytearray"):
        COMPILED.count_satisfied({TERMS[0]}, [], {TERMS[0]: [b"abc"]}, {}, {}, counts)
    with pytest.raises(ValueError, match="whole uint32"):
        COMPILED.count_satisfied({TERMS[0]}, [], {TERMS[0]: a_bucket[TERMS[0]][:-1]}, {}, {}, counts)
    with pytest.raises(ValueError, match="past its end"):  # a record that says it has more terms than it holds
        COMPILED.count_satisfied({TERMS[0]}, [], {TERMS[0]: a_bucket[TERMS[0]][:-4]}, {}, {}, counts)
    with pytest.raises(ValueError, match="past its end"):
        broken = bytearray(array(tables.NUMBER, [0, 7, 0]).tobytes())
        COMPILED.count_satisfied({TERMS[0]}, [], {TERMS[0]: broken}, {}, {}, counts)
    with pytest.raises(KeyError):
        COMPILED.count_satisfied(set(), [Conjunction((TERMS[0],))], {}, {}, {}, counts)
    with pytest.raises(IndexError):
        COMPILED.count_rewarded(array("q"), bytes(8), 1, (), b"")
    with pytest.raises(IndexError):
        COMPILED.flagged(bytes(4), b"\x01", [])
    with pytest.raises(TypeError, match="uint32"):
        COMPILED.flagged(bytes(3), b"", [])
    with pytest.raises(ZeroDivisionError):
        COMPILED.table_sums(b"\x01", (), counts, counts, array("q", [1]))
    with pytest.raises(ZeroDivisionError):
        COMPILED.sums_by_pool(b"", (), b"\x01", counts, counts, array("q", [1]))
    with pytest.raises(TypeError):
        COMPILED.sums_by_pool(b"", (), None, counts, counts, counts)
    with pytest.raises(TypeError):
        COMPILED.untrack()


@pytest.mark.parametrize("python", ["tables", "everything"])
def test_the_pinned_run_is_the_same_in_python(python: str, tmp_path: Path) -> None:
    """The behaviour pin, in a fresh process: with the Python table passes, and with no compiled
    module at all (a copy of the installed package without them)."""
    environment = {**os.environ, "SKINNERLAB_PURE_PYTHON": "1"}
    learner_in_python = ""  # the table passes alone in Python: the learner as installed
    if python == "everything":
        learner_in_python = "assert set(compiled_modules()) <= {'_tables'}, compiled_modules()\n"
        if set(compiled_modules()) > {"_tables"}:
            # compiled by mypyc: import a copy of the package without its extension modules instead
            copied = tmp_path / "skinnerlab"
            shutil.copytree(Path(skinnerlab.__file__).parent, copied, ignore=shutil.ignore_patterns("*.so", "*.pyd"))
            environment["PYTHONPATH"] = os.pathsep.join([str(tmp_path), os.environ.get("PYTHONPATH", "")])
    script = (
        "import sys; sys.path.insert(0, 'tests/subjects')\n"
        "from skinnerlab.subjects.skinnerbot import compiled_modules, tables\n"
        "assert not tables.COMPILED\n"
        f"{learner_in_python}"
        "import test_behaviour_pinned as pin\n"
        "pin.test_the_learner_behaves_exactly_as_pinned_on_dmts()\n"
    )
    done = subprocess.run(
        [sys.executable, "-c", script], cwd=ROOT, env=environment, capture_output=True, text=True, timeout=300
    )
    assert done.returncode == 0, done.stderr[-2000:]


@needs_compiled
def test_counting_with_more_terms_than_the_bitset_on_the_stack() -> None:
    """Past 2,048 numbered terms the compiled count keeps its bitset on the heap: the same results."""
    many = [Term(Predicate("SEE", f"x{i}")) for i in range(2_200)]
    registry = ConjunctionRegistry()
    for first, second in pairwise(many):
        registry.add(Conjunction((first, second)))
    held = set(many[2_000:2_150]) | set(many[:3])
    python, compiled = registry.counts[:], registry.counts[:]
    assert len(registry._term_ids) > 2_048
    _count_both(registry, held, python, compiled)
    assert sum(python) > 100
