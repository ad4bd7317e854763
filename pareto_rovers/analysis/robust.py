"""Robust fronts: every point of a front in the same perturbed trials, each at a quantile.

A point's robust objectives are a quantile of its trials' f1 (maximized: a low quantile is
the area most trials reach) and the opposite quantile of f2; the robust front is the set of
points no other point beats on both. Built on :func:`~pareto_rovers.analysis.stress.stress_designs`.
"""

from __future__ import annotations

import dataclasses
from typing import Any

import numpy as np
import pandas as pd

from ..front import nondominated_mask
from ..model.perturbation import Perturbation, PerturbationError
from ..model.perturbed import simulate_trials
from ..model.scenario import Scenario
from ..model.trial_measures import measure
from .stress import stress_designs

__all__ = ["RobustFront", "robust_front", "ROBUST_TRIALS", "ROBUST_QUANTILE"]

#: Trials per point of a robust front by default (``stress --all``).
ROBUST_TRIALS = 200
#: The quantile of f1 a robust front takes by default (f2 at one minus it): a pessimistic
#: view of both, f1 being maximized.
ROBUST_QUANTILE = 0.1


@dataclasses.dataclass(frozen=True)
class RobustFront:
    """Every point of a front in perturbed trials, each at a quantile of f1 and f2.

    Attributes
    ----------
    scenario : str
        The scenario's name.
    perturbation : Perturbation
        What went wrong.
    trials, seed : int
        Trials per point, from which seed (every point meets the same trials).
    target_tol : float
        The target tolerance ``feasible`` was judged with.
    quantile : float
        The quantile of f1 (f2 is taken at ``1 - quantile``).
    points : pandas.DataFrame
        One row per point: ``point`` (its row in the given designs), ``f1``, ``f2``
        (nominal), ``f1_robust``, ``f2_robust`` (the quantiles), ``feasible_share`` (the share
        of its trials that keep every constraint), ``target_miss_median`` and ``robust_front``
        (whether no other point beats it on both quantiles).
    trials_table : pandas.DataFrame
        One row per point and trial: ``point``, then
        :data:`~pareto_rovers.analysis.stress.STRESS_COLUMNS`.
    """

    scenario: str
    perturbation: Perturbation
    trials: int
    seed: int
    target_tol: float
    quantile: float
    points: pd.DataFrame
    trials_table: pd.DataFrame

    def to_dict(self) -> dict[str, Any]:
        """JSON-ready summary (``robust.json``)."""
        pts = self.points
        return {
            "scenario": self.scenario,
            "perturbation": self.perturbation.to_dict(),
            "trials": self.trials,
            "seed": self.seed,
            "target_tol": self.target_tol,
            "quantiles": {"f1": self.quantile, "f2": 1.0 - self.quantile},
            "points": int(len(pts)),
            "robust_front_points": int(pts["robust_front"].sum()),
            "feasible_share_median": float(pts["feasible_share"].median()) if len(pts) else None,
        }


def robust_front(
    scenario: Scenario,
    X: np.ndarray,
    perturbation: Perturbation,
    *,
    trials: int = ROBUST_TRIALS,
    seed: int = 0,
    target_tol: float | None = None,
    quantile: float = ROBUST_QUANTILE,
) -> RobustFront:
    """Stress every design of a front and take each at a quantile: a robust front.

    Parameters
    ----------
    scenario : Scenario
        The mission.
    X : numpy.ndarray
        ``(n, n_var)`` the front's designs.
    perturbation : Perturbation
        What goes wrong.
    trials : int
        Trials per design (the same trials for every design).
    seed : int
        Seed of the trials.
    target_tol : float, optional
        The target tolerance ``feasible`` is judged with (default: the scenario's).
    quantile : float
        The quantile of f1, in ``(0, 1)``; f2 is taken at ``1 - quantile`` (0.1: the f1 that
        90% of trials reach and the f2 that 90% stay below).

    Returns
    -------
    RobustFront
    """
    if not 0.0 < quantile < 1.0:
        raise PerturbationError("quantile", f"must be in (0, 1), got {quantile!r}")
    X = np.atleast_2d(np.asarray(X, float))
    rows = stress_designs(scenario, X, perturbation, trials=trials, seed=seed,
                          target_tol=target_tol)  # fmt: skip
    rows = rows.rename(columns={"design": "point"})
    nominal = measure(scenario, simulate_trials(scenario, X, Perturbation(), trials=1))
    g = rows.groupby("point", sort=True)
    f1q = g["f1"].quantile(quantile).to_numpy()
    f2q = g["f2"].quantile(1.0 - quantile).to_numpy()
    points = pd.DataFrame(
        {
            "point": np.arange(len(X)),
            "f1": nominal["f1"].to_numpy(),
            "f2": nominal["f2"].to_numpy(),
            "f1_robust": f1q,
            "f2_robust": f2q,
            "feasible_share": g["feasible"].mean().to_numpy(),
            "target_miss_median": g["target_miss"].median().to_numpy(),
        }
    )
    points["robust_front"] = nondominated_mask(np.column_stack([-f1q, f2q])) if len(X) else []
    return RobustFront(
        scenario=scenario.name,
        perturbation=perturbation,
        trials=int(trials),
        seed=int(seed),
        target_tol=float(scenario.target_tol if target_tol is None else target_tol),
        quantile=float(quantile),
        points=points,
        trials_table=rows,
    )
