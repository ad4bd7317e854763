"""Epsilon-constraint fronts: the best f2 subject to f1 at least epsilon, by multistart SLSQP.

Unlike a weighted sum, an epsilon constraint reaches points in non-convex parts of a front.
"""

from __future__ import annotations

import time
from typing import Any

import numpy as np
from pymoo.core.problem import Problem
from scipy.optimize import OptimizeResult

from ..arrays import coarse_to_fine, halfway, unit_spans
from ..front import Front
from ..model.scenario import Scenario
from ._slsqp import multistart
from .budget import Clock
from .options import EpsilonOptions, PayoffOptions
from .payoff import PayoffTable, payoff_table
from .search import SearchModel
from .search_models import search_model
from .starts import make_starts
from .streams import Stream
from .warm_start import Candidate, Walk, reach_again

__all__ = ["REACH_STARTS", "solve_epsilon", "epsilon_constraint_front"]

#: An epsilon search with the cell-count anchor aims this much (relative) above its bound:
#: the exact cell count of its answer may be a cell or two below the one it searched with.
EPS_SLACK = 0.02
#: SLSQP settings of an epsilon solve: a bound that cannot be met gives up sooner than a
#: weighted sum would.
EPS_OPTIONS = {"maxiter": 150}
#: Rounds (cell-count anchors) of an epsilon solve.
EPS_ROUNDS = 3
#: f1-alone solves from the front's own designs after the bounds (:func:`reach_again`);
#: none in the scaled form, where each costs a whole solve of a large swarm.
REACH_STARTS = 4


def solve_epsilon(
    target: Scenario | Problem | SearchModel,
    eps: float,
    *,
    payoff: PayoffTable,
    x0: np.ndarray | None = None,
    starts: int = EpsilonOptions.starts,
    seed: int = 0,
) -> OptimizeResult:
    """Best f2 subject to f1 at least as good as ``eps`` (natural units).

    For rovers: minimize the consensus error subject to an explored area ``f1 >= eps``;
    for generic problems: minimize ``F2`` subject to ``F1 <= eps``. Both objectives are
    scaled by the payoff table's ranges.

    Parameters
    ----------
    target : Scenario, pymoo Problem or SearchModel
        The problem.
    eps : float
        The bound on f1, natural units.
    payoff : PayoffTable
        Supplies the scales (only its ``ideal`` and ``nadir`` are used; any object with
        those two attributes will do).
    x0 : numpy.ndarray, optional
        Replaces the first start (a warm start).
    starts : int
        Number of starts.
    seed : int
        Seed of the random starts.

    Returns
    -------
    scipy.optimize.OptimizeResult
        As :func:`~pareto_rovers.solvers._slsqp.multistart`, plus ``eps``; ``extra_ok`` says
        whether the exact f1 meets ``eps``.
    """
    return _solve(search_model(target), eps, payoff, x0, starts, seed, (Stream.EPSILON, 0))


def _solve(model: SearchModel, eps, payoff, x0, starts, seed, stream, clock=None) -> OptimizeResult:
    """One epsilon solve by multistart SLSQP, its starts drawn from ``stream``."""
    bound = model.senses.signs[0] * eps  # minimized units: F1 <= bound
    span = unit_spans(np.abs(np.asarray(payoff.nadir, float) - np.asarray(payoff.ideal, float)))
    xs = make_starts(model, starts, seed, *stream, x0=x0)
    slack = EPS_SLACK * abs(bound) if model.anchor(xs[0]) is not None else 0.0

    def scalar(F):
        return F[:, 1] / span[1]

    def aim(F):  # what the search meets
        return ((bound - slack - F[:, 0]) / span[0])[:, None]

    def check(F):  # what its answer is judged by
        return ((bound - F[:, 0]) / span[0])[:, None]

    res = multistart(
        model, xs, scalar, aim, options=EPS_OPTIONS, max_rounds=EPS_ROUNDS, extra_check=check,
        clock=clock,
    )  # fmt: skip
    res.eps = float(eps)
    return res


def epsilon_constraint_front(
    target: Scenario | Problem | SearchModel,
    *,
    seed: int = 0,
    payoff: PayoffTable | None = None,
    payoff_starts: int = PayoffOptions.starts,
    clock: Clock | None = None,
    **options: Any,
) -> Front:
    """A front from epsilon-constraint solves with ``eps`` over the payoff table's f1 range.

    ``n_points`` bounds spread evenly from the f1 ideal (the area optimum) to the f1 nadir
    (f1 at the f2 optimum), solved coarse to fine (the middle one, the middles of the gaps
    left, the two ends last; :func:`~pareto_rovers.arrays.coarse_to_fine`), so a run stopped
    early still spans its front. Each solve is warm-started from the best design met so far
    that already meets its bound (the feasible one with the best f2 among every start's
    answer and the payoff optima), so SLSQP starts inside its feasible set and only has to
    trade f1 surplus for f2; then ``starts - 1`` seeded random starts. Every start's answer
    and the payoff optima are candidates. Last, f1 alone is optimized again from up to
    :data:`REACH_STARTS` of the front's designs in the better half of its f1 range (one
    start each, :func:`~pareto_rovers.solvers.warm_start.reach_again`; not in the scaled
    form of large swarms): the payoff table's random starts often stop at a smaller area
    than a start the walk found.

    A ``budget`` only stops the run: a run given a larger one makes the same solves in the
    same order, and goes on after the f1 solves in rounds while the budget lasts (where a
    run without a budget ends): each round solves the bounds halfway between those solved so
    far, warm-started as above, with ``starts - 1`` random starts more.

    Parameters
    ----------
    target : Scenario, pymoo Problem or SearchModel
        The problem.
    seed : int
        Seed of every random start.
    payoff : PayoffTable, optional
        A payoff table to reuse (else computed with ``payoff_starts`` starts and ``seed``).
    payoff_starts : int
        SLSQP starts per objective of the payoff table computed when none is given.
    clock : Clock, optional
        A clock to run on instead of one of its own: its budget replaces ``budget`` and its
        archive takes every design met.
    **options
        :class:`~pareto_rovers.solvers.options.EpsilonOptions`.

    Returns
    -------
    Front
        Feasible non-dominated points and the run's progress; ``meta`` records options, the
        payoff table, every ``eps``, evaluations, seconds and, where f1 was solved again,
        ``reach`` (the best f1 before and after).

    Raises
    ------
    OptionError
        An unknown option or a bad value.
    """
    t0 = time.perf_counter()
    opts = EpsilonOptions.from_mapping(options)
    model = search_model(target)
    clock = Clock(opts.spend, model.n_var) if clock is None else clock
    if payoff is None:
        payoff = payoff_table(model, starts=payoff_starts, seed=seed, clock=clock)
    bounds = [float(v) for v in np.linspace(payoff.ideal[0], payoff.nadir[0], opts.n_points)]
    walk = Walk(model, payoff, clock)
    solved: list[float] = []

    def solve(eps: float, prev: np.ndarray | None) -> OptimizeResult:
        x0 = _meeting_the_bound(walk.candidates, model.senses.signs[0] * eps, prev)
        stream = (Stream.EPSILON, len(solved))
        res = _solve(model, eps, payoff, x0, opts.starts, seed, stream, clock)
        solved.append(eps)
        walk.meet(res)
        return res

    prev = payoff.x_f1
    for eps in [bounds[k] for k in coarse_to_fine(len(bounds))]:
        if clock.exhausted():
            break
        res = solve(eps, prev)
        prev = res.x if res.feasible else prev  # an infeasible answer is no warm start
    n_reach = 0 if model.scaled else REACH_STARTS
    reach = reach_again(walk, payoff, n_reach) if n_reach and not clock.exhausted() else None
    while clock.budget is not None and not clock.exhausted():  # rounds of halfway bounds
        for eps in halfway(solved, descending=True):
            if clock.exhausted():
                break
            solve(eps, None)
    meta = {
        "options": opts.to_dict(),
        "payoff": payoff.to_dict(),
        "eps": solved,
        "evaluations": int(walk.nfev),
        "seconds": time.perf_counter() - t0,
    }
    if reach is not None:
        meta["reach"] = reach
    return walk.front("epsilon-constraint", seed, meta)


def _meeting_the_bound(
    candidates: list[Candidate], bound: float, prev: np.ndarray | None
) -> np.ndarray | None:
    """Warm start of an epsilon solve: the best-f2 feasible candidate meeting its bound.

    A candidate meets the bound when its minimized F1 is at most ``bound``; ties go to the
    one met first. Without one, the previous feasible answer.
    """
    meets = [c for c in candidates if c.feasible and c.F[0] <= bound]
    if not meets:
        return prev
    return min(meets, key=lambda c: c.F[1]).x
