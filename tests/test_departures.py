"""benchmarks/departures.py (issue 13 §1): its variants follow PAPER_PRESET, its table is right on
synthetic figures, and one real run of a variant measures what it says."""

from __future__ import annotations

import importlib.util
import sys
from pathlib import Path
from types import ModuleType
from typing import Any

import pytest

from skinnerlab.parameters import PAPER_PRESET
from skinnerlab.protocol import load_protocol

ROOT = Path(__file__).resolve().parents[1]


def _load() -> ModuleType:
    spec = importlib.util.spec_from_file_location("departures", ROOT / "benchmarks" / "departures.py")
    assert spec is not None and spec.loader is not None
    module = importlib.util.module_from_spec(spec)
    sys.modules["departures"] = module  # dataclasses look their module up
    spec.loader.exec_module(module)
    return module


departures = _load()


def test_a_variant_per_reading_of_the_preset_beside_the_default_and_the_whole_preset() -> None:
    names = [v.name for v in departures.paper_variants()]
    assert names[0] == "default" and names[-1] == "preset=paper"
    assert [v.name for v in departures.variants()] == names + [v.name for v in departures.sensitivity_variants()]
    assert [n.partition("=")[0] for n in names[1:-1]] == list(departures.flat(PAPER_PRESET))
    assert "nonstationarity.max_resets=null" in names
    assert "deletion.subset_keeps_instrumental=false" in names


@pytest.mark.parametrize("variant", departures.variants(), ids=lambda v: v.name)
def test_each_variants_overrides_set_the_papers_value(variant: Any) -> None:
    """The overrides, parsed as ``--set`` parses them, give the paper's value (null and false included)."""
    subject = load_protocol(ROOT / "protocols" / "dmts.yaml", variant.overrides).protocol.subject
    paper = departures.flat(PAPER_PRESET)
    for key, value in paper.items():
        node = subject
        for part in key.split("."):
            node = getattr(node, part)
        name = variant.name
        if name == "preset=paper" or name.partition("=")[0] == key:
            assert node == value, (name, key)
        else:
            assert node != value, (name, key)  # only the variant's own reading departs from the default


def _figures(variant: str, protocol: str, accuracies: list[float], created: list[int]) -> list[object]:
    return [
        departures.Figures(variant, protocol, seed, accuracy, n)
        for seed, (accuracy, n) in enumerate(zip(accuracies, created, strict=True))
    ]


def test_the_table_on_synthetic_figures() -> None:
    chosen = [departures.Variant("default", ()), departures.Variant("picks_on_tie=2", ("subject.picks_on_tie=2",))]
    figures = [
        *_figures("default", "dmts", [0.95, 0.8, 0.79, 1.0], [400, 500, 450, 300]),
        *_figures("default", "barpress", [1.0, 0.5, 0.9], [1, 1, 1]),
        *_figures("default", "toysort", [0.6, 0.7], [1, 1]),
        *_figures("picks_on_tie=2", "dmts", [0.1, 0.85, 0.5], [800, 700, 900]),
        # no barpress or toysort runs for this variant: '—'
    ]
    lines = departures.table(chosen, reversed(figures)).splitlines()
    assert lines[0].startswith("| Variant | DMTS seeds ≥ 0.8 | DMTS median last-20 | DMTS median created |")
    assert lines[0].endswith("| barpress median last-20 | toysort median last-20 |")
    assert lines[1] == "|:---|---:|---:|---:|---:|---:|"
    # default: 0.8, 0.95 and 1.0 pass (0.79 does not); median of 0.79, 0.8, 0.95, 1.0 = 0.875;
    # created median 425; barpress median 0.9; toysort median 0.65
    assert lines[2] == "| `default` | 3/4 | 0.875 | 425 | 0.900 | 0.650 |"
    assert lines[3] == "| `picks_on_tie=2` | 1/3 | 0.500 | 800 | — | — |"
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
            node: Any = changed.subject
            for part in key.split("."):
                node = getattr(node, part)
            assert str(node).lower() == value
            assert changed.stages == default.stages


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
    assert departures.run_one(job) == first
