"""Which stored solution a figure shows: the scenario's weighted-sum choice, or point N.

The default is the weighted-sum front's point that minimizes the scenario's normalized
weighted sum at its ``a1`` (the ideal and nadir of the stored payoff table); without a
weighted-sum front, the point of all stored fronts that minimizes the same sum on the union's
ideal and nadir (the front point nearest to the weighted-sum choice after normalization).
``point=N`` picks entry N of the scenario's pooled non-dominated front (all methods and seeds,
sorted by ascending f1).
"""

from __future__ import annotations

import dataclasses

import numpy as np
import pandas as pd

from .front import KEY_COLUMNS, nondominated_mask
from .indicators import bounds_of
from .solvers.scalarize import normalized
from .sweep.results import SweepData

__all__ = ["Chosen", "pooled_front", "choose_point"]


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
    rows = pd.concat([data.front(t).data for t in data.task_ids(scenario)], ignore_index=True)
    if rows.empty:
        return rows
    F = data.minimized(scenario, rows)
    nd = rows[nondominated_mask(F)]
    return nd.sort_values(["f1", "f2"], kind="stable").reset_index(drop=True)


def choose_point(data: SweepData, scenario: str, point: int | None = None) -> Chosen:
    """The solution to show for a scenario (see the module docstring).

    Raises
    ------
    ValueError
        No stored point, or ``point`` out of range.
    """
    if point is not None:
        front = pooled_front(data, scenario)
        if not 0 <= point < len(front):
            raise ValueError(
                f"--point {point} is out of range: {scenario} has {len(front)} points on its "
                f"pooled front (0..{len(front) - 1})"
            )
        row = front.iloc[point]
        return _chosen(row, f"point {point} of {len(front)} on the pooled front (by f1)")
    a1 = data.scenario(scenario).a1 if data.is_rover(scenario) else 0.5
    ws_ids = [
        t for t in data.task_ids(scenario) if data.tasks[t]["task"]["method"] == "weighted-sum"
    ]
    ws_rows = [data.front(t).data for t in ws_ids]
    ws = pd.concat(ws_rows, ignore_index=True) if ws_rows else pd.DataFrame()
    payoff = data.payoff(scenario)
    sign = np.array([-1.0 if k == "max" else 1.0 for k in data.senses(scenario)])
    if len(ws) and payoff is not None:
        rows, ideal, nadir = ws, sign * payoff["ideal"], sign * payoff["nadir"]
        how = f"weighted-sum front's best point at a1 = {a1:g} (payoff-normalized)"
    else:
        rows = pd.concat([data.front(t).data for t in data.task_ids(scenario)], ignore_index=True)
        if rows.empty:
            raise ValueError(f"{scenario} has no stored feasible point")
        ideal, nadir = bounds_of(data.minimized(scenario, rows))
        how = f"stored point nearest the weighted sum at a1 = {a1:g} (union-normalized)"
    F = data.minimized(scenario, rows)
    best = int(np.argmin(normalized(F, a1, ideal, nadir)))
    return _chosen(rows.iloc[best], how)


def _chosen(row: pd.Series, how: str) -> Chosen:
    design = row.drop(labels=list(KEY_COLUMNS)).dropna().to_numpy(dtype=float)
    return Chosen(
        x=design, f1=float(row["f1"]), f2=float(row["f2"]), method=str(row["method"]),
        seed=int(row["seed"]), how=how,
    )  # fmt: skip
