"""The mission as the solvers see it: :class:`RoverSearchModel`.

Within an SLSQP round f1 is the area times the round's cell count plus the change of the
smooth cell spread (:mod:`~pareto_rovers.solvers.cell_spread`); the target is an equality; at
many spacing constraints the scaled form shows SLSQP a working set with exact derivatives.
Random starts and an evolutionary run's initial population are drawn here too.
"""

from __future__ import annotations

from typing import Any

import numpy as np

from ..model import kernel
from ..model.batch_values import aggregates, batch_values
from ..model.constraints import (
    Constraints,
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
from ..model.problem import evaluate_designs
from ..model.repair import close_leader_path, repair_weights
from ..model.scenario import Scenario
from ..model.swarm import simulate, tangents
from ..model.topology import leader_ward_weights
from ..senses import ROVER_SENSES
from .cell_spread import CellAnchor, cell_anchor, cell_spread, cell_spread_gradient
from .search import SearchDerivatives, SearchModel, SearchValues

__all__ = ["RoverSearchModel", "SPACING_MARGIN", "LEADER_WARD_PULL"]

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
        kernel.warm()  # the compiled code loaded now, before a method starts its clock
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

    def exact(self, X):
        """Exact ``(f1, f2, feasible)`` of a batch: the fused kernel, no trajectories kept.

        The bits of :func:`~pareto_rovers.model.problem.evaluate_designs`; the spacing
        constraints are aggregated per family where the MOEAs see them so (the same
        feasibility decision, bounded memory).
        """
        s = self.scenario
        X = self.layout.as_batch(X)
        v = batch_values(s, X, aggregate=aggregates(s))
        ok = np.all((X >= self.lower) & (X <= self.upper), axis=1)
        return v.f1, v.f2, Constraints(G=v.G, H=v.H, bounds_ok=ok).feasible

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
