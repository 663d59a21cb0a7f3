"""The front door (``skinnerlab/__init__.py``) and the one error hierarchy (``skinnerlab/errors.py``).

Every name of ``skinnerlab.__all__`` resolves, lazily, and is documented; every public error is a
SkinnerlabError defined in errors.py with a one-line docstring, still importable from the module
that raises it, and pickles as itself.
"""

from __future__ import annotations

import importlib
import inspect
import pickle
import pkgutil
import subprocess
import sys

import pytest

import skinnerlab
from skinnerlab import errors

PUBLIC = [name for name in skinnerlab.__all__ if not name.startswith("__")]


@pytest.mark.parametrize("name", PUBLIC)
def test_every_public_name_resolves_and_is_documented(name: str) -> None:
    value = getattr(skinnerlab, name)
    assert value is not None
    doc = value.__doc__  # its own, not inherited: a class's __doc__ is not inherited
    assert doc and doc.strip(), f"skinnerlab.{name} has no docstring"


def test_all_is_the_groups_and_nothing_else() -> None:
    grouped = [name for group in skinnerlab._GROUPS.values() for name in group]
    assert len(grouped) == len(set(grouped))
    assert sorted(skinnerlab.__all__) == sorted(["__version__", *grouped])
    assert set(skinnerlab.__all__) <= set(dir(skinnerlab))


@pytest.mark.parametrize(
    ("name", "module"),
    [
        ("run_protocol", "skinnerlab.run"),
        ("simulate", "skinnerlab.engine"),
        ("load_protocol", "skinnerlab.protocol"),
        ("read_trace", "skinnerlab.trace"),
        ("summary", "skinnerlab.trace"),
        ("parse_predictor", "skinnerlab.language"),
        ("ProtocolError", "skinnerlab.errors"),
    ],
)
def test_the_front_door_hands_out_the_same_objects_as_their_modules(name: str, module: str) -> None:
    assert getattr(skinnerlab, name) is getattr(importlib.import_module(module), name)


def test_an_unknown_name_is_an_attribute_error() -> None:
    with pytest.raises(AttributeError, match="no attribute 'run_protocols'"):
        skinnerlab.run_protocols  # noqa: B018


def test_importing_the_package_loads_none_of_it() -> None:
    probe = "import sys, skinnerlab; print(sorted(m for m in sys.modules if m.startswith('skinnerlab')))"
    done = subprocess.run([sys.executable, "-c", probe], capture_output=True, text=True, check=True)
    assert done.stdout.strip() == "['skinnerlab']"


def test_star_import_gives_every_public_name() -> None:
    namespace: dict[str, object] = {}
    exec("from skinnerlab import *", namespace)
    assert set(skinnerlab.__all__) <= set(namespace)


# --- the error hierarchy ------------------------------------------------------------------------

#: Each public error and the module that raises it, which still exports it.
RAISED_IN = {
    "MixedProtocolsError": "skinnerlab.trace.across",
    "DamagedTraceError": "skinnerlab.trace.indexed",
    "SubjectError": "skinnerlab.engine",
    "BatchError": "skinnerlab.batch",
    "BatchInterruptedError": "skinnerlab.batch",
    "SeedError": "skinnerlab.batch",
    "UnavailableSubjectError": "skinnerlab.subjects",
    "ScriptError": "skinnerlab.subjects.script",
}
ERRORS = [
    value
    for name in errors.__all__
    if isinstance(value := getattr(errors, name), type) and issubclass(value, BaseException)
]


def test_every_public_error_is_defined_in_errors_under_skinnerlab_error() -> None:
    assert {error.__name__ for error in ERRORS} >= {*RAISED_IN, "NotationError", "ScheduleSyntaxError"}
    for error in ERRORS:
        assert issubclass(error, errors.SkinnerlabError)
        assert error.__module__ == "skinnerlab.errors"


@pytest.mark.parametrize("error", ERRORS, ids=lambda error: error.__name__)
def test_every_error_has_a_docstring_of_its_own_whose_first_line_is_a_sentence(error: type) -> None:
    assert error.__doc__, f"{error.__name__} has no docstring"
    assert error.__doc__.strip().splitlines()[0].endswith(".")


@pytest.mark.parametrize(("name", "module"), sorted(RAISED_IN.items()))
def test_an_error_is_still_importable_from_the_module_that_raises_it(name: str, module: str) -> None:
    assert getattr(importlib.import_module(module), name) is getattr(errors, name)


def test_no_public_error_is_defined_outside_errors() -> None:
    root = skinnerlab.__file__.rsplit("/", 1)[0]
    bases = "|".join(error.__name__ for error in ERRORS)
    found = subprocess.run(
        ["grep", "-rlE", rf"^class \w+\(([\w.]+\.)?({bases})\b", root, "--include=*.py"],
        capture_output=True,
        text=True,
    ).stdout.split()
    assert [path for path in found if not path.endswith("/errors.py")] == []


def test_the_syntax_errors_share_one_base_that_does_not_shadow_the_builtin() -> None:
    for error in (errors.PredictorSyntaxError, errors.ExpressionSyntaxError, errors.ScheduleSyntaxError):
        assert error.__mro__[1] is errors.NotationError
        assert not issubclass(error, SyntaxError)
    assert issubclass(errors.NotationError, ValueError)


@pytest.mark.parametrize(
    "error",
    [
        errors.SubjectError("the subject chose PRESS(lever), which is not available"),
        errors.ScriptError("scripted action 2 is not available"),
        errors.UnavailableSubjectError("unknown subject 'robot'"),
        errors.DamagedTraceError("no footer"),
        errors.MixedProtocolsError("traces of 2 protocols"),
        errors.BatchError("--jobs must be at least 1, not 0"),
        errors.SeedError("seed 3: boom"),
        errors.ExpressionSyntaxError("expected a condition after '&'", "a = b &", 1, 8),
        errors.ProtocolError([errors.Problem("p.yaml", 3, 4, "unknown key")]),
    ],
    ids=lambda error: type(error).__name__,
)
def test_every_error_pickles_as_itself(error: errors.SkinnerlabError) -> None:
    loaded = pickle.loads(pickle.dumps(error))
    assert type(loaded) is type(error)
    assert str(loaded) == str(error)
    assert loaded.exit_code == error.exit_code


def test_the_interrupted_batch_pickles_with_its_result() -> None:
    from skinnerlab.batch import BatchResult

    parameters = inspect.signature(BatchResult).parameters
    result = BatchResult(**{name: [] for name in parameters if parameters[name].default is inspect.Parameter.empty})
    loaded = pickle.loads(pickle.dumps(errors.BatchInterruptedError("interrupted", result)))
    assert type(loaded) is errors.BatchInterruptedError
    assert str(loaded) == "interrupted" and loaded.result == result and loaded.exit_code == 130


def test_load_read_and_open_take_a_path_and_parse_takes_text() -> None:
    """Words with one meaning (issue 17): a ``load_*``/``read_*``/``open_*`` function's first parameter is a path,
    a ``parse_*`` function's is text."""
    for info in pkgutil.walk_packages(skinnerlab.__path__, "skinnerlab."):
        if info.name.startswith(("skinnerlab.cli", "skinnerlab.__main__")):
            continue
        module = importlib.import_module(info.name)
        for name, function in inspect.getmembers(module, inspect.isfunction):
            if function.__module__ != info.name or name.startswith("_"):
                continue
            first = next(iter(inspect.signature(function).parameters), None)
            if first is None:
                continue
            annotation = str(inspect.signature(function).parameters[first].annotation)
            if name.startswith(("load_", "read_", "open_")):
                assert "Path" in annotation, f"{info.name}.{name}({first}: {annotation}) should take a path"
            elif name.startswith("parse_"):
                assert annotation == "str", f"{info.name}.{name}({first}: {annotation}) should take text"
