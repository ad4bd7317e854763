"""An NSGA-II population the hybrid's loop advances one generation at a time.

pymoo's ask-and-tell interface drives :class:`~pymoo.algorithms.moo.nsga2.NSGA2` with the
rovers' repair and crossover (as :func:`~pareto_rovers.solvers.evolutionary.evolve_front`
runs it), so that the loop can interleave generations with other operators. A population
may hold its selection at an f1 floor that moves as the archive grows (one more inequality
on the minimized objective, recomputed from the stored objectives: nothing is simulated
again), and designs found elsewhere may join it (evaluated, then NSGA-II's survival).
"""

from __future__ import annotations

from typing import Any

import numpy as np
from pymoo.algorithms.moo.nsga2 import NSGA2
from pymoo.core.population import Population
from pymoo.core.problem import Problem
from pymoo.core.termination import NoTermination

from ..model.constraints import Constraints
from ..model.problem import RoverProblem
from .budget import Clock
from .evolutionary import _crossover, _Floored
from .search import SearchModel

__all__ = ["SteppedNSGA2"]


class SteppedNSGA2:
    """One NSGA-II population, a generation per :meth:`step`.

    Parameters
    ----------
    model : SearchModel
        The problem (its crossover: :func:`~pareto_rovers.solvers.evolutionary._crossover`).
    problem : pymoo Problem
        What NSGA-II evaluates.
    repair : pymoo Repair or None
        Applied to every design NSGA-II makes.
    X0 : numpy.ndarray
        The initial population (its first generation evaluates them).
    seed : int
        pymoo's seed.
    floor : float, optional
        Hold selection at minimized ``F1 <= floor`` (:meth:`set_floor` moves it).
    """

    def __init__(
        self,
        model: SearchModel,
        problem: Problem,
        repair: Any,
        X0: np.ndarray,
        seed: int,
        floor: float | None = None,
    ) -> None:
        self.model = model
        self.inner = problem
        self.problem: Problem = problem if floor is None else _Floored(problem, float(floor))
        common: dict[str, Any] = {"sampling": np.asarray(X0, float)}
        if repair is not None:
            common["repair"] = repair
        crossover = _crossover(model)
        if crossover is not None:
            common["crossover"] = crossover
        self.algo = NSGA2(pop_size=len(X0), eliminate_duplicates=True, **common)
        self.algo.setup(self.problem, termination=NoTermination(), seed=int(seed), verbose=False)

    @property
    def pop_size(self) -> int:
        """Designs a generation makes."""
        return int(self.algo.pop_size)

    def step(self, clock: Clock) -> Population:
        """One generation: the designs it made, evaluated (spent on ``clock``)."""
        infills = self.algo.ask()
        self._evaluate(infills, clock)
        self.algo.tell(infills=infills)
        return infills

    def exact(self, infills: Population) -> tuple[np.ndarray, np.ndarray] | None:
        """Minimized objectives and feasibility of evaluated designs, read off NSGA-II's values.

        On the rover mission the problem evaluates exactly what the model's exact evaluation
        does (the same objectives, the same constraints, batch-invariant bits), so nothing
        is simulated again; the feasibility rule is the model's
        (:attr:`~pareto_rovers.model.constraints.Constraints.feasible`). Elsewhere (a robust
        or a generic problem): ``None``, the caller asks the model.
        """
        if not isinstance(self.inner, RoverProblem):
            return None
        X, G, H = infills.get("X"), infills.get("G"), infills.get("H")
        if self.problem is not self.inner:  # the floor's column is not the mission's
            G = G[:, :-1]
        lo, hi = self.inner.xl, self.inner.xu
        ok = Constraints(G=G, H=H, bounds_ok=np.all((X >= lo) & (X <= hi), axis=1)).feasible
        return np.asarray(infills.get("F"), float), ok

    def set_floor(self, bound: float) -> None:
        """Hold selection at minimized ``F1 <= bound``; the survivors are ranked again."""
        self.problem.bound = float(bound)
        pop = self.algo.pop
        if pop is None or not len(pop):
            return
        scale = max(1.0, abs(bound))
        for ind in pop:
            G = np.array(ind.G, float)
            G[-1] = (ind.F[0] - bound) / scale
            ind.G = G
            ind.CV = None  # pymoo computes it again from G
        self._survive(pop)

    def inject(self, X: np.ndarray, clock: Clock) -> None:
        """Designs found elsewhere join (evaluated and spent on ``clock``), then survival."""
        pop = self.algo.pop
        if pop is None or not len(X):
            return
        new = Population.new(X=np.atleast_2d(np.asarray(X, float)))
        self._evaluate(new, clock)
        self._survive(Population.merge(pop, new))

    def _evaluate(self, pop: Population, clock: Clock) -> None:
        before = self.algo.evaluator.n_eval
        self.algo.evaluator.eval(self.problem, pop)
        clock.spend(int(self.algo.evaluator.n_eval - before))

    def _survive(self, pop: Population) -> None:
        self.algo.pop = self.algo.survival.do(
            self.problem, pop, n_survive=self.pop_size, algorithm=self.algo,
            random_state=self.algo.random_state,
        )  # fmt: skip
