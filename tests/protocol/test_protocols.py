"""The shipped protocols (protocols/*.yaml): each loads, is documented, and round-trips its expressions.

Also the staleness test of ``schemas/protocol.schema.json``: the committed schema must be the one
the models generate, or editors check protocols against an old format.
"""

from __future__ import annotations

from collections.abc import Callable, Iterator
from pathlib import Path
from typing import Any

import pytest

from skinnerlab.language.expression import Assign, Condition, Duration, Generator
from skinnerlab.language.expression_grammar import (
    parse_condition,
    parse_duration,
    parse_effect,
    parse_generator,
    parse_pattern,
)
from skinnerlab.language.grammar import parse_predictor
from skinnerlab.language.predicate import Predicate
from skinnerlab.parameters import PredictorsParameters
from skinnerlab.protocol import Protocol, load_protocol, protocol_schema_text

ROOT = Path(__file__).resolve().parents[2]
PROTOCOLS = sorted((ROOT / "protocols").glob("*.yaml"))
SCHEMA = ROOT / "schemas" / "protocol.schema.json"
MODELINE = "# yaml-language-server: $schema=../schemas/protocol.schema.json"
SHIPPED = {"dmts", "magazine", "barpress", "toysort", "superstition", "extinction"}

each_protocol = pytest.mark.parametrize("path", PROTOCOLS, ids=[path.name for path in PROTOCOLS])


@pytest.fixture(scope="module")
def loaded() -> dict[str, Protocol]:
    return {path.name: load_protocol(path).protocol for path in PROTOCOLS}


def test_the_named_protocols_are_shipped() -> None:
    assert {path.stem for path in PROTOCOLS} >= SHIPPED


@each_protocol
def test_loads_without_error(path: Path) -> None:
    loaded = load_protocol(path)
    assert loaded.protocol.name == path.stem, "a protocol's name should be its file's name"
    assert loaded.text == path.read_text(encoding="utf-8")


@each_protocol
def test_first_line_points_editors_at_the_schema(path: Path) -> None:
    first = path.read_text(encoding="utf-8").splitlines()[0]
    assert first == MODELINE
    target = first.split("$schema=", 1)[1]
    assert (path.parent / target).resolve() == SCHEMA.resolve()


@each_protocol
def test_is_documented(path: Path, loaded: dict[str, Protocol]) -> None:
    protocol = loaded[path.name]
    assert protocol.title.strip()
    assert protocol.description.strip()
    assert "§" in protocol.description, "the description should cite the paper section it models"
    assert protocol.references and all(reference.strip() for reference in protocol.references)
    assert protocol.tags and all(tag.strip() for tag in protocol.tags)
    for stage in protocol.stages:
        assert stage.description.strip(), f"stage '{stage.name}' has no description"


# --- every expression round-trips ------------------------------------------------------------

Found = tuple[str, Callable[[str], Any], Any]


def _conditions(where: str, condition: Condition | None) -> Iterator[Found]:
    if condition is not None:
        yield where, parse_condition, condition


def _effects(where: str, effects: list[Assign]) -> Iterator[Found]:
    for i, effect in enumerate(effects):
        yield f"{where}[{i}]", parse_effect, effect


def _duration(where: str, duration: Duration) -> Iterator[Found]:
    yield where, parse_duration, duration


def _pattern(where: str, pattern: Predicate) -> Iterator[Found]:
    yield where, parse_pattern, pattern


def _generator(where: str, generator: Generator) -> Iterator[Found]:
    yield where, parse_generator, generator


def expressions(protocol: Protocol) -> Iterator[Found]:
    """Every parsed expression in ``protocol`` as (where, its parse function, its value)."""
    box = protocol.box
    for kind in ("stimuli", "actions"):
        for pattern, condition in getattr(box, kind).items():
            yield from _pattern(f"box.{kind}.{pattern}", pattern)
            yield from _conditions(f"box.{kind}.{pattern}", condition)
    for pattern, reinforcer in box.reinforcers.items():
        yield from _pattern(f"box.reinforcers.{pattern}", pattern)
        yield from _conditions(f"box.reinforcers.{pattern}.when", reinforcer.when)
    for stage in protocol.stages:
        at = f"stages.{stage.name}"
        if stage.free_reinforcement is not None:
            yield from _duration(f"{at}.free_reinforcement.every", stage.free_reinforcement.every)
            yield from _effects(f"{at}.free_reinforcement.do", stage.free_reinforcement.do)
        if stage.trial is None:
            continue
        trial = stage.trial
        for name, generator in trial.variables.items():
            yield from _generator(f"{at}.trial.variables.{name}", generator)
        yield from _effects(f"{at}.trial.at_end", trial.at_end)
        yield from _duration(f"{at}.trial.inter_trial", trial.inter_trial)
        for phase_name, phase in trial.phases.items():
            where = f"{at}.trial.phases.{phase_name}"
            yield from _effects(f"{where}.enter", phase.enter)
            for event in phase.on:
                yield from _pattern(f"{where}.on.{event}", event)
            for i, (event, transition) in enumerate(phase.transitions()):
                here = f"{where}.{event or 'when/timeout'}#{i}"
                yield from _conditions(f"{here}.if", getattr(transition, "guard", None))
                yield from _effects(f"{here}.do", transition.do)
            if phase.timeout is not None:
                yield from _duration(f"{where}.timeout.after", phase.timeout.after)
    if isinstance(protocol.subject, PredictorsParameters):
        for i, predictor in enumerate(protocol.subject.predictors):
            yield f"subject.predictors[{i}]", parse_predictor, predictor


@each_protocol
def test_every_expression_round_trips(path: Path, loaded: dict[str, Protocol]) -> None:
    found = list(expressions(loaded[path.name]))
    assert found
    for where, parse, value in found:
        text = str(value)
        assert parse(text) == value, f"{where}: {text!r} does not parse back to {value!r}"
        assert str(parse(text)) == text, f"{where}: {text!r} is not printed canonically"


@each_protocol
def test_the_model_round_trips_through_its_json_form(path: Path, loaded: dict[str, Protocol]) -> None:
    protocol = loaded[path.name]
    data = protocol.model_dump(mode="json", by_alias=True)
    assert Protocol.model_validate(data) == protocol


def test_the_set_exercises_the_format(loaded: dict[str, Protocol]) -> None:
    """Across the shipped protocols, every feature of the format is used at least once."""
    used: set[str] = set()
    for protocol in loaded.values():
        if protocol.subject.model_fields_set - {"kind"}:
            used.add("subject parameters")
        for device in protocol.box.devices.values():
            if device.initial is not None and device.initial != device.states[0]:
                used.add("initial")
            if device.reverts is not None:
                used.add("reverts")
        if protocol.box.stimuli:
            used.add("stimuli")
        for reinforcer in protocol.box.reinforcers.values():
            if reinforcer.at is not None and reinforcer.available_for > 1:
                used.add("reinforcer at + available_for")
            if reinforcer.at is None and reinforcer.delay == 0:
                used.add("reinforcer delay 0, anywhere")
        for stage in protocol.stages:
            for feature in ("criterion", "regress", "free_reinforcement", "extinction", "correction"):
                if getattr(stage, feature) is not None:
                    used.add(feature)
            if stage.criterion is not None and stage.trials is not None:
                used.add("criterion with a trial cap")
            if stage.free_reinforcement is not None:
                used.add(type(stage.free_reinforcement.every).__name__)
            if stage.trial is None:
                continue
            trial = stage.trial
            if trial.max_steps is not None:
                used.add("max_steps")
            if trial.at_end:
                used.add("at_end")
            used.update(type(generator).__name__ for generator in trial.variables.values())
            used.add(type(trial.inter_trial).__name__)
            for phase in trial.phases.values():
                if phase.when:
                    used.add("when")
                if any(isinstance(value, list) for value in phase.on.values()):
                    used.add("guarded transitions")
                if any(getattr(transition, "times", 1) > 1 for _, transition in phase.transitions()):
                    used.add("times")
                if phase.timeout is not None:
                    used.add(type(phase.timeout.after).__name__)
    wanted = {
        "subject parameters",
        "initial",
        "reverts",
        "stimuli",
        "reinforcer at + available_for",
        "reinforcer delay 0, anywhere",
        "criterion with a trial cap",
        "regress",
        "free_reinforcement",
        "extinction",
        "correction",
        "max_steps",
        "at_end",
        "when",
        "guarded transitions",
        # "times" (a count of events, > 1) left with extinction.yaml's FR 2 stage (issue 13 §4);
        # tests/engine/test_semantics.py runs it
        "Alternate",
        "OtherThan",
        "Uniform",
        "Geometric",
        "Fixed",
    }
    assert wanted <= used, f"not used by any shipped protocol: {sorted(wanted - used)}"
    assert used & {"RandomChoice", "Balanced"}, "no shipped protocol draws a random(...) or balanced(...) variable"


# --- the committed schema --------------------------------------------------------------------


def test_committed_schema_is_up_to_date() -> None:
    committed = SCHEMA.read_text(encoding="utf-8") if SCHEMA.exists() else ""
    assert committed == protocol_schema_text(), (
        "schemas/protocol.schema.json is stale: run `skinnerlab schema --out schemas/protocol.schema.json`"
    )
