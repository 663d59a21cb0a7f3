"""The skinnerbot: Touretzky & Saksida's learning model (§2.2-§2.6), and the fixed-set subject.

Its rooms: :mod:`.working_memory` (§2.2), :mod:`.conjunctions` and :mod:`.reinforcer` (the tables of
§2.3), :mod:`.predictor` and :mod:`.merit` (§2.6), :mod:`.acting` and :mod:`.selection` (acting,
§2.5), and the learning rules :mod:`.growth` (§2.3), :mod:`.acquisition` (§2.4), :mod:`.creation`
and :mod:`.deletion` (§2.6), :mod:`.nonstationarity` (§2.1.2); :mod:`.skinnerbot` composes the
learner, :mod:`.fixed` the ``predictors`` subject.

Installed with a C compiler, the learner's modules run compiled by mypyc, and its table passes in C
(:mod:`.tables`); the same Python runs elsewhere, with the same results (docs/model.md, "Speed").
"""

import importlib.machinery
import importlib.util
import pkgutil

from skinnerlab.subjects.skinnerbot.acting import NOT_REINFORCED, Acting
from skinnerlab.subjects.skinnerbot.fixed import PredictorsSubject, levels_from_text
from skinnerlab.subjects.skinnerbot.merit import demerit, merit
from skinnerlab.subjects.skinnerbot.skinnerbot import Skinnerbot

__all__ = [
    "NOT_REINFORCED",
    "Acting",
    "PredictorsSubject",
    "Skinnerbot",
    "compiled_modules",
    "demerit",
    "levels_from_text",
    "merit",
]


def compiled_modules() -> list[str]:
    """The learner's modules that run compiled (an extension module in place of the ``.py`` file),
    by name: all of them where ``pip install`` compiled them (setup.py), only ``_tables`` (the table
    passes) in an editable install, none where no C compiler was found."""
    compiled = []
    for module in pkgutil.iter_modules(__path__):
        spec = importlib.util.find_spec(f"{__name__}.{module.name}")
        if spec is not None and isinstance(spec.loader, importlib.machinery.ExtensionFileLoader):
            compiled.append(module.name)
    return compiled
