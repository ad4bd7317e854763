"""A chosen design as a plan a robot can run: every rover's time-stamped poses.

Our headings are measured clockwise from ``+Y`` (docs/model.md); ROS (REP 103) and the
waypoint followers of navigation stacks (Nav2) take a yaw counterclockwise from ``+X``. So

    yaw = pi/2 - heading, wrapped to (-pi, pi].

A straight path along ``+Y`` (heading 0) has yaw ``pi/2``. The pose at step ``t`` is the
rover's position after ``t`` steps and the heading it took its last step with (``h(0) = 0``
at the start).
"""

from __future__ import annotations

import dataclasses
from typing import Any

import numpy as np
import pandas as pd

from ..model.objectives import objectives
from ..model.robust import RobustRoverProblem
from ..model.scenario import Scenario
from ..model.swarm import simulate

__all__ = ["PLAN_FORMAT", "Plan", "build_plan", "yaw_from_heading", "ROVER_COLUMNS"]

#: Format tag of plan.json.
PLAN_FORMAT = "pareto_rovers.export.plan/1"
#: Columns of a rover's waypoint CSV.
ROVER_COLUMNS = ("t", "x", "y", "z", "yaw")
UNITS = {
    "t": "step index (0 = start); one step moves a rover by the scenario's step_length",
    "x, y": "the scenario's length unit (that of start, target and step_length); x east, y north",
    "z": "0 (planar)",
    "heading": "radians, clockwise from +y (the paper's and the model's convention)",
    "yaw": "radians, counterclockwise from +x (ROS REP 103): pi/2 - heading in (-pi, pi]",
}


def yaw_from_heading(heading: Any) -> np.ndarray:
    """ROS yaw of a heading: ``pi/2 - heading`` wrapped to ``(-pi, pi]``."""
    a = np.pi / 2 - np.asarray(heading, float)
    yaw = np.pi - np.mod(np.pi - a, 2 * np.pi)
    return np.where(yaw <= -np.pi, np.pi, yaw)  # np.mod may round up to 2 pi


@dataclasses.dataclass(frozen=True, eq=False)
class Plan:
    """A chosen design of a scenario and the poses it gives every rover.

    Attributes
    ----------
    scenario : Scenario
        The mission.
    x : numpy.ndarray
        The design vector.
    method, seed, rule, how : str, int, str, str
        Where it came from and how it was chosen.
    f1, f2, n_cells, area : float, float, int, float
        Its objectives, recomputed by the model.
    weights : numpy.ndarray
        ``(m-1, m)``, rows followers.
    leader_headings : numpy.ndarray
        ``(T,)``, the leader's ``h_L(1) .. h_L(T)``.
    poses : numpy.ndarray
        ``(m, T+1, 3)``: ``x, y, heading`` of every rover at ``t = 0 .. T``.
    robust : dict or None
        A scenario with a ``[robust]`` table: the plan's ``f1`` and ``f2`` at the table's
        quantiles over its trials and the ``kept`` share of trials that keep every constraint
        (what its front holds; ``f1``, ``f2`` above are the nominal mission's).
    """

    scenario: Scenario
    x: np.ndarray
    method: str
    seed: int
    rule: str
    how: str
    f1: float
    f2: float
    n_cells: int
    area: float
    weights: np.ndarray
    leader_headings: np.ndarray
    poses: np.ndarray
    robust: dict[str, float] | None = None

    def rover_table(self, agent: int) -> pd.DataFrame:
        """One rover's waypoints ``t, x, y, z, yaw`` (the form Nav2's waypoint follower reads)."""
        p = self.poses[agent]
        return pd.DataFrame(
            {
                "t": np.arange(len(p), dtype="int64"),
                "x": p[:, 0],
                "y": p[:, 1],
                "z": np.zeros(len(p)),
                "yaw": yaw_from_heading(p[:, 2]),
            }
        )

    def to_dict(self) -> dict[str, Any]:
        """The content of plan.json (plain JSON types)."""
        s = self.scenario
        rovers = []
        for a in range(s.n_agents):
            p = self.poses[a]
            rovers.append(
                {
                    "agent": a,
                    "role": "leader" if a == s.leader else "follower",
                    "poses": [
                        {
                            "t": t,
                            "x": float(x),
                            "y": float(y),
                            "heading": float(h),
                            "yaw": float(yaw_from_heading(h)),
                        }  # fmt: skip
                        for t, (x, y, h) in enumerate(p)
                    ],
                }
            )
        return {
            "format": PLAN_FORMAT,
            "units": UNITS,
            "scenario": s.name,
            "scenario_toml": s.to_toml(),
            "method": self.method,
            "seed": self.seed,
            "rule": self.rule,
            "how": self.how,
            "f1": self.f1,
            "f2": self.f2,
            "n_cells": self.n_cells,
            "area": self.area,
            **({} if self.robust is None else {"robust": self.robust}),
            "weights": self.weights.tolist(),
            "leader_headings": self.leader_headings.tolist(),
            "design": self.x.tolist(),
            "rovers": rovers,
        }


def build_plan(
    scenario: Scenario, x: np.ndarray, *, method: str, seed: int, rule: str, how: str
) -> Plan:
    """Simulate a design and collect its plan.

    Parameters
    ----------
    scenario : Scenario
        The mission.
    x : numpy.ndarray
        ``(n_var,)`` design.
    method, seed, rule, how
        Provenance, stored with the plan.

    Returns
    -------
    Plan
    """
    x = np.asarray(x, float).reshape(-1)
    tr = simulate(scenario, x)
    ob = objectives(scenario, tr, margin=False)
    P = tr.positions[0]  # (T+1, m, 2)
    H = tr.headings[0]  # (T+1, m)
    poses = np.concatenate([P, H[:, :, None]], axis=2).transpose(1, 0, 2)
    return Plan(
        scenario=scenario,
        x=x,
        method=str(method),
        seed=int(seed),
        rule=str(rule),
        how=str(how),
        f1=float(ob.f1[0]),
        f2=float(ob.f2[0]),
        n_cells=int(ob.n_cells[0]),
        area=float(ob.area[0]),
        weights=tr.weights[0],
        leader_headings=H[1:, scenario.leader].copy(),
        poses=np.ascontiguousarray(poses),
        robust=_robust_values(scenario, x),
    )


def _robust_values(scenario: Scenario, x: np.ndarray) -> dict[str, float] | None:
    """A robust scenario's quantiles and kept share of one design (None: nominal scenario)."""
    if scenario.robust is None:
        return None
    r = RobustRoverProblem(scenario).robust_values(x)
    return {"f1": float(r["f1"][0]), "f2": float(r["f2"][0]), "kept": float(r["kept"][0])}
