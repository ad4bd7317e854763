"""pareto_rovers: a multi-rover lunar exploration mission as a two-objective problem.

m rovers: m-1 followers steer by consensus over their neighbours' headings, the last one,
the leader, steers a designed path. Explored area (maximized) trades against heading
disagreement (minimized). See ``docs/model.md`` for every convention.

The public names load on first use (``from pareto_rovers import RoverProblem``), so that
``import pareto_rovers`` itself loads no numerical library.
"""

from ._lazy import lazy_exports

__version__ = "0.5.0.dev1"

__all__ = [
    "Constraints",
    "DesignLayout",
    "Front",
    "Evaluation",
    "InputError",
    "Objectives",
    "RoverProblem",
    "RoverRepair",
    "Scenario",
    "Trajectory",
    "WeightRepair",
    "close_leader_path",
    "constraint_names",
    "constraints",
    "evaluate_designs",
    "load_scenario",
    "objectives",
    "parse_scenario",
    "project_capped_simplex",
    "repair_weights",
    "simulate",
]

__getattr__, __dir__ = lazy_exports(
    __name__,
    {
        ".errors": ["InputError"],
        ".front": ["Front"],
        ".model.constraints": ["Constraints", "constraint_names", "constraints"],
        ".model.design": ["DesignLayout"],
        ".model.objectives": ["Objectives", "objectives"],
        ".model.problem": ["Evaluation", "RoverProblem", "evaluate_designs"],
        ".model.repair": [
            "RoverRepair",
            "WeightRepair",
            "close_leader_path",
            "project_capped_simplex",
            "repair_weights",
        ],
        ".model.scenario": ["Scenario", "load_scenario", "parse_scenario"],
        ".model.swarm": ["Trajectory", "simulate"],
    },
)
