"""Repairs that make the row constraints hold by construction (pymoo ``Repair`` operators)."""

from __future__ import annotations

import numpy as np
from pymoo.core.repair import Repair

from .design import DesignLayout
from .scenario import Scenario
from .scenario_rules import symmetric_centre

__all__ = [
    "project_capped_simplex",
    "repair_weights",
    "bend_leader_path",
    "close_leader_path",
    "WeightRepair",
    "RoverRepair",
]


def project_capped_simplex(V: np.ndarray, lower: float, upper: float) -> np.ndarray:
    """Euclidean projection of each row onto ``{lower <= w <= upper, sum(w) = 1}``.

    The projection is ``clip(v - tau, lower, upper)`` with the ``tau`` that makes the row sum
    to one; ``tau`` is found exactly on the piecewise-linear sum between its breakpoints, and
    the last rounding residue is spread over the entries strictly inside the bounds.

    Parameters
    ----------
    V : numpy.ndarray
        ``(n, k)`` rows; needs ``k * lower <= 1 <= k * upper``.
    lower, upper : float
        The bounds.

    Returns
    -------
    numpy.ndarray
        ``(n, k)`` projected rows.
    """
    V = np.asarray(V, dtype=float)
    n, k = V.shape
    if not k * lower <= 1.0 <= k * upper:
        raise ValueError(f"no row of {k} weights in [{lower}, {upper}] sums to 1")
    B = np.sort(np.concatenate([V - upper, V - lower], axis=1), axis=1)  # (n, 2k)
    g = np.clip(V[:, None, :] - B[:, :, None], lower, upper).sum(axis=2)  # nonincreasing
    j = np.clip(np.sum(g >= 1.0, axis=1) - 1, 0, 2 * k - 2)
    r = np.arange(n)
    b0, b1, g0, g1 = B[r, j], B[r, j + 1], g[r, j], g[r, j + 1]
    drop = g0 - g1
    with np.errstate(divide="ignore", invalid="ignore"):
        tau = np.where(drop > 0, b0 + (g0 - 1.0) * (b1 - b0) / drop, b0)
    W = np.clip(V - tau[:, None], lower, upper)
    free = (W > lower) & (W < upper)
    nfree = free.sum(axis=1)
    resid = 1.0 - W.sum(axis=1)
    adjust = np.where(nfree > 0, resid / np.maximum(nfree, 1), 0.0)
    # the residue is a few ulps; clipping again keeps a corner solution inside the box
    return np.clip(np.where(free, W + adjust[:, None], W), lower, upper)


def repair_weights(scenario: Scenario, X: np.ndarray) -> np.ndarray:
    """Return a copy of ``X`` whose weights make every follower row feasible.

    Free weights: each row projected onto ``{weight_min <= w <= weight_max, sum = 1}``.
    Symmetric weights (rows sum to one by construction; the derived diagonals must stay
    within the bounds): the variables clipped to the bounds, then moved towards the centre
    point (every variable :func:`~pareto_rovers.model.scenario_rules.symmetric_centre`)
    just as far as keeps every diagonal within the bounds. Fixed weights: nothing to repair.

    Parameters
    ----------
    scenario : Scenario
        Supplies the layout and weight bounds.
    X : numpy.ndarray
        ``(n, n_var)`` designs (or one ``(n_var,)`` vector).

    Returns
    -------
    numpy.ndarray
        Same shape as ``X``; headings untouched.
    """
    layout = DesignLayout(scenario)
    single = np.ndim(X) == 1
    out = layout.as_batch(X).copy()
    for sl in layout.row_slices:
        out[:, sl] = project_capped_simplex(out[:, sl], scenario.weight_min, scenario.weight_max)
    if scenario.symmetric_weights:
        out[:, : layout.n_weights] = _towards_centre(scenario, layout, out[:, : layout.n_weights])
    return out[0] if single else out


#: A symmetric repair stops this fraction short of a diagonal's bound (rounding room).
_DIAGONAL_ROOM = 1e-12


def _towards_centre(scenario: Scenario, layout: DesignLayout, V: np.ndarray) -> np.ndarray:
    """Symmetric weight variables ``V`` (``(n, k)``) moved into the feasible set."""
    lo, hi = scenario.weight_min, scenario.weight_max
    c = symmetric_centre(scenario.neighbours, lo, hi)
    V = np.clip(V, lo, hi)
    rows, cols = layout.weight_index
    f = scenario.n_followers
    # each row's off-diagonal sum, minus the centre's: the diagonal is 1 - k c - s * excess
    excess = np.zeros((V.shape[0], f))
    for v, (i, j) in enumerate(zip(rows, cols, strict=True)):
        excess[:, i] += V[:, v] - c
        if j < f:
            excess[:, j] += V[:, v] - c
    k = scenario.neighbours[:f].sum(axis=1) - 1
    diag_c = 1.0 - k * c
    room = np.where(excess > 0, diag_c - lo, hi - diag_c) * (1 - _DIAGONAL_ROOM)
    with np.errstate(divide="ignore", invalid="ignore"):
        limit = np.where(excess != 0, room / np.abs(excess), np.inf)
    s = np.minimum(1.0, limit.min(axis=1, initial=np.inf))[:, None]
    return np.where(s >= 1.0, V, c + s * (V - c))


#: A path ending this close to the target (per axis) is left as it is.
ON_TARGET = 1e-12


def _wrap(a: np.ndarray) -> np.ndarray:
    """Angles wrapped to ``[-pi, pi)``."""
    return (a + np.pi) % (2 * np.pi) - np.pi


#: Newton steps of :func:`bend_leader_path`.
BEND_ITERATIONS = 12


def bend_leader_path(scenario: Scenario, X: np.ndarray) -> np.ndarray:
    """Turn and bend each leader path smoothly towards the target (not exactly onto it).

    Adds ``c0 + c1 (t / (k - 1) - 1/2)`` to the ``k`` heading variables, a rotation and a
    uniform change of curvature, with ``(c0, c1)`` from a few damped Newton steps on the
    path's end point. Where the steps do not bring the end closer the path is left as it was.
    The change is spread over the whole path, so a smooth path stays smooth;
    :func:`close_leader_path` (``smooth=True``) then removes what is left exactly.
    """
    layout = DesignLayout(scenario)
    single = np.ndim(X) == 1
    out = layout.as_batch(X).copy()
    k, a = layout.n_headings, scenario.step_length
    if k < 2:
        return out[0] if single else out
    start = scenario.start_array[scenario.leader]
    target = start + (scenario.target_array - start) * (k / scenario.steps)
    h0 = out[:, layout.n_weights :]
    U = np.stack([np.ones(k), np.arange(k) / (k - 1) - 0.5])  # (2, k)

    def residual(h):
        end = start + a * np.stack([np.sin(h).sum(axis=1), np.cos(h).sum(axis=1)], axis=1)
        return target - end  # (n, 2)

    c = np.zeros((len(out), 2))
    r0 = residual(h0)
    for _ in range(BEND_ITERATIONS):
        h = h0 + c @ U
        r = residual(h)
        # d end / d c_j = a * (sum cos(h) u_j, -sum sin(h) u_j)
        J = a * np.stack([np.cos(h) @ U.T, -np.sin(h) @ U.T], axis=1)  # (n, 2, 2)
        det = J[:, 0, 0] * J[:, 1, 1] - J[:, 0, 1] * J[:, 1, 0]
        ok = np.abs(det) > 1e-12
        safe = np.where(ok, det, 1.0)
        dc = np.stack(
            [
                (J[:, 1, 1] * r[:, 0] - J[:, 0, 1] * r[:, 1]) / safe,
                (-J[:, 1, 0] * r[:, 0] + J[:, 0, 0] * r[:, 1]) / safe,
            ],
            axis=1,
        )
        step = np.minimum(1.0, 0.5 / np.maximum(np.abs(dc).max(axis=1), 1e-300))  # damped
        c = c + np.where(ok[:, None], step[:, None] * dc, 0.0)
    w = layout.n_weights
    h = np.clip(h0 + c @ U, layout.lower[w:], layout.upper[w:])
    better = np.hypot(*residual(h).T) < np.hypot(*r0.T)
    out[:, w:] = np.where(better[:, None], h, h0)
    return out[0] if single else out


def close_leader_path(scenario: Scenario, X: np.ndarray, smooth: bool = False) -> np.ndarray:
    """Re-plan the end of each leader path so that it ends exactly on the target.

    Two unit steps of length ``alpha`` sum to any residual ``r`` with ``|r| <= 2 alpha``: their
    headings are ``phi +- delta`` with ``phi`` the heading of ``r`` and
    ``cos(delta) = |r| / (2 alpha)``. For each design the smallest ``k >= 2`` whose residual
    from position ``T - k`` is within ``k * alpha`` is used: headings ``T-k+1 .. T-2`` point
    straight at the target, the last two close the path in closed form (of the two mirror
    solutions, the one nearer the old last two headings). A path that already ends on the
    target keeps its headings up to rounding. Weights are untouched.

    Parameters
    ----------
    scenario : Scenario
        Supplies start, target and step length (its validation guarantees ``k = T`` works).
    X : numpy.ndarray
        ``(n, n_var)`` designs or one ``(n_var,)`` vector.
    smooth : bool
        First :func:`bend_leader_path` (the whole path turned and bent towards the target),
        so that the closing steps are small and a smooth path stays smooth; the
        evolutionary methods' repair does this.

    Returns
    -------
    numpy.ndarray
        Same shape as ``X``.
    """
    layout = DesignLayout(scenario)
    single = np.ndim(X) == 1
    out = layout.as_batch(X).copy()
    if smooth:
        out = bend_leader_path(scenario, out)
    # a periodic path repeats its P-step pattern q = T / P times: it ends on the target
    # exactly when the pattern alone ends on start + (target - start) / q
    T, a = layout.n_headings, scenario.step_length
    start_point = scenario.start_array[scenario.leader]
    target = start_point + (scenario.target_array - start_point) * (T / scenario.steps)
    n = out.shape[0]
    h = out[:, layout.n_weights :]
    step = a * np.stack([np.sin(h), np.cos(h)], axis=-1)
    start = np.broadcast_to(start_point, (n, 1, 2))
    P = np.cumsum(np.concatenate([start, step], axis=1), axis=1)  # (n, T+1, 2)
    ks = np.arange(2, T + 1)
    R = target - P[:, T - ks]  # residual from position T-k, (n, T-1, 2)
    dist = np.hypot(R[..., 0], R[..., 1])
    reach = dist <= ks * a * (1 + 1e-12)
    reach[:, -1] = True  # k = T: guaranteed by the scenario's reachability rule
    ki = np.argmax(reach, axis=1)
    k = ks[ki]
    r, d = R[np.arange(n), ki], dist[np.arange(n), ki]
    phi = np.arctan2(r[:, 0], r[:, 1])
    rem = np.clip(d - (k - 2) * a, 0.0, 2 * a)
    delta = np.arccos(rem / (2 * a))
    t = np.arange(1, T + 1)[None, :]
    straight = (t > T - k[:, None]) & (t <= T - 2)
    h_new = np.where(straight, phi[:, None], h)
    old = h[:, -2:]
    cand = [np.stack([phi + s * delta, phi - s * delta], axis=1) for s in (1.0, -1.0)]
    cost = [np.abs(_wrap(c - old)).sum(axis=1) for c in cand]
    last2 = np.where((cost[0] <= cost[1])[:, None], cand[0], cand[1])
    h_new[:, -2:] = _wrap(last2)
    # keep the old headings where the re-planned ones are the same angle (avoids -pi/pi flips)
    same = np.abs(_wrap(h_new - h)) == 0
    # and keep paths that already end on the target: arccos is ill-conditioned near 2 alpha
    there = np.all(np.abs(P[:, T] - target) <= ON_TARGET, axis=1)
    out[:, layout.n_weights :] = np.where(same | there[:, None], h, h_new)
    return out[0] if single else out


class WeightRepair(Repair):
    """pymoo repair: project each weight row onto ``{weight_min <= w <= weight_max, sum = 1}``.

    Parameters
    ----------
    scenario : Scenario
        The mission whose rows are repaired.
    """

    def __init__(self, scenario: Scenario) -> None:
        super().__init__()
        self.scenario = scenario

    def _do(self, problem, X, **kwargs):  # noqa: D102 - pymoo hook
        return repair_weights(self.scenario, X)


class RoverRepair(Repair):
    """pymoo repair that makes rows and target hold by construction.

    Projects every weight row (:func:`repair_weights`), then closes the leader's path on the
    target (:func:`close_leader_path`). Spacing is left to the constraints.

    Parameters
    ----------
    scenario : Scenario
        The mission whose designs are repaired.
    smooth : bool
        Close paths smoothly (``close_leader_path(..., smooth=True)``): the whole path is
        turned and bent towards the target before its last steps close it.
    """

    def __init__(self, scenario: Scenario, smooth: bool = False) -> None:
        super().__init__()
        self.scenario = scenario
        self.smooth = bool(smooth)

    def _do(self, problem, X, **kwargs):  # noqa: D102 - pymoo hook
        X = repair_weights(self.scenario, X)
        return close_leader_path(self.scenario, X, smooth=self.smooth)
