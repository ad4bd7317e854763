"""How plans fare in the perturbed mission: each trial measured, the quantiles of a plan.

:func:`stress_designs` runs designs through :func:`~pareto_rovers.model.perturbed.simulate_trials`
in chunks (memory stays bounded whatever the number of trials) and measures each trial: f1,
f2, the leader's miss of the target, the two spacing slacks and whether the trial keeps every
constraint. :func:`stress_design` does it for one chosen plan and returns a
:class:`StressResult` with the nominal values beside the trials'. What a stress perturbs and
how many trials it runs (:class:`~pareto_rovers.model.trial_settings.StressSettings`) is
settled in the model, beside the ``[robust]`` table's settings; this module re-exports it.
"""

from __future__ import annotations

import dataclasses
from typing import Any

import numpy as np
import pandas as pd

from ..model.perturbation import Perturbation
from ..model.perturbed import simulate_trials
from ..model.scenario import Scenario
from ..model.trial_measures import MEASURES, measure
from ..model.trial_settings import DEFAULT_TRIALS, STRESS_KEYS, StressSettings

__all__ = [
    "STRESS_COLUMNS",
    "STRESS_KEYS",
    "StressSettings",
    "MEASURES",
    "QUANTILES",
    "DEFAULT_TRIALS",
    "StressResult",
    "stress_design",
    "stress_designs",
    "measure",
    "fan_positions",
    "FAN_TRIALS",
]

#: Columns of one stressed plan's table (``stress.parquet``).
STRESS_COLUMNS = ("trial", *MEASURES, "feasible")
#: The quantiles a stress prints and stores.
QUANTILES = (0.05, 0.5, 0.95)
#: Trial paths a stress figure draws.
FAN_TRIALS = 200
#: Trajectory columns (designs x trials) simulated at once: bounds the memory of a stress.
CHUNK_COLUMNS = 1024


def stress_designs(
    scenario: Scenario,
    X: np.ndarray,
    perturbation: Perturbation,
    *,
    trials: int = DEFAULT_TRIALS,
    seed: int = 0,
    target_tol: float | None = None,
    chunk: int = CHUNK_COLUMNS,
) -> pd.DataFrame:
    """Every design in ``trials`` trials: columns ``design``, ``trial``, the measures, ``feasible``.

    Every design meets the same trials (common random numbers); the trials are simulated
    ``chunk`` trajectory columns at a time, so the result is the same bits for any chunk.
    """
    X = np.atleast_2d(np.asarray(X, float))
    perturbation.check(scenario)
    per = max(1, chunk // max(1, len(X)))  # trials per chunk, every design at once
    parts = []
    for first in range(0, trials, per):
        n = min(per, trials - first)
        tr = simulate_trials(scenario, X, perturbation, trials=n, seed=seed, first_trial=first)
        part = measure(scenario, tr, target_tol)
        part.insert(0, "trial", np.tile(np.arange(first, first + n), len(X)))
        part.insert(0, "design", np.repeat(np.arange(len(X)), n))
        parts.append(part)
    out = pd.concat(parts, ignore_index=True)
    return out.sort_values(["design", "trial"], kind="stable").reset_index(drop=True)


@dataclasses.dataclass(frozen=True)
class StressResult:
    """One plan in the perturbed mission.

    Attributes
    ----------
    scenario : str
        The scenario's name.
    perturbation : Perturbation
        What went wrong.
    trials, seed : int
        How many trials, from which seed.
    target_tol : float
        The target tolerance ``feasible`` was judged with.
    nominal : dict
        The plan's measures in the nominal mission (the same keys as a trial's).
    data : pandas.DataFrame
        One row per trial, :data:`STRESS_COLUMNS`.
    """

    scenario: str
    perturbation: Perturbation
    trials: int
    seed: int
    target_tol: float
    nominal: dict[str, Any]
    data: pd.DataFrame

    @property
    def feasible_share(self) -> float:
        """The share of trials that keep every constraint."""
        return float(self.data["feasible"].mean())

    def quantiles(self, q=QUANTILES) -> pd.DataFrame:
        """Quantiles of every measure: one row per measure, one column per quantile."""
        Q = self.data[list(MEASURES)].quantile(list(q)).T
        Q.columns = [f"q{round(100 * v):02d}" for v in q]
        return Q

    def to_dict(self) -> dict[str, Any]:
        """JSON-ready summary (``stress.json``)."""
        return {
            "scenario": self.scenario,
            "perturbation": self.perturbation.to_dict(),
            "trials": self.trials,
            "seed": self.seed,
            "target_tol": self.target_tol,
            "nominal": self.nominal,
            "feasible_share": self.feasible_share,
            "quantiles": {
                m: {c: float(v) for c, v in row.items()} for m, row in self.quantiles().iterrows()
            },
        }


def stress_design(
    scenario: Scenario,
    x: np.ndarray,
    perturbation: Perturbation,
    *,
    trials: int = DEFAULT_TRIALS,
    seed: int = 0,
    target_tol: float | None = None,
) -> StressResult:
    """One plan in ``trials`` perturbed trials, with its nominal measures beside them.

    Parameters
    ----------
    scenario : Scenario
        The mission.
    x : numpy.ndarray
        ``(n_var,)`` the plan.
    perturbation : Perturbation
        What goes wrong (heading noise, link loss, rover loss).
    trials : int
        Number of trials.
    seed : int
        Seed of the trials.
    target_tol : float, optional
        The target tolerance a trial's ``feasible`` is judged with (per axis; default the
        scenario's ``target_tol``: under heading noise an open-loop leader almost never meets
        it).

    Returns
    -------
    StressResult
    """
    x = np.asarray(x, float).reshape(-1)
    rows = stress_designs(
        scenario, x[None], perturbation, trials=trials, seed=seed, target_tol=target_tol
    )
    nominal = simulate_trials(scenario, x[None], Perturbation(), trials=1)  # simulate's bits
    nom = measure(scenario, nominal, target_tol).iloc[0].to_dict()
    nom = {k: (bool(v) if k == "feasible" else float(v)) for k, v in nom.items()}
    return StressResult(
        scenario=scenario.name,
        perturbation=perturbation,
        trials=int(trials),
        seed=int(seed),
        target_tol=float(scenario.target_tol if target_tol is None else target_tol),
        nominal=nom,
        data=rows.drop(columns="design"),
    )


def fan_positions(
    scenario: Scenario,
    x: np.ndarray,
    perturbation: Perturbation,
    *,
    trials: int = FAN_TRIALS,
    seed: int = 0,
) -> np.ndarray:
    """The positions of one plan in its first ``trials`` trials: ``(trials, T+1, m, 2)``.

    The same trials as :func:`stress_design` with the same seed (its trials ``0 ..
    trials-1``): the paths a stress figure draws.
    """
    tr = simulate_trials(scenario, np.asarray(x, float)[None], perturbation, trials=trials,
                         seed=seed).trajectory  # fmt: skip
    return tr.positions
