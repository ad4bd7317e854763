"""Objectives and constraints of a batch straight from the compiled kernel, no trajectories kept.

What :class:`~pareto_rovers.model.problem.RoverProblem` evaluates a population with: the
same numbers as :func:`~pareto_rovers.model.problem.evaluate_designs` (to the bit), without
the ``(T+1, m, n)`` arrays. Large scenarios (from :data:`AGGREGATE_FROM` spacing constraints
on) can have their spacing constraints aggregated per family, so that memory stays bounded as
the swarm and the horizon grow.
"""

from __future__ import annotations

import dataclasses

import numpy as np

from . import kernel
from .constraints import constraint_names, spacing_rows
from .design import DesignLayout
from .scenario import Scenario
from .swarm import leader_headings

__all__ = [
    "BatchValues",
    "batch_values",
    "aggregates",
    "column_names",
    "n_columns",
    "AGGREGATE_FROM",
]

#: From this many spacing constraints on, the MOEAs see them aggregated per family.
AGGREGATE_FROM = 10_000


@dataclasses.dataclass(frozen=True)
class BatchValues:
    """Objectives and constraints of ``n`` designs.

    Attributes
    ----------
    f1, f2, area, cell_value : numpy.ndarray
        ``(n,)`` as in :class:`~pareto_rovers.model.objectives.Objectives`.
    n_cells : numpy.ndarray
        ``(n,)`` int.
    G : numpy.ndarray
        ``(n, len(column_names(scenario, aggregated)))`` inequalities, feasible when ``<= 0``.
    H : numpy.ndarray
        ``(n, m-1)`` row sums minus one.
    aggregated : bool
        Whether ``G``'s spacing columns are per family (:func:`column_names`).
    """

    f1: np.ndarray
    f2: np.ndarray
    area: np.ndarray
    n_cells: np.ndarray
    cell_value: np.ndarray
    G: np.ndarray
    H: np.ndarray
    aggregated: bool


def aggregates(scenario: Scenario) -> bool:
    """Whether the scenario is large enough for the aggregated constraint form."""
    return spacing_rows(scenario) >= AGGREGATE_FROM


def column_names(scenario: Scenario, aggregated: bool) -> tuple[str, ...]:
    """Names of ``G``'s columns, one by one or aggregated.

    One by one: :func:`~pareto_rovers.model.constraints.constraint_names`. Aggregated:
    ``target_x``, ``target_y``, one column per spacing family
    (:data:`~pareto_rovers.model.kernel.FAMILIES_EUCLIDEAN` or ``FAMILIES_AXIS``: the sum of
    the family's positive parts: each time step's over the followers, added as numpy adds a
    row, then the steps' sums in time order), then the symmetric
    diagonals as :func:`~pareto_rovers.model.constraints.constraint_names` has them.
    """
    names = constraint_names(scenario)
    if not aggregated:
        return names
    euclid = scenario.spacing_norm == "euclidean"
    families = kernel.FAMILIES_EUCLIDEAN if euclid else kernel.FAMILIES_AXIS
    return (*names[:2], *families, *names[2 + spacing_rows(scenario) :])


def n_columns(scenario: Scenario, aggregated: bool) -> int:
    """``len(column_names(scenario, aggregated))``, without building the names."""
    s = scenario
    families = (3 if s.spacing_norm == "euclidean" else 4) if aggregated else spacing_rows(s)
    return 2 + families + (2 * s.n_followers if s.symmetric_weights else 0)


def batch_values(scenario: Scenario, X: np.ndarray, *, aggregate: bool = False) -> BatchValues:
    """Evaluate a batch with the fused kernel.

    Parameters
    ----------
    scenario : Scenario
        The mission.
    X : numpy.ndarray
        ``(n, n_var)`` designs or one ``(n_var,)`` vector.
    aggregate : bool
        Spacing constraints per family (:func:`column_names`) instead of one column each.

    Returns
    -------
    BatchValues
    """
    s = scenario
    layout = DesignLayout(s)
    X = layout.as_batch(X)
    n, L = X.shape[0], s.leader
    W = layout.weights(X)
    idx, used = s.slots
    G = np.empty((n, n_columns(s, aggregate)))
    area, f2, value = np.empty(n), np.empty(n), np.empty(n)
    n_cells = np.empty(n, dtype=np.int64)
    vm = s.value_map
    grid = np.zeros((1, 1)) if vm is None else np.array(vm.grid, dtype=float)
    cx0, cy0 = (0, 0) if vm is None else vm.first_cell
    consts = np.array([*s.target, s.target_tol, s.min_spacing, s.max_spacing, s.cell_size])
    with kernel.threads_for(n * s.n_agents * s.steps):
        kernel.evaluate_batch(
            W, leader_headings(layout, X), idx, used, s.start_array, float(s.step_length),
            consts, s.spacing_norm == "euclidean", aggregate, grid, int(cx0), int(cy0),
            0.0 if vm is None else float(vm.default), vm is not None,
            area, n_cells, value, f2, G,
        )  # fmt: skip
    if s.symmetric_weights:  # weight_min - w_ii, w_ii - weight_max: the last 2 (m-1) columns
        diag = np.diagonal(W[:, :, :L], axis1=1, axis2=2)
        np.subtract(s.weight_min, diag, out=G[:, -2 * L : -L])
        np.subtract(diag, s.weight_max, out=G[:, -L:])
    return BatchValues(
        f1=area * value, f2=f2, area=area, n_cells=n_cells, cell_value=value, G=G,
        H=W.sum(axis=2) - 1.0, aggregated=aggregate,
    )  # fmt: skip
