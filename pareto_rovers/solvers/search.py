"""What gradient solvers see of a problem: batched values, smooth parts, polish, feasibility.

A :class:`SearchModel` evaluates a batch of designs once and returns everything SLSQP needs:
exact minimized objectives, a smooth version of them for finite differences, equality and
inequality constraints. Two kinds exist: :class:`RoverSearchModel` (the mission; within a
round f1 is the area times the round's cell count plus the change of the smooth cell spread,
:mod:`~pareto_rovers.solvers.cell_spread`; the target is an equality) and
:class:`PymooSearchModel` (any 2-objective pymoo ``Problem``).
"""

from __future__ import annotations

import dataclasses
from typing import Any

import numpy as np
from pymoo.core.problem import Problem

from ..front import Front
from ..model.constraints import (
    constraint_jacobian,
    constraints,
    row_sum_jacobian,
    spacing_rows,
)
from ..model.design import DesignLayout
from ..model.objectives import (
    area_gradient,
    bounding_area,
    consensus_error,
    consensus_error_gradient,
    objectives,
)
from ..model.problem import RoverProblem, evaluate_designs
from ..model.repair import close_leader_path, repair_weights
from ..model.scenario import Scenario
from ..model.swarm import simulate, tangents
from ..model.topology import leader_ward_weights
from ..senses import MIN_SENSES, ROVER_SENSES, Senses
from .cell_spread import CellAnchor, cell_anchor, cell_spread, cell_spread_gradient

__all__ = [
    "SearchValues",
    "SearchDerivatives",
    "SearchModel",
    "RoverSearchModel",
    "PymooSearchModel",
    "search_model",
    "SPACING_MARGIN",
]

#: Random start paths longer than this many headings take proportionally smaller steps.
WALK_STEPS = 30
#: Spacing constraints within this many step lengths of binding are shown to SLSQP.
WORKING_MARGIN = 1.0
#: From this many spacing constraints on, the scaled form (working set, exact derivatives):
#: below it SLSQP's dense subproblem is cheap and re-solves would cost more than they save.
WORKING_SET_MIN_ROWS = 1000
#: SLSQP keeps rover spacing constraints this far (length units) inside their bounds, so that
#: its answers, which meet active constraints only to about 1e-10, are exactly feasible.
SPACING_MARGIN = 1e-7
#: The share of the way to leader-ward weights an evolutionary start moves, drawn uniformly
#: from this range per start (:meth:`RoverSearchModel.population_starts`).
LEADER_WARD_PULL = (0.6, 1.0)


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


class RoverSearchModel(SearchModel):
    """The rover mission for gradient solvers.

    Derivatives: f1 = area * N_cells with N_cells piecewise constant; finite differences
    across a cell boundary are spurious. Each SLSQP round therefore optimizes the smooth
    ``area * (N0 + S(x) - S(x0))``: ``N0`` the cell count where the round starts, ``S`` the
    positions' :mod:`cell spread <pareto_rovers.solvers.cell_spread>` (:meth:`anchor`), so
    the round sees cells lost to bunching positions; rounds repeat from the answer while the
    count changes, and the exact f1 decides between them.
    Constraints: row sums (unless they hold by construction) and the target as equalities,
    spacing (and symmetric diagonals) as inequalities, kept ``SPACING_MARGIN`` inside their
    bounds. :meth:`polish` repairs the weights and snaps the leader's last two headings onto
    the target in closed form.

    **Scaled form** (large swarms and long missions; by default from
    :data:`WORKING_SET_MIN_ROWS` spacing constraints on): SLSQP sees a working set of the
    spacing constraints (:meth:`working_set`) and gets exact derivatives from one tangent
    simulation (:meth:`derivatives`) instead of ``n_var + 1`` simulations of finite
    differences. Below that size the plain form (every constraint, batched finite
    differences) is cheaper; it is the form Simulations I-III are measured with.

    Parameters
    ----------
    scenario : Scenario
        The mission.
    scaled : bool, optional
        Force the scaled form on (``True``) or off (``False``); default: by size. For
        comparing the two forms (``benchmarks/bench_scale.py`` measures the scaled form
        against the plain one); a run needs neither.
    """

    senses = ROVER_SENSES

    def __init__(self, scenario: Scenario, scaled: bool | None = None) -> None:
        self.scenario = scenario
        self.layout = DesignLayout(scenario)
        self.name = scenario.name
        self.names = self.layout.names
        self.lower = self.layout.lower
        self.upper = self.layout.upper
        self._leader_ward = leader_ward_weights(scenario.neighbours)
        self.scaled = spacing_rows(scenario) >= WORKING_SET_MIN_ROWS if scaled is None else scaled
        if self.scaled:
            self.working_margin = WORKING_MARGIN * scenario.step_length
            self.exact_derivatives = True

    def anchor(self, x: np.ndarray) -> CellAnchor:
        """The round's anchor at ``x``: its cells' value and the pairs the spread watches.

        The value is the visited cells' count without a value map; the pairs are those whose
        :func:`~pareto_rovers.solvers.cell_spread.cell_spread` the round follows.
        """
        tr = simulate(self.scenario, self.layout.as_batch(x))
        value = objectives(self.scenario, tr, margin=False).cell_value[0]
        return cell_anchor(self.scenario, tr, float(value))

    def working_set(self, slack: np.ndarray) -> np.ndarray:
        """Per follower and spacing kind: the tightest time step, and the near-binding minima.

        A near-binding minimum is a local minimum of the slack along time that is below the
        margin. Spacing constraints of neighbouring time steps are nearly the same constraint (rows
        SLSQP's least-squares subproblem would carry twice for nothing); the minima along
        time stand for them, and a constraint that later gets tighter joins on its own.
        """
        s = self.scenario
        n = spacing_rows(s)
        S = slack[:n].reshape(-1, s.steps, s.n_followers)  # (kind, t, follower), time-major
        lower = np.concatenate([np.full_like(S[:, :1], np.inf), S[:, :-1]], axis=1)
        upper = np.concatenate([S[:, 1:], np.full_like(S[:, :1], np.inf)], axis=1)
        local = (S <= lower) & (S <= upper) & (S < self.working_margin)
        tightest = np.zeros_like(local)
        k, i = np.meshgrid(np.arange(S.shape[0]), np.arange(S.shape[2]), indexing="ij")
        tightest[k, S.argmin(axis=1), i] = True
        # the few other rows (symmetric diagonals) are always shown
        return np.concatenate([np.flatnonzero(local | tightest), np.arange(n, len(slack))])

    def values(self, X: np.ndarray, anchor: CellAnchor | None = None) -> SearchValues:  # noqa: D102
        s = self.scenario
        X = self.layout.as_batch(X)
        tr = simulate(s, X)
        c = constraints(s, tr, X)
        area, f2 = bounding_area(tr), consensus_error(tr)
        if anchor is None:  # exact values; smooth ones as a round starting at row 0 sees them
            ob = objectives(s, tr, margin=False)
            F = self.senses.minimized_columns(ob.f1, f2)
            base = cell_anchor(s, simulate(s, X[:1]), float(ob.cell_value[0]))
            F_smooth = self.senses.minimized_columns(area * self._smooth_cells(tr, base), f2)
            F_smooth[0] = F[0]
        else:  # one round of the cell-count continuation: f1 = area * (N0 + S - S0), smooth;
            # the exact cell count is not needed
            F = F_smooth = self.senses.minimized_columns(area * self._smooth_cells(tr, anchor), f2)
        target = tr.end(s.leader) - s.target_array
        # rows that sum to one by construction are no constraint (and a zero row of the
        # equality Jacobian would make SLSQP's subproblem singular)
        eq = target if self.layout.rows_by_construction else np.concatenate([c.H, target], axis=1)
        ineq = -c.G[:, 2:] - SPACING_MARGIN
        return SearchValues(
            F=F, F_smooth=F_smooth, eq=eq, ineq=ineq, state=tr if tr.n == 1 else None
        )

    def derivatives(
        self, x: np.ndarray, anchor: CellAnchor, active: np.ndarray | None, state: Any = None
    ) -> SearchDerivatives:
        """Exact derivatives at one design (the scaled form).

        Of the smooth minimized objectives (f1 with the round's anchor), the equalities,
        and the inequality columns ``active`` (all when ``None``) of :meth:`values`.
        """
        s = self.scenario
        tg = tangents(s, np.asarray(x, float), state)
        cells = self._smooth_cells(tg.trajectory, anchor)[0]
        area = bounding_area(tg.trajectory)[0]
        df1 = cells * area_gradient(tg) + area * cell_spread_gradient(s, tg, anchor)
        dF = self.senses.minimized(np.stack([df1, consensus_error_gradient(tg)], axis=1)).T
        L = s.leader
        d_target = np.stack([tg.dx[-1, L], tg.dy[-1, L]])
        if self.layout.rows_by_construction:
            deq = d_target
        else:
            deq = np.vstack([row_sum_jacobian(s), d_target])
        n_ineq = spacing_rows(s) + (2 * s.n_followers if s.symmetric_weights else 0)
        cols = np.arange(n_ineq) if active is None else np.asarray(active, dtype=np.int64)
        return SearchDerivatives(F=dF, eq=deq, ineq=-constraint_jacobian(s, tg, 2 + cols))

    def _smooth_cells(self, tr, anchor: CellAnchor) -> np.ndarray:
        """``(n,)`` the round's smooth cell value ``N0 + S(x) - S(x0)``."""
        return anchor.value + (cell_spread(self.scenario, tr, anchor) - anchor.spread)

    def polish(self, x: np.ndarray) -> np.ndarray:  # noqa: D102
        x = np.clip(x, self.lower, self.upper)
        return close_leader_path(self.scenario, repair_weights(self.scenario, x))

    def exact(self, X):  # noqa: D102
        ev = evaluate_designs(self.scenario, X, margin=False)
        return ev.f1, ev.f2, ev.feasible

    def initial_guess(self, rng: np.random.Generator) -> np.ndarray:
        """The paper's guess (equal weights, headings 0), headings dithered by N(0, 0.01)."""
        nb = self.scenario.neighbours[: self.scenario.n_followers]
        W = nb / nb.sum(axis=1, keepdims=True)
        x = self.layout.encode(W, 0.01 * rng.standard_normal(self.layout.n_headings))
        return repair_weights(self.scenario, x)

    def random_starts(self, n: int, rng: np.random.Generator) -> np.ndarray:
        """Random weights (projected) and a wandering leader path closed on the target.

        Headings are the target bearing plus a random walk whose step scale is drawn per
        start (uniform in ``[0.05, 0.6]``, times ``sqrt(30 / k)`` for ``k > 30`` heading
        variables); :func:`close_leader_path` then makes each path end on the target.
        """
        s = self.scenario
        X = rng.uniform(self.lower, self.upper, size=(n, self.n_var))
        bearing = np.arctan2(*(s.target_array - s.start_array[s.leader]))
        k = self.layout.n_headings
        # a walk's spread grows with the square root of its length: beyond the paper's 30
        # steps its steps shrink, so that long paths start as smooth as the paper's do
        scale = rng.uniform(0.05, 0.6, size=(n, 1)) * np.sqrt(min(1.0, WALK_STEPS / k))
        walk = np.cumsum(scale * rng.standard_normal((n, k)), axis=1)
        X[:, self.layout.n_weights :] = np.clip(bearing + walk, -np.pi, np.pi)
        return close_leader_path(s, repair_weights(s, X))

    def population_starts(self, n: int, rng: np.random.Generator) -> np.ndarray:
        """Random starts; where some follower does not hear the leader, pulled leader-ward.

        On such a topology the leader's heading reaches the far followers only through
        others, and random weights leave them so far behind that no random start keeps the
        spacing limits (none of 100 on ``configs/swarm16.toml``). There each start's weights
        move a share ``u ~ U(LEADER_WARD_PULL)`` of the way to
        :func:`~pareto_rovers.model.topology.leader_ward_weights`, then are projected onto
        the bounds; the paths are the random starts' own.
        """
        X = self.random_starts(n, rng)
        s = self.scenario
        W = None if s.fixed_weights is not None or s.symmetric_weights else self._leader_ward
        if W is None or not n:
            return X
        u = rng.uniform(*LEADER_WARD_PULL, size=(n, 1, 1))
        mixed = (1.0 - u) * self.layout.weights(X) + u * W[None]
        X = self.layout.encode(mixed, self.layout.headings(X))
        return close_leader_path(s, repair_weights(s, X))

    def describe(self, x: np.ndarray) -> dict[str, Any]:
        """Weights, headings, target error and smallest spacing slack of ``x``."""
        ev = evaluate_designs(self.scenario, x)
        end = ev.trajectory.end(self.scenario.leader)[0]
        return {
            "weights": self.layout.weights(x)[0],
            "headings": self.layout.headings(x)[0],
            "target_error": float(np.max(np.abs(end - self.scenario.target_array))),
            "spacing_slack": float(np.min(-ev.constraints.G[0, 2:])),
            "n_cells": int(ev.objectives.n_cells[0]),
            "area": float(ev.objectives.area[0]),
        }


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


def search_model(target: Scenario | Problem | SearchModel, name: str | None = None) -> SearchModel:
    """The search model of a scenario, a pymoo problem, or a model passed through.

    A :class:`~pareto_rovers.model.problem.RoverProblem` is recognised and treated as its
    scenario; a scenario with a ``[robust]`` table gets a
    :class:`~pareto_rovers.solvers.robust_search.RobustSearchModel`.
    """
    if isinstance(target, SearchModel):
        return target
    if isinstance(target, Scenario) and target.robust is not None:
        from .robust_search import RobustSearchModel  # it builds on this module

        return RobustSearchModel(target)
    if isinstance(target, Scenario):
        return RoverSearchModel(target)
    if isinstance(target, RoverProblem):
        return RoverSearchModel(target.scenario)
    if isinstance(target, Problem):
        return PymooSearchModel(target, name=name)
    raise TypeError(f"cannot optimize a {type(target).__name__}: need a Scenario or pymoo Problem")
