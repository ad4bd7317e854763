"""Solvers: each returns a result object or a :class:`~pareto_rovers.front.Front`."""

from .epsilon import epsilon_constraint_front, solve_epsilon
from .evolutionary import ALGORITHMS, evolve_front
from .hybrid import hybrid_front
from .options import (
    METHOD_OPTIONS,
    METHODS,
    EpsilonOptions,
    EvolutionaryOptions,
    HybridOptions,
    MethodOptions,
    OptionError,
    WeightedSumOptions,
)
from .payoff import PayoffTable, payoff_table
from .scalarize import SCALARIZATIONS
from .search import PymooSearchModel, RoverSearchModel, SearchModel, search_model
from .weighted_sum import solve_weighted_sum, weighted_sum_front

__all__ = [
    "ALGORITHMS",
    "METHODS",
    "METHOD_OPTIONS",
    "EpsilonOptions",
    "EvolutionaryOptions",
    "HybridOptions",
    "MethodOptions",
    "OptionError",
    "WeightedSumOptions",
    "evolve_front",
    "hybrid_front",
    "SCALARIZATIONS",
    "PayoffTable",
    "PymooSearchModel",
    "RoverSearchModel",
    "SearchModel",
    "epsilon_constraint_front",
    "payoff_table",
    "search_model",
    "solve_epsilon",
    "solve_weighted_sum",
    "weighted_sum_front",
]
