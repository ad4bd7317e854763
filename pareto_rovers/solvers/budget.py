"""Budgets: how much a run may spend, and the archive of everything it found on the way.

A :class:`~pareto_rovers.solvers.options.Budget` (declared with the method options) is
seconds of wall time (``"90s"``, ``"2min"``, ``"1.5h"``) or a number of evaluations
(``200000``: designs simulated, as every method counts them in its ``meta``). A
:class:`Clock` runs one method's run against its budget (or against none): it counts the
evaluations the run pays, says when the budget is spent, and keeps the run's
:class:`Archive`, every feasible non-dominated design the run met, with the moment each
arrived and what found it. From the arrivals, :meth:`Clock.progress` gives the front as it stood at
:data:`CHECKPOINTS` even fractions of the budget (of the evaluations spent, without a
budget): the run's front at any cost, for figures and for scoring methods at the same
budget.

A budget in seconds is checked between generations, between SLSQP starts and at every SLSQP
iteration, so a run ends at most one generation, or one SLSQP iteration and the exact
evaluation of its answer, after the budget. An evaluation budget gives the same front on
every machine; a time budget does not (a faster machine goes further).
"""

from __future__ import annotations

import math
import time
from typing import Any

import numpy as np
import pandas as pd

from ..front import PROGRESS_COLUMNS, PROGRESS_DTYPES, nondominated_mask
from .options import Budget

__all__ = [
    "Budget",
    "Clock",
    "Archive",
    "CHECKPOINTS",
    "PROGRESS_COLUMNS",
    "progress_front",
]

#: Checkpoints of a run's progress: the front at k / CHECKPOINTS of its budget, k = 1..
CHECKPOINTS = 64


class Archive:
    """Every feasible non-dominated design offered, each with when it arrived.

    Designs come in batches with their exact minimized objectives and feasibility; a batch's
    feasible designs join, and any design another dominates leaves (of exact duplicates the
    one that came first stays). The front therefore never loses hypervolume. Non-dominated
    filtering is pymoo's non-dominated sorting, one vectorized call per batch.

    Parameters
    ----------
    n_var : int
        Design length.
    """

    def __init__(self, n_var: int) -> None:
        self.X = np.zeros((0, n_var))
        self.F = np.zeros((0, 2))
        self.sources = np.zeros(0, object)
        self._arrivals: list[tuple[float, int, np.ndarray]] = []

    def add(self, X: np.ndarray, F: np.ndarray, feasible: np.ndarray, seconds: float,
            evaluations: int, source: str = "") -> int:  # fmt: skip
        """Offer designs ``X`` with minimized objectives ``F`` and their feasibility.

        ``source`` names what found them (kept beside each design, :attr:`sources`).
        Returns how many of them joined.
        """
        ok = np.asarray(feasible, bool) & np.isfinite(F).all(axis=1)
        if not ok.any():
            return 0
        X = np.vstack([self.X, np.asarray(X, float)[ok]])
        F = np.vstack([self.F, np.asarray(F, float)[ok]])
        sources = np.concatenate([self.sources, np.full(int(ok.sum()), source, object)])
        keep = nondominated_mask(F)
        new = keep[len(self.F) :]
        if new.any():
            self._arrivals.append((seconds, evaluations, F[len(self.F) :][new]))
        self.X, self.F, self.sources = X[keep], F[keep], sources[keep]
        return int(new.sum())

    def __len__(self) -> int:
        return len(self.F)

    @property
    def arrivals(self) -> list[tuple[float, int, np.ndarray]]:
        """``(seconds, evaluations, F)`` of each batch that brought a non-dominated point."""
        return self._arrivals


class Clock:
    """One run against its budget: the time and evaluations spent, the archive it keeps.

    Parameters
    ----------
    budget : Budget or None
        ``None``: no limit (the run stops as its options say).
    n_var : int
        Design length (for the archive).
    valuer : SearchModel, optional
        Values every offered design afresh (:meth:`SearchModel.exact`) instead of taking the
        objectives it comes with: a robust run's nominal designs (its SLSQP fronts) join at
        robust values.
    """

    def __init__(self, budget: Budget | None, n_var: int, valuer: Any = None) -> None:
        self.budget = budget
        self.valuer = valuer
        self.t0 = time.perf_counter()
        self.evaluations = 0
        self.archive = Archive(n_var)
        self._in_flight = 0
        self._ticks: list[tuple[int, float]] = [(0, 0.0)]

    @property
    def seconds(self) -> float:
        """Seconds since the run started."""
        return time.perf_counter() - self.t0

    def spend(self, evaluations: int) -> None:
        """Count evaluations the run paid (and note when)."""
        self.evaluations += int(evaluations)
        self._in_flight = 0
        self._ticks.append((self.evaluations, self.seconds))

    def spent(self) -> float:
        """What has been spent, in the budget's unit (evaluations without a budget)."""
        if self.budget is not None and self.budget.seconds is not None:
            return self.seconds
        return float(self.evaluations + self._in_flight)

    def fraction(self) -> float:
        """Share of the budget spent (0 without a budget)."""
        return 0.0 if self.budget is None else self.spent() / self.budget.amount

    def exhausted(self) -> bool:
        """Whether the budget is spent (with a budget in seconds, what is in flight counts)."""
        return self.budget is not None and self.fraction() >= 1.0

    def late(self, seconds: float | None = None) -> bool:
        """Whether the budget is spent, counting what was reported (at ``seconds``: now).

        What the run meets from then on came once its budget was spent and is not kept
        (:meth:`offer`): a run keeps what it met before its budget was spent.
        """
        if self.budget is None:
            return False
        if self.budget.seconds is not None:
            now = self.seconds if seconds is None else seconds
            return now >= self.budget.seconds
        return self.evaluations >= self.budget.amount

    def in_flight(self, evaluations: int) -> None:
        """Evaluations a solver has made but not yet reported (checked against the budget)."""
        self._in_flight = int(evaluations)

    def offer(self, X: np.ndarray, F: np.ndarray, feasible: np.ndarray, source: str = "") -> bool:
        """Offer designs met (minimized objectives ``F``) to the run's archive.

        Designs met once the whole budget is spent (:meth:`late`: the work that was under
        way when it ran out, or that ended just as it did) are refused, so a run's archive
        holds what it met before its budget was spent, and a run given a larger budget held
        the same when it had spent this one (:meth:`progress` reads arrivals strictly before
        each checkpoint). Each offer is stamped with the moment it is made; ``source``
        names what found the designs (:attr:`Archive.sources`).

        Returns
        -------
        bool
            Whether the designs were taken (``False``: late).
        """
        now = self.seconds
        if self.late(now):
            return False
        if self.valuer is not None and len(X):
            f1, f2, feasible = self.valuer.exact(X)
            F = self.valuer.senses.minimized_columns(f1, f2)
        self.archive.add(X, F, feasible, now, self.evaluations, source)
        return True

    def progress(self, senses) -> pd.DataFrame:
        """The run's front at each checkpoint (see :data:`PROGRESS_COLUMNS`), natural units.

        Checkpoint k holds every arrival before k / :data:`CHECKPOINTS` of the budget (of the
        evaluations spent in all, without a budget); its ``seconds`` and ``evaluations`` are
        that moment's (the other unit read off the run's record of both, linearly between
        records). The last checkpoint holds everything, at what the run spent in all.
        """
        timed = self.budget is not None and self.budget.seconds is not None
        total = self.budget.amount if self.budget is not None else float(self.evaluations)
        ticks = np.array(self._ticks + [(self.evaluations, self.seconds)], float)
        arrivals = self.archive.arrivals
        F = np.zeros((0, 2))
        rows: list[tuple] = []
        i = 0
        for k in range(1, CHECKPOINTS + 1):
            end = math.inf if k == CHECKPOINTS else total * k / CHECKPOINTS
            first = i
            while i < len(arrivals) and arrivals[i][0 if timed else 1] < end:
                i += 1
            if i > first:
                F = np.vstack([F, *(a[2] for a in arrivals[first:i])])
                F = F[nondominated_mask(F)]
            if k == CHECKPOINTS:
                secs, evals = ticks[-1, 1], ticks[-1, 0]
            elif timed:
                secs, evals = end, np.interp(end, ticks[:, 1], ticks[:, 0])
            else:
                secs, evals = np.interp(end, ticks[:, 0], ticks[:, 1]), end
            secs, evals = float(secs), int(round(evals))
            if len(F):
                f1, f2 = senses.natural(F).T
                rows += [(k, secs, evals, a, b) for a, b in zip(f1, f2, strict=True)]
            else:
                rows.append((k, secs, evals, math.nan, math.nan))
        return pd.DataFrame(rows, columns=PROGRESS_COLUMNS).astype(PROGRESS_DTYPES)


#: A checkpoint counts as within a budget up to this share beyond it (a run may finish its
#: last generation or SLSQP iteration after its budget).
OVERSHOOT = 0.05


def progress_front(progress: pd.DataFrame, budget: Budget) -> pd.DataFrame:
    """The front of the last checkpoint within ``budget`` (and :data:`OVERSHOOT`).

    Parameters
    ----------
    progress : pandas.DataFrame
        A run's progress table.
    budget : Budget
        Where to read it.

    Returns
    -------
    pandas.DataFrame
        ``f1``, ``f2`` of the front the run held then (empty when it held none, or when its
        first checkpoint is already past ``budget``).
    """
    col = budget.unit
    at = progress[progress[col] <= budget.amount * (1 + OVERSHOOT)]
    if at.empty:
        return progress.iloc[:0][["f1", "f2"]]
    last = at[at["checkpoint"] == at["checkpoint"].max()]
    return last[["f1", "f2"]].dropna()
