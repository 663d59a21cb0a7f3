"""The skinnerbot: Touretzky & Saksida's learning model (§2.2-§2.6), and the fixed-set subject.

Its rooms: :mod:`.working_memory` (§2.2), :mod:`.conjunctions` and :mod:`.reinforcer` (the tables of
§2.3), :mod:`.predictor` and :mod:`.merit` (§2.6), :mod:`.acting` and :mod:`.selection` (acting,
§2.5), and the learning rules :mod:`.growth` (§2.3), :mod:`.acquisition` (§2.4), :mod:`.creation`
and :mod:`.deletion` (§2.6), :mod:`.nonstationarity` (§2.1.2); :mod:`.skinnerbot` composes the
learner, :mod:`.fixed` the ``predictors`` subject.
"""

from skinnerlab.subjects.skinnerbot.acting import NOT_REINFORCED, Acting
from skinnerlab.subjects.skinnerbot.fixed import PredictorsSubject, levels_from_text
from skinnerlab.subjects.skinnerbot.merit import demerit, merit
from skinnerlab.subjects.skinnerbot.skinnerbot import Skinnerbot

__all__ = ["NOT_REINFORCED", "Acting", "PredictorsSubject", "Skinnerbot", "demerit", "levels_from_text", "merit"]
