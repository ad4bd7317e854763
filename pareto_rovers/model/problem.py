"""The rover mission as a vectorized pymoo ``Problem``, and a one-call evaluation."""

from __future__ import annotations

import dataclasses

import numpy as np
from pymoo.core.problem import Problem

from ..senses import ROVER_SENSES
from .batch_values import aggregates, batch_values, column_names
from .constraints import Constraints, constraints
from .design import DesignLayout
from .objectives import Objectives, objectives
from .scenario import Scenario
from .swarm import Trajectory, simulate

__all__ = ["Evaluation", "evaluate_designs", "RoverProblem"]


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
    holds by construction. The population is evaluated by the compiled kernel
    (:func:`~pareto_rovers.model.batch_values.batch_values`), its designs in parallel.

    Parameters
    ----------
    scenario : Scenario
        The mission.
    aggregate : bool, optional
        One ``G`` column per spacing family (the sum of its positive parts) instead of one per
        time step and follower: the same feasibility and the same total violation, in
        bounded memory. Default: from
        :data:`~pareto_rovers.model.batch_values.AGGREGATE_FROM` spacing constraints on.
    **kwargs
        Passed to :class:`pymoo.core.problem.Problem` (e.g. ``elementwise_runner`` is not
        used; ``parallelization`` settings of pymoo are accepted).
    """

    def __init__(self, scenario: Scenario, aggregate: bool | None = None, **kwargs) -> None:
        self.scenario = scenario
        self.layout = DesignLayout(scenario)
        self.aggregated = aggregates(scenario) if aggregate is None else bool(aggregate)
        self.constraint_names = column_names(scenario, self.aggregated)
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
        v = batch_values(self.scenario, x, aggregate=self.aggregated)
        out["F"] = ROVER_SENSES.minimized_columns(v.f1, v.f2)
        out["G"], out["H"] = v.G, v.H
