"""The skinnerbot: Touretzky & Saksida's learning model (§2.2-§2.6), and the fixed-set subject."""

from skinnerlab.subjects.skinnerbot.merit import demerit, merit
from skinnerlab.subjects.skinnerbot.skinnerbot import NOT_REINFORCED, Skinnerbot, levels_from_text

__all__ = ["NOT_REINFORCED", "Skinnerbot", "demerit", "levels_from_text", "merit"]
