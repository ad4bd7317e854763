"""Constraints of the mission as pymoo conventions: ``G <= 0`` inequalities, ``H == 0`` rows."""

from __future__ import annotations

import dataclasses

import numpy as np

from .design import DesignLayout
from .scenario import Scenario
from .swarm import Trajectory

__all__ = ["Constraints", "constraints", "constraint_names", "spacing_rows", "ROW_SUM_TOL"]

#: Largest ``|sum_j w_ij - 1|`` a feasible design may have.
ROW_SUM_TOL = 1e-9


@dataclasses.dataclass(frozen=True)
class Constraints:
    """Constraint values of a batch of designs.

    Attributes
    ----------
    G : numpy.ndarray
        ``(n, n_ieq)`` inequalities, feasible when ``<= 0``; columns named by
        :func:`constraint_names`.
    H : numpy.ndarray
        ``(n, m-1)`` row sums minus one, feasible when ``|H| <= ROW_SUM_TOL``.
    bounds_ok : numpy.ndarray
        ``(n,)`` bool, every weight within ``[weight_min, weight_max]`` and every heading
        within ``[-pi, pi]``.
    """

    G: np.ndarray
    H: np.ndarray
    bounds_ok: np.ndarray

    @property
    def feasible(self) -> np.ndarray:
        """``(n,)`` bool: every constraint holds (the toolkit's one feasibility rule)."""
        return (
            np.all(self.G <= 0, axis=1)
            & np.all(np.abs(self.H) <= ROW_SUM_TOL, axis=1)
            & self.bounds_ok
        )

    @property
    def violation(self) -> np.ndarray:
        """``(n,)`` total violation: sum of positive ``G``, ``|H|`` beyond its tolerance."""
        g = np.clip(self.G, 0, None).sum(axis=1)
        h = np.clip(np.abs(self.H) - ROW_SUM_TOL, 0, None).sum(axis=1)
        return g + h


def constraint_names(scenario: Scenario) -> tuple[str, ...]:
    """Names of the ``G`` columns, in order.

    ``target_x``, ``target_y``; then for every ``t = 1 .. T`` and follower ``i``:
    ``min_spacing_t<t>_a<i>`` (Euclidean) or ``min_spacing_x_t<t>_a<i>`` and
    ``min_spacing_y_t<t>_a<i>`` (``spacing_norm = "axis"``); then ``max_spacing_x_t<t>_a<i>``
    and ``max_spacing_y_t<t>_a<i>``. The spacing blocks are each ordered time-major. With
    ``symmetric_weights``, last: ``diagonal_min_a<i>`` and ``diagonal_max_a<i>`` for every
    follower (its derived diagonal weight within ``[weight_min, weight_max]``).
    """
    T, f = scenario.steps, scenario.n_followers
    ta = [(t, i) for t in range(1, T + 1) for i in range(f)]
    names = ["target_x", "target_y"]
    if scenario.spacing_norm == "euclidean":
        names += [f"min_spacing_t{t}_a{i}" for t, i in ta]
    else:
        names += [f"min_spacing_x_t{t}_a{i}" for t, i in ta]
        names += [f"min_spacing_y_t{t}_a{i}" for t, i in ta]
    names += [f"max_spacing_x_t{t}_a{i}" for t, i in ta]
    names += [f"max_spacing_y_t{t}_a{i}" for t, i in ta]
    if scenario.symmetric_weights:
        names += [f"diagonal_{b}_a{i}" for b in ("min", "max") for i in range(f)]
    return tuple(names)


def spacing_rows(scenario: Scenario) -> int:
    """How many of the ``G`` columns (after the two target ones) are spacing constraints."""
    blocks = 3 if scenario.spacing_norm == "euclidean" else 4
    return blocks * scenario.steps * scenario.n_followers


def constraints(scenario: Scenario, trajectory: Trajectory, X: np.ndarray) -> Constraints:
    """Evaluate every constraint.

    Parameters
    ----------
    scenario : Scenario
        The mission.
    trajectory : Trajectory
        ``simulate(scenario, X)``.
    X : numpy.ndarray
        The designs (for the weight rows and bounds).

    Returns
    -------
    Constraints
    """
    layout = DesignLayout(scenario)
    X = layout.as_batch(X)
    tr, L = trajectory, scenario.leader
    tx, ty = scenario.target
    tol = scenario.target_tol
    k = scenario.steps * L
    dx = (tr.x[1:, :L] - tr.x[1:, L, None]).reshape(k, tr.n)  # (T (m-1), n), time-major
    dy = (tr.y[1:, :L] - tr.y[1:, L, None]).reshape(k, tr.n)
    n_spacing = spacing_rows(scenario)
    n_diag = 2 * L if scenario.symmetric_weights else 0
    # built constraint-major (contiguous per row); G is its transpose, a view
    Gt = np.empty((2 + n_spacing + n_diag, tr.n))
    np.subtract(np.abs(tr.x[-1, L] - tx), tol, out=Gt[0])
    np.subtract(np.abs(tr.y[-1, L] - ty), tol, out=Gt[1])
    rows = iter(range(2, 2 + n_spacing + 1, k))
    adx, ady = np.abs(dx), np.abs(dy)
    if scenario.spacing_norm == "euclidean":
        r = next(rows)
        np.subtract(scenario.min_spacing, np.sqrt(dx * dx + dy * dy), out=Gt[r : r + k])
    else:
        for a in (adx, ady):
            r = next(rows)
            np.subtract(scenario.min_spacing, a, out=Gt[r : r + k])
    for a in (adx, ady):
        r = next(rows)
        np.subtract(a, scenario.max_spacing, out=Gt[r : r + k])
    if n_diag:
        diag = np.diagonal(tr.weights[:, :, :L], axis1=1, axis2=2).T  # (m-1, n)
        r = 2 + n_spacing
        np.subtract(scenario.weight_min, diag, out=Gt[r : r + L])
        np.subtract(diag, scenario.weight_max, out=Gt[r + L : r + 2 * L])
    G = Gt.T
    H = tr.weights.sum(axis=2) - 1.0
    bounds_ok = np.all((X >= layout.lower) & (X <= layout.upper), axis=1)
    return Constraints(G=G, H=H, bounds_ok=bounds_ok)
