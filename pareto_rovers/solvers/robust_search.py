"""The search model of a scenario with a ``[robust]`` table: quantile objectives, nominal stages.

:class:`RobustSearchModel` is what the evolutionary methods and the hybrid see of a robust
scenario. Its exact values are those of
:class:`~pareto_rovers.model.robust.RobustRoverProblem` (f1 and f2 at the table's quantiles
over its fixed trials; feasible: the nominal constraints hold and enough trials keep every
constraint), so archives, fronts and their progress hold robust values. The perturbed
objectives have no usable derivatives, so the gradient (SLSQP) stages of the hybrid solve
the nominal mission (:attr:`RobustSearchModel.gradient_model`) and hand their designs on as
starting points; the weighted-sum and epsilon-constraint methods refuse a robust scenario.
"""

from __future__ import annotations

from typing import Any

import numpy as np

from ..front import Front
from ..model.robust import RobustRoverProblem
from ..model.scenario import Scenario
from .rover_search import RoverSearchModel
from .search import SearchModel

__all__ = ["RobustSearchModel"]


class RobustSearchModel(RoverSearchModel):
    """A robust scenario as the solvers see it (module docstring).

    Parameters
    ----------
    scenario : Scenario
        A scenario with a ``robust`` table.
    """

    robust = True

    def __init__(self, scenario: Scenario) -> None:
        if scenario.robust is None:
            raise ValueError(f"scenario {scenario.name!r} has no [robust] table")
        super().__init__(scenario)
        self.problem = RobustRoverProblem(scenario)
        self._nominal = RoverSearchModel(scenario)

    @property
    def gradient_model(self) -> SearchModel:
        """The nominal mission: what the gradient stages solve."""
        return self._nominal

    def exact(self, X):  # noqa: D102
        r = self.problem.robust_values(np.asarray(X, float).reshape(-1, self.n_var))
        return r["f1"], r["f2"], r["feasible"]

    def front(self, X: np.ndarray, *, method: str, seed: int, meta=None, **kw: Any) -> Front:
        """The feasible non-dominated front of ``X`` at its robust values.

        ``meta["robust"]`` holds the scenario's robust settings.
        """
        meta = {**(meta or {}), "robust": self.scenario.robust.to_dict()}
        return super().front(X, method=method, seed=seed, meta=meta, **kw)
