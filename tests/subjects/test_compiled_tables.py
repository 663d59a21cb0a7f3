"""The compiled core and the Python it stands in for give the same results, bit for bit (setup.py).

Where ``pip install`` found a C compiler the learner runs compiled: its table passes in C
(tables.py, against their Python twins), its other modules through mypyc; the Python runs
elsewhere, in an editable install, or (the table passes) with SKINNERLAB_PURE_PYTHON=1. Each pair
of table passes is compared on random tables (hypothesis), and the whole pinned run is repeated in
a fresh process with the Python tables, and with no compiled module at all.
"""

from __future__ import annotations

import os
import shutil
import subprocess
import sys
import sysconfig
from collections import Counter
from itertools import pairwise
from pathlib import Path

import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

import skinnerlab
from skinnerlab.language.conjunction import Conjunction
from skinnerlab.language.predicate import Predicate
from skinnerlab.language.term import TemporalTag, Term
from skinnerlab.subjects.skinnerbot import compiled_modules, tables
from skinnerlab.subjects.skinnerbot.conjunctions import NULL, ConjunctionRegistry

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


@needs_compiled
@settings(max_examples=150, deadline=None)
@given(conjunctions, st.lists(held, min_size=1, max_size=6))
def test_counting_a_step_is_the_same(groups: list[set[Term]], steps: list[set[Term]]) -> None:
    assert COMPILED is not None
    registry = _registry(groups)
    python_counts, compiled_counts = Counter(registry.satisfied_count), Counter(registry.satisfied_count)
    for terms in steps:
        parts = (registry._index, registry._rests, registry._term_ids)
        expected = tables.PYTHON["count_larger"](terms, *parts, python_counts)
        found = COMPILED.count_larger(terms, *parts, compiled_counts)
        assert found == expected
        assert [id(c) for c in found] == [id(c) for c in expected]  # the same objects, in the same order
        assert list(compiled_counts.items()) == list(python_counts.items())


tables_of_counts = st.lists(
    st.tuples(term_sets(max_size=3), st.integers(0, 400), st.integers(0, 60), st.integers(0, 400)),
    min_size=1,
    max_size=60,
)


Table = tuple[list[Conjunction], Counter[Conjunction], Counter[Conjunction], Counter[Conjunction]]


def _counts(rows: list[tuple[set[Term], int, int, int]]) -> Table:
    """Conjunctions with counts since a baseline and reward counts, as a reinforcer's table has them."""
    found: dict[Conjunction, None] = {}
    counts: Counter[Conjunction] = Counter()
    baseline: Counter[Conjunction] = Counter()
    rewarded: Counter[Conjunction] = Counter()
    for terms, samples, rewards, since in rows:
        c = Conjunction(sorted(terms, key=str)) if terms else NULL
        if c in found:
            continue
        found[c] = None
        counts[c] = since + samples
        baseline[c] = since
        if min(rewards, samples):
            rewarded[c] = min(rewards, samples)
    return list(found), counts, baseline, rewarded


@needs_compiled
@settings(max_examples=200, deadline=None)
@given(tables_of_counts, st.floats(0, 1), st.floats(0, 80))
def test_the_table_statistics_are_the_same_bit_for_bit(
    rows: list[tuple[set[Term], int, int, int]], rate_bar: float, reward_bar: float
) -> None:
    assert COMPILED is not None
    order, counts, baseline, rewarded = _counts(rows)
    python = tables.PYTHON
    sums = COMPILED.table_sums(order, counts, baseline, rewarded)
    assert [x.hex() for x in sums] == [x.hex() for x in python["table_sums"](order, counts, baseline, rewarded)]
    chosen = COMPILED.best(order, rate_bar, reward_bar, counts, baseline, rewarded)
    assert chosen == python["best"](order, rate_bar, reward_bar, counts, baseline, rewarded)
    scores = COMPILED.merits(order, counts, baseline, rewarded)
    assert [x.hex() for x in scores] == [x.hex() for x in python["merits"](order, counts, baseline, rewarded)]
    members = set(order[::2])
    python_counter, compiled_counter = Counter(rewarded), Counter(rewarded)
    python["count_members"](python_counter, order, members)
    COMPILED.count_members(compiled_counter, order, members)
    assert list(compiled_counter.items()) == list(python_counter.items())


def test_counts_too_large_for_the_compiled_arithmetic_fall_back_to_python() -> None:
    c = Conjunction((TERMS[0],))
    counts, baseline, rewarded = Counter({c: 3 * 2**40}), Counter({c: 1}), Counter({c: 2**40})
    assert tables.table_sums([c], counts, baseline, rewarded) == tables.PYTHON["table_sums"](
        [c], counts, baseline, rewarded
    )
    assert tables.merits([c], counts, baseline, rewarded) == tables.PYTHON["merits"]([c], counts, baseline, rewarded)
    big: Counter[Conjunction] = Counter({c: 2**70})
    tables.count_members(big, [c], {c})
    assert big[c] == 2**70 + 1


@needs_compiled
def test_wrong_arguments_are_type_errors_not_crashes() -> None:
    assert COMPILED is not None
    with pytest.raises(TypeError):
        COMPILED.count_larger([], {}, {}, {}, Counter())
    with pytest.raises(TypeError):
        COMPILED.table_sums([], [], {}, {})
    with pytest.raises(TypeError):
        COMPILED.best((), 0.0, 0.0, {}, {}, {})
    with pytest.raises(ValueError, match="one length"):
        COMPILED.count_larger({TERMS[0]}, {TERMS[0]: [NULL]}, {TERMS[0]: []}, {}, Counter())
    with pytest.raises(TypeError, match="uint32"):
        COMPILED.count_larger({TERMS[0]}, {TERMS[0]: [NULL]}, {TERMS[0]: [b"abc"]}, {}, Counter())
    with pytest.raises(ZeroDivisionError):
        COMPILED.table_sums([NULL], Counter(), Counter(), Counter({NULL: 1}))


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
    assert COMPILED is not None
    many = [Term(Predicate("SEE", f"x{i}")) for i in range(2_200)]
    registry = ConjunctionRegistry()
    for first, second in pairwise(many):
        registry.add(Conjunction((first, second)))
    held = set(many[2_000:2_150]) | set(many[:3])
    parts = (registry._index, registry._rests, registry._term_ids)
    python_counts, compiled_counts = Counter(registry.satisfied_count), Counter(registry.satisfied_count)
    expected = tables.PYTHON["count_larger"](held, *parts, python_counts)
    assert len(registry._term_ids) > 2_048 and len(expected) > 100
    assert COMPILED.count_larger(held, *parts, compiled_counts) == expected
    assert compiled_counts == python_counts
