"""The rover mission as a vectorized pymoo ``Problem``, and a one-call evaluation."""

from __future__ import annotations

import dataclasses

import numpy as np
from pymoo.core.problem import Problem

from ..senses import ROVER_SENSES
from .constraints import Constraints, constraint_names, constraints
from .design import DesignLayout
from .objectives import Objectives, objectives
from .scenario import Scenario
from .swarm import Trajectory, simulate

__all__ = ["Evaluation", "evaluate_designs", "RoverProblem", "EVAL_CHUNK"]

#: RoverProblem evaluates a batch in chunks of about this many agent positions.
EVAL_CHUNK = 2**20


@dataclasses.dataclass(frozen=True)
class Evaluation:
    """Everything one simulation of a batch yields.

    Attributes
    ----------
    X : numpy.ndarray
        ``(n, n_var)`` the designs.
    trajectory : Trajectory
    objectives : Objectives
    constraints : Constraints
    """

    X: np.ndarray
    trajectory: Trajectory
    objectives: Objectives
    constraints: Constraints

    @property
    def f1(self) -> np.ndarray:
        """Explored area (maximized), ``(n,)``."""
        return self.objectives.f1

    @property
    def f2(self) -> np.ndarray:
        """Consensus error (minimized), ``(n,)``."""
        return self.objectives.f2

    @property
    def F(self) -> np.ndarray:
        """pymoo's minimized objectives ``[-f1, f2]``, ``(n, 2)``."""
        return ROVER_SENSES.minimized_columns(self.objectives.f1, self.objectives.f2)

    @property
    def feasible(self) -> np.ndarray:
        """``(n,)`` bool, every constraint holds."""
        return self.constraints.feasible


def evaluate_designs(scenario: Scenario, X: np.ndarray, *, margin: bool = True) -> Evaluation:
    """Simulate once and compute objectives and constraints of every design.

    Parameters
    ----------
    scenario : Scenario
        The mission.
    X : numpy.ndarray
        ``(n, n_var)`` designs or one ``(n_var,)`` vector.
    margin : bool
        Also compute the cell-boundary margin (``Objectives.boundary_margin``).

    Returns
    -------
    Evaluation
    """
    X = DesignLayout(scenario).as_batch(X)
    traj = simulate(scenario, X)
    return Evaluation(
        X=X,
        trajectory=traj,
        objectives=objectives(scenario, traj, margin=margin),
        constraints=constraints(scenario, traj, X),
    )


class RoverProblem(Problem):
    """The mission as a pymoo problem, evaluated on the whole population at once.

    ``F = [-f1, f2]`` (pymoo minimizes; f1 is the explored area), ``G <= 0`` the target and
    spacing constraints (columns named by :attr:`constraint_names`), ``H = 0`` the follower
    weight rows summing to one. Bounds: weights in ``[weight_min, weight_max]``, headings in
    ``[-pi, pi]``. Pair it with :class:`~pareto_rovers.model.repair.WeightRepair` so that ``H``
    holds by construction.

    Parameters
    ----------
    scenario : Scenario
        The mission.
    **kwargs
        Passed to :class:`pymoo.core.problem.Problem` (e.g. ``elementwise_runner`` is not
        used; ``parallelization`` settings of pymoo are accepted).
    """

    def __init__(self, scenario: Scenario, **kwargs) -> None:
        self.scenario = scenario
        self.layout = DesignLayout(scenario)
        self.constraint_names = constraint_names(scenario)
        super().__init__(
            n_var=self.layout.n_var,
            n_obj=2,
            n_ieq_constr=len(self.constraint_names),
            n_eq_constr=scenario.n_followers,
            xl=self.layout.lower,
            xu=self.layout.upper,
            **kwargs,
        )

    @property
    def var_names(self) -> tuple[str, ...]:
        """Design column names, ``w_<i>_<j>`` then ``heading_<t>``."""
        return self.layout.names

    def _evaluate(self, x, out, *args, **kwargs):  # noqa: D102 - pymoo hook
        s = self.scenario
        step = max(1, EVAL_CHUNK // (s.n_agents * (s.steps + 1)))
        # a large batch in chunks that stay in cache (a design's bits do not depend on it);
        # G is filled constraint-major, chunk by chunk, and handed over as its transpose
        F = np.empty((len(x), 2))
        Gt = np.empty((self.n_ieq_constr, len(x)))
        H = np.empty((len(x), self.n_eq_constr))
        for k in range(0, len(x), step):
            xk = x[k : k + step]
            traj = simulate(s, xk)
            obj = objectives(s, traj, margin=False)
            F[k : k + step] = ROVER_SENSES.minimized_columns(obj.f1, obj.f2)
            H[k : k + step] = constraints(s, traj, xk, out=Gt[:, k : k + step]).H
        out["F"], out["G"], out["H"] = F, Gt.T, H
