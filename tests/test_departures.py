"""benchmarks/departures.py (issue 13 §1): its variants follow PAPER_PRESET, its table is right on
synthetic figures, and one real run of a variant measures what it says."""

from __future__ import annotations

from pathlib import Path
from typing import Any

import departures
import pytest
from measured_block import is_stale, with_measured

from skinnerlab.parameters import PAPER_PRESET, SkinnerbotParameters, dotted, value_at
from skinnerlab.protocol import load_protocol

ROOT = Path(__file__).resolve().parents[1]


DEFAULT = SkinnerbotParameters()


def test_a_variant_per_reading_of_the_preset_beside_the_default_and_the_whole_preset() -> None:
    names = [v.name for v in departures.paper_variants()]
    assert names[0] == "default" and names[-1] == "preset=paper"
    assert [v.name for v in departures.variants()] == names + [v.name for v in departures.sensitivity_variants()]
    assert [n.partition("=")[0] for n in names[1:-1]] == list(dotted(PAPER_PRESET))
    assert "picks_on_tie=2" in names  # a departure of the default: flipped to the paper's
    assert "nonstationarity.max_resets=1" in names  # the paper's reading: flipped to the alternative


@pytest.mark.parametrize("variant", departures.variants(), ids=lambda v: v.name)
def test_each_variant_flips_only_its_own_reading(variant: Any) -> None:
    """The overrides, parsed as ``--set`` parses them (null and false included), move the variant's own reading
    away from the default, to the paper's or to skinnerlab's alternative, and leave the others as they are;
    ``preset=paper`` gives every paper reading."""
    subject = load_protocol(ROOT / "protocols" / "dmts.yaml", variant.overrides).protocol.subject
    for key, value in dotted(PAPER_PRESET).items():
        node = value_at(subject, key)
        name = variant.name
        if name == "preset=paper":
            assert node == value, (name, key)
        elif name.partition("=")[0] == key:
            assert node != value_at(DEFAULT, key), (name, key)
            assert node in (value, departures.ALTERNATIVES[key]), (name, key)
        else:
            assert node == value_at(DEFAULT, key), (name, key)


def test_every_reading_of_the_preset_has_an_alternative_that_differs_from_it() -> None:
    paper = dotted(PAPER_PRESET)
    assert set(departures.ALTERNATIVES) == set(paper)
    assert all(departures.ALTERNATIVES[key] != value for key, value in paper.items())


@pytest.mark.parametrize(
    ("outcomes", "expected"),
    [
        (["correct"] * 20, (1.0, 1.0, 20)),
        (["incorrect"] * 10 + ["correct"] * 20, (1.0, 20 / 30, 26)),  # at 26: 16 of the last 20 correct
        (["omission", "correct"] * 10, (1.0, 1.0, 20)),  # omissions are not judged
        (["incorrect", "correct"] * 15, (0.5, 0.5, None)),  # never reaches 0.8
        (["correct"] * 19, (1.0, 1.0, None)),  # fewer than 20 trials: never judged
    ],
)
def test_scored_figures(outcomes: list[str], expected: tuple[float, float, int | None]) -> None:
    last, whole, to_pass = departures.scored_figures(outcomes)
    assert (last, whole) == pytest.approx(expected[:2])
    assert to_pass == expected[2]


def _figures(
    variant: str, protocol: str, accuracies: list[float], created: list[int], to_pass: list[int | None] | None = None
) -> list[object]:
    passes = to_pass or [None] * len(accuracies)
    return [
        departures.Figures(variant, protocol, seed, accuracy, n, accuracy - 0.1, reached, 10 * n)
        for seed, (accuracy, n, reached) in enumerate(zip(accuracies, created, passes, strict=True))
    ]


def test_the_table_on_synthetic_figures() -> None:
    chosen = [departures.Variant("default", ()), departures.Variant("picks_on_tie=2", ("subject.picks_on_tie=2",))]
    figures = [
        *_figures("default", "dmts", [0.95, 0.8, 0.79, 1.0], [400, 500, 450, 300], [30, 60, None, 20]),
        *_figures("default", "barpress", [1.0, 0.5, 0.9], [1, 1, 1]),
        *_figures("default", "toysort", [0.6, 0.7], [1, 1]),
        *_figures("picks_on_tie=2", "dmts", [0.1, 0.85, 0.5], [800, 700, 900], [None, 40, None]),
        # no barpress or toysort runs for this variant: '—'
    ]
    lines = departures.table(chosen, reversed(figures)).splitlines()
    assert lines[0].startswith(
        "| Variant | DMTS seeds ≥ 0.8 | DMTS median last-20 | DMTS mean final-stage accuracy "
        "| DMTS median trials to 0.8 | DMTS median created | DMTS median conjunctions |"
    )
    assert lines[0].endswith("| barpress median last-20 | toysort median last-20 |")
    assert lines[1] == "|:---|---:|---:|---:|---:|---:|---:|---:|---:|"
    # default: 0.8, 0.95 and 1.0 pass (0.79 does not); median of 0.79, 0.8, 0.95, 1.0 = 0.875; the stage
    # accuracies are 0.1 lower (mean 0.785); trials to pass 20, 30, 60, never: median of 30 and 60 = 45;
    # created median 425; barpress median 0.9; toysort median 0.65
    assert lines[2] == "| `default` | 3/4 | 0.875 | 0.785 | 45 | 425 | 4250 | 0.900 | 0.650 |"
    # two of three never passed: the median is beyond the one that did
    assert lines[3] == "| `picks_on_tie=2` | 1/3 | 0.500 | 0.383 | >40 | 800 | 8000 | — | — |"
    assert len(lines) == 4


def test_unknown_variants_are_refused_and_a_parameter_name_picks_its_variant() -> None:
    assert [v.name for v in departures.chosen_variants(["picks_on_tie", "default"])] == ["default", "picks_on_tie=2"]
    with pytest.raises(SystemExit, match="unknown variants"):
        departures.chosen_variants(["picks_on_ties"])


def test_the_sensitivity_variants_move_one_number_each() -> None:
    """Each sensitivity variant's overrides change what its name says and nothing else of the subject."""
    default = load_protocol(ROOT / "protocols" / "dmts.yaml").protocol
    for variant in departures.sensitivity_variants():
        changed = load_protocol(ROOT / "protocols" / "dmts.yaml", variant.overrides).protocol
        key, _, value = variant.name.partition("=")
        if variant.dmts_only:
            stages = [s for s in changed.stages if s.name in departures.DMTS_TRIAL_STAGES]
            assert stages and all(str(s.trial.inter_trial) == value for s in stages)
            assert changed.subject == default.subject
        else:
            assert str(value_at(changed.subject, key)).lower() == value
            assert changed.stages == default.stages
            assert changed.subject != default.subject


def test_a_dmts_only_variant_runs_on_dmts_alone() -> None:
    shorter = [v for v in departures.sensitivity_variants() if v.dmts_only]
    assert {p for _, _, p, _ in departures.jobs_for(shorter, [1, 2], [1])} == {"dmts"}


def test_jobs_cover_every_variant_protocol_and_seed() -> None:
    chosen = departures.chosen_variants(["default", "preset=paper"])
    work = departures.jobs_for(chosen, [100, 101], [100])
    assert sorted((v, p, s) for v, _, p, s in work) == sorted(
        (v.name, p, s)
        for v in chosen
        for p, seeds in [("dmts", [100, 101]), ("barpress", [100]), ("toysort", [100])]
        for s in seeds
    )


def test_one_real_run_measures_its_trials_and_predictors() -> None:
    """barpress on one seed: the accuracy is the final stage's last-20 accuracy, in [0, 1], and the
    learner created predictors; the same job twice gives the same figures (runs are seeded)."""
    job = ("preset=paper", ("subject.preset=paper",), "barpress", 100)
    first = departures.run_one(job)
    assert 0.0 <= first.accuracy <= 1.0 and first.created > 0
    assert first.conjunctions > 0  # the learner's registry was read
    assert departures.run_one(job) == first


def test_the_measured_block_is_the_command_then_the_table_between_its_own_markers() -> None:
    chosen = [departures.Variant("default", ())]
    figures = _figures("default", "dmts", [0.9], [400], [25])
    text = departures.measured_text("python benchmarks/departures.py --seeds 1..1", chosen, figures)
    assert text.startswith("`python benchmarks/departures.py --seeds 1..1`:\n\n| Variant |")
    assert text.endswith("|\n")
    doc = f"# A\n\ntext before\n{departures.BEGIN}\nold table\n{departures.END}\ntext after\n"
    new = with_measured(doc, text, departures.BEGIN, departures.END)
    assert new == f"# A\n\ntext before\n{departures.BEGIN}\n{text}{departures.END}\ntext after\n"
    assert not is_stale(new, text, departures.BEGIN, departures.END)
    assert is_stale(doc, text, departures.BEGIN, departures.END)
    with pytest.raises(SystemExit, match="<!-- departures:begin -->"):
        with_measured("# no markers\n", text, departures.BEGIN, departures.END)
