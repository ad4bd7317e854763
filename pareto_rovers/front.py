"""The Front: a table of feasible, non-dominated trade-off points, backed by pandas.

One row per point: ``scenario``, ``method``, ``seed``, ``f1``, ``f2``, ``feasible``, then the
design columns (``w_<i>_<j>``, ``heading_<t>`` for rovers; ``x_<k>`` for generic problems).
For rovers ``f1`` is the explored area (maximized) and ``f2`` the consensus error; for generic
problems both are pymoo's minimized objectives. :attr:`Front.senses` says which.

A front is built once, with everything it holds (provenance, message, traces), and never
changed afterwards.
"""

from __future__ import annotations

import dataclasses
from collections.abc import Sequence
from typing import Any

import numpy as np
import pandas as pd
from pymoo.util.nds.non_dominated_sorting import NonDominatedSorting

from .senses import MIN_SENSES, ROVER_SENSES, Senses

__all__ = [
    "Front",
    "KEY_COLUMNS",
    "KEY_DTYPES",
    "PROGRESS_COLUMNS",
    "PROGRESS_DTYPES",
    "ROVER_SENSES",
    "MIN_SENSES",
    "nondominated_mask",
]

KEY_COLUMNS = ("scenario", "method", "seed", "f1", "f2", "feasible")
KEY_DTYPES = {
    "scenario": "string",
    "method": "string",
    "seed": "int64",
    "f1": "float64",
    "f2": "float64",
    "feasible": "bool",
}
#: Columns of a progress table (:attr:`Front.progress`): one row per point of the front at
#: each checkpoint (a checkpoint whose front is empty has one row with NaN objectives).
PROGRESS_COLUMNS = ["checkpoint", "seconds", "evaluations", "f1", "f2"]
PROGRESS_DTYPES = {
    "checkpoint": "int64",
    "seconds": "float64",
    "evaluations": "int64",
    "f1": "float64",
    "f2": "float64",
}


def nondominated_mask(F: np.ndarray) -> np.ndarray:
    """Boolean mask of the non-dominated rows of a minimized ``(n, 2)`` objective matrix.

    Exact duplicates keep only their first occurrence. Uses pymoo's non-dominated sorting.
    """
    F = np.asarray(F, dtype=float)
    mask = np.zeros(len(F), dtype=bool)
    if len(F) == 0:
        return mask
    _, first = np.unique(F, axis=0, return_index=True)
    first = np.sort(first)
    nd = NonDominatedSorting().do(F[first], only_non_dominated_front=True)
    mask[first[nd]] = True
    return mask


@dataclasses.dataclass(frozen=True, eq=False)
class Front:
    """Feasible non-dominated points of one method on one problem, and how they were made.

    Frozen and built once (by :meth:`from_points`, or by storage when read back); treat
    ``data`` and ``meta`` as read-only.

    Attributes
    ----------
    data : pandas.DataFrame
        ``KEY_COLUMNS`` then design columns; rows sorted by ascending ``f1``.
    senses : Senses
        ``("max", "min")`` for rovers (f1 is an area), ``("min", "min")`` for generic problems.
    meta : dict
        Provenance: options, payoff table, evaluations, seconds, message. JSON-ready values.
    trace : pandas.DataFrame, optional
        Evolutionary runs: one row per generation (``generation``, ``evaluations``, ``hv``,
        ``n_points``, ``operator``: the algorithm); the hybrid: one per step of its loop.
    progress : pandas.DataFrame, optional
        The run's front as it stood at fixed fractions of its budget
        (:data:`PROGRESS_COLUMNS`; see :mod:`pareto_rovers.solvers.budget`), for figures and
        scores at any cost.
    """

    data: pd.DataFrame
    senses: Senses = ROVER_SENSES
    meta: dict[str, Any] = dataclasses.field(default_factory=dict)
    trace: pd.DataFrame | None = None
    progress: pd.DataFrame | None = None

    def __post_init__(self) -> None:
        object.__setattr__(self, "senses", Senses.parse(self.senses))

    @classmethod
    def from_points(
        cls,
        X: np.ndarray,
        f1: np.ndarray,
        f2: np.ndarray,
        feasible: np.ndarray,
        *,
        names: Sequence[str],
        scenario: str,
        method: str,
        seed: int,
        senses: Senses = ROVER_SENSES,
        meta: dict[str, Any] | None = None,
        trace: pd.DataFrame | None = None,
        progress: pd.DataFrame | None = None,
    ) -> Front:
        """Build a front from candidate points, keeping the feasible non-dominated ones.

        Parameters
        ----------
        X : numpy.ndarray
            ``(n, n_var)`` designs.
        f1, f2 : numpy.ndarray
            ``(n,)`` objective values in the problem's natural senses.
        feasible : numpy.ndarray
            ``(n,)`` bool.
        names : sequence of str
            Design column names.
        scenario, method : str
            Identify the problem and the method.
        seed : int
            Seed of the run.
        senses : Senses
            Sense of ``f1`` and ``f2``.
        meta : dict, optional
            Provenance. Its ``message`` defaults to how many points were kept (or that none
            was feasible).
        trace, progress : pandas.DataFrame, optional
            The evolutionary trace and the run's progress (see the class attributes).
        """
        senses = Senses.parse(senses)
        X = np.asarray(X, dtype=float).reshape(len(f1), len(names))
        f1 = np.asarray(f1, dtype=float)
        f2 = np.asarray(f2, dtype=float)
        keep = np.asarray(feasible, dtype=bool) & np.isfinite(f1) & np.isfinite(f2)
        idx = np.flatnonzero(keep)
        idx = idx[nondominated_mask(senses.minimized_columns(f1[idx], f2[idx]))]
        idx = idx[np.lexsort((f2[idx], f1[idx]))]
        df = pd.DataFrame(X[idx], columns=list(names))
        head = pd.DataFrame(
            {
                "scenario": pd.Series([scenario] * len(idx), dtype="string"),
                "method": pd.Series([method] * len(idx), dtype="string"),
                "seed": np.full(len(idx), seed, dtype=np.int64),
                "f1": f1[idx],
                "f2": f2[idx],
                "feasible": np.ones(len(idx), dtype=bool),
            }
        )
        data = pd.concat([head, df], axis=1)
        meta = dict(meta or {})
        meta.setdefault("message", _count_message(len(idx)))
        return cls(data=data, senses=senses, meta=meta, trace=trace, progress=progress)

    def __len__(self) -> int:
        return len(self.data)

    @property
    def design_columns(self) -> list[str]:
        """Names of the design columns."""
        return [c for c in self.data.columns if c not in KEY_COLUMNS]

    @property
    def X(self) -> np.ndarray:
        """``(n, n_var)`` designs."""
        return self.data[self.design_columns].to_numpy(dtype=float)

    @property
    def f1(self) -> np.ndarray:
        """``(n,)`` first objective, natural sense."""
        return self.data["f1"].to_numpy(dtype=float)

    @property
    def f2(self) -> np.ndarray:
        """``(n,)`` second objective."""
        return self.data["f2"].to_numpy(dtype=float)

    @property
    def F(self) -> np.ndarray:
        """``(n, 2)`` objectives as minimized (``f1`` negated when it is maximized)."""
        return self.senses.minimized_columns(self.f1, self.f2)

    @property
    def message(self) -> str:
        """What the method said (e.g. why the front is empty)."""
        return str(self.meta.get("message", ""))


def _count_message(n: int) -> str:
    return f"{n} feasible non-dominated points" if n else "no feasible point found"
