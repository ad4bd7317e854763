"""Solvers: each front method returns a :class:`~pareto_rovers.front.Front`.

The methods a sweep runs, with their options and how figures draw them, are one table:
:data:`~pareto_rovers.solvers.registry.METHODS`.
"""

from .epsilon import epsilon_constraint_front, solve_epsilon
from .evolutionary import ALGORITHMS, evolve_front
from .fixed_weights import fixed_weights_front
from .hybrid import hybrid_front
from .options import (
    EpsilonOptions,
    EvolutionaryOptions,
    FixedWeightsOptions,
    HybridOptions,
    MethodOptions,
    OptionError,
    PayoffOptions,
    SolveOptions,
    WeightedSumOptions,
)
from .payoff import PayoffTable, payoff_table
from .registry import DEFAULT_METHODS, METHOD_NAMES, METHODS, Method
from .rover_search import RoverSearchModel
from .scalarize import SCALARIZATIONS
from .search import PymooSearchModel, SearchModel
from .search_models import search_model
from .weighted_sum import solve_weighted_sum, weighted_sum_front

__all__ = [
    "ALGORITHMS",
    "DEFAULT_METHODS",
    "METHODS",
    "METHOD_NAMES",
    "Method",
    "EpsilonOptions",
    "EvolutionaryOptions",
    "FixedWeightsOptions",
    "HybridOptions",
    "MethodOptions",
    "OptionError",
    "PayoffOptions",
    "SolveOptions",
    "WeightedSumOptions",
    "evolve_front",
    "fixed_weights_front",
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
