"""A smooth stand-in for f1's visited cells, for the gradient solvers' cell-count rounds.

f1 is ``area * N_cells`` and ``N_cells`` is piecewise constant, so each SLSQP round holds
``N_cells`` at ``N0``, its value where the round starts (see
:class:`~pareto_rovers.solvers.rover_search.RoverSearchModel`). Held fixed alone, it would hide
that straightening the paths and bunching the rovers loses cells.

The **cell spread** ``S`` counts the positions (every agent, ``t = 0 .. T``, in cell units) with
each one shared among its near neighbours::

    S = sum_p w_p / (1 + sum_{q != p} k(p, q)),   k(p, q) = b(dx) b(dy),   b(u) = (1 - u**2)**2

for ``|u| < 1`` (``b = 0`` beyond), ``w_p`` the value of ``p``'s cell (1 without a value map).
An isolated position counts as one cell, two on top of each other as one between them; ``b``
has zero slope at 0 and at +-1, so ``S`` is continuously differentiable. A round then optimizes
``area * (N0 + S(x) - S(x0))``: the exact f1 where the round starts, and the derivative of how
the positions spread. Only the pairs within :data:`RADIUS` cells in both coordinates at the
round's start are watched (a k-d tree finds them), so the cost grows with the positions, not
their square; the next round looks again.
"""

from __future__ import annotations

import dataclasses

import numpy as np
import scipy.sparse
from scipy.spatial import cKDTree

from ..model.kernel import spread_batch, threads_for
from ..model.scenario import Scenario
from ..model.swarm import Tangents, Trajectory

__all__ = ["RADIUS", "CellAnchor", "cell_anchor", "cell_spread", "cell_spread_gradient"]

#: Pairs at most this many cells apart (in both coordinates) where a round starts are watched.
#: The kernel reaches one cell; the margin lets positions move a cell before a pair is missed.
RADIUS = 2.0


@dataclasses.dataclass(frozen=True)
class CellAnchor:
    """What one cell-count round holds: the exact cell value and the watched pairs.

    Two anchors are equal when their cell values are (the rounds stop when one repeats).

    Attributes
    ----------
    value : float
        The visited cells' value where the round starts (their count without a value map).
    spread : float
        :func:`cell_spread` there.
    pairs : numpy.ndarray
        ``(P, 2)`` watched pairs of flat position indices (``t * m + agent``).
    weights : numpy.ndarray
        ``(K,)`` each position's cell value where the round starts.
    incidence : scipy.sparse.csr_matrix
        ``(K, P)``: position ``p`` belongs to pair ``j``.
    """

    value: float
    spread: float = dataclasses.field(compare=False)
    pairs: np.ndarray = dataclasses.field(compare=False, repr=False)
    weights: np.ndarray = dataclasses.field(compare=False, repr=False)
    incidence: scipy.sparse.csr_matrix = dataclasses.field(compare=False, repr=False)


def _cells(scenario: Scenario, trajectory: Trajectory) -> tuple[np.ndarray, np.ndarray]:
    """``(K, n)`` coordinates in cell units, positions flat (``t * m + agent``)."""
    tr = trajectory
    K = tr.x.shape[0] * tr.x.shape[1]
    c = scenario.cell_size
    return tr.x.reshape(K, tr.n) / c, tr.y.reshape(K, tr.n) / c


def _bump(u: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """``b(u) = (1 - u**2)**2`` inside ``|u| < 1`` (0 outside) and its derivative."""
    v = np.clip(1.0 - u * u, 0.0, None)
    return v * v, -4.0 * u * v


def cell_anchor(scenario: Scenario, trajectory: Trajectory, value: float) -> CellAnchor:
    """The anchor of a round starting at one design (``trajectory.n == 1``).

    Parameters
    ----------
    scenario : Scenario
        The mission (``cell_size``, ``value_map``).
    trajectory : Trajectory
        The design's trajectory.
    value : float
        Its exact cell value (``Objectives.cell_value``).
    """
    xs, ys = _cells(scenario, trajectory)
    pts = np.column_stack([xs[:, 0], ys[:, 0]])
    pairs = cKDTree(pts).query_pairs(RADIUS, p=np.inf, output_type="ndarray")
    pairs = pairs[np.lexsort((pairs[:, 1], pairs[:, 0]))].astype(np.int64).reshape(-1, 2)
    K, P = len(pts), len(pairs)
    cols = np.arange(P)
    incidence = scipy.sparse.csr_matrix(
        (np.ones(2 * P), (pairs.T.ravel(), np.concatenate([cols, cols]))), shape=(K, P)
    )
    # int64 indices, the compiled spread's input (kernel.spread_batch), whatever scipy chose
    incidence.indptr = incidence.indptr.astype(np.int64)
    incidence.indices = incidence.indices.astype(np.int64)
    vm = scenario.value_map
    weights = np.ones(K) if vm is None else vm.lookup(np.floor(pts[:, 0]), np.floor(pts[:, 1]))
    anchor = CellAnchor(float(value), 0.0, pairs, weights, incidence)
    spread = float(cell_spread(scenario, trajectory, anchor)[0])
    return dataclasses.replace(anchor, spread=spread)


def _shares(scenario: Scenario, trajectory: Trajectory, anchor: CellAnchor):
    xs, ys = _cells(scenario, trajectory)
    i, j = anchor.pairs[:, 0], anchor.pairs[:, 1]
    bx, dbx = _bump(xs[i] - xs[j])
    by, dby = _bump(ys[i] - ys[j])
    crowd = 1.0 + anchor.incidence @ (bx * by)  # (K, n)
    return crowd, (bx, dbx, by, dby)


def cell_spread(scenario: Scenario, trajectory: Trajectory, anchor: CellAnchor) -> np.ndarray:
    """``(n,)`` the cell spread ``S`` of every design of a batch, on the anchor's pairs.

    Computed by :func:`~pareto_rovers.model.kernel.spread_batch` (the numbers of the numpy
    formulation in :func:`_shares`, designs in parallel).
    """
    tr = trajectory
    K = tr.x.shape[0] * tr.x.shape[1]
    inc = anchor.incidence
    out = np.empty(tr.n)
    with threads_for(tr.n * K):
        spread_batch(
            np.ascontiguousarray(tr.x.reshape(K, tr.n)),
            np.ascontiguousarray(tr.y.reshape(K, tr.n)), float(scenario.cell_size),
            anchor.pairs, inc.indptr, inc.indices, anchor.weights, out,
        )  # fmt: skip
    return out


def cell_spread_gradient(scenario: Scenario, tg: Tangents, anchor: CellAnchor) -> np.ndarray:
    """``(n_var,)`` derivative of :func:`cell_spread` of one design (tangents ``tg``)."""
    crowd, (bx, dbx, by, dby) = _shares(scenario, tg.trajectory, anchor)
    i, j = anchor.pairs[:, 0], anchor.pairs[:, 1]
    dS_dcrowd = -anchor.weights / crowd[:, 0] ** 2  # (K,)
    dS_dk = dS_dcrowd[i] + dS_dcrowd[j]  # (P,)
    gx = dS_dk * (dbx * by)[:, 0]  # d S / d (x_i - x_j), cell units
    gy = dS_dk * (bx * dby)[:, 0]
    K = len(anchor.weights)
    dpx = np.bincount(i, gx, K) - np.bincount(j, gx, K)
    dpy = np.bincount(i, gy, K) - np.bincount(j, gy, K)
    n_var = tg.dx.shape[-1]
    dx, dy = tg.dx.reshape(K, n_var), tg.dy.reshape(K, n_var)
    return (dpx @ dx + dpy @ dy) / scenario.cell_size
