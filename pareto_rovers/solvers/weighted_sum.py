"""The paper's method: a weighted sum of the two objectives, solved by multistart SLSQP."""

from __future__ import annotations

import time
from collections.abc import Sequence
from typing import Any

import numpy as np
from pymoo.core.problem import Problem
from scipy.optimize import OptimizeResult

from ..front import Front
from ..model.scenario import Scenario
from .options import SOLVE_DEFAULTS, WeightedSumOptions
from .payoff import PayoffTable, payoff_table
from .scalarize import make_scalar
from .search import SearchModel, search_model
from .slsqp import multistart
from .starts import make_starts
from .streams import Stream
from .warm_start import Revisit, start_front, warm_started_front

__all__ = ["solve_weighted_sum", "weighted_sum_front"]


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
    stream: tuple[Stream, int] = (Stream.SOLVE, 0),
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
    stream : (Stream, int)
        The random stream of the starts (a front gives each of its points its own).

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
    res = multistart(model, make_starts(model, starts, seed, *stream, x0=x0), scalar)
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


def weighted_sum_front(
    target: Scenario | Problem | SearchModel,
    *,
    seed: int = 0,
    payoff: PayoffTable | None = None,
    **options: Any,
) -> Front:
    """A front from weighted sums with ``a1`` over ``linspace(0, 1, n_weights)``.

    Each weight is solved with ``starts`` starts: the previous weight's answer (warm start;
    the dithered initial guess for the first), then seeded random ones. Then a second pass
    from the last weight to the first: a weight whose answer is beaten on its own weighted
    sum by a design met afterwards (a start's answer at another weight, a payoff optimum) is
    solved again from that design with one start; both answers stay (when the chain of warm
    starts stays at one end of the front and then jumps to the other, the weights before the
    jump get a start from beyond it). The payoff optima (``a1 = 1`` and ``a1 = 0`` solved alone)
    are candidates too. Weighted sums reach only the
    convex hull of a front; see :func:`~pareto_rovers.solvers.epsilon.epsilon_constraint_front`.

    Parameters
    ----------
    target : Scenario, pymoo Problem or SearchModel
        The problem.
    seed : int
        Seed of every random start.
    payoff : PayoffTable, optional
        A payoff table to reuse (else computed with ``payoff_starts`` starts and ``seed``).
    **options
        :class:`~pareto_rovers.solvers.options.WeightedSumOptions`: ``n_weights`` (21),
        ``starts`` (4), ``scalarization`` (``"normalized"``), ``payoff_starts`` (8).

    Returns
    -------
    Front
        Feasible non-dominated points; ``meta`` records the options, the payoff table, the
        ``a1`` of every solve, the ``revisited`` ones, evaluations and seconds.

    Raises
    ------
    OptionError
        An unknown option or a bad value.
    """
    t0, opts, model, payoff = start_front(target, WeightedSumOptions, options, seed, payoff)

    def solver(starts: int):
        def solve(k: int, a1: float, x0: np.ndarray | None) -> OptimizeResult:
            return solve_weighted_sum(
                model,
                a1,
                ideal=payoff.ideal,
                nadir=payoff.nadir,
                x0=x0,
                starts=starts,
                seed=seed,
                scalarization=opts.scalarization,
                stream=(Stream.WEIGHTED_SUM, k),
            )

        return solve

    def scalar(a1: float):
        return make_scalar(opts.scalarization, a1, payoff.ideal, payoff.nadir, model.senses)

    return warm_started_front(
        model,
        method="weighted-sum",
        seed=seed,
        payoff=payoff,
        parameters=np.linspace(0.0, 1.0, opts.n_weights),
        parameter_name="a1",
        solve=solver(opts.starts),
        first_start=None,
        options=opts.to_dict(),
        started=t0,
        revisit=Revisit(scalar, solver(1)),  # the second pass: one start, the better design
    )
