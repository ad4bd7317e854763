"""Swarm dynamics: consensus headings and step-by-step positions for a batch of designs."""

from __future__ import annotations

import dataclasses

import numpy as np

from . import kernel
from .design import DesignLayout
from .scenario import Scenario
from .topology import neighbour_slots

__all__ = [
    "Trajectory",
    "Tangents",
    "simulate",
    "tangents",
    "neighbour_slots",
    "integrate_positions",
    "trig",
]


@dataclasses.dataclass(frozen=True)
class Trajectory:
    """Headings and positions of every agent for a batch of ``n`` designs.

    The fields are time-major, batch-last arrays (fast reductions per design); the
    properties give the batch-first views of the public API.

    Attributes
    ----------
    h : numpy.ndarray
        ``(T+1, m, n)`` headings in radians; ``h[0] == 0`` (every agent starts at heading 0).
    x, y : numpy.ndarray
        ``(T+1, m, n)`` coordinates; ``[0]`` is the scenario's ``start``.
    weights : numpy.ndarray
        ``(n, m-1, m)`` follower weight matrices the headings were computed with.
    """

    h: np.ndarray
    x: np.ndarray
    y: np.ndarray
    weights: np.ndarray

    @property
    def n(self) -> int:
        """Batch size."""
        return self.h.shape[2]

    def end(self, agent: int) -> np.ndarray:
        """``(n, 2)`` final position of one agent."""
        return np.column_stack([self.x[-1, agent], self.y[-1, agent]])

    @property
    def headings(self) -> np.ndarray:
        """``(n, T+1, m)`` headings."""
        return np.ascontiguousarray(self.h.transpose(2, 0, 1))

    @property
    def positions(self) -> np.ndarray:
        """``(n, T+1, m, 2)`` positions; ``[..., 0]`` is X, ``[..., 1]`` is Y."""
        return np.stack([self.x, self.y], axis=-1).transpose(2, 0, 1, 3).copy()


def simulate(scenario: Scenario, X: np.ndarray) -> Trajectory:
    """Run the consensus dynamics and kinematics for every design in ``X``.

    For ``t = 0 .. T-1``: follower ``i`` takes ``h_i(t+1) = sum_j w_ij h_j(t)``, summed over
    ``j`` in agent order (its neighbour slots, :func:`neighbour_slots`, left to right); the
    leader takes its design heading ``h_L(t+1)``. Then every agent steps
    ``X(t+1) = X(t) + alpha sin h(t+1)``, ``Y(t+1) = Y(t) + alpha cos h(t+1)``, accumulated in
    time order from ``start``. Computed by the compiled kernel
    (:func:`~pareto_rovers.model.kernel.simulate_batch`), designs in parallel.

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
    h, x, y = (np.empty((T + 1, m, n)) for _ in range(3))
    idx, used = scenario.slots
    HL, start, alpha = leader_headings(layout, X), scenario.start_array, scenario.step_length
    with kernel.threads_for(n * m * T):
        kernel.simulate_batch(W, HL, idx, used, start, float(alpha), h, x, y)
    return Trajectory(h=h, x=x, y=y, weights=W)


def integrate_positions(
    scenario: Scenario, h: np.ndarray, moving: np.ndarray | None = None
) -> tuple[np.ndarray, np.ndarray]:
    """Positions ``(T+1, m, n)`` X and Y from headings ``h`` ``(T+1, m, n)``, from ``start``.

    ``P(t+1) = P(t) + alpha (sin, cos) h(t+1)``, accumulated in time order. ``moving``
    ``(T, m, n)`` bool, optional: a step is taken only where it is true (a lost rover's
    later steps are exact zeros; the perturbed mission).
    """
    T, m, n = h.shape[0] - 1, h.shape[1], h.shape[2]
    start, alpha = scenario.start_array, scenario.step_length
    steps = trig(h[1:])
    coords = []
    for k in (0, 1):
        inc = np.empty((T + 1, m, n))
        inc[0] = start[:, k, None]
        np.multiply(steps[k], alpha, out=inc[1:])  # trig(h) * alpha, as the kernel has it
        if moving is not None:
            inc[1:] *= moving
        # P(t+1) = P(t) + step, accumulated in time order. Both branches do the same
        # sequential additions (same bits); the in-place loop is faster on large batches.
        if n >= 256:
            for t in range(T):
                inc[t + 1] += inc[t]
            coords.append(inc)
        else:
            coords.append(np.cumsum(inc, axis=0))
    return coords[0], coords[1]


def trig(h: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """``(sin h, cos h)`` of an array of headings, as the model computes them.

    The model's own sine and cosine (:func:`~pareto_rovers.model.kernel.sincos`: fdlibm's
    polynomials in plain IEEE arithmetic, within an ulp), not the platform's: the same bits on
    every machine and every library version.
    """
    flat = np.ascontiguousarray(h, dtype=float).ravel()
    s, c = np.empty_like(flat), np.empty_like(flat)
    kernel.sincos_array(flat, s, c)
    return s.reshape(np.shape(h)), c.reshape(np.shape(h))


def leader_headings(layout: DesignLayout, X: np.ndarray) -> np.ndarray:
    """``(n, T)`` C-contiguous leader headings of a batch (the kernel's input)."""
    return np.ascontiguousarray(layout.headings(X), dtype=float)


@dataclasses.dataclass(frozen=True)
class Tangents:
    """Exact first derivatives of one design's trajectory with respect to its variables.

    Attributes
    ----------
    trajectory : Trajectory
        The design's trajectory (``n = 1``).
    dh, dx, dy : numpy.ndarray
        ``(T+1, m, n_var)``: ``d h_a(t) / d x_v``, ``d X_a(t) / d x_v``, ``d Y_a(t) / d x_v``.
    """

    trajectory: Trajectory
    dh: np.ndarray
    dx: np.ndarray
    dy: np.ndarray


def tangents(scenario: Scenario, x: np.ndarray, trajectory: Trajectory | None = None) -> Tangents:
    """Simulate one design and differentiate its trajectory exactly (forward mode).

    The headings are linear in the leader's headings and bilinear in weights and headings:
    ``dh_i(t+1) = sum_j w_ij dh_j(t) + sum_j (dw_ij/dx) h_j(t)`` (over the neighbour slots,
    compiled: :func:`~pareto_rovers.model.kernel.tangents_one`; derivatives need no fixed
    summation order); the leader's ``dh_L(t)`` is 1 for the
    variable that sets ``h_L(t)``. Positions follow as
    ``dX(t) = alpha sum_{s <= t} cos h(s) dh(s)`` and
    ``dY(t) = -alpha sum_{s <= t} sin h(s) dh(s)``. Costs about one simulation of ``n_var``
    designs, without their trigonometry.

    Parameters
    ----------
    scenario : Scenario
        The mission.
    x : numpy.ndarray
        ``(n_var,)`` one design.
    trajectory : Trajectory, optional
        ``simulate(scenario, x)``, when the caller has it already.

    Returns
    -------
    Tangents
    """
    layout = DesignLayout(scenario)
    tr = simulate(scenario, x) if trajectory is None else trajectory
    T, m = scenario.steps, scenario.n_agents
    nv, nw = layout.n_var, layout.n_weights
    h = np.ascontiguousarray(tr.h[:, :, 0])  # (T+1, m)
    var, row, col, coef = (np.ascontiguousarray(c) for c in layout.weight_jacobian())
    lead = np.ascontiguousarray(nw + layout.heading_of_time, dtype=np.int64)
    sin_h, cos_h = trig(h[1:])
    dh, dx, dy = (np.empty((T + 1, m, nv)) for _ in range(3))
    idx, used = scenario.slots
    kernel.tangents_one(
        np.ascontiguousarray(tr.weights[0]), h, idx, used, var.astype(np.int64),
        row.astype(np.int64), col.astype(np.int64), coef.astype(float), lead,
        float(scenario.step_length), sin_h, cos_h, dh, dx, dy,
    )  # fmt: skip
    return Tangents(trajectory=tr, dh=dh, dx=dx, dy=dy)
