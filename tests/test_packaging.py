"""The built wheel carries the predictor grammar and works when installed away from the repository."""

from __future__ import annotations

import os
import shutil
import subprocess
import sys
import zipfile
from pathlib import Path

import pytest

REPO = Path(__file__).resolve().parents[1]

# What a build must not see or write back: VCS data, caches and earlier build output.
NOT_SOURCES = shutil.ignore_patterns(
    ".git", "build", "dist", "*.egg-info", ".venv", "__pycache__", ".hypothesis", ".pytest_cache",
    ".ruff_cache", "runs", "*.so", "*.pyd",
)  # fmt: skip

PROGRAM = """
import skinnerlab
from skinnerlab.resources import grammar_path
print(skinnerlab.parse_predictor("25: RECEIVE(water) <- HEAR(PUMP) & AT(A2):fut"))
print(grammar_path("predictor.lark"))
print(skinnerlab.__file__)
"""


@pytest.fixture(scope="module")
def wheel(tmp_path_factory: pytest.TempPathFactory) -> Path:
    """One wheel per session, built from a copy of the working tree (so the build leaves no
    ``build/`` or ``*.egg-info`` behind in the repository)."""
    root = tmp_path_factory.mktemp("wheel")
    source = root / "source"
    shutil.copytree(REPO, source, ignore=NOT_SOURCES)
    built = subprocess.run(
        [sys.executable, "-m", "pip", "wheel", str(source), "--no-deps", "-w", str(root / "dist"), "-q"],
        capture_output=True,
        text=True,
        timeout=600,
    )
    assert built.returncode == 0, f"pip wheel failed:\n{built.stdout}\n{built.stderr}"
    (found,) = (root / "dist").glob("skinnerlab-*.whl")
    return found


def test_wheel_contains_the_grammar(wheel: Path) -> None:
    with zipfile.ZipFile(wheel) as archive:
        names = archive.namelist()
        grammar = archive.read("skinnerlab/grammars/predictor.lark").decode("utf-8")
    assert "skinnerlab/grammars/predictor.lark" in names
    assert grammar == (REPO / "grammars" / "predictor.lark").read_text(encoding="utf-8")
    assert "skinnerlab/py.typed" in names
    assert "skinnerlab/language/grammar.py" in names
    # The top-level grammars/ directory must not land outside the package.
    assert not any(name.startswith("grammars/") for name in names)


@pytest.mark.skipif(shutil.which("cc") is None and shutil.which("gcc") is None, reason="no C compiler here")
def test_wheel_carries_the_compiled_core_where_a_compiler_is(wheel: Path) -> None:
    """setup.py's optional extensions, built wherever the machine can (the Python runs elsewhere): the
    table passes, the trace's chunk streams, and each learner module compiled by mypyc with their
    shared library, beside the ``.py`` files, which the wheel keeps."""
    with zipfile.ZipFile(wheel) as archive:
        names = archive.namelist()
    learner = REPO / "skinnerlab" / "subjects" / "skinnerbot"
    compiled = {name.split(".")[0] for name in names if name.endswith((".so", ".pyd"))}
    expected = {
        f"skinnerlab/subjects/skinnerbot/{path.stem}"
        for path in learner.glob("*.py")
        if path.name not in ("__init__.py", "tables.py")
    }
    core = {"skinnerlab/subjects/skinnerbot/_tables", "skinnerlab/trace/_stream", "skinnerlab_learner__mypyc"}
    assert compiled == {*expected, *core}
    assert {f"skinnerlab/subjects/skinnerbot/{path.name}" for path in learner.glob("*.py")} <= set(names)


def test_installed_wheel_finds_its_grammar(wheel: Path, tmp_path: Path) -> None:
    site = tmp_path / "site"
    pip_install = [sys.executable, "-m", "pip", "install", "--no-deps", "--no-index", "-q"]
    installed = subprocess.run(
        [*pip_install, "--target", str(site), str(wheel)],
        capture_output=True,
        text=True,
        timeout=300,
    )
    assert installed.returncode == 0, installed.stderr
    env = {**os.environ, "PYTHONPATH": str(site), "PYTHONIOENCODING": "utf-8"}
    done = subprocess.run(
        [sys.executable, "-c", PROGRAM], cwd=tmp_path, env=env, capture_output=True, text=True, timeout=60
    )
    assert done.returncode == 0, done.stderr
    printed, grammar, module = done.stdout.splitlines()
    assert printed == "25: RECEIVE(water) ← HEAR(PUMP) & AT(A2):fut"
    assert Path(module).resolve().is_relative_to(site.resolve()), "imported the repository, not the wheel"
    assert Path(grammar).resolve() == (site / "skinnerlab" / "grammars" / "predictor.lark").resolve()
    assert Path(grammar).is_file()


def test_every_package_directory_is_listed_in_pyproject() -> None:
    """pyproject lists packages by hand (for the grammars/schemas mapping); none may be forgotten."""
    import tomllib

    repo = Path(__file__).resolve().parents[1]
    listed = set(tomllib.loads((repo / "pyproject.toml").read_text())["tool"]["setuptools"]["packages"])
    found = {
        ".".join(init.parent.relative_to(repo).parts)
        for init in (repo / "skinnerlab").rglob("__init__.py")
        if "__pycache__" not in init.parts
    }
    assert found <= listed, f"add these to [tool.setuptools] packages in pyproject.toml: {sorted(found - listed)}"
