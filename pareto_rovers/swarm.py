"""Swarm dynamics: consensus headings and step-by-step positions for a batch of designs."""

from __future__ import annotations

import dataclasses

import numpy as np

from .design import DesignLayout
from .scenario import Scenario

__all__ = ["Trajectory", "simulate"]


@dataclasses.dataclass(frozen=True)
class Trajectory:
    """Headings and positions of every agent for a batch of ``n`` designs.

    Attributes
    ----------
    headings : numpy.ndarray
        ``(n, T+1, m)`` radians; ``headings[:, 0] == 0`` (every agent starts at heading 0).
    positions : numpy.ndarray
        ``(n, T+1, m, 2)``, ``[..., 0]`` is X and ``[..., 1]`` is Y; ``positions[:, 0]`` is the
        scenario's ``start``.
    weights : numpy.ndarray
        ``(n, m-1, m)`` follower weight matrices the headings were computed with.
    """

    headings: np.ndarray
    positions: np.ndarray
    weights: np.ndarray

    @property
    def n(self) -> int:
        """Batch size."""
        return self.headings.shape[0]


def simulate(scenario: Scenario, X: np.ndarray) -> Trajectory:
    """Run the consensus dynamics and kinematics for every design in ``X``.

    For ``t = 0 .. T-1``: follower ``i`` takes ``h_i(t+1) = sum_j w_ij h_j(t)``, summed over
    ``j`` in agent order; the leader takes its design heading ``h_L(t+1)``. Then every agent
    steps ``X(t+1) = X(t) + alpha sin h(t+1)``, ``Y(t+1) = Y(t) + alpha cos h(t+1)``,
    accumulated in time order from ``start``.

    Parameters
    ----------
    scenario : Scenario
        The mission.
    X : numpy.ndarray
        ``(n, n_var)`` design vectors (a single ``(n_var,)`` vector is treated as ``n = 1``).

    Returns
    -------
    Trajectory
    """
    layout = DesignLayout(scenario)
    X = layout.as_batch(X)
    n, T, m = X.shape[0], scenario.steps, scenario.n_agents
    W = layout.weights(X)
    headings = np.zeros((n, T + 1, m))
    headings[:, 1:, m - 1] = layout.headings(X)
    for t in range(T):
        prev = headings[:, t, :]
        acc = W[:, :, 0] * prev[:, None, 0]
        for j in range(1, m):
            acc = acc + W[:, :, j] * prev[:, None, j]
        headings[:, t + 1, : m - 1] = acc
    alpha = scenario.step_length
    step = np.stack([alpha * np.sin(headings[:, 1:]), alpha * np.cos(headings[:, 1:])], axis=-1)
    positions = np.empty((n, T + 1, m, 2))
    positions[:, 0] = scenario.start_array
    for t in range(T):
        positions[:, t + 1] = positions[:, t] + step[:, t]
    return Trajectory(headings=headings, positions=positions, weights=W)
