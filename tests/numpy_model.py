"""The mission's simulation, objectives and constraints written with numpy array operations.

The compiled kernel (``pareto_rovers.model.kernel``) is held to these numbers bit for bit
(tests/test_kernel.py): the consensus sum over neighbour slots left to right, positions
accumulated in time order, f2 and the value-map sum as numpy reduces a contiguous row.
"""

from __future__ import annotations

import numpy as np

from pareto_rovers.model import kernel
from pareto_rovers.model.constraints import constraints
from pareto_rovers.model.design import DesignLayout
from pareto_rovers.model.objectives import objectives
from pareto_rovers.model.swarm import Trajectory, neighbour_slots


def sincos(x: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """The model's sine and cosine (``kernel.sincos``) as numpy array operations."""
    k = kernel
    x = np.asarray(x, dtype=float)
    with np.errstate(invalid="ignore", over="ignore"):  # far values are replaced below
        return _sincos(x, k)


def _sincos(x, k):
    fn = np.rint(x * k._INVPIO2)
    r = x - fn * k._PIO2_1
    w = fn * k._PIO2_2
    t = r
    r = t - w
    w = fn * k._PIO2_2T - ((t - r) - w)
    y0 = r - w
    y1 = (r - y0) - w
    z = y0 * y0
    ww = z * z
    rs = k._S2 + z * (k._S3 + z * k._S4) + z * ww * (k._S5 + z * k._S6)
    v = z * y0
    s = y0 - ((z * (0.5 * y1 - v * rs) - y1) - v * k._S1)
    rc = z * (k._C1 + z * (k._C2 + z * k._C3)) + ww * ww * (k._C4 + z * (k._C5 + z * k._C6))
    hz = 0.5 * z
    w1 = 1.0 - hz
    c = w1 + (((1.0 - w1) - hz) + (z * rc - y0 * y1))
    q = fn - 4.0 * np.floor(fn * 0.25)
    odd = (q == 1.0) | (q == 3.0)
    sn, cs = np.where(odd, c, s), np.where(odd, s, c)
    sn, cs = np.where(q >= 2.0, -sn, sn), np.where((q == 1.0) | (q == 2.0), -cs, cs)
    far = np.abs(x) > k._REDUCED_UP_TO  # the platform's beyond the reduction's range
    return np.where(far, np.sin(x), sn), np.where(far, np.cos(x), cs)


def libm_sincos(x: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """The platform's ``np.sin`` and ``np.cos`` (how the model computed them before its own)."""
    return np.sin(x), np.cos(x)


def positions(scenario, h: np.ndarray, trig=sincos) -> tuple[np.ndarray, np.ndarray]:
    """``(T+1, m, n)`` X and Y from headings: steps ``trig(h) * alpha`` added in time order."""
    start, alpha = scenario.start_array, scenario.step_length
    out = []
    for k, part in enumerate(trig(h[1:])):
        inc = np.empty(h.shape)
        inc[0] = start[:, k, None]
        inc[1:] = part * alpha
        out.append(np.cumsum(inc, axis=0))
    return out[0], out[1]


def simulate(scenario, X, trig=sincos) -> Trajectory:
    """Headings and positions of a batch, with numpy (the kernel's reference).

    ``trig`` computes ``(sin, cos)`` of the headings: the model's own (:func:`sincos`) or the
    platform's (:func:`libm_sincos`, the benchmarks' baseline).
    """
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
    x, y = positions(scenario, h, trig)
    return Trajectory(h=h, x=x, y=y, weights=W)


def evaluate(scenario, X):
    """``(trajectory, objectives, constraints)`` of a batch, with numpy."""
    X = DesignLayout(scenario).as_batch(X)
    tr = simulate(scenario, X)
    return tr, objectives(scenario, tr), constraints(scenario, tr, X)


#: The numpy formulation evaluates a large batch in chunks of about this many positions.
EVAL_CHUNK = 2**20


def problem_values(scenario, X, trig=sincos) -> dict:
    """``F``, ``G``, ``H`` of a batch as pymoo gets them, with numpy (chunks kept in cache)."""
    from pareto_rovers.senses import ROVER_SENSES

    s = scenario
    X = DesignLayout(s).as_batch(X)
    step = max(1, EVAL_CHUNK // (s.n_agents * (s.steps + 1)))
    F, G, H = [], [], []
    for k in range(0, len(X), step):
        xk = X[k : k + step]
        tr = simulate(s, xk, trig)
        ob = objectives(s, tr, margin=False)
        c = constraints(s, tr, xk)
        F.append(ROVER_SENSES.minimized_columns(ob.f1, ob.f2))
        G.append(c.G)
        H.append(c.H)
    return {"F": np.concatenate(F), "G": np.concatenate(G), "H": np.concatenate(H)}


def tangents(scenario, x):
    """``(dh, dx, dy)`` of one design, with numpy: one matrix product per step."""
    layout = DesignLayout(scenario)
    tr = simulate(scenario, x)
    T, m, L = scenario.steps, scenario.n_agents, scenario.leader
    nv, nw = layout.n_var, layout.n_weights
    h = tr.h[:, :, 0]
    dh = np.zeros((T + 1, m, nv))
    dh[1 + np.arange(T), L, nw + layout.heading_of_time] = 1.0
    var, row, col, coef = layout.weight_jacobian()
    forcing = np.zeros((T, m - 1, nv))
    np.add.at(forcing, (slice(None), row, var), coef * h[:-1, col])
    W = tr.weights[0]
    for t in range(T):
        dh[t + 1, : m - 1] = W @ dh[t] + forcing[t]
    sin_h, cos_h = sincos(h[1:])
    a = scenario.step_length
    dx, dy = np.zeros_like(dh), np.zeros_like(dh)
    dx[1:] = np.cumsum(dh[1:] * (a * cos_h)[:, :, None], axis=0)
    dy[1:] = np.cumsum(dh[1:] * (-a * sin_h)[:, :, None], axis=0)
    return dh, dx, dy
