"""The search model of any problem: a scenario, a robust scenario or a pymoo ``Problem``.

Every method takes its problem through :func:`search_model`, which picks among the kinds of
:class:`~pareto_rovers.solvers.search.SearchModel`; it sits above all of them (each builds on
:mod:`pareto_rovers.solvers.search`).
"""

from __future__ import annotations

from pymoo.core.problem import Problem

from ..model.problem import RoverProblem
from ..model.scenario import Scenario
from .robust_search import RobustSearchModel
from .rover_search import RoverSearchModel
from .search import PymooSearchModel, SearchModel

__all__ = ["search_model"]


def search_model(target: Scenario | Problem | SearchModel, name: str | None = None) -> SearchModel:
    """The search model of a scenario, a pymoo problem, or a model passed through.

    A :class:`~pareto_rovers.model.problem.RoverProblem` is recognised and treated as its
    scenario; a scenario with a ``[robust]`` table gets a
    :class:`~pareto_rovers.solvers.robust_search.RobustSearchModel`.
    """
    if isinstance(target, SearchModel):
        return target
    if isinstance(target, Scenario) and target.robust is not None:
        return RobustSearchModel(target)
    if isinstance(target, Scenario):
        return RoverSearchModel(target)
    if isinstance(target, RoverProblem):
        return RoverSearchModel(target.scenario)
    if isinstance(target, Problem):
        return PymooSearchModel(target, name=name)
    raise TypeError(f"cannot optimize a {type(target).__name__}: need a Scenario or pymoo Problem")
