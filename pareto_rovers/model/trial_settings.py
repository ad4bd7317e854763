"""Settings of a set of perturbed trials: how many, from which seed, what goes wrong.

:class:`TrialSettings` is what a ``[stress]`` table (:class:`StressSettings`) and a
``[robust]`` table (:class:`RobustSettings`) share; each adds its own fields and checks.
"""

from __future__ import annotations

import dataclasses
from typing import Any, ClassVar

from .perturbation import Perturbation, PerturbationError, finite_number

__all__ = [
    "TrialSettings",
    "StressSettings",
    "STRESS_KEYS",
    "DEFAULT_TRIALS",
    "RobustSettings",
    "ROBUST_KEYS",
]

#: Trials of one stressed plan by default (a ``[stress]`` table's ``trials``).
DEFAULT_TRIALS = 1000


def _whole(v) -> bool:
    return isinstance(v, int) and not isinstance(v, bool)


@dataclasses.dataclass(frozen=True)
class TrialSettings:
    """Trials, their seed, the perturbation and the target tolerance they are judged by.

    Parameters
    ----------
    trials : int
        Trials per plan (``>= 1``).
    seed : int
        Seed of the trials (``>= 0``).
    heading_noise, link_loss, rover_loss, leader_can_fail
        The :class:`~pareto_rovers.model.perturbed.Perturbation`.
    target_tol : float or None
        The target tolerance a trial is judged with (``> 0``; ``None``: the scenario's).
    """

    #: The keys of the table these settings are read from (a subclass adds its own).
    KEYS: ClassVar[tuple[str, ...]] = (
        "trials",
        "seed",
        "heading_noise",
        "link_loss",
        "rover_loss",
        "leader_can_fail",
        "target_tol",
    )

    trials: int = 1
    seed: int = 0
    heading_noise: float = 0.0
    link_loss: float = 0.0
    rover_loss: int = 0
    leader_can_fail: bool = False
    target_tol: float | None = None

    def __post_init__(self) -> None:
        if not _whole(self.trials) or self.trials < 1:
            raise PerturbationError("trials", f"must be an integer >= 1, got {self.trials!r}")
        if not _whole(self.seed) or self.seed < 0:
            raise PerturbationError("seed", f"must be an integer >= 0, got {self.seed!r}")
        t = self.target_tol
        if t is not None and (not finite_number(t) or t <= 0):
            raise PerturbationError("target_tol", f"must be a number > 0, got {t!r}")
        self.perturbation  # noqa: B018 - checks the perturbation's own fields

    @classmethod
    def from_mapping(cls, values: dict[str, Any]):
        """From a table; an unknown key raises ``PerturbationError`` naming it."""
        for key in values:
            if key not in cls.KEYS:
                raise PerturbationError(key, f"unknown key (allowed: {', '.join(cls.KEYS)})")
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

    def to_table(self) -> dict[str, Any]:
        """The fields as a TOML table (``target_tol`` left out when it is the scenario's)."""
        return {k: v for k, v in self.to_dict().items() if v is not None}


@dataclasses.dataclass(frozen=True)
class StressSettings(TrialSettings):
    """A stress as a sweep file's ``[stress]`` table or the ``stress`` flags give it.

    The fields of :class:`~pareto_rovers.model.trial_settings.TrialSettings`; ``trials``
    defaults to :data:`DEFAULT_TRIALS`.
    """

    trials: int = DEFAULT_TRIALS


#: The keys of a ``[stress]`` table.
STRESS_KEYS = StressSettings.KEYS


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

    @property
    def percents(self) -> tuple[float, float]:
        """The quantiles of f1 and f2 in percent (``10, 90`` at the default)."""
        q = round(100 * self.quantile, 6)
        return q, round(100 - q, 6)

    def __post_init__(self) -> None:
        super().__post_init__()
        q, share = self.quantile, self.min_share
        if not finite_number(q) or not 0 < q < 1:
            raise PerturbationError("quantile", f"must be in (0, 1), got {q!r}")
        if not finite_number(share) or not 0 <= share <= 1:
            raise PerturbationError("min_share", f"must be in [0, 1], got {share!r}")


#: The keys of a ``[robust]`` table.
ROBUST_KEYS = RobustSettings.KEYS
