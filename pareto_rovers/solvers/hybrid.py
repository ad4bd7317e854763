"""The hybrid: NSGA-II seeded with the SLSQP fronts, its front polished by epsilon SLSQP.

1. The payoff table, the weighted-sum front and the epsilon-constraint front, computed
   exactly as the pure methods compute them (same options, same seed: the same points), or
   taken from those methods' stored fronts (``stages``), which gives the same bits.
2. NSGA-II whose initial population starts with the designs of both fronts.
3. Up to ``n_polish`` points of NSGA-II's front, evenly spread along f1, each polished by an
   epsilon-constraint SLSQP solve started from it with its own f1 as the bound (so a polished
   point is at least as good on f1 and usually better on f2).
4. The front: the feasible non-dominated set of everything above. It contains the pure
   SLSQP fronts' points, so its hypervolume is never below theirs.
"""

from __future__ import annotations

import time
from typing import Any, NamedTuple

import numpy as np
from pymoo.core.problem import Problem

from ..front import Front
from ..scenario import Scenario
from .epsilon import epsilon_constraint_front, solve_epsilon
from .evolutionary import evolve_front
from .payoff import payoff_table
from .search import SearchModel, search_model
from .weighted_sum import weighted_sum_front

__all__ = ["hybrid_front"]


class _Bounds(NamedTuple):
    """The ideal and nadir a polish normalizes by (what it needs of a payoff table)."""

    ideal: tuple[float, float]
    nadir: tuple[float, float]


_STAGE_POLISH = 3000
#: A polish is a local improvement: fewer iterations and rounds than a full solve.
POLISH_OPTIONS = {"maxiter": 100}


def hybrid_front(
    target: Scenario | Problem | SearchModel,
    *,
    pop_size: int = 100,
    n_gen: int = 200,
    n_polish: int = 20,
    seed: int = 0,
    weighted_sum: dict[str, Any] | None = None,
    epsilon: dict[str, Any] | None = None,
    stages: tuple[Front, Front] | None = None,
) -> Front:
    """Seeded NSGA-II plus epsilon-constraint polish; see the module docstring.

    Parameters
    ----------
    target : Scenario, pymoo Problem or SearchModel
        The problem.
    pop_size, n_gen : int
        NSGA-II settings.
    n_polish : int
        How many NSGA-II points to polish (``>= 0``).
    seed : int
        Seed for every stage.
    weighted_sum, epsilon : dict, optional
        Options of :func:`weighted_sum_front` (``n_weights``, ``starts``,
        ``scalarization``) and :func:`epsilon_constraint_front` (``n_points``, ``starts``);
        pass the pure methods' options to reuse their exact points. The payoff table uses
        the weighted sum's ``starts``.
    stages : (Front, Front), optional
        The weighted-sum and epsilon-constraint fronts of this problem and seed, already
        computed with those options (a sweep passes its stored ones); skips step 1.

    Returns
    -------
    Front
        Method ``"hybrid"``; ``meta`` holds the options, the payoff table, evaluations and
        seconds of every stage; ``trace`` is NSGA-II's.
    """
    if int(n_polish) != n_polish or n_polish < 0:
        raise ValueError(f"n_polish must be an integer >= 0, got {n_polish}")
    t0 = time.perf_counter()
    model = search_model(target)
    ws_opts = {"n_weights": 21, "starts": 4, **(weighted_sum or {})}
    eps_opts = {"n_points": 21, "starts": 4, **(epsilon or {})}
    # each stage computes its payoff table as the pure method does (with its own starts)
    same_payoff = ws_opts["starts"] == eps_opts["starts"]
    if stages is None:
        payoff = payoff_table(model, starts=ws_opts["starts"], seed=seed)
        eps_payoff = payoff if same_payoff else None
        ws = weighted_sum_front(model, seed=seed, payoff=payoff, **ws_opts)
        eps = epsilon_constraint_front(model, seed=seed, payoff=eps_payoff, **eps_opts)
        bounds = payoff
    else:
        ws, eps = stages
        bounds = _Bounds(tuple(ws.meta["payoff"]["ideal"]), tuple(ws.meta["payoff"]["nadir"]))
    all_seeds = np.unique(np.vstack([ws.X, eps.X]), axis=0)
    seeds = all_seeds[: int(pop_size)]  # the population holds at most pop_size of them
    evo = evolve_front(
        model, algorithm="nsga2", pop_size=pop_size, n_gen=n_gen, seed=seed, initial=seeds,
        method="hybrid",
    )  # fmt: skip
    polished, polish_evals = [], 0
    if len(evo) and n_polish:
        pick = np.unique(np.linspace(0, len(evo) - 1, min(int(n_polish), len(evo))).round())
        for k, i in enumerate(pick.astype(int)):
            res = solve_epsilon(
                model, float(evo.f1[i]), payoff=bounds, x0=evo.X[i], starts=1, seed=seed,
                stage=_STAGE_POLISH + k, options=POLISH_OPTIONS, max_rounds=2,
            )  # fmt: skip
            polish_evals += res.nfev
            polished.append(res.x)
    candidates = np.vstack([all_seeds, evo.X, *([np.array(polished)] if polished else [])])
    # a payoff table both stages share is counted in both fronts but paid once
    shared_payoff = ws.meta["payoff"]["nfev"] if same_payoff else 0
    evaluations = (
        ws.meta["evaluations"] + eps.meta["evaluations"] - shared_payoff
        + evo.meta["evaluations"] + polish_evals
    )  # fmt: skip
    meta = {
        "options": {
            "pop_size": int(pop_size), "n_gen": int(n_gen), "n_polish": int(n_polish),
            "weighted_sum": ws_opts, "epsilon": eps_opts,
        },
        "payoff": ws.meta["payoff"],
        "evaluations": int(evaluations),
        "seconds": time.perf_counter() - t0,
        "stages": {
            "weighted_sum_points": len(ws), "epsilon_points": len(eps),
            "nsga2_points": len(evo), "polished": len(polished),
            "slsqp_evaluations": int(
                ws.meta["evaluations"] + eps.meta["evaluations"] - shared_payoff
            ),
        },
    }  # fmt: skip
    front = model.front(candidates, method="hybrid", seed=seed, meta=meta)
    front.meta["message"] = (
        f"{len(front)} feasible non-dominated points" if len(front) else "no feasible point found"
    )
    return Front(
        data=front.data, senses=front.senses, meta=front.meta, trace=evo.trace,
        trace_points=evo.trace_points,
    )  # fmt: skip
