"""Which stored solution to show: the scenario's weighted-sum choice, or point N.

The default is the weighted-sum point that minimizes the scenario's normalized weighted sum
at its ``a1``, each point scalarized with the payoff table (ideal and nadir) of its own run,
the normalization that run's SLSQP solves used; over several seeds the smallest such value
wins. Without a weighted-sum front (or payoff table), it is the point of all stored fronts
that minimizes the same sum on the union's ideal and nadir (the front point nearest to the
weighted-sum choice after normalization). ``point=N`` picks entry N of the scenario's pooled
non-dominated front (all methods and seeds, sorted by ascending f1).

Every command that shows a chosen solution (plot, animate, report) chooses it here, before
anything is drawn or written.
"""

from __future__ import annotations

import dataclasses
from collections.abc import Sequence

import numpy as np
import pandas as pd

from .front import KEY_COLUMNS, nondominated_mask
from .indicators import bounds_of
from .solvers.scalarize import normalized
from .sweep.results import SweepData

__all__ = ["Chosen", "NoSuchPoint", "pooled_front", "choose_point", "choose_points"]


class NoSuchPoint(ValueError):
    """The asked-for point does not exist (no feasible point, or N beyond the front)."""


@dataclasses.dataclass(frozen=True)
class Chosen:
    """The solution a figure shows.

    Attributes
    ----------
    x : numpy.ndarray
        Its design vector.
    f1, f2 : float
        Its stored objectives.
    method : str
        The method whose front holds it.
    seed : int
        That run's seed.
    how : str
        How it was chosen (for captions and the report).
    """

    x: np.ndarray
    f1: float
    f2: float
    method: str
    seed: int
    how: str


def pooled_front(data: SweepData, scenario: str) -> pd.DataFrame:
    """All stored points of a scenario that no other stored point dominates, by f1."""
    rows = _rows(data, data.task_ids(scenario))
    if rows.empty:
        return rows
    nd = rows[nondominated_mask(data.minimized(scenario, rows))]
    return nd.sort_values(["f1", "f2"], kind="stable").reset_index(drop=True)


def choose_point(data: SweepData, scenario: str, point: int | None = None) -> Chosen:
    """The solution to show for a scenario (see the module docstring).

    Raises
    ------
    NoSuchPoint
        No stored feasible point, or ``point`` beyond the pooled front.
    """
    if point is not None:
        front = pooled_front(data, scenario)
        if not len(front):
            raise NoSuchPoint(f"{scenario} has no feasible point to pick from")
        if not 0 <= point < len(front):
            raise NoSuchPoint(
                f"{point} is out of range: {scenario} has {len(front)} points on its pooled "
                f"front (0..{len(front) - 1})"
            )
        return _chosen(
            front.iloc[point], f"point {point} of {len(front)} on the pooled front (by f1)"
        )
    a1 = data.scenario(scenario).a1 if data.is_rover(scenario) else 0.5
    ws = [t for t in data.task_ids(scenario, "weighted-sum") if data.payoff(t) is not None]
    best: tuple[float, pd.Series] | None = None
    for t in ws:  # each run's points on that run's own payoff normalization
        rows = data.front(t).data
        if len(rows):
            value, row = _best(data, scenario, rows, a1, data.payoff(t))
            if best is None or value < best[0]:
                best = (value, row)
    if best is not None:
        how = f"weighted-sum point best at a1 = {a1:g} (its run's payoff normalization)"
        return _chosen(best[1], how)
    rows = _rows(data, data.task_ids(scenario))
    if rows.empty:
        raise NoSuchPoint(f"{scenario} has no stored feasible point")
    ideal, nadir = bounds_of(data.minimized(scenario, rows))
    _, row = _best(data, scenario, rows, a1, None, ideal, nadir)
    return _chosen(row, f"stored point nearest the weighted sum at a1 = {a1:g} (union-normalized)")


def choose_points(
    data: SweepData, scenarios: Sequence[str], point: int | None = None
) -> dict[str, Chosen | None]:
    """The chosen solution of each scenario, or ``None``.

    Without ``point``: the default choice of every rover scenario with a stored feasible
    point, ``None`` for the others (generic problems, rover scenarios without points). With
    ``point``: point N of every scenario's pooled front, generic problems included; a
    scenario without points, or with a front shorter than ``point``, raises
    :class:`NoSuchPoint`.
    """
    out: dict[str, Chosen | None] = {}
    for s in scenarios:
        has_points = data.is_rover(s) and len(pooled_front(data, s)) > 0
        out[s] = choose_point(data, s, point) if has_points or point is not None else None
    return out


def _rows(data: SweepData, task_ids: Sequence[str]) -> pd.DataFrame:
    return pd.concat([data.front(t).data for t in task_ids], ignore_index=True)


def _best(data, scenario, rows, a1, payoff, ideal=None, nadir=None) -> tuple[float, pd.Series]:
    """The row minimizing the normalized weighted sum, and its value."""
    senses = data.senses(scenario)
    if payoff is not None:
        ideal, nadir = senses.minimized(payoff["ideal"]), senses.minimized(payoff["nadir"])
    values = normalized(data.minimized(scenario, rows), a1, ideal, nadir)
    k = int(np.argmin(values))
    return float(values[k]), rows.iloc[k]


def _chosen(row: pd.Series, how: str) -> Chosen:
    design = row.drop(labels=list(KEY_COLUMNS)).dropna().to_numpy(dtype=float)
    return Chosen(
        x=design,
        f1=float(row["f1"]),
        f2=float(row["f2"]),
        method=str(row["method"]),
        seed=int(row["seed"]),
        how=how,
    )
