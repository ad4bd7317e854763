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

import numpy as np
from pymoo.core.problem import Problem

from .perturbed import draw_trials, simulate_trials
from .problem import RoverProblem, evaluate_designs
from .scenario import Scenario
from .trial_measures import measure
from .trial_settings import ROBUST_KEYS, RobustSettings

__all__ = ["RobustSettings", "RobustRoverProblem", "ROBUST_KEYS"]

#: Trajectory columns (designs x trials) simulated at once.
CHUNK_COLUMNS = 4096
#: Designs whose values a problem remembers (about 40 MB at Simulation II's 42 variables);
#: past it the memory starts again.
MEMO_DESIGNS = 100_000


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
    settings : RobustSettings, optional
        The trials, the perturbation, the quantile and the feasibility rule (default: the
        scenario's ``robust`` table).
    **kwargs
        Passed to :class:`pymoo.core.problem.Problem`.
    """

    def __init__(
        self, scenario: Scenario, settings: RobustSettings | None = None, **kwargs
    ) -> None:
        settings = scenario.robust if settings is None else settings
        if settings is None:
            raise ValueError(f"scenario {scenario.name!r} has no [robust] table: pass settings")
        self.scenario = scenario
        self.settings = settings
        self.nominal = RoverProblem(scenario)
        self.draws = draw_trials(scenario, settings.perturbation, trials=settings.trials,
                                 seed=settings.seed)  # fmt: skip
        self.constraint_names = (*self.nominal.constraint_names, "kept_share")
        self._memo: dict[bytes, np.ndarray] = {}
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
        """Per design: ``f1`` and ``f2`` at their quantiles, the ``kept`` share, ``feasible``.

        ``feasible``: the nominal constraints hold and ``kept >= min_share``. A design's
        values depend on the design alone (not on the batch it comes in), so they are
        remembered: a design met again (a parent in the next generation, an archive's
        member) is not simulated again.
        """
        X = np.atleast_2d(np.asarray(X, float))
        keys = [row.tobytes() for row in X]
        new = list(dict.fromkeys(k for k in keys if k not in self._memo))
        if new:
            if len(self._memo) + len(new) > MEMO_DESIGNS:
                self._memo.clear()
            rows = {k: i for i, k in enumerate(keys)}
            values = self._simulate(X[[rows[k] for k in new]])
            self._memo.update(zip(new, values, strict=True))
        v = np.array([self._memo[k] for k in keys]).reshape(len(X), 4)
        return {"f1": v[:, 0], "f2": v[:, 1], "kept": v[:, 2], "feasible": v[:, 3] > 0}

    def _simulate(self, X: np.ndarray) -> np.ndarray:
        """``(n, 4)``: f1 and f2 quantiles, kept share, feasible (1.0 or 0.0) of designs X."""
        s, k = self.settings, self.settings.trials
        per = max(1, CHUNK_COLUMNS // k)
        out = np.empty((len(X), 4))
        out[:, 3] = evaluate_designs(self.scenario, X, margin=False).feasible
        for a in range(0, len(X), per):
            xa = X[a : a + per]
            tr = simulate_trials(self.scenario, xa, s.perturbation, trials=k, draws=self.draws)
            m = measure(self.scenario, tr, s.target_tol)
            shape = (len(xa), k)  # design-major: each design's trials in a row
            f1 = m["f1"].to_numpy().reshape(shape)
            f2 = m["f2"].to_numpy().reshape(shape)
            out[a : a + per, 0] = np.quantile(f1, s.quantile, axis=1)
            out[a : a + per, 1] = np.quantile(f2, 1.0 - s.quantile, axis=1)
            out[a : a + per, 2] = m["feasible"].to_numpy().reshape(shape).mean(axis=1)
        out[:, 3] *= out[:, 2] >= s.min_share
        return out

    def _evaluate(self, x, out, *args, **kwargs):  # noqa: D102 - pymoo hook
        nominal = self.nominal.evaluate(x, return_as_dictionary=True)
        r = self.robust_values(x)
        out["F"] = np.column_stack([-r["f1"], r["f2"]])
        out["G"] = np.hstack([nominal["G"], (self.settings.min_share - r["kept"])[:, None]])
        out["H"] = nominal["H"]
