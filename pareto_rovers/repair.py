"""Repairs that make the row constraints hold by construction (pymoo ``Repair`` operators)."""

from __future__ import annotations

import numpy as np
from pymoo.core.repair import Repair

from .design import DesignLayout
from .scenario import Scenario

__all__ = ["project_capped_simplex", "repair_weights", "WeightRepair"]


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
    return np.where(free, W + adjust[:, None], W)


def repair_weights(scenario: Scenario, X: np.ndarray) -> np.ndarray:
    """Return a copy of ``X`` whose every follower row is projected onto its feasible set.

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
