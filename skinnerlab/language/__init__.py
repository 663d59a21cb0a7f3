"""The predictor language: predicates, terms, conjunctions and predictors, with parse and print.

Values are immutable and hashable; ``str(x)`` prints the canonical form, which parses back to an
equal value. A text that does not parse raises :class:`~skinnerlab.errors.PredictorSyntaxError`.
Protocol expressions have their own parsers (:mod:`.expression_grammar`, raising
:class:`~skinnerlab.errors.ExpressionSyntaxError`, imported only where needed), and so do schedules
of reinforcement (:mod:`.schedule` for the values, :mod:`.schedule_grammar` for
:func:`parse_schedule`, raising :class:`~skinnerlab.errors.ScheduleSyntaxError`; ``parse_schedule``
is also here, imported on first use). All three notations are parsed by the one machinery of
:mod:`.parsing`.
"""

from typing import TYPE_CHECKING, Any

from skinnerlab.language.conjunction import Conjunction
from skinnerlab.language.grammar import parse_conjunction, parse_predicate, parse_predictor, parse_term
from skinnerlab.language.predicate import Predicate
from skinnerlab.language.predictor import ARROW, ASCII_ARROW, Predictor
from skinnerlab.language.term import TemporalTag, Term

__all__ = [
    "ARROW",
    "ASCII_ARROW",
    "Conjunction",
    "Predicate",
    "Predictor",
    "TemporalTag",
    "Term",
    "parse_conjunction",
    "parse_predicate",
    "parse_predictor",
    "parse_schedule",
    "parse_term",
]

if TYPE_CHECKING:
    from skinnerlab.language.schedule_grammar import parse_schedule


def __getattr__(name: str) -> Any:
    """``parse_schedule``, imported from :mod:`.schedule_grammar` on first use and kept here."""
    if name != "parse_schedule":
        raise AttributeError(f"module 'skinnerlab.language' has no attribute {name!r}")
    from skinnerlab.language.schedule_grammar import parse_schedule

    globals()[name] = parse_schedule
    return parse_schedule
