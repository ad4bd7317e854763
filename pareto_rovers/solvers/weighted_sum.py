"""The paper's method: a weighted sum of the two objectives, solved by multistart SLSQP."""

from __future__ import annotations

import time
from collections.abc import Sequence

import numpy as np
from pymoo.core.problem import Problem
from scipy.optimize import OptimizeResult

from ..front import Front
from ..scenario import Scenario
from .payoff import PayoffTable, payoff_table
from .scalarize import make_scalar
from .search import SearchModel, search_model
from .slsqp import multistart
from .starts import make_starts

__all__ = ["solve_weighted_sum", "weighted_sum_front"]

_STAGE_SOLVE = 10


def solve_weighted_sum(
    target: Scenario | Problem | SearchModel,
    a1: float | None = None,
    *,
    ideal: Sequence[float] | None = None,
    nadir: Sequence[float] | None = None,
    x0: np.ndarray | None = None,
    starts: int = 8,
    seed: int = 0,
    scalarization: str = "normalized",
    payoff: PayoffTable | None = None,
    stage: int = _STAGE_SOLVE,
) -> OptimizeResult:
    """Minimize one weighted sum of the normalized objectives with multistart SLSQP.

    Parameters
    ----------
    target : Scenario, pymoo Problem or SearchModel
        The problem.
    a1 : float, optional
        Weight of the first objective (explored area); defaults to the scenario's ``a1``
        (0.5 for generic problems). ``a2 = 1 - a1``.
    ideal, nadir : sequence of float, optional
        Natural-unit ideal and nadir; default to the payoff table's (computed once here with
        the same ``starts`` and ``seed`` unless ``payoff`` is given).
    x0 : numpy.ndarray, optional
        A design vector that replaces the first start.
    starts : int
        Number of starts: the paper's initial guess (equal weights, headings 0) dithered,
        then seeded random ones.
    seed : int
        Seed of the dither and the random starts.
    scalarization : {"normalized", "paper"}
        See :mod:`pareto_rovers.solvers.scalarize`.
    payoff : PayoffTable, optional
        A payoff table to reuse.
    stage : int
        Stream index for the random starts (fronts give each point its own).

    Returns
    -------
    scipy.optimize.OptimizeResult
        ``x``, ``f1``, ``f2``, ``fun``, ``success``, ``message``, ``nit``, ``nfev``,
        ``seconds``, ``feasible``, ``ideal``, ``nadir``, ``a1``, ``scalarization``,
        ``runs``, ``best_start``; for rovers also ``weights`` ((m-1) x m), ``headings``,
        ``target_error``, ``spacing_slack``, ``n_cells``, ``area``.
    """
    t0 = time.perf_counter()
    model = search_model(target)
    if a1 is None:
        scenario = getattr(model, "scenario", None)
        a1 = scenario.a1 if scenario is not None else 0.5
    nfev = 0
    if ideal is None or nadir is None:
        if payoff is None:
            payoff = payoff_table(model, starts=starts, seed=seed)
            nfev += payoff.nfev
        ideal = payoff.ideal if ideal is None else ideal
        nadir = payoff.nadir if nadir is None else nadir
    scalar = make_scalar(scalarization, float(a1), ideal, nadir, model.senses)
    res = multistart(model, make_starts(model, starts, seed, stage, x0=x0), scalar)
    out = OptimizeResult(res)
    out.update(model.describe(res.x))
    out.update(
        nfev=int(res.nfev + nfev),
        seconds=time.perf_counter() - t0,
        ideal=tuple(float(v) for v in ideal),
        nadir=tuple(float(v) for v in nadir),
        a1=float(a1),
        scalarization=scalarization,
        success=bool(res.feasible),
        message=("feasible: " if res.feasible else "no feasible start: ") + res.message,
    )
    return out


def weighted_sum_front(
    target: Scenario | Problem | SearchModel,
    *,
    n_weights: int = 21,
    starts: int = 4,
    seed: int = 0,
    scalarization: str = "normalized",
    payoff: PayoffTable | None = None,
) -> Front:
    """A front from weighted sums with ``a1`` over ``linspace(0, 1, n_weights)``.

    Each weight is solved with ``starts`` starts: the previous weight's answer (warm start;
    the dithered initial guess for the first), then seeded random ones. The payoff optima
    (``a1 = 1`` and ``a1 = 0`` solved alone) are candidates too. Weighted sums reach only the
    convex hull of a front; see :func:`~pareto_rovers.solvers.epsilon.epsilon_constraint_front`.

    Returns
    -------
    Front
        Feasible non-dominated points; ``meta`` records the options, the payoff table, the
        ``a1`` of every solve, evaluations and seconds.
    """
    t0 = time.perf_counter()
    model = search_model(target)
    if n_weights < 2:
        raise ValueError(f"n_weights must be >= 2, got {n_weights}")
    if payoff is None:
        payoff = payoff_table(model, starts=starts, seed=seed)
    nfev = payoff.nfev
    X, a1s, prev = [payoff.x_f1, payoff.x_f2], [1.0, 0.0], None
    for k, a1 in enumerate(np.linspace(0.0, 1.0, n_weights)):
        res = solve_weighted_sum(
            model, float(a1), ideal=payoff.ideal, nadir=payoff.nadir, x0=prev, starts=starts,
            seed=seed, scalarization=scalarization, stage=_STAGE_SOLVE + 1 + k,
        )  # fmt: skip
        nfev += res.nfev
        X.append(res.x)
        a1s.append(float(a1))
        prev = res.x if res.feasible else prev
    meta = {
        "options": {"n_weights": n_weights, "starts": starts, "scalarization": scalarization},
        "payoff": payoff.to_dict(),
        "evaluations": int(nfev),
        "seconds": time.perf_counter() - t0,
    }
    front = model.front(np.array(X), method="weighted-sum", seed=seed, meta=meta)
    if len(front) == 0:
        front.meta["message"] = "no feasible point found"
    return front
