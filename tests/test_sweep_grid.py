"""``skinnerlab.sweep_grid``: values and ranges, grids, random samples, run ids and sweep files with located errors."""

from __future__ import annotations

import itertools
from decimal import Decimal
from pathlib import Path

import pytest
from hypothesis import given
from hypothesis import strategies as st

from skinnerlab.errors import ProtocolError, SweepError
from skinnerlab.protocol import load_protocol
from skinnerlab.sweep_grid import (
    MAX_RUNS,
    Dimension,
    SweepSpec,
    canonical_override,
    check_dimensions,
    load_sweep_file,
    parse_grid,
    parse_values,
    plan_sweep,
    point_overrides,
    run_id,
)

PROTOCOLS = Path(__file__).resolve().parents[1] / "protocols"
MAGAZINE = PROTOCOLS / "magazine.yaml"


@pytest.mark.parametrize(
    ("text", "values"),
    [
        ("0.05,0.1,0.2", [0.05, 0.1, 0.2]),
        ("4..12:2", [4, 6, 8, 10, 12]),
        ("2..4", [2, 3, 4]),
        ("0..0.3:0.1", [0.0, 0.1, 0.2, 0.3]),  # exact decimal steps: the last end is there, as 0.3
        ("1,4..8:2,4", [1, 4, 6, 8]),  # a mix, each value once, in the order given
        ("true,false", [True, False]),
        ("greedy, softmax", ["greedy", "softmax"]),
        ("5..5", [5]),
    ],
)
def test_values_are_lists_ranges_or_both(text: str, values: list[object]) -> None:
    assert parse_values(text) == values
    assert [type(v) for v in parse_values(text)] == [type(v) for v in values]


@pytest.mark.parametrize(
    ("text", "message"),
    [
        ("", "no values"),
        ("1,,2", "no values"),
        ("12..4", "empty (it runs backwards)"),
        ("1..4:0", "the step of '1..4:0' must be above 0"),
        ("1..4:-1", "must be above 0"),
        ("a..b", "bad range 'a..b'"),
        ("0..1000000", "more than 10,000"),
    ],
)
def test_bad_values_are_refused_in_words(text: str, message: str) -> None:
    with pytest.raises(SweepError, match=message.replace("(", r"\(").replace(")", r"\)")):
        parse_values(text)


@given(
    st.integers(-50, 50),
    st.integers(0, 40),
    st.sampled_from(["1", "2", "0.5", "0.25", "3"]),
)
def test_a_range_steps_evenly_from_its_start_to_at_most_its_end(low: int, span: int, step: str) -> None:
    values = parse_values(f"{low}..{low + span}:{step}")
    assert values[0] == low
    assert all(low <= value <= low + span for value in values)
    gaps = {Decimal(str(b)) - Decimal(str(a)) for a, b in itertools.pairwise(values)}
    assert gaps <= {Decimal(step)}
    assert low + span - Decimal(str(values[-1])) < Decimal(step)  # the next step would pass the end


def test_a_key_is_canonical_and_a_misspelt_one_gets_a_suggestion() -> None:
    assert parse_grid("exploration=0.1,0.2") == Dimension("subject.exploration", (0.1, 0.2))
    assert parse_grid("stages.magazine.trials=5..10:5").key == "stages.magazine.trials"
    with pytest.raises(SweepError, match="did you mean 'exploration'"):
        parse_grid("exploraton=0.1")
    with pytest.raises(SweepError, match="expected KEY=VALUES"):
        parse_grid("subject.exploration")


def test_the_plan_is_the_product_with_the_last_key_fastest() -> None:
    spec = SweepSpec((Dimension("a", (1, 2)), Dimension("b", ("x", "y", "z"))), (7, 8))
    plan = plan_sweep(spec, protocol_seed=0)
    assert plan.keys == ("a", "b")
    assert plan.points == ((1, "x"), (1, "y"), (1, "z"), (2, "x"), (2, "y"), (2, "z"))
    assert plan.runs == 12


def test_a_random_sample_is_drawn_without_replacement_and_reproducibly() -> None:
    grid = (Dimension("a", tuple(range(10))), Dimension("b", tuple(range(10))))
    spec = SweepSpec(grid, (1,), random=7)
    first = plan_sweep(spec, protocol_seed=3)
    assert first == plan_sweep(spec, protocol_seed=3)
    assert len(set(first.points)) == 7
    assert set(first.points) <= set(plan_sweep(SweepSpec(grid, (1,)), 3).points)
    assert plan_sweep(spec, protocol_seed=4).points != first.points  # another protocol seed, another sample
    assert len(plan_sweep(SweepSpec(grid, (1,), random=500), 3).points) == 100  # at most the whole grid


def test_too_many_runs_and_a_key_swept_twice_are_refused() -> None:
    huge = SweepSpec((Dimension("a", tuple(range(1000))), Dimension("b", tuple(range(1000)))), (1,))
    with pytest.raises(SweepError, match=f"more than one sweep runs \\({MAX_RUNS:,}\\)"):
        plan_sweep(huge, 0)
    assert plan_sweep(SweepSpec(huge.grid, (1, 2), random=20), 0).runs == 40  # a sample of it is fine
    with pytest.raises(SweepError, match="swept twice"):
        plan_sweep(SweepSpec((Dimension("a", (1,)), Dimension("a", (2,))), (1,)), 0)


def test_a_run_id_is_the_hash_of_protocol_overrides_seed_and_subject() -> None:
    overrides = point_overrides(["subject.exploration"], [0.1])
    assert overrides == ["subject.exploration=0.1"]
    base = run_id("text", overrides, 1, "skinnerbot")
    assert len(base) == 16 and base == run_id("text", overrides, 1, "skinnerbot")
    others = {
        run_id("text!", overrides, 1, "skinnerbot"),
        run_id("text", ["subject.exploration=0.2"], 1, "skinnerbot"),
        run_id("text", overrides, 2, "skinnerbot"),
        run_id("text", overrides, 1, "random"),
    }
    assert base not in others and len(others) == 4
    # the value as written does not matter: 0.10 and 0.1 are one value, so one run
    assert parse_grid("exploration=0.10").values == parse_grid("subject.exploration=0.1").values
    assert canonical_override("subject.persistence", {"PRESS": 4}) == 'subject.persistence={"PRESS": 4}'


def test_each_value_is_checked_against_the_protocol_before_anything_runs() -> None:
    base = load_protocol(MAGAZINE)
    good = SweepSpec((parse_grid("exploration=0,0.5"),), (1,))
    assert check_dimensions(good, base) == []
    bad = SweepSpec((parse_grid("exploration=0.1,7"),), (1,))
    problems = check_dimensions(bad, base)
    assert len(problems) == 1
    assert "subject.exploration=7" in str(problems[0]) and "less than or equal to 1" in str(problems[0])


SWEEP_FILE = """\
grid:
  subject.exploration: [0.05, 0.2]
  stages.magazine.trials: 5..10:5
seeds: 1..3
random: 3
set: [max_steps=300]
subject: skinnerbot
"""


def test_a_sweep_file_says_what_the_options_say(tmp_path: Path) -> None:
    path = tmp_path / "sweep.yaml"
    path.write_text(SWEEP_FILE)
    spec, where = load_sweep_file(path)
    assert spec == SweepSpec(
        (Dimension("subject.exploration", (0.05, 0.2)), Dimension("stages.magazine.trials", (5, 10))),
        (1, 2, 3),
        3,
        ("max_steps=300",),
        "skinnerbot",
    )
    assert (where["stages.magazine.trials"].line, where["stages.magazine.trials"].column) == (3, 3)


@pytest.mark.parametrize(
    ("text", "located"),
    [
        (SWEEP_FILE.replace("seeds:", "seed:"), "4:1: unknown key 'seed'; did you mean 'seeds'?"),
        (SWEEP_FILE.replace("random: 3", "randm: 3"), "5:1: unknown key 'randm'; did you mean 'random'?"),
        (SWEEP_FILE.replace("5..10:5", "10..5"), "3:27: the range '10..5' is empty"),
        (SWEEP_FILE.replace("subject.exploration:", "explorashun:"), "2:3: unknown key 'explorashun'"),
        (SWEEP_FILE.replace("seeds: 1..3", "seeds: 3..1"), "4:8: the range '3..1' is empty"),
        (SWEEP_FILE.replace("random: 3", "random: 0"), "5:9: random is how many grid points"),
        (SWEEP_FILE.replace("[max_steps=300]", "[nokey]"), "6:7: expected key=value"),
        (SWEEP_FILE.replace("seeds: 1..3\n", ""), "1:1: no 'seeds'"),
        ("seeds: 1\n", "1:1: no 'grid'"),
        (SWEEP_FILE.replace("grid:", "grid:\n  a: 1\ngrid:"), "duplicate key 'grid'"),
    ],
)
def test_a_bad_sweep_file_is_refused_at_its_line_and_column(tmp_path: Path, text: str, located: str) -> None:
    path = tmp_path / "sweep.yaml"
    path.write_text(text)
    with pytest.raises(ProtocolError) as caught:
        load_sweep_file(path)
    assert f"{path}:" in str(caught.value)
    assert located in str(caught.value)


@pytest.mark.parametrize(
    ("change", "message"),
    [
        (("[0.05, 0.2]", "[0.05, 2]"), "subject.exploration=2: subject.skinnerbot.exploration: Input should be less"),
        (("subject.exploration:", "subject.exploraton:"), "unknown key 'exploraton'; did you mean 'exploration'?"),
    ],
)
def test_a_bad_key_or_value_in_a_sweep_file_is_named_at_its_key(
    tmp_path: Path, change: tuple[str, str], message: str
) -> None:
    path = tmp_path / "sweep.yaml"
    path.write_text(SWEEP_FILE.replace(*change))
    spec, where = load_sweep_file(path)
    problems = check_dimensions(spec, load_protocol(MAGAZINE), where)
    assert [(p.file, p.line, p.column) for p in problems] == [(str(path), 2, 3)]
    assert message in problems[0].message


@given(st.lists(st.integers(1, 4), min_size=1, max_size=4))
def test_the_plan_without_a_sample_is_every_combination_in_product_order(sizes: list[int]) -> None:
    grid = tuple(Dimension(f"k{i}", tuple(range(size))) for i, size in enumerate(sizes))
    plan = plan_sweep(SweepSpec(grid, (1,)), protocol_seed=0)
    assert list(plan.points) == list(itertools.product(*(dimension.values for dimension in grid)))
