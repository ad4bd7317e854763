"""The mission optimized for its perturbed trials: quantile objectives, a share-of-trials rule.

:class:`RobustRoverProblem` is a vectorized pymoo ``Problem`` whose objectives are a
quantile of each design's f1 over a fixed set of perturbed trials (f1 maximized: a low
quantile, the area most trials reach) and the opposite quantile of its f2. Every design of
every generation meets the same trials (common random numbers: trials ``0 .. trials-1`` of
the settings' seed, drawn once), so selection compares like with like and a design's values
never change between generations. Feasible: the nominal constraints hold (the plan as
designed) and at least ``min_share`` of its trials keep every constraint
(:func:`~pareto_rovers.model.trial_measures.measure`, the target within ``target_tol``).
"""

from __future__ import annotations

import dataclasses
from typing import ClassVar

import numpy as np
from pymoo.core.problem import Problem

from .perturbed import PerturbationError, draw_trials, simulate_trials
from .problem import RoverProblem
from .scenario import Scenario
from .trial_measures import measure
from .trial_settings import TrialSettings, finite_number

__all__ = ["RobustSettings", "RobustRoverProblem", "ROBUST_KEYS"]

#: Trajectory columns (designs x trials) simulated at once.
CHUNK_COLUMNS = 4096


@dataclasses.dataclass(frozen=True)
class RobustSettings(TrialSettings):
    """What a robust optimization optimizes for.

    The fields of :class:`~pareto_rovers.model.trial_settings.TrialSettings` (``trials``
    per design, the same for every design), and:

    Parameters
    ----------
    quantile : float
        f1 is taken at this quantile of the trials, f2 at ``1 - quantile`` (in ``(0, 1)``).
    min_share : float
        A design is feasible when at least this share of its trials keep every constraint
        (in ``[0, 1]``), besides its nominal constraints.
    """

    KEYS: ClassVar[tuple[str, ...]] = (*TrialSettings.KEYS, "quantile", "min_share")

    trials: int = 64
    quantile: float = 0.1
    min_share: float = 0.9

    def __post_init__(self) -> None:
        super().__post_init__()
        q, share = self.quantile, self.min_share
        if not finite_number(q) or not 0 < q < 1:
            raise PerturbationError("quantile", f"must be in (0, 1), got {q!r}")
        if not finite_number(share) or not 0 <= share <= 1:
            raise PerturbationError("min_share", f"must be in [0, 1], got {share!r}")


#: The keys of a ``[robust]`` table.
ROBUST_KEYS = RobustSettings.KEYS


class RobustRoverProblem(Problem):
    """The mission's quantile objectives over fixed perturbed trials, as a pymoo problem.

    ``F = [-q(f1), q'(f2)]`` with ``q`` the settings' quantile over the trials and ``q'`` one
    minus it; ``G <= 0``: the nominal :class:`~pareto_rovers.model.problem.RoverProblem`
    inequalities, then ``min_share - kept``, ``kept`` the share of the design's trials that
    keep every constraint; ``H = 0``: the nominal weight rows. Pair it with the nominal
    problem's repair (:class:`~pareto_rovers.model.repair.RoverRepair`).

    Parameters
    ----------
    scenario : Scenario
        The mission.
    settings : RobustSettings
        The trials, the perturbation, the quantile and the feasibility rule.
    **kwargs
        Passed to :class:`pymoo.core.problem.Problem`.
    """

    def __init__(self, scenario: Scenario, settings: RobustSettings, **kwargs) -> None:
        self.scenario = scenario
        self.settings = settings
        self.nominal = RoverProblem(scenario)
        self.draws = draw_trials(scenario, settings.perturbation, trials=settings.trials,
                                 seed=settings.seed)  # fmt: skip
        self.constraint_names = (*self.nominal.constraint_names, "kept_share")
        super().__init__(
            n_var=self.nominal.n_var,
            n_obj=2,
            n_ieq_constr=self.nominal.n_ieq_constr + 1,
            n_eq_constr=self.nominal.n_eq_constr,
            xl=self.nominal.xl,
            xu=self.nominal.xu,
            **kwargs,
        )

    def robust_values(self, X: np.ndarray) -> dict[str, np.ndarray]:
        """Per design: ``f1`` and ``f2`` at their quantiles and the ``kept`` share of trials."""
        s, k = self.settings, self.settings.trials
        X = np.atleast_2d(np.asarray(X, float))
        per = max(1, CHUNK_COLUMNS // k)
        f1, f2, kept = (np.empty(len(X)) for _ in range(3))
        for a in range(0, len(X), per):
            xa = X[a : a + per]
            tr = simulate_trials(self.scenario, xa, s.perturbation, trials=k, draws=self.draws)
            m = measure(self.scenario, tr, s.target_tol)
            shape = (len(xa), k)  # design-major: each design's trials in a row
            f1[a : a + per] = np.quantile(m["f1"].to_numpy().reshape(shape), s.quantile, axis=1)
            f2[a : a + per] = np.quantile(
                m["f2"].to_numpy().reshape(shape), 1.0 - s.quantile, axis=1
            )
            kept[a : a + per] = m["feasible"].to_numpy().reshape(shape).mean(axis=1)
        return {"f1": f1, "f2": f2, "kept": kept}

    def _evaluate(self, x, out, *args, **kwargs):  # noqa: D102 - pymoo hook
        nominal = self.nominal.evaluate(x, return_as_dictionary=True)
        r = self.robust_values(x)
        out["F"] = np.column_stack([-r["f1"], r["f2"]])
        out["G"] = np.hstack([nominal["G"], (self.settings.min_share - r["kept"])[:, None]])
        out["H"] = nominal["H"]
