"""Constraints of the mission as pymoo conventions: ``G <= 0`` inequalities, ``H == 0`` rows."""

from __future__ import annotations

import dataclasses

import numpy as np

from .design import DesignLayout
from .scenario import Scenario
from .swarm import Tangents, Trajectory

__all__ = [
    "Constraints",
    "constraints",
    "constraint_names",
    "constraint_jacobian",
    "row_sum_jacobian",
    "spacing_rows",
    "ROW_SUM_TOL",
]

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
        # along contiguous rows (G is a constraint-major transpose): bits independent of batch
        g = np.ascontiguousarray(np.clip(self.G, 0, None)).sum(axis=1)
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


def constraints(
    scenario: Scenario, trajectory: Trajectory, X: np.ndarray, *, out: np.ndarray | None = None
) -> Constraints:
    """Evaluate every constraint.

    Parameters
    ----------
    scenario : Scenario
        The mission.
    trajectory : Trajectory
        ``simulate(scenario, X)``.
    X : numpy.ndarray
        The designs (for the weight rows and bounds).
    out : numpy.ndarray, optional
        ``(n_constraints, n)`` float64 array to write ``G`` into, constraint-major (``G`` is then
        ``out.T``, a view); a fresh one by default.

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
    shape = (2 + n_spacing + n_diag, tr.n)
    Gt = np.empty(shape) if out is None else out
    if Gt.shape != shape or Gt.dtype != np.float64:
        raise ValueError(f"out must be float64 of shape {shape}, got {Gt.dtype} {Gt.shape}")
    np.subtract(np.abs(tr.x[-1, L] - tx), tol, out=Gt[0])
    np.subtract(np.abs(tr.y[-1, L] - ty), tol, out=Gt[1])
    # row blocks of k: [min spacing (one euclidean block, or x then y)], |dx| - max, |dy| - max
    if scenario.spacing_norm == "euclidean":
        g = Gt[2 : 2 + k]  # min - sqrt(dx dx + dy dy), in place
        np.multiply(dx, dx, out=g)
        g += dy * dy
        np.sqrt(g, out=g)
        np.subtract(scenario.min_spacing, g, out=g)
        lower, upper = (None, None), (2 + k, 2 + 2 * k)
    else:
        lower, upper = (2, 2 + k), (2 + 2 * k, 2 + 3 * k)
    for d, lo, up in zip((dx, dy), lower, upper, strict=True):
        g = Gt[up : up + k]
        np.abs(d, out=g)  # |d| computed once, in place (the same bits as separate arrays)
        if lo is not None:
            np.subtract(scenario.min_spacing, g, out=Gt[lo : lo + k])
        g -= scenario.max_spacing
    if n_diag:
        diag = np.diagonal(tr.weights[:, :, :L], axis1=1, axis2=2).T  # (m-1, n)
        r = 2 + n_spacing
        np.subtract(scenario.weight_min, diag, out=Gt[r : r + L])
        np.subtract(diag, scenario.weight_max, out=Gt[r + L : r + 2 * L])
    G = Gt.T
    H = tr.weights.sum(axis=2) - 1.0
    bounds_ok = np.all((X >= layout.lower) & (X <= layout.upper), axis=1)
    return Constraints(G=G, H=H, bounds_ok=bounds_ok)


def constraint_jacobian(scenario: Scenario, tg: Tangents, columns: np.ndarray) -> np.ndarray:
    """``(len(columns), n_var)``: derivatives of some ``G`` columns of one design.

    ``columns`` index ``G`` as :func:`constraint_names` orders it. ``abs`` and the Euclidean
    distance are differentiated where they are smooth (a subgradient at 0).
    """
    L, T, f = scenario.leader, scenario.steps, scenario.n_followers
    tr = tg.trajectory
    columns = np.asarray(columns, dtype=np.int64)
    out = np.zeros((len(columns), tg.dx.shape[2]))
    n_spacing = spacing_rows(scenario)
    euclid = scenario.spacing_norm == "euclidean"
    # the target: |X_L(T) - x*| - tol
    for c, (p, dp, goal) in enumerate(
        ((tr.x, tg.dx, scenario.target[0]), (tr.y, tg.dy, scenario.target[1]))
    ):
        hit = columns == c
        out[hit] = np.sign(p[-1, L, 0] - goal) * dp[-1, L]
    spacing = (columns >= 2) & (columns < 2 + n_spacing)
    if spacing.any():
        r = columns[spacing] - 2
        block, rest = np.divmod(r, T * f)
        t, i = np.divmod(rest, f)
        t = t + 1
        dx = tr.x[t, i, 0] - tr.x[t, L, 0]
        dy = tr.y[t, i, 0] - tr.y[t, L, 0]
        ddx = tg.dx[t, i] - tg.dx[t, L]
        ddy = tg.dy[t, i] - tg.dy[t, L]
        kinds = ["min", "max_x", "max_y"] if euclid else ["min_x", "min_y", "max_x", "max_y"]
        rows = np.zeros((len(r), out.shape[1]))
        for b, kind in enumerate(kinds):
            k = block == b
            if kind == "min":  # min_spacing - hypot(dx, dy)
                dist = np.hypot(dx[k], dy[k])
                with np.errstate(invalid="ignore", divide="ignore"):
                    u = np.where(dist > 0, 1.0 / dist, 0.0)
                rows[k] = -(dx[k] * u)[:, None] * ddx[k] - (dy[k] * u)[:, None] * ddy[k]
            elif kind.startswith("min"):  # min_spacing - |d|
                d, dd = (dx, ddx) if kind == "min_x" else (dy, ddy)
                rows[k] = -np.sign(d[k])[:, None] * dd[k]
            else:  # |d| - max_spacing
                d, dd = (dx, ddx) if kind == "max_x" else (dy, ddy)
                rows[k] = np.sign(d[k])[:, None] * dd[k]
        out[spacing] = rows
    diagonal = columns >= 2 + n_spacing
    if diagonal.any():
        layout = DesignLayout(scenario)
        dW = _weight_derivatives(layout)  # (f, m, n_var)
        d = columns[diagonal] - 2 - n_spacing
        i = d % f
        sign = np.where(d < f, -1.0, 1.0)  # min: weight_min - w_ii; max: w_ii - weight_max
        out[diagonal] = sign[:, None] * dW[i, i]
    return out


def row_sum_jacobian(scenario: Scenario) -> np.ndarray:
    """``(m-1, n_var)``: derivatives of the row sums ``H`` (constant: ``H`` is affine)."""
    return _weight_derivatives(DesignLayout(scenario)).sum(axis=1)


def _weight_derivatives(layout: DesignLayout) -> np.ndarray:
    """``(m-1, m, n_var)``: ``d W[i, j] / d x_v`` (constant)."""
    s = layout.scenario
    out = np.zeros((s.n_followers, s.n_agents, layout.n_var))
    var, row, col, coef = layout.weight_jacobian()
    np.add.at(out, (row, col, var), coef)
    return out
