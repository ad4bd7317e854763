"""Solvers: each front method returns a :class:`~pareto_rovers.front.Front`.

The methods a sweep runs, with their options and how figures draw them, are one table:
:data:`~pareto_rovers.solvers.registry.METHODS`. The names below load on first use, so that
importing the package (for its names and defaults) loads no solver.
"""

from .._lazy import lazy_exports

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

__getattr__, __dir__ = lazy_exports(
    __name__,
    {
        ".constants": ["DEFAULT_METHODS", "METHOD_NAMES", "SCALARIZATIONS"],
        ".epsilon": ["epsilon_constraint_front", "solve_epsilon"],
        ".evolutionary": ["ALGORITHMS", "evolve_front"],
        ".fixed_weights": ["fixed_weights_front"],
        ".hybrid": ["hybrid_front"],
        ".options": [
            "EpsilonOptions",
            "EvolutionaryOptions",
            "FixedWeightsOptions",
            "HybridOptions",
            "MethodOptions",
            "OptionError",
            "PayoffOptions",
            "SolveOptions",
            "WeightedSumOptions",
        ],
        ".payoff": ["PayoffTable", "payoff_table"],
        ".registry": ["METHODS", "Method"],
        ".rover_search": ["RoverSearchModel"],
        ".search": ["PymooSearchModel", "SearchModel"],
        ".search_models": ["search_model"],
        ".weighted_sum": ["solve_weighted_sum", "weighted_sum_front"],
    },
)
