"""The paper's method: a weighted sum of the two objectives, solved by multistart SLSQP."""

from __future__ import annotations

import time
from collections.abc import Sequence
from typing import Any

import numpy as np
from pymoo.core.problem import Problem
from scipy.optimize import OptimizeResult

from ..arrays import halfway
from ..front import Front
from ..model.scenario import Scenario
from ._slsqp import multistart
from .budget import Clock
from .options import SOLVE_DEFAULTS, PayoffOptions, SolveOptions, WeightedSumOptions
from .payoff import PayoffTable, payoff_table
from .scalarize import make_scalar
from .search import SearchModel
from .search_models import search_model
from .starts import make_starts
from .streams import Stream
from .warm_start import Candidate, Walk

__all__ = ["solve_weighted_sum", "weighted_sum_front"]

#: The scalarization of a weighted-sum front (the paper's is for ``solve`` alone).
FRONT_SCALARIZATION = "normalized"


def solve_weighted_sum(
    target: Scenario | Problem | SearchModel,
    a1: float | None = None,
    *,
    ideal: Sequence[float] | None = None,
    nadir: Sequence[float] | None = None,
    x0: np.ndarray | None = None,
    starts: int = SOLVE_DEFAULTS.starts,
    seed: int = 0,
    scalarization: str = SOLVE_DEFAULTS.scalarization,
    payoff: PayoffTable | None = None,
    budget: str | int | None = SOLVE_DEFAULTS.budget,
    clock: Clock | None = None,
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
        See :mod:`pareto_rovers.solvers.scalarize`; ``"paper"`` reproduces the paper's.
    payoff : PayoffTable, optional
        A payoff table to reuse.
    budget : str or int, optional
        Seconds (``"90s"``) or evaluations the solve may spend, payoff table included
        (:mod:`pareto_rovers.solvers.budget`): no start begins once it is spent, and a
        start stops at its current iterate.
    clock : Clock, optional
        The clock of a run this solve belongs to (one that computed ``payoff`` on it, say);
        it replaces ``budget``.

    Returns
    -------
    scipy.optimize.OptimizeResult
        ``x``, ``f1``, ``f2``, ``fun``, ``feasible`` (the best start's design satisfies every
        constraint), ``success``, ``status`` and ``message`` (what SLSQP said of that start),
        ``nit`` (its iterations), ``nit_total``, ``nfev``, ``seconds``, ``ideal``,
        ``nadir``, ``a1``, ``scalarization``, ``runs``, ``best_start``; for rovers also
        ``weights`` ((m-1) x m), ``headings``, ``target_error``, ``spacing_slack``,
        ``n_cells``, ``area``.
    """
    t0 = time.perf_counter()
    model = search_model(target)
    if clock is None:
        clock = Clock(SolveOptions(budget=budget).spend, model.n_var)
    if a1 is None:
        scenario = getattr(model, "scenario", None)
        a1 = scenario.a1 if scenario is not None else 0.5
    nfev = 0
    if ideal is None or nadir is None:
        if payoff is None:
            payoff = payoff_table(model, starts=starts, seed=seed, clock=clock)
            nfev += payoff.nfev
        ideal = payoff.ideal if ideal is None else ideal
        nadir = payoff.nadir if nadir is None else nadir
    res = _solve(model, float(a1), ideal, nadir, x0, starts, seed, scalarization,
                 (Stream.SOLVE, 0), clock)  # fmt: skip
    out = OptimizeResult(res)
    out.update(model.describe(res.x))
    out.update(
        nfev=int(res.nfev + nfev),
        seconds=time.perf_counter() - t0,
        ideal=tuple(float(v) for v in ideal),
        nadir=tuple(float(v) for v in nadir),
        a1=float(a1),
        scalarization=scalarization,
    )
    return out


def _solve(
    model, a1, ideal, nadir, x0, starts, seed, scalarization, stream, clock=None
) -> OptimizeResult:
    """One weighted sum by multistart SLSQP, its starts drawn from ``stream``."""
    scalar = make_scalar(scalarization, a1, ideal, nadir, model.senses)
    xs = make_starts(model, starts, seed, *stream, x0=x0)
    return multistart(model, xs, scalar, clock=clock)


def weighted_sum_front(
    target: Scenario | Problem | SearchModel,
    *,
    seed: int = 0,
    payoff: PayoffTable | None = None,
    payoff_starts: int = PayoffOptions.starts,
    clock: Clock | None = None,
    **options: Any,
) -> Front:
    """A front from weighted sums with ``a1`` over ``linspace(0, 1, n_weights)``.

    Each weight is solved with ``starts`` starts: the previous weight's answer (warm start;
    the dithered initial guess for the first), then seeded random ones. Then a second pass
    from the last weight to the first: a weight whose answer is beaten on its own weighted
    sum by a design met afterwards (a start's answer at another weight, a payoff optimum) is
    solved again from that design with one start; both answers stay (when the chain of warm
    starts stays at one end of the front and then jumps to the other, the weights before the
    jump get a start from beyond it). Every start's answer and the payoff optima are
    candidates. Weighted sums reach only the convex hull of a front; see
    :func:`~pareto_rovers.solvers.epsilon.epsilon_constraint_front`.

    A ``budget`` only stops the run: a run given a larger one makes the same solves in the
    same order, and goes on after the second pass in rounds while the budget lasts (where a
    run without a budget ends): each round solves the weights halfway between those solved
    so far, from the best design met on that weighted sum, then ``starts - 1`` random starts.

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
        :class:`~pareto_rovers.solvers.options.WeightedSumOptions`.

    Returns
    -------
    Front
        Feasible non-dominated points and the run's progress; ``meta`` records the options,
        the payoff table, the ``a1`` of every solve, the ``revisited`` ones, evaluations and
        seconds.

    Raises
    ------
    OptionError
        An unknown option or a bad value.
    """
    t0 = time.perf_counter()
    opts = WeightedSumOptions.from_mapping(options)
    model = search_model(target)
    clock = Clock(opts.spend, model.n_var) if clock is None else clock
    if payoff is None:
        payoff = payoff_table(model, starts=payoff_starts, seed=seed, clock=clock)
    weights = list(np.linspace(0.0, 1.0, opts.n_weights))
    walk = Walk(model, payoff, clock)

    def solve(k: int, x0: np.ndarray | None, starts: int) -> OptimizeResult:
        a1 = float(weights[k])
        stream = (Stream.WEIGHTED_SUM, k)
        return _solve(model, a1, payoff.ideal, payoff.nadir, x0, starts, seed,
                      FRONT_SCALARIZATION, stream, clock)  # fmt: skip

    answers, prev = [], None
    for k in range(len(weights)):
        if clock.exhausted():
            break
        res = solve(k, prev, opts.starts)
        answers.append(walk.answer(res))
        walk.meet(res)
        prev = res.x if res.feasible else prev  # an infeasible answer is no warm start
    revisited = []
    for k in reversed(range(len(answers))):  # the second pass: one start, the better design
        if clock.exhausted():
            break
        better = _better_design(walk, answers[k], _scalar(model, payoff, float(weights[k])))
        if better is not None:
            walk.meet(solve(k, better, 1))
            revisited.append(float(weights[k]))
    while clock.budget is not None and not clock.exhausted():  # rounds of halfway weights
        for a1 in halfway(weights):
            if clock.exhausted():
                break
            weights.append(a1)
            x0 = _better_design(walk, None, _scalar(model, payoff, a1))
            walk.meet(solve(len(weights) - 1, x0, opts.starts))
    meta = {
        "options": opts.to_dict(),
        "payoff": payoff.to_dict(),
        "a1": [float(v) for v in weights[: len(answers)] + weights[opts.n_weights :]],
        "evaluations": int(walk.nfev),
        "seconds": time.perf_counter() - t0,
        "revisited": revisited,
    }
    return walk.front("weighted-sum", seed, meta)


def _scalar(model: SearchModel, payoff: PayoffTable, a1: float):
    return make_scalar(FRONT_SCALARIZATION, a1, payoff.ideal, payoff.nadir, model.senses)


def _better_design(walk: Walk, own: Candidate | None, scalar) -> np.ndarray | None:
    """The feasible design met so far that is best on ``scalar``, if it beats ``own``.

    Ties go to the design met first, and to ``own`` when it is feasible (``own = None``:
    the best one, if any).
    """
    feasible = walk.feasible()
    if not feasible:
        return None
    scores = scalar(np.array([c.F for c in feasible]))
    best = int(np.argmin(scores))
    if own is not None and own.feasible and scores[best] >= scalar(own.F[None])[0]:
        return None
    return feasible[best].x
