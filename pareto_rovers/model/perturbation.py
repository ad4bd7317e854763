"""What goes wrong on the way: the :class:`Perturbation` of a perturbed mission, checked.

The perturbed simulation itself is :mod:`pareto_rovers.model.perturbed`; its conventions are
those of docs/model.md ("The perturbed mission").
"""

from __future__ import annotations

import dataclasses
import math
from typing import Any, Protocol

__all__ = ["Perturbation", "PerturbationError", "finite_number"]


class _Rovers(Protocol):
    """What :meth:`Perturbation.check` reads of a scenario: its number of rovers."""

    n_agents: int


def finite_number(v) -> bool:
    """Whether ``v`` is a finite int or float (not a bool)."""
    return isinstance(v, (int, float)) and not isinstance(v, bool) and math.isfinite(v)


@dataclasses.dataclass(frozen=True)
class Perturbation:
    """What goes wrong on the way: heading noise, lost links, lost rovers.

    Parameters
    ----------
    heading_noise : float
        Standard deviation of the noise on every executed heading, radians, ``>= 0``.
    link_loss : float
        Probability that a directed follower edge is down at a step, in ``[0, 1]``.
    rover_loss : int
        Rovers that stop during the mission, ``0 <= K < n_agents`` (followers only unless
        ``leader_can_fail``).
    leader_can_fail : bool
        Whether the leader may be among the lost rovers.
    """

    heading_noise: float = 0.0
    link_loss: float = 0.0
    rover_loss: int = 0
    leader_can_fail: bool = False

    def __post_init__(self) -> None:
        bad = _problem(self)
        if bad:
            key, why = bad
            raise PerturbationError(key, why)

    @property
    def nominal(self) -> bool:
        """Whether nothing is perturbed (the trials are the nominal trajectory)."""
        return self.heading_noise == 0 and self.link_loss == 0 and self.rover_loss == 0

    def check(self, scenario: _Rovers) -> None:
        """Refuse a perturbation the scenario cannot take (``rover_loss`` too large).

        Parameters
        ----------
        scenario : Scenario
            The :class:`~pareto_rovers.model.scenario.Scenario` (only its ``n_agents`` is
            read).

        Raises
        ------
        PerturbationError
            Naming ``rover_loss``.
        """
        if self.rover_loss >= scenario.n_agents:  # followers alone are n_agents - 1
            raise PerturbationError(
                "rover_loss", f"must be below the scenario's {scenario.n_agents} rovers"
            )

    def to_dict(self) -> dict[str, Any]:
        """JSON-ready fields."""
        return dataclasses.asdict(self)


class PerturbationError(ValueError):
    """A bad perturbation value; ``key`` names the field."""

    def __init__(self, key: str, why: str) -> None:
        super().__init__(f"{key}: {why}")
        self.key = key
        self.why = why


def _problem(p: Perturbation) -> tuple[str, str] | None:
    if not finite_number(p.heading_noise) or p.heading_noise < 0:
        return "heading_noise", f"must be a number >= 0 (radians), got {p.heading_noise!r}"
    if not finite_number(p.link_loss) or not 0 <= p.link_loss <= 1:
        return "link_loss", f"must be a probability in [0, 1], got {p.link_loss!r}"
    if not isinstance(p.rover_loss, int) or isinstance(p.rover_loss, bool) or p.rover_loss < 0:
        return "rover_loss", f"must be an integer >= 0, got {p.rover_loss!r}"
    if not isinstance(p.leader_can_fail, bool):
        return "leader_can_fail", f"must be true or false, got {p.leader_can_fail!r}"
    return None
