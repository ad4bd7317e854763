"""What gradient solvers see of a problem: batched values, smooth parts, polish, feasibility.

A :class:`SearchModel` evaluates a batch of designs once and returns everything SLSQP needs:
exact minimized objectives, a smooth version of them for finite differences, equality and
inequality constraints. Three kinds exist:
:class:`~pareto_rovers.solvers.rover_search.RoverSearchModel` (the mission),
:class:`~pareto_rovers.solvers.robust_search.RobustSearchModel` (the mission's ``[robust]``
quantiles) and :class:`PymooSearchModel` (any 2-objective pymoo ``Problem``);
:func:`~pareto_rovers.solvers.search_models.search_model` picks one for a problem.
"""

from __future__ import annotations

import dataclasses
from typing import Any

import numpy as np
from pymoo.core.problem import Problem

from ..front import Front
from ..senses import MIN_SENSES, Senses

__all__ = [
    "SearchValues",
    "SearchDerivatives",
    "SearchModel",
    "PymooSearchModel",
]


@dataclasses.dataclass(frozen=True)
class SearchValues:
    """One batch evaluation as a gradient solver uses it.

    Attributes
    ----------
    F : numpy.ndarray
        ``(n, 2)`` exact minimized objectives.
    F_smooth : numpy.ndarray
        ``(n, 2)`` objectives whose differences against row 0 are usable derivatives; row 0
        equals ``F[0]``.
    eq : numpy.ndarray
        ``(n, n_eq)`` equality constraints, wanted ``= 0``.
    ineq : numpy.ndarray
        ``(n, n_ineq)`` inequality constraints, wanted ``>= 0`` (scipy's sign).
    state : object, optional
        What the model computed on the way (the rover trajectory), for
        :meth:`SearchModel.derivatives` at the same design.
    """

    F: np.ndarray
    F_smooth: np.ndarray
    eq: np.ndarray
    ineq: np.ndarray
    state: Any = None


@dataclasses.dataclass(frozen=True)
class SearchDerivatives:
    """Exact derivatives at one design, as a gradient solver uses them.

    Attributes
    ----------
    F : numpy.ndarray
        ``(2, n_var)``: of the smooth minimized objectives.
    eq : numpy.ndarray
        ``(n_eq, n_var)``: of the equality constraints.
    ineq : numpy.ndarray
        ``(k, n_var)``: of the inequality constraints asked for.
    """

    F: np.ndarray
    eq: np.ndarray
    ineq: np.ndarray


class SearchModel:
    """Interface of a problem as seen by the gradient solvers."""

    #: Sense of (f1, f2): the one place a model's objectives are flipped to minimized units.
    senses: Senses = MIN_SENSES
    name: str = "problem"
    #: The form for large problems (working set, exact derivatives); the solvers spend less
    #: on refinements there.
    scaled: bool = False
    names: tuple[str, ...] = ()
    lower: np.ndarray
    upper: np.ndarray
    #: SLSQP is shown only the inequality constraints whose slack is below this (a working
    #: set, grown as needed; see :func:`~pareto_rovers.solvers._slsqp.slsqp_run`); ``None``
    #: shows every constraint.
    working_margin: float | None = None
    #: Whether its exact values are a scenario's ``[robust]`` quantiles
    #: (:class:`~pareto_rovers.solvers.robust_search.RobustSearchModel`).
    robust: bool = False

    @property
    def gradient_model(self) -> SearchModel:
        """The model the gradient (SLSQP) stages solve: this one (a robust model: the nominal)."""
        return self

    @property
    def n_var(self) -> int:
        """Number of design variables."""
        return len(self.lower)

    def values(self, X: np.ndarray, anchor: Any = None) -> SearchValues:
        """Evaluate a batch; row 0 is the base point for ``F_smooth``.

        ``anchor`` (from :meth:`anchor`) holds the non-smooth parts fixed for one SLSQP round.
        """
        raise NotImplementedError

    def anchor(self, x: np.ndarray) -> Any:
        """State that makes the objectives smooth near ``x`` for one round (None: none)."""
        return None

    #: Whether :meth:`derivatives` gives exact derivatives (else solvers difference
    #: :meth:`values`).
    exact_derivatives: bool = False

    def derivatives(
        self, x: np.ndarray, anchor: Any, active: np.ndarray | None, state: Any = None
    ) -> SearchDerivatives:
        """Exact derivatives at ``x``, for models with :attr:`exact_derivatives`.

        ``state``: :attr:`SearchValues.state` of ``x`` alone, if the caller has it.
        """
        raise NotImplementedError

    def working_set(self, slack: np.ndarray) -> np.ndarray:
        """Indices of the inequality constraints to show SLSQP, given their slack at a point.

        By default those with slack below :attr:`working_margin` (violated ones included).
        """
        return np.flatnonzero(slack < self.working_margin)

    def polish(self, x: np.ndarray) -> np.ndarray:
        """Make a solver's output exactly feasible where that is cheap (bounds, repairs)."""
        return np.clip(x, self.lower, self.upper)

    def exact(self, X: np.ndarray) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """Natural-unit ``f1``, ``f2`` and the feasibility mask of a batch.

        The mask is the problem's own feasibility rule (for rovers
        :attr:`~pareto_rovers.model.constraints.Constraints.feasible`); fronts keep only these.
        """
        raise NotImplementedError

    def random_starts(self, n: int, rng: np.random.Generator) -> np.ndarray:
        """``n`` random start designs."""
        return rng.uniform(self.lower, self.upper, size=(n, self.n_var))

    def population_starts(self, n: int, rng: np.random.Generator) -> np.ndarray:
        """``n`` designs of an evolutionary initial population (default: random starts)."""
        return self.random_starts(n, rng)

    def initial_guess(self, rng: np.random.Generator) -> np.ndarray:
        """A deterministic-looking first start (middle of the box, slightly dithered)."""
        mid = 0.5 * (self.lower + self.upper)
        span = self.upper - self.lower
        return np.clip(mid + 1e-3 * span * rng.standard_normal(self.n_var), self.lower, self.upper)

    def front(
        self,
        X: np.ndarray,
        *,
        method: str,
        seed: int,
        meta: dict[str, Any] | None = None,
        trace: Any = None,
        progress: Any = None,
    ) -> Front:
        """The feasible non-dominated front of candidate designs ``X`` (see ``Front``)."""
        X = np.asarray(X, float).reshape(-1, self.n_var)
        f1, f2, ok = self.exact(X) if len(X) else (np.zeros(0), np.zeros(0), np.zeros(0, bool))
        return Front.from_points(
            X,
            f1,
            f2,
            ok,
            names=self.names,
            scenario=self.name,
            method=method,
            seed=seed,
            senses=self.senses,
            meta=meta,
            trace=trace,
            progress=progress,
        )

    def describe(self, x: np.ndarray) -> dict[str, Any]:
        """Extra fields a solve result reports for design ``x``."""
        return {}


class PymooSearchModel(SearchModel):
    """Any pymoo ``Problem`` with two objectives, for the gradient solvers.

    Parameters
    ----------
    problem : pymoo.core.problem.Problem
        ``n_obj == 2``; finite bounds ``xl``, ``xu``.
    name : str, optional
        Name used in fronts; defaults to the class name in lower case.
    eq_tol : float
        ``|H|`` allowed in a feasible point.
    """

    senses = MIN_SENSES

    def __init__(self, problem: Problem, name: str | None = None, eq_tol: float = 1e-6) -> None:
        if problem.n_obj != 2:
            name = type(problem).__name__
            raise ValueError(f"need a 2-objective problem, {name} has {problem.n_obj}")
        self.problem = problem
        self.name = name or type(problem).__name__.lower()
        self.names = tuple(f"x_{k}" for k in range(problem.n_var))
        self.lower = np.asarray(problem.xl, float)
        self.upper = np.asarray(problem.xu, float)
        if not (np.all(np.isfinite(self.lower)) and np.all(np.isfinite(self.upper))):
            raise ValueError("the problem needs finite bounds xl and xu")
        self.eq_tol = eq_tol

    def _raw(self, X):
        out = self.problem.evaluate(np.atleast_2d(X), return_as_dictionary=True)
        n = len(np.atleast_2d(X))
        G = out.get("G")
        H = out.get("H")
        G = np.zeros((n, 0)) if G is None else np.asarray(G, float).reshape(n, -1)
        H = np.zeros((n, 0)) if H is None else np.asarray(H, float).reshape(n, -1)
        return np.asarray(out["F"], float).reshape(n, 2), G, H

    def values(self, X: np.ndarray, anchor: Any = None) -> SearchValues:  # noqa: D102
        F, G, H = self._raw(X)
        return SearchValues(F=F, F_smooth=F, eq=H, ineq=-G)

    def exact(self, X):  # noqa: D102
        F, G, H = self._raw(X)
        ok = np.all(G <= 0, axis=1) & np.all(np.abs(H) <= self.eq_tol, axis=1)
        ok &= np.all((X >= self.lower) & (X <= self.upper), axis=1)
        return F[:, 0], F[:, 1], ok
