"""The compiled core: the learner's table passes and the trace's chunk streams in C, and the learner's
modules through mypyc.

Everything else about the package is in pyproject.toml. Every part is optional, and the Python
runs with the same results bit for bit where they are not built (docs/model.md, "Speed"):

- ``skinnerlab/subjects/skinnerbot/_tables.c``, one C extension: the table passes, which
  ``tables.py`` picks over its Python twins when it was built;
- ``skinnerlab/trace/_stream.c``, another: the trace's chunk streams, which ``trace/layout.py``
  picks over its Python twin when it was built;
- the learner's other modules (``subjects/skinnerbot/*.py``), compiled by mypyc (mypy's compiler of
  type-annotated Python to C extensions), which Python imports in place of the ``.py`` files beside
  them. They are built all or none: if one fails, none is kept. An editable install
  (``pip install -e``) leaves them out, so that an edit to a ``.py`` file takes effect.

Where no C compiler is found, or a build fails, ``pip install`` goes on with the Python.
``SKINNERLAB_BUILD_PURE=1`` skips them all on purpose.
"""

from __future__ import annotations

import functools
import os
import sys
from pathlib import Path

from setuptools import Extension, setup
from setuptools.command.build_ext import build_ext

LEARNER = Path("skinnerlab", "subjects", "skinnerbot")
#: The learner's modules that stay Python: the package's door, and the table passes' chooser
#: (whose Python twins must stay interpreted to be compared with the C ones).
INTERPRETED = {"__init__.py", "tables.py"}


@functools.cache
def _compiled_learner() -> list[Extension]:
    """The learner's modules as mypyc extensions, or none where mypyc is not installed (once a process)."""
    try:
        from mypyc.build import mypycify
    except ImportError:  # a build without pyproject.toml's build requirements
        return []
    modules = sorted(str(path) for path in LEARNER.glob("*.py") if path.name not in INTERPRETED)
    # mypyc's own type check, the same wherever it runs: without pyproject.toml's [tool.mypy] (its
    # pydantic plugin may not be installed where the package is built) and without the packages
    # installed there, so that what the modules import from other packages is Any.
    options = ["--config-file=", "--no-site-packages", "--ignore-missing-imports", "--follow-imports=silent"]
    extensions = mypycify([*options, *modules], group_name="skinnerlab_learner")
    for extension in extensions:
        extension.optional = True
    return extensions


def _builds_for_install() -> bool:
    """Whether this run of setup.py builds what gets installed (a wheel, or an install), rather than
    metadata (where mypyc's minute would be wasted) or an editable install (where compiled modules
    would stand in for the ``.py`` files being edited)."""
    commands = set(sys.argv[1:])
    return bool(commands & {"bdist_wheel", "build", "build_ext", "install"}) and not commands & {
        "editable_wheel",
        "develop",
        "--inplace",
        "-i",
    }


class BuildCompiledCore(build_ext):
    """Build with products and sums kept apart (no fused multiply-add), as Python computes them;
    add the mypyc modules here, not before (metadata needs none of them), and keep them only if
    every one of them was built."""

    learner: tuple[str, ...] = ()  # the names of the mypyc extensions

    def finalize_options(self) -> None:
        if self.distribution.ext_modules and _builds_for_install() and not self.inplace:
            self.learner = tuple(ext.name for ext in _compiled_learner())
            known = {ext.name for ext in self.distribution.ext_modules}  # finalized again: add them once
            new = [ext for ext in _compiled_learner() if ext.name not in known]
            self.distribution.ext_modules = [*self.distribution.ext_modules, *new]
        super().finalize_options()

    def build_extensions(self) -> None:
        self.check_extensions_list(self.extensions)
        failed = False
        for ext in self.extensions:
            if failed and ext.name in self.learner:
                continue
            try:
                self.build_extension(ext)
            except Exception as error:  # a compiler's error: go on with the Python
                if not ext.optional:
                    raise
                self.warn(f"building extension {ext.name!r} failed, the Python runs instead: {error}")
                if ext.name in self.learner:
                    failed = True
                    for name in self.learner:  # half a compiled learner would not import
                        Path(self.get_ext_fullpath(name)).unlink(missing_ok=True)

    def build_extension(self, ext: Extension) -> None:
        if self.compiler.compiler_type in ("unix", "mingw32", "cygwin"):
            ext.extra_compile_args = [*ext.extra_compile_args, "-ffp-contract=off"]
        super().build_extension(ext)


TABLES = Extension("skinnerlab.subjects.skinnerbot._tables", [str(LEARNER / "_tables.c")], optional=True)
STREAM = Extension("skinnerlab.trace._stream", [str(Path("skinnerlab", "trace", "_stream.c"))], optional=True)
pure = os.environ.get("SKINNERLAB_BUILD_PURE", "") not in ("", "0")
setup(ext_modules=[] if pure else [TABLES, STREAM], cmdclass={"build_ext": BuildCompiledCore})
