"""pareto_rovers: a multi-rover lunar exploration mission as a two-objective problem.

m rovers: m-1 followers steer by consensus over their neighbours' headings, the last one,
the leader, steers a designed path. Explored area (maximized) trades against heading
disagreement (minimized). See ``docs/model.md`` for every convention.
"""

from .errors import InputError
from .front import Front
from .model.constraints import Constraints, constraint_names, constraints
from .model.design import DesignLayout
from .model.objectives import Objectives, objectives
from .model.problem import Evaluation, RoverProblem, evaluate_designs
from .model.repair import (
    RoverRepair,
    WeightRepair,
    close_leader_path,
    project_capped_simplex,
    repair_weights,
)
from .model.scenario import Scenario, load_scenario, parse_scenario
from .model.swarm import Trajectory, simulate

__version__ = "0.5.0.dev0"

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
