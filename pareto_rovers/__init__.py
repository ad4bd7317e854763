"""pareto_rovers: a multi-rover lunar exploration mission as a two-objective problem.

m rovers: m-1 followers steer by consensus over their neighbours' headings, the last one,
the leader, steers a designed path. Explored area (maximized) trades against heading
disagreement (minimized). See ``docs/model.md`` for every convention.
"""

from .constraints import Constraints, constraint_names, constraints
from .design import DesignLayout
from .errors import InputError
from .front import Front
from .objectives import Objectives, objectives
from .problem import Evaluation, RoverProblem, evaluate_designs
from .repair import (
    RoverRepair,
    WeightRepair,
    close_leader_path,
    project_capped_simplex,
    repair_weights,
)
from .scenario import Scenario, load_scenario, parse_scenario
from .swarm import Trajectory, simulate

__version__ = "0.3.0"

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
