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
import math
from typing import Any

import numpy as np
from pymoo.core.problem import Problem

from .perturbed import Perturbation, PerturbationError, draw_trials, simulate_trials
from .problem import RoverProblem
from .scenario import Scenario
from .trial_measures import measure

__all__ = ["RobustSettings", "RobustRoverProblem", "ROBUST_KEYS"]

#: The keys of a ``[robust]`` table (and of :class:`RobustSettings`).
ROBUST_KEYS = (
    "trials",
    "seed",
    "heading_noise",
    "link_loss",
    "rover_loss",
    "leader_can_fail",
    "quantile",
    "target_tol",
    "min_share",
)
#: Trajectory columns (designs x trials) simulated at once.
CHUNK_COLUMNS = 4096


@dataclasses.dataclass(frozen=True)
class RobustSettings:
    """What a robust optimization optimizes for.

    Parameters
    ----------
    trials : int
        Trials per design (``>= 1``; the same for every design).
    seed : int
        Seed of the trials (``>= 0``).
    heading_noise, link_loss, rover_loss, leader_can_fail
        The :class:`~pareto_rovers.model.perturbed.Perturbation`.
    quantile : float
        f1 is taken at this quantile of the trials, f2 at ``1 - quantile`` (in ``(0, 1)``).
    target_tol : float or None
        The target tolerance a trial is judged by (``> 0``; ``None``: the scenario's).
    min_share : float
        A design is feasible when at least this share of its trials keep every constraint
        (in ``[0, 1]``), besides its nominal constraints.
    """

    trials: int = 64
    seed: int = 0
    heading_noise: float = 0.0
    link_loss: float = 0.0
    rover_loss: int = 0
    leader_can_fail: bool = False
    quantile: float = 0.1
    target_tol: float | None = None
    min_share: float = 0.9

    def __post_init__(self) -> None:
        def whole(v) -> bool:
            return isinstance(v, int) and not isinstance(v, bool)

        def real(v) -> bool:
            return isinstance(v, (int, float)) and not isinstance(v, bool) and math.isfinite(v)

        if not whole(self.trials) or self.trials < 1:
            raise PerturbationError("trials", f"must be an integer >= 1, got {self.trials!r}")
        if not whole(self.seed) or self.seed < 0:
            raise PerturbationError("seed", f"must be an integer >= 0, got {self.seed!r}")
        if not real(self.quantile) or not 0 < self.quantile < 1:
            raise PerturbationError("quantile", f"must be in (0, 1), got {self.quantile!r}")
        t = self.target_tol
        if t is not None and (not real(t) or t <= 0):
            raise PerturbationError("target_tol", f"must be a number > 0, got {t!r}")
        if not real(self.min_share) or not 0 <= self.min_share <= 1:
            raise PerturbationError("min_share", f"must be in [0, 1], got {self.min_share!r}")
        self.perturbation  # noqa: B018 - checks the perturbation's own fields

    @classmethod
    def from_mapping(cls, values: dict[str, Any]) -> RobustSettings:
        """From a ``[robust]`` table; an unknown key raises ``PerturbationError`` naming it."""
        for key in values:
            if key not in ROBUST_KEYS:
                raise PerturbationError(key, f"unknown key (allowed: {', '.join(ROBUST_KEYS)})")
        return cls(**values)

    @property
    def perturbation(self) -> Perturbation:
        """The perturbation of these settings."""
        return Perturbation(
            heading_noise=self.heading_noise,
            link_loss=self.link_loss,
            rover_loss=self.rover_loss,
            leader_can_fail=self.leader_can_fail,
        )

    def to_dict(self) -> dict[str, Any]:
        """JSON-ready fields."""
        return dataclasses.asdict(self)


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
