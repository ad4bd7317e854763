"""Epsilon-constraint fronts: the best f2 subject to f1 at least epsilon, by multistart SLSQP.

Unlike a weighted sum, an epsilon constraint reaches points in non-convex parts of a front.
"""

from __future__ import annotations

from typing import Any

import numpy as np
from pymoo.core.problem import Problem
from scipy.optimize import OptimizeResult

from ..front import Front
from ..model.scenario import Scenario
from .options import EpsilonOptions
from .payoff import PayoffTable
from .search import SearchModel, search_model
from .slsqp import multistart
from .starts import make_starts
from .streams import Stream
from .warm_start import Candidate, start_front, warm_started_front

__all__ = ["solve_epsilon", "epsilon_constraint_front", "meeting_the_bound"]

#: Relative margin by which a rover search overshoots its f1 bound (see solve_epsilon).
EPS_SLACK = 0.02
#: Epsilon solves converge or give up sooner than weighted sums: most iterations beyond
#: these are spent on bounds that cannot be met.
EPS_OPTIONS = {"maxiter": 150}


def solve_epsilon(
    target: Scenario | Problem | SearchModel,
    eps: float,
    *,
    payoff: PayoffTable,
    x0: np.ndarray | None = None,
    starts: int = EpsilonOptions.starts,
    seed: int = 0,
    stream: tuple[Stream, int] = (Stream.EPSILON, 0),
    options: dict | None = None,
    max_rounds: int = 3,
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
    stream : (Stream, int)
        The random stream of the starts (each point of a front has its own).
    options, max_rounds
        Passed to :func:`~pareto_rovers.solvers.slsqp.slsqp_run` (default
        ``EPS_OPTIONS``, 3 rounds).

    Returns
    -------
    scipy.optimize.OptimizeResult
        As :func:`~pareto_rovers.solvers.slsqp.multistart`, plus ``eps``; ``extra_ok`` says
        whether the exact f1 meets ``eps``.
    """
    model = search_model(target)
    bound = model.senses.signs[0] * eps  # minimized units: F1 <= bound
    span = np.abs(np.asarray(payoff.nadir, float) - np.asarray(payoff.ideal, float))
    span = np.where(span > 0, span, 1.0)
    # With a cell-count anchor the search meets its bound on area * (N0 + S - S0); the exact
    # count of the answer may be a cell or two lower, so the search aims EPS_SLACK higher.
    xs = make_starts(model, starts, seed, *stream, x0=x0)
    slack = EPS_SLACK * abs(bound) if model.anchor(xs[0]) is not None else 0.0

    def scalar(F):
        return F[:, 1] / span[1]

    def aim(F):
        return ((bound - slack - F[:, 0]) / span[0])[:, None]

    def check(F):
        return ((bound - F[:, 0]) / span[0])[:, None]

    res = multistart(
        model,
        xs,
        scalar,
        aim,
        options=options or EPS_OPTIONS,
        max_rounds=max_rounds,
        extra_check=check,
    )
    res.eps = float(eps)
    return res


def epsilon_constraint_front(
    target: Scenario | Problem | SearchModel,
    *,
    seed: int = 0,
    payoff: PayoffTable | None = None,
    **options: Any,
) -> Front:
    """A front from epsilon-constraint solves with ``eps`` over the payoff table's f1 range.

    ``eps`` walks down from the f1 ideal (the area optimum) to the f1 nadir (f1 at the f2
    optimum) in ``n_points`` even steps. Each solve is warm-started from the best design met
    so far that already meets its bound (the feasible one with the best f2 among every
    start's answer and the payoff optima), so SLSQP starts inside its feasible set and only
    has to trade f1 surplus for f2; then ``starts - 1`` seeded random starts. The payoff
    optima are candidates too. Last, f1 alone is optimized again from up to
    ``reach_starts`` of the front's designs in the better half of its f1 range (one start
    each, :func:`~pareto_rovers.solvers.warm_start.reach_starts`): the payoff table's
    random starts often stop at a smaller area than a start the walk found.

    Parameters
    ----------
    target : Scenario, pymoo Problem or SearchModel
        The problem.
    seed : int
        Seed of every random start.
    payoff : PayoffTable, optional
        A payoff table to reuse (else computed with ``payoff_starts`` starts and ``seed``).
    **options
        :class:`~pareto_rovers.solvers.options.EpsilonOptions`: ``n_points`` (21),
        ``starts`` (4), ``payoff_starts`` (8), ``reach_starts`` (4).

    Returns
    -------
    Front
        Feasible non-dominated points; ``meta`` records options, the payoff table, every
        ``eps``, evaluations, seconds and, with ``reach_starts > 0``, ``reach`` (the best
        f1 before and after the f1-alone solves).

    Raises
    ------
    OptionError
        An unknown option or a bad value.
    """
    t0, opts, model, payoff = start_front(target, EpsilonOptions, options, seed, payoff)

    def solve(k: int, eps: float, x0: np.ndarray | None) -> OptimizeResult:
        return solve_epsilon(
            model,
            eps,
            payoff=payoff,
            x0=x0,
            starts=opts.starts,
            seed=seed,
            stream=(Stream.EPSILON, k),
        )

    return warm_started_front(
        model,
        method="epsilon-constraint",
        seed=seed,
        payoff=payoff,
        parameters=np.linspace(payoff.ideal[0], payoff.nadir[0], opts.n_points),
        parameter_name="eps",
        solve=solve,
        first_start=payoff.x_f1,
        options=opts.to_dict(),
        started=t0,
        choose_start=meeting_the_bound(model.senses.signs[0]),
        n_reach=opts.reach_starts,
    )


def meeting_the_bound(sign: float):
    """Warm start of an epsilon solve: the best-f2 feasible candidate meeting its bound.

    ``sign`` is the first objective's sign (-1 when it is maximized): a candidate meets
    ``eps`` when its minimized F1 is at most ``sign * eps``. Without one, the previous
    feasible answer.
    """

    def choose(eps: float, candidates: list[Candidate], prev):
        meets = [c for c in candidates if c.feasible and c.F[0] <= sign * eps]
        if not meets:
            return prev
        return min(meets, key=lambda c: c.F[1]).x

    return choose
