"""The predictor language: predicates, terms, conjunctions and predictors, with parse and print.

Values are immutable and hashable; ``str(x)`` prints the canonical form, which parses back to an
equal value. A text that does not parse raises :class:`~skinnerlab.errors.PredictorSyntaxError`.
Protocol expressions have their own parsers (:mod:`.expression_grammar`, raising
:class:`~skinnerlab.errors.ExpressionSyntaxError`, imported only where needed); both notations,
and the schedules to come, are parsed by the one machinery of :mod:`.parsing`.
"""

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
    "parse_term",
]
