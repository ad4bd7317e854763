"""The two objectives from a trajectory: explored area f1 (maximize), consensus error f2."""

from __future__ import annotations

import dataclasses

import numpy as np

from .scenario import Scenario
from .swarm import Tangents, Trajectory

__all__ = [
    "Objectives",
    "objectives",
    "bounding_area",
    "consensus_error",
    "area_gradient",
    "consensus_error_gradient",
    "boundary_margin",
    "cell_indices",
]


@dataclasses.dataclass(frozen=True)
class Objectives:
    """Objective values of a batch of designs, natural units.

    Attributes
    ----------
    f1 : numpy.ndarray
        ``(n,)`` explored area ``area * cell_value`` (to be maximized).
    f2 : numpy.ndarray
        ``(n,)`` consensus error, the residual sum of squares of follower headings against
        the leader's over ``t = 1 .. T`` (to be minimized).
    area : numpy.ndarray
        ``(n,)`` bounding box ``(max X - min X) * (max Y - min Y)`` of all positions.
    n_cells : numpy.ndarray
        ``(n,)`` int, distinct grid cells holding at least one position.
    cell_value : numpy.ndarray
        ``(n,)`` what those cells are worth: their number, or with a value map the sum of
        their values.
    boundary_margin : numpy.ndarray or None
        ``(n,)`` smallest distance, in cells, from a cell boundary of any coordinate that went
        through a turn (see :func:`boundary_margin`); ``None`` when not asked for. Below about
        ``1e-9`` the cell count depends on the last bits of the arithmetic.
    """

    f1: np.ndarray
    f2: np.ndarray
    area: np.ndarray
    n_cells: np.ndarray
    cell_value: np.ndarray
    boundary_margin: np.ndarray | None


def cell_indices(positions: np.ndarray, cell_size: float) -> np.ndarray:
    """Integer cell ``(floor(X / cell_size), floor(Y / cell_size))`` of every position.

    The rule the objectives count cells by (figures shade the same cells).

    Parameters
    ----------
    positions : numpy.ndarray
        ``(..., 2)`` coordinates.
    cell_size : float
        Side of a cell (the scenario's ``cell_size``).

    Returns
    -------
    numpy.ndarray
        ``int64`` array of the same shape.
    """
    return np.floor(np.asarray(positions, float) / cell_size).astype(np.int64)


def _visited_cells(xs: np.ndarray, ys: np.ndarray, cell_size: float, value_map=None):
    """Distinct cells per column of two ``(K, n)`` coordinate arrays, and their value.

    Cell indices stay float64 (exact integers far below 2**53) and are folded into one key
    per position before a single transpose and sort. Returns the counts and, with a value
    map, the summed values of the distinct cells (each row summed along its contiguous
    sorted keys, so the same bits whatever the batch); without one, the counts again.
    """
    cx = np.floor(xs if cell_size == 1.0 else xs / cell_size)  # a fresh array either way
    cy = np.floor(ys if cell_size == 1.0 else ys / cell_size)
    cx_min, cy_min = cx.min(), cy.min()
    span = cy.max() - cy_min + 1.0
    # key = (cx - cx_min) * span + (cy - cy_min), in place: exact integers, so any order of
    # these operations gives the same key
    cx -= cx_min
    cx *= span
    cx += cy
    cx -= cy_min
    keys = np.ascontiguousarray(cx.T)
    keys.sort(axis=1)
    new = np.empty(keys.shape, dtype=bool)
    new[:, 0] = True
    np.not_equal(keys[:, 1:], keys[:, :-1], out=new[:, 1:])
    counts = np.count_nonzero(new, axis=1)
    if value_map is None:
        return counts, counts
    k, w = keys.astype(np.int64), int(span)
    values = value_map.lookup(k // w + cx_min, k % w + cy_min)
    return counts, np.where(new, values, 0.0).sum(axis=1)


def objectives(scenario: Scenario, trajectory: Trajectory, *, margin: bool = True) -> Objectives:
    """Compute f1, f2 and their parts.

    Parameters
    ----------
    scenario : Scenario
        The mission (``cell_size``).
    trajectory : Trajectory
        Output of :func:`~pareto_rovers.model.swarm.simulate`.
    margin : bool
        Also compute :func:`boundary_margin` (solvers skip it; it is then ``None``).

    Returns
    -------
    Objectives
    """
    tr = trajectory
    n = tr.n
    K = tr.x.shape[0] * tr.x.shape[1]  # (T+1) m positions per design
    xs, ys = tr.x.reshape(K, n), tr.y.reshape(K, n)
    area = bounding_area(tr)
    if n == 0:
        n_cells = value = np.zeros(0, dtype=np.int64)
    else:
        n_cells, value = _visited_cells(xs, ys, scenario.cell_size, scenario.value_map)
    return Objectives(
        f1=area * value,
        f2=consensus_error(tr),
        area=area,
        n_cells=n_cells,
        cell_value=value,
        boundary_margin=boundary_margin(scenario, tr) if margin else None,
    )


def bounding_area(trajectory: Trajectory) -> np.ndarray:
    """``(n,)`` area ``(max X - min X) * (max Y - min Y)`` of all positions, start included."""
    tr = trajectory
    if tr.n == 0:
        return np.zeros(0)
    K = tr.x.shape[0] * tr.x.shape[1]
    xs, ys = tr.x.reshape(K, tr.n), tr.y.reshape(K, tr.n)
    return (xs.max(axis=0) - xs.min(axis=0)) * (ys.max(axis=0) - ys.min(axis=0))


def consensus_error(trajectory: Trajectory) -> np.ndarray:
    """``(n,)`` f2: the sum over ``t = 1 .. T`` and followers of ``(h_i(t) - h_L(t))**2``."""
    tr = trajectory
    d = tr.h[1:, :-1] - tr.h[1:, -1:]
    d = d.reshape(d.shape[0] * d.shape[1], tr.n)
    d *= d
    # reduce each design along a contiguous row: the same summation order whatever the batch
    return np.ascontiguousarray(d.T).sum(axis=1)


def area_gradient(tg: Tangents) -> np.ndarray:
    """``(n_var,)`` derivative of :func:`bounding_area` of one design (tangents ``tg``).

    The box's sides move with the extreme positions (a subgradient where two positions tie).
    """
    tr = tg.trajectory
    xs, ys = tr.x[:, :, 0], tr.y[:, :, 0]
    drx = _extreme_rate(xs, tg.dx)
    dry = _extreme_rate(ys, tg.dy)
    rx, ry = xs.max() - xs.min(), ys.max() - ys.min()
    return drx * ry + rx * dry


def _extreme_rate(c: np.ndarray, dc: np.ndarray) -> np.ndarray:
    """Derivative of ``max(c) - min(c)`` over every position."""
    hi = np.unravel_index(np.argmax(c), c.shape)
    lo = np.unravel_index(np.argmin(c), c.shape)
    return dc[hi] - dc[lo]


def consensus_error_gradient(tg: Tangents) -> np.ndarray:
    """``(n_var,)`` derivative of :func:`consensus_error` of one design."""
    h = tg.trajectory.h[1:, :, 0]
    d = h[:, :-1] - h[:, -1:]  # (T, m-1)
    dd = tg.dh[1:, :-1] - tg.dh[1:, -1:]  # (T, m-1, n_var)
    return 2.0 * np.einsum("tf,tfv->v", d, dd)


def boundary_margin(scenario: Scenario, trajectory: Trajectory) -> np.ndarray:
    """Smallest distance (cells) from a cell boundary of any coordinate a turn produced.

    A coordinate is exact, and does not count, while its agent's headings so far are all
    exactly 0: ``sin(0) = 0`` and ``cos(0) = 1`` in every implementation, and the time-ordered
    sum of exact steps is fixed by the convention. Every other coordinate went through a sine
    or cosine of a non-zero angle; below about ``1e-9`` cells from a boundary its cell can
    differ between correct implementations.

    Returns
    -------
    numpy.ndarray
        ``(n,)``; ``inf`` when no coordinate went through a turn.
    """
    tr = trajectory
    turned = np.logical_or.accumulate(tr.h != 0.0, axis=0)  # (T+1, m, n)
    out = np.full(tr.n, np.inf)
    for c in (tr.x, tr.y):
        scaled = c / scenario.cell_size
        dist = np.abs(scaled - np.round(scaled))
        out = np.minimum(out, np.where(turned, dist, np.inf).min(axis=(0, 1)))
    return out
