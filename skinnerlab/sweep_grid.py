"""A sweep's grid: which settings run, each over which seeds, and the id of every run.

A grid is a list of dimensions, each a protocol key (``subject.exploration``, any key ``run --set``
takes) with its values: ``--grid subject.exploration=0.05,0.1,0.2`` or a range
``--grid subject.persistence.PRESS=4..12:2`` (both ends included; ``4..12`` steps by 1). Every
point of the grid runs with every seed. ``random=N`` keeps N points drawn without replacement from
the grid, by ``generator(seed, "sweep")`` on the protocol's seed, so a sample is reproducible.
A sweep file in YAML says the same (:func:`load_sweep_file`), its faults located ``FILE:LINE:COL``.

Each run's settings are the protocol plus its overrides, exactly what ``run --set`` does. A run's
id hashes the protocol text, the overrides (as canonical ``key=JSON`` texts), the seed and the
subject's kind: the same run always has the same id, so a sweep resumes, and two sweeps into one
directory share the traces of the runs they share.
"""

from __future__ import annotations

import hashlib
import json
import math
from collections.abc import Iterable, Sequence
from dataclasses import dataclass
from decimal import Decimal, InvalidOperation
from pathlib import Path
from typing import Any

from skinnerlab.batch import parse_seeds
from skinnerlab.engine.engine import generator
from skinnerlab.errors import BatchError, Problem, ProtocolError, SweepError, did_you_mean
from skinnerlab.protocol import LoadedProtocol, parse_override, parse_protocol
from skinnerlab.protocol.textfile import read_text_file
from skinnerlab.protocol.yaml_document import YamlDocument, parse_yaml

__all__ = [
    "MAX_RUNS",
    "MAX_VALUES",
    "Dimension",
    "SweepPlan",
    "SweepSpec",
    "canonical_override",
    "check_dimensions",
    "load_sweep_file",
    "parse_grid",
    "parse_values",
    "plan_sweep",
    "point_overrides",
    "run_id",
]

MAX_VALUES = 10_000
"""The most values one dimension of a grid takes."""

MAX_RUNS = 100_000
"""The most runs (grid points x seeds) one sweep takes: its plan stays small in memory."""

VALUES_FORM = "expected values such as 0.05,0.1,0.2 or a range 4..12:2 (A..B[:STEP], both ends included)"
"""What :func:`parse_values` accepts, quoted in its errors."""

SWEEP_FILE_KEYS = ("grid", "seeds", "random", "set", "subject")
"""The keys of a sweep file."""


@dataclass(frozen=True, slots=True)
class Dimension:
    """One swept key and its values, in order; ``key`` is canonical (``exploration`` -> ``subject.exploration``)."""

    key: str
    values: tuple[Any, ...]


@dataclass(frozen=True, slots=True)
class SweepSpec:
    """What a sweep runs, as the user said it: the grid, the seeds, a sample size, fixed overrides, a subject."""

    grid: tuple[Dimension, ...]
    seeds: tuple[int, ...]
    random: int | None = None
    overrides: tuple[str, ...] = ()
    subject: str | None = None


@dataclass(frozen=True, slots=True)
class SweepPlan:
    """The grid points a sweep runs (each a value per dimension, in the grid's order) and its seeds."""

    keys: tuple[str, ...]
    points: tuple[tuple[Any, ...], ...]
    seeds: tuple[int, ...]

    @property
    def runs(self) -> int:
        """How many runs: points x seeds."""
        return len(self.points) * len(self.seeds)


def canonical_key(key: str, where: str) -> str:
    """``exploration`` -> ``subject.exploration``, as ``--set`` reads it; a misspelt top key gets a did-you-mean."""
    try:
        return ".".join(parse_override(f"{key}=0").path)
    except ProtocolError as error:
        message = error.problems[0].message if error.problems else str(error)
        raise SweepError(f"{where}: {message}") from None


def canonical_override(key: str, value: Any) -> str:
    """The override text a run gets: ``key=`` and the value as JSON (which YAML reads back as the same value)."""
    return f"{key}={json.dumps(value, ensure_ascii=False)}"


def _number(text: str) -> Decimal | None:
    try:
        number = Decimal(text)
    except InvalidOperation:
        return None
    return number if number.is_finite() else None


def _range(part: str, where: str) -> list[Any]:
    """The values of ``A..B`` or ``A..B:STEP``, both ends included (exact decimal steps: 0..0.3:0.1 has 0.3)."""
    bounds, _, step_text = part.partition(":")
    first, _, last = bounds.partition("..")
    low, high = _number(first.strip()), _number(last.strip())
    step = _number(step_text.strip()) if step_text else Decimal(1)
    if low is None or high is None or step is None:
        raise SweepError(f"{where}: bad range {part!r}: {VALUES_FORM}")
    if step <= 0:
        raise SweepError(f"{where}: the step of {part!r} must be above 0")
    if low > high:
        raise SweepError(f"{where}: the range {part!r} is empty (it runs backwards)")
    count = int((high - low) / step) + 1
    if count > MAX_VALUES:
        raise SweepError(f"{where}: {part!r} has {count:,} values, more than {MAX_VALUES:,}")
    floats = any("." in text or "e" in text.lower() for text in (first, last, step_text))
    return [float(low + i * step) if floats else int(low + i * step) for i in range(count)]


def parse_values(text: str, where: str = "--grid") -> list[Any]:
    """Values from ``0.05,0.1,0.2``, ``4..12:2`` or a mix (``1,4..8:2``); each read as a YAML value, each once."""
    parts = [part.strip() for part in text.split(",")]
    if not text.strip() or any(not part for part in parts):
        raise SweepError(f"{where}: no values in {text!r}: {VALUES_FORM}")
    values: list[Any] = []
    for part in parts:
        if ".." in part:
            values.extend(_range(part, where))
        else:
            values.append(_yaml_value(part, where))
    unique = _unique(values)
    if len(unique) > MAX_VALUES:
        raise SweepError(f"{where}: {len(unique):,} values, more than {MAX_VALUES:,}")
    return unique


def _yaml_value(text: str, where: str) -> Any:
    """A value as ``--set`` reads it: YAML (``0.1`` a number, ``true`` a boolean), else the text itself."""
    try:
        return parse_yaml(f"value: {text}\n", where).data["value"]
    except ProtocolError:
        return text


def _unique(values: Iterable[Any]) -> list[Any]:
    seen: dict[str, Any] = {}
    for value in values:
        seen.setdefault(json.dumps(value, sort_keys=True), value)
    return list(seen.values())


def parse_grid(text: str) -> Dimension:
    """One ``--grid KEY=VALUES`` option as a dimension."""
    key, sep, values = text.partition("=")
    where = f"--grid {text}"
    if not sep or not key.strip():
        raise SweepError(f"{where}: expected KEY=VALUES, e.g. subject.exploration=0.05,0.1,0.2")
    return Dimension(canonical_key(key.strip(), where), tuple(parse_values(values, where)))


def run_id(text: str, overrides: Sequence[str], seed: int, subject: str) -> str:
    """A run's id: 16 hex digits of SHA-256 over the protocol text, its overrides, seed and subject kind."""
    identity = {
        "protocol_sha256": hashlib.sha256(text.encode("utf-8")).hexdigest(),
        "overrides": list(overrides),
        "seed": seed,
        "subject": subject,
    }
    return hashlib.sha256(json.dumps(identity, sort_keys=True).encode("utf-8")).hexdigest()[:16]


def plan_sweep(spec: SweepSpec, protocol_seed: int) -> SweepPlan:
    """The points and seeds of a spec; with ``random``, that many points drawn from the grid without replacement."""
    keys = tuple(dimension.key for dimension in spec.grid)
    if len(set(keys)) != len(keys):
        twice = next(key for key in keys if keys.count(key) > 1)
        raise SweepError(f"the key {twice} is swept twice; give all its values in one --grid")
    sizes = [len(dimension.values) for dimension in spec.grid]
    total = math.prod(sizes)
    chosen: Sequence[int] = range(total)
    if spec.random is not None:
        if spec.random < 1:
            raise SweepError(f"--random must be at least 1, not {spec.random}")
        count = min(spec.random, total)
        if count * len(spec.seeds) <= MAX_RUNS:  # else refused below, before drawing
            chosen = sorted(generator(protocol_seed, "sweep").sample(range(total), count))
    if len(chosen) * len(spec.seeds) > MAX_RUNS:
        raise SweepError(
            f"{len(chosen) * len(spec.seeds):,} runs, more than one sweep runs ({MAX_RUNS:,}); "
            "sample the grid with --random N or split it"
        )
    points = []
    for index in chosen:
        point = []
        for dimension, size in zip(reversed(spec.grid), reversed(sizes), strict=True):  # the last key varies fastest
            index, at = divmod(index, size)
            point.append(dimension.values[at])
        points.append(tuple(reversed(point)))
    return SweepPlan(keys, tuple(points), spec.seeds)


def check_dimensions(spec: SweepSpec, base: LoadedProtocol, located: dict[str, Problem] | None = None) -> list[Problem]:
    """Every value of every dimension against the protocol, one at a time (a bad value fails before any run).

    ``located`` maps a key to where a sweep file wrote it, so the problem names the file's line.
    """
    from skinnerlab.batch import _extra_overrides

    problems: list[Problem] = []
    for dimension in spec.grid:
        for value in dimension.values:
            override = canonical_override(dimension.key, value)
            try:
                # the fixed overrides made anew each time: applying --subject's stores its dict in the data
                fixed = _extra_overrides(spec.subject, spec.overrides)
                parse_protocol(base.text, base.filename, (*fixed, parse_override(override)))
            except ProtocolError as error:
                for problem in error.problems:
                    where = located.get(dimension.key) if located else None
                    detail = problem.message if problem.file.startswith("--set") else str(problem)
                    if where is not None:
                        problems.append(Problem(where.file, where.line, where.column, f"{override}: {detail}"))
                    else:
                        problems.append(Problem(f"--grid {dimension.key}", 0, 0, f"{override}: {detail}"))
                break  # one bad value per key is enough to say
    return problems


def load_sweep_file(path: str | Path) -> tuple[SweepSpec, dict[str, Problem]]:
    """A sweep file (``grid``, ``seeds``, optional ``random``, ``set``, ``subject``) and where each grid key is.

    Every fault is a ProtocolError located ``FILE:LINE:COL``; an unknown key gets a did-you-mean.
    """
    filename = str(path)
    document = parse_yaml(read_text_file(path), filename)
    data: dict[str, Any] = document.data
    problems: list[Problem] = []

    def problem(loc: Sequence[str | int], message: str, *, key: bool = False) -> None:
        line, column = document.position(loc, key=key)
        problems.append(Problem(filename, line, column, message))

    for name in data:
        if name not in SWEEP_FILE_KEYS:
            problem([name], f"unknown key '{name}'" + did_you_mean(str(name), SWEEP_FILE_KEYS), key=True)
    grid, where = _file_grid(document, problem)
    seeds: tuple[int, ...] = ()
    if "seeds" not in data:
        problems.append(Problem(filename, 1, 1, "no 'seeds': say which seeds each grid point runs, e.g. seeds: 1..10"))
    else:
        try:
            seeds = tuple(parse_seeds(str(data["seeds"])))
        except BatchError as error:
            problem(["seeds"], str(error))
    random = data.get("random")
    if random is not None and (isinstance(random, bool) or not isinstance(random, int) or random < 1):
        problem(["random"], f"random is how many grid points to draw, a whole number >= 1, not {random!r}")
    fixed = data.get("set", [])
    if not isinstance(fixed, list) or not all(isinstance(item, str) for item in fixed):
        problem(["set"], "set is a list of KEY=VALUE texts, e.g. [max_steps=4000]")
        fixed = []
    for index, item in enumerate(fixed):
        try:
            parse_override(item)
        except ProtocolError as error:
            problem(["set", index], error.problems[0].message if error.problems else str(error))
    subject = data.get("subject")
    if subject is not None and not isinstance(subject, str):
        problem(["subject"], f"subject is a subject's kind such as skinnerbot, not {subject!r}")
    if problems:
        raise ProtocolError(sorted(problems, key=lambda p: (p.line, p.column)))
    spec = SweepSpec(tuple(grid), seeds, random, tuple(fixed), subject)
    return spec, where


def _file_grid(document: YamlDocument, problem: Any) -> tuple[list[Dimension], dict[str, Problem]]:
    """The ``grid:`` mapping of a sweep file: key -> a list of values or a range text."""
    data = document.data
    grid = data.get("grid")
    where: dict[str, Problem] = {}
    if grid is None:
        problem([], "no 'grid': give the keys to sweep, e.g. grid: {subject.exploration: [0.05, 0.1]}")
        return [], where
    if not isinstance(grid, dict) or not grid:
        problem(["grid"], "grid is a mapping of keys to their values, e.g. subject.exploration: [0.05, 0.1]")
        return [], where
    dimensions: list[Dimension] = []
    for key, values in grid.items():
        line, column = document.position(["grid", key], key=True)
        try:
            canonical = canonical_key(str(key), "grid")
            if isinstance(values, list):
                listed = _unique(values)
                if not listed:
                    raise SweepError(f"grid: {key} has no values")
            elif isinstance(values, str | int | float) and not isinstance(values, bool):
                listed = parse_values(str(values), "grid")
            else:
                raise SweepError(f"grid: {key} takes a list of values or a range text such as 4..12:2")
        except SweepError as error:
            message = str(error).removeprefix("grid: ")
            problem(["grid", key], message, key="unknown key" in message)
            continue
        where[canonical] = Problem(document.filename, line, column, "")
        dimensions.append(Dimension(canonical, tuple(listed)))
    return dimensions, where


def point_overrides(keys: Sequence[str], point: Sequence[Any]) -> list[str]:
    """A grid point's overrides, as canonical texts, in the grid's key order."""
    return [canonical_override(key, value) for key, value in zip(keys, point, strict=True)]
