"""The mission's simulation, objectives and constraints written with numpy array operations.

The compiled kernel (``pareto_rovers.model.kernel``) is held to these numbers bit for bit
(tests/test_kernel.py): the consensus sum over neighbour slots left to right, positions
accumulated in time order, f2 and the value-map sum as numpy reduces a contiguous row.
"""

from __future__ import annotations

import numpy as np

from pareto_rovers.model.constraints import constraints
from pareto_rovers.model.design import DesignLayout
from pareto_rovers.model.objectives import objectives
from pareto_rovers.model.swarm import Trajectory, integrate_positions, neighbour_slots


def simulate(scenario, X) -> Trajectory:
    """Headings and positions of a batch, with numpy (the kernel's reference)."""
    layout = DesignLayout(scenario)
    X = layout.as_batch(X)
    n, T, m = X.shape[0], scenario.steps, scenario.n_agents
    W = layout.weights(X)
    h = np.zeros((T + 1, m, n))
    h[1:, m - 1] = layout.headings(X).T
    f = W.shape[1]
    idx, used = neighbour_slots(scenario.neighbours, f)
    rows = np.arange(f)
    w = np.where(used[:, :, None], W[:, rows[None, :], idx].transpose(1, 2, 0), 0.0)
    for t in range(T):
        prev = h[t]
        acc = w[0] * prev[idx[0]]
        for k in range(1, len(idx)):  # each follower's neighbours in agent order
            acc += w[k] * prev[idx[k]]
        h[t + 1, :f] = acc
    x, y = integrate_positions(scenario, h)
    return Trajectory(h=h, x=x, y=y, weights=W)


def evaluate(scenario, X):
    """``(trajectory, objectives, constraints)`` of a batch, with numpy."""
    X = DesignLayout(scenario).as_batch(X)
    tr = simulate(scenario, X)
    return tr, objectives(scenario, tr), constraints(scenario, tr, X)
