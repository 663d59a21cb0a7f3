"""Tiny pydantic models and helpers shared by the tests of the YAML rooms of skinnerlab.protocol."""

from __future__ import annotations

from typing import Annotated, Any, Literal

import pytest
from pydantic import BaseModel, ConfigDict, Discriminator, Field, Tag, field_validator

from skinnerlab.errors import Problem, ProtocolError
from skinnerlab.protocol.validation_problems import parse_model
from skinnerlab.protocol.yaml_document import parse_yaml

# --------------------------------------------------------------------------------------------------
# Tiny models: nested, list of models, dict of models, discriminated and plain unions, a validator
# --------------------------------------------------------------------------------------------------


class Strict(BaseModel):
    model_config = ConfigDict(extra="forbid", frozen=True)


class Light(Strict):
    color: str
    level: int = 0

    @field_validator("level")
    @classmethod
    def _level_in_range(cls, level: int) -> int:
        if not 0 <= level <= 10:
            raise ValueError("level must be between 0 and 10")
        return level


class Lever(Strict):
    kind: Literal["lever"]
    name: str
    force: float = 1.0


class NosePoke(Strict):
    kind: Literal["nosepoke"]
    name: str
    depth: int = 1


Input = Annotated[Lever | NosePoke, Field(discriminator="kind")]


class Stage(Strict):
    name: str
    trials: int
    mode: Literal["fixed", "random"] = "fixed"


class Box(Strict):
    name: str
    light: Light
    inputs: list[Input] = []
    lights: dict[str, Light] = {}
    stages: list[Stage] = []
    duration: int | list[int] | None = None
    spare: Lever | Light | None = None


class Tone(Strict):
    freq: float
    level: int = 1


class Named(Strict):
    name: str = Field(alias="id")


def _stimulus_kind(value: Any) -> str:
    return "named" if isinstance(value, str) or "id" in value else "tone"


Stimulus = Annotated[Annotated[Tone, Tag("tone")] | Annotated[Named, Tag("named")], Discriminator(_stimulus_kind)]


class Stimuli(Strict):
    stimuli: dict[str, Stimulus] = {}


def problems_of(text: str, model: type[BaseModel] = Box) -> list[Problem]:
    """The problems ``parse_model`` reports for ``text`` (which must be faulty)."""
    with pytest.raises(ProtocolError) as caught:
        parse_model(text, "box.yaml", model)
    return caught.value.problems


def one_problem(text: str, model: type[BaseModel] = Box) -> Problem:
    problems = problems_of(text, model)
    assert len(problems) == 1, problems
    return problems[0]


def yaml_problems(text: str) -> list[Problem]:
    with pytest.raises(ProtocolError) as caught:
        parse_yaml(text, "p.yaml")
    return caught.value.problems
