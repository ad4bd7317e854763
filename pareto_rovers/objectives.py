"""The two objectives from a trajectory: explored area f1 (maximize), consensus error f2."""

from __future__ import annotations

import dataclasses

import numpy as np

from .scenario import Scenario
from .swarm import Trajectory

__all__ = ["Objectives", "objectives", "boundary_margin", "cell_indices", "count_cells"]


@dataclasses.dataclass(frozen=True)
class Objectives:
    """Objective values of a batch of designs, natural units.

    Attributes
    ----------
    f1 : numpy.ndarray
        ``(n,)`` explored area ``area * n_cells`` (to be maximized).
    f2 : numpy.ndarray
        ``(n,)`` consensus error, the residual sum of squares of follower headings against
        the leader's over ``t = 1 .. T`` (to be minimized).
    area : numpy.ndarray
        ``(n,)`` bounding box ``(max X - min X) * (max Y - min Y)`` of all positions.
    n_cells : numpy.ndarray
        ``(n,)`` int, distinct grid cells holding at least one position.
    boundary_margin : numpy.ndarray
        ``(n,)`` smallest distance, in cells, from a cell boundary of any coordinate that a
        non-zero step produced. Below about ``1e-9`` the cell count depends on the last bits
        of the arithmetic (see ``docs/model.md``).
    """

    f1: np.ndarray
    f2: np.ndarray
    area: np.ndarray
    n_cells: np.ndarray
    boundary_margin: np.ndarray


def cell_indices(scenario: Scenario, positions: np.ndarray) -> np.ndarray:
    """Integer cell ``(floor(X / cell_size), floor(Y / cell_size))`` of every position.

    Parameters
    ----------
    scenario : Scenario
        Supplies ``cell_size``.
    positions : numpy.ndarray
        ``(..., 2)`` coordinates.

    Returns
    -------
    numpy.ndarray
        ``int64`` array of the same shape.
    """
    return np.floor(positions / scenario.cell_size).astype(np.int64)


def count_cells(cells: np.ndarray) -> np.ndarray:
    """Number of distinct cells per design.

    Parameters
    ----------
    cells : numpy.ndarray
        ``(n, k, 2)`` integer cell indices.

    Returns
    -------
    numpy.ndarray
        ``(n,)`` int64 counts.
    """
    return _count_distinct(cells[..., 0], cells[..., 1])


def _count_distinct(cx: np.ndarray, cy: np.ndarray) -> np.ndarray:
    """Distinct ``(cx, cy)`` pairs per row of two ``(n, k)`` integer arrays."""
    span_y = int(cy.max() - cy.min()) + 1 if cy.size else 1
    keys = (cx - cx.min()) * span_y + (cy - cy.min())
    keys.sort(axis=1)
    return 1 + np.count_nonzero(np.diff(keys, axis=1), axis=1)


def objectives(scenario: Scenario, trajectory: Trajectory) -> Objectives:
    """Compute f1, f2 and their parts.

    Parameters
    ----------
    scenario : Scenario
        The mission (``cell_size``).
    trajectory : Trajectory
        Output of :func:`~pareto_rovers.swarm.simulate`.

    Returns
    -------
    Objectives
    """
    tr = trajectory
    n = tr.n
    xs, ys = tr.x.reshape(-1, n), tr.y.reshape(-1, n)  # (K, n), K = (T+1) m
    area = (xs.max(axis=0) - xs.min(axis=0)) * (ys.max(axis=0) - ys.min(axis=0))
    cs = scenario.cell_size
    cx = np.floor(xs / cs).astype(np.int64).T
    cy = np.floor(ys / cs).astype(np.int64).T
    n_cells = _count_distinct(np.ascontiguousarray(cx), np.ascontiguousarray(cy))
    d = (tr.h[1:, :-1] - tr.h[1:, -1:]).reshape(-1, n)
    # reduce each design along a contiguous row: the same summation order whatever the batch
    f2 = np.ascontiguousarray((d * d).T).sum(axis=1)
    return Objectives(
        f1=area * n_cells,
        f2=f2,
        area=area,
        n_cells=n_cells,
        boundary_margin=boundary_margin(scenario, tr),
    )


def boundary_margin(scenario: Scenario, trajectory: Trajectory) -> np.ndarray:
    """Smallest distance (cells) from a cell boundary of any coordinate a non-zero step made.

    Coordinates that never moved (the start, or steps of exactly zero) are exact and do not
    count. Below about ``1e-9`` the cell count depends on the last bits of the arithmetic.

    Returns
    -------
    numpy.ndarray
        ``(n,)``; ``inf`` when nothing moved.
    """
    out = np.full(trajectory.n, np.inf)
    for c in (trajectory.x, trajectory.y):
        scaled = c / scenario.cell_size
        dist = np.abs(scaled[1:] - np.round(scaled[1:]))
        moved = c[1:] != c[:-1]
        out = np.minimum(out, np.where(moved, dist, np.inf).reshape(-1, trajectory.n).min(axis=0))
    return out
