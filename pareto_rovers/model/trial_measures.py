"""What a perturbed trial is judged by: f1, f2, the target miss, spacing slacks, feasibility.

:func:`measure` takes the trials :func:`~pareto_rovers.model.perturbed.simulate_trials`
simulated and gives one row per trajectory; a stress (:mod:`pareto_rovers.analysis.stress`)
and a robust problem (:mod:`pareto_rovers.model.robust`) both judge trials by it.
"""

from __future__ import annotations

import numpy as np
import pandas as pd

from .constraints import ROW_SUM_TOL, constraints
from .objectives import objectives
from .perturbed import Trials
from .scenario import Scenario

__all__ = ["MEASURES", "measure"]

#: The per-trial measures, in column order.
MEASURES = ("f1", "f2", "target_miss", "min_spacing_slack", "max_spacing_slack")


def measure(scenario: Scenario, trials: Trials, target_tol: float | None = None) -> pd.DataFrame:
    """Each simulated trial's measures, one row per column of ``trials``.

    ``target_miss``: the leader's distance from the target at ``T``. ``min_spacing_slack``:
    the smallest ``distance - min_spacing`` of any follower to the leader over ``t = 1 .. T``
    (below 0: too close; the per-axis form with ``spacing_norm = "axis"``).
    ``max_spacing_slack``: the smallest ``max_spacing - |d|`` over both axes (below 0: out of
    radio range), a lost rover left out from its stop on (and every follower, once the leader
    is lost: the mission no longer holds them together). ``feasible``: every constraint holds
    by the toolkit's rule (:attr:`~pareto_rovers.model.constraints.Constraints.feasible`), the
    maximum spacing with the same lost rovers left out and the target within ``target_tol``
    per axis (default: the scenario's own).
    """
    tr, s = trials.trajectory, scenario
    ob = objectives(s, tr, margin=False)
    c = constraints(s, tr, trials.X)
    G, L, k = c.G, s.leader, s.steps * s.n_followers
    n_min = k if s.spacing_norm == "euclidean" else 2 * k
    below = G[:, 2 : 2 + n_min]  # min_spacing - distance (per axis for "axis")
    above = G[:, 2 + n_min : 2 + n_min + 2 * k]  # |dX| - max_spacing, then |dY|
    # (T, f, n) -> (n, k) time-major, as the constraint columns are: gone after its last move
    stop = np.tile(trials.stop.T, trials.designs)  # (m, n)
    t = np.arange(1, s.steps + 1)[:, None, None]
    gone = (t > stop[None, :L]) | (t > stop[None, L : L + 1])
    gone = gone.reshape(k, -1).T
    above = np.where(np.tile(gone, 2), -np.inf, above)
    ex, ey = tr.x[-1, L] - s.target[0], tr.y[-1, L] - s.target[1]
    tol = s.target_tol if target_tol is None else float(target_tol)
    target_ok = (np.abs(ex) <= tol) & (np.abs(ey) <= tol)
    feasible = (
        target_ok
        & np.all(below <= 0, axis=1)
        & np.all(above <= 0, axis=1)
        & np.all(G[:, 2 + n_min + 2 * k :] <= 0, axis=1)  # symmetric diagonals, if any
        & np.all(np.abs(c.H) <= ROW_SUM_TOL, axis=1)
        & c.bounds_ok
    )
    lower, upper = -below.max(axis=1), -above.max(axis=1)
    miss = np.hypot(ex, ey)
    return pd.DataFrame(
        {
            "f1": ob.f1,
            "f2": ob.f2,
            "target_miss": miss,
            "min_spacing_slack": lower,
            "max_spacing_slack": upper,
            "feasible": feasible,
        }
    )
