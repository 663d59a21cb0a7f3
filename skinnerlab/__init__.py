"""skinnerlab: declarative operant-conditioning experiments in silico.

Implements the skinnerbot of Touretzky & Saksida, "Operant Conditioning in Skinnerbots"
(Adaptive Behavior 5(3/4), 1997), with Skinner boxes and staged protocols written as YAML.
"""

from skinnerlab.errors import PredictorSyntaxError, SkinnerlabError
from skinnerlab.language import (
    Conjunction,
    Predicate,
    Predictor,
    TemporalTag,
    Term,
    parse_conjunction,
    parse_predicate,
    parse_predictor,
    parse_term,
)

__version__ = "0.1.0"

__all__ = [
    "Conjunction",
    "Predicate",
    "Predictor",
    "PredictorSyntaxError",
    "SkinnerlabError",
    "TemporalTag",
    "Term",
    "__version__",
    "parse_conjunction",
    "parse_predicate",
    "parse_predictor",
    "parse_term",
]
