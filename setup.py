"""The compiled core: one optional C extension, the learner's table passes (skinnerlab/subjects/skinnerbot/tables.py).

Everything else about the package is in pyproject.toml. The extension is optional: where no C
compiler is found, or it fails, ``pip install`` goes on and the Python twins run, with the same
results bit for bit (docs/model.md, "Speed"). ``SKINNERLAB_BUILD_PURE=1`` skips it on purpose.
"""

import os

from setuptools import Extension, setup
from setuptools.command.build_ext import build_ext


class BuildTables(build_ext):
    """Build with products and sums kept apart (no fused multiply-add), as Python computes them."""

    def build_extension(self, ext: Extension) -> None:
        if self.compiler.compiler_type in ("unix", "mingw32", "cygwin"):
            ext.extra_compile_args = [*ext.extra_compile_args, "-ffp-contract=off"]
        super().build_extension(ext)


extensions = []
if os.environ.get("SKINNERLAB_BUILD_PURE", "") in ("", "0"):
    extensions.append(
        Extension(
            "skinnerlab.subjects.skinnerbot._tables",
            ["skinnerlab/subjects/skinnerbot/_tables.c"],
            optional=True,
        )
    )

setup(ext_modules=extensions, cmdclass={"build_ext": BuildTables})
