"""The hybrid: one search loop over SLSQP solves and NSGA-II generations, one archive.

Without a budget (the main job's plan):

1. The payoff table, the weighted-sum front and the epsilon-constraint front, computed
   exactly as the pure methods compute them (same options, same seed, one shared payoff
   table: the same points), or taken from those methods' stored fronts (``stages``), which
   gives the same bits; stored stages made with other options are refused.
2. The search loop (:mod:`~pareto_rovers.solvers.hybrid_loop`) from the archive of both
   fronts, for ``evaluations`` more.

With a ``budget``, the loop alone, from an empty archive (its first step is the payoff table
from one start an objective), until the budget is spent: a budget only stops it, so a run
given a budget is the run given any larger one, stopped there (bit for bit with an
evaluation budget: nothing the loop chooses reads the clock's seconds or the budget).

The front is the archive: every feasible non-dominated design the run met. It contains the
SLSQP fronts' points when they were stage 1, so its hypervolume is never below theirs.

On a scenario with a ``[robust]`` table, stage 1 solves the nominal mission (the perturbed
objectives have no usable derivatives: :mod:`~pareto_rovers.solvers.robust_search`); the
archive values every design at the robust quantiles, and the loop runs its evolutionary
operators only, on those.
"""

from __future__ import annotations

import dataclasses
import time
from typing import Any, NamedTuple

import numpy as np
import pandas as pd
from pymoo.core.problem import Problem

from ..front import Front
from ..hypervolume import bounds_of, hypervolume
from ..model.scenario import Scenario
from .budget import Clock
from .epsilon import epsilon_constraint_front
from .hybrid_loop import OPERATORS, LoopRecord, LoopSettings, search_loop
from .options import HybridOptions, PayoffOptions
from .payoff import payoff_table
from .search import SearchModel
from .search_models import search_model
from .weighted_sum import weighted_sum_front

__all__ = ["hybrid_front", "LoopSettings", "OPERATORS"]


class _Stages(NamedTuple):
    """The SLSQP stages: both fronts and the evaluations they cost (payoff table once)."""

    weighted_sum: Front
    epsilon: Front
    evaluations: int


def hybrid_front(
    target: Scenario | Problem | SearchModel,
    *,
    seed: int = 0,
    stages: tuple[Front, Front] | None = None,
    payoff_starts: int = PayoffOptions.starts,
    **options: Any,
) -> Front:
    """The SLSQP fronts, then the search loop; with a budget the loop alone (module docstring).

    Parameters
    ----------
    target : Scenario, pymoo Problem or SearchModel
        The problem.
    seed : int
        Seed of every stage and of the loop.
    stages : (Front, Front), optional
        The weighted-sum and epsilon-constraint fronts of this problem and seed, already
        computed with the stage options and ``payoff_starts`` (a sweep passes its stored
        ones); skips their computation. Not with a budget.
    payoff_starts : int
        SLSQP starts per objective of the payoff table its SLSQP stages share.
    **options
        :class:`~pareto_rovers.solvers.options.HybridOptions`; ``weighted_sum`` and
        ``epsilon`` are the stages' options, as mappings (pass the pure methods' options to
        reuse their exact points).

    Returns
    -------
    Front
        Method ``"hybrid"``; ``meta`` holds the resolved options, evaluations and seconds,
        ``loop`` (its settings, restarts, and per operator its steps, evaluations and the
        front points it brought), ``sources`` (what brought each front point, in the front's
        row order: an operator, ``"weighted-sum"`` or ``"epsilon-constraint"``) and,
        without a budget, the payoff table and ``stages`` (points and evaluations of the
        SLSQP fronts); ``trace`` has one row per loop step (``generation`` is the step,
        ``operator`` what it applied).

    Raises
    ------
    OptionError
        An unknown option or a bad value.
    ValueError
        ``stages`` computed with other options than the stage options, or from a payoff
        table with other starts than ``payoff_starts``, or given with a budget.
    """
    t0 = time.perf_counter()
    opts = HybridOptions.from_mapping(options)
    model = search_model(target)
    clock = Clock(opts.spend, model.n_var, valuer=model if model.robust else None)
    if stages is not None and clock.budget is not None:
        raise ValueError("a budgeted hybrid computes everything itself (its seconds are its own)")
    meta: dict[str, Any] = {"options": opts.to_dict()}
    if clock.budget is None:
        st = _slsqp_stages(model, opts, seed, stages, PayoffOptions(payoff_starts), clock)
        meta["payoff"] = st.weighted_sum.meta["payoff"]
        meta["stages"] = {
            "weighted_sum_points": len(st.weighted_sum),
            "epsilon_points": len(st.epsilon),
            "slsqp_evaluations": int(st.evaluations),
        }
    settings = LoopSettings()
    record = search_loop(
        model, target, clock, seed=seed, pop_size=opts.pop_size, evaluations=opts.evaluations,
        settings=settings, started=clock.budget is None,
    )  # fmt: skip
    meta.update(evaluations=int(clock.evaluations), seconds=time.perf_counter() - t0)
    if not len(clock.archive) and clock.late():
        meta["message"] = (
            f"the budget ran out before the loop's first step was done ({clock.evaluations} "
            "evaluations spent): nothing of a cut step is kept; a larger budget keeps what "
            "it finds"
        )
    front = model.front(
        clock.archive.X,
        method="hybrid",
        seed=seed,
        meta=meta,
        trace=_trace(record),
        progress=clock.progress(model.senses),
    )
    sources = _sources(clock, front)
    loop = _loop_meta(record, settings, sources)
    return dataclasses.replace(front, meta={**front.meta, "loop": loop, "sources": sources})


def _slsqp_stages(
    model: SearchModel,
    opts: HybridOptions,
    seed: int,
    stages: tuple[Front, Front] | None,
    payoff: PayoffOptions,
    clock: Clock,
) -> _Stages:
    """Both SLSQP fronts, computed as the pure methods do, or the stored ones checked.

    They solve the model's gradient model (a robust scenario: the nominal mission), each on
    its own (its options' budget included, as the pure method runs); the hybrid's clock then
    counts their evaluations and its archive takes their designs.
    """
    grad = model.gradient_model
    if stages is None:
        table = payoff_table(grad, starts=payoff.starts, seed=seed)
        ws = weighted_sum_front(grad, seed=seed, payoff=table, **opts.weighted_sum.to_dict())
        eps = epsilon_constraint_front(grad, seed=seed, payoff=table, **opts.epsilon.to_dict())
    else:
        ws, eps = stages
        for name, front, want in (
            ("weighted-sum", ws, opts.weighted_sum),
            ("epsilon-constraint", eps, opts.epsilon),
        ):
            if front.meta.get("options") != want.to_dict():
                raise ValueError(
                    f"the stored {name} stage was computed with options "
                    f"{front.meta.get('options')}, not the hybrid's {want.to_dict()}"
                )
            starts = front.meta.get("payoff", {}).get("starts")
            if starts != payoff.starts:
                raise ValueError(
                    f"the stored {name} stage's payoff table had {starts} starts per "
                    f"objective, not the hybrid's {payoff.starts}"
                )
    shared = ws.meta["payoff"]["nfev"]
    st = _Stages(ws, eps, int(ws.meta["evaluations"] + eps.meta["evaluations"] - shared))
    clock.spend(st.evaluations)
    for name, front in (("weighted-sum", ws), ("epsilon-constraint", eps)):
        X = np.unique(front.X, axis=0) if len(front) else front.X
        if model.robust:  # the clock values them robustly
            clock.offer(X, np.zeros((len(X), 2)), np.ones(len(X), bool), name)
        else:
            f1, f2, ok = model.exact(X)
            clock.offer(X, model.senses.minimized_columns(f1, f2), ok, name)
    return st


def _sources(clock: Clock, front: Front) -> list[str]:
    """What brought each front point, in the front's row order (matched by design)."""
    found = {x.tobytes(): s for x, s in zip(clock.archive.X, clock.archive.sources, strict=True)}
    return [str(found[np.ascontiguousarray(x, float).tobytes()]) for x in front.X]


def _loop_meta(record: LoopRecord, settings: LoopSettings, sources: list[str]) -> dict:
    """The loop's record for ``meta``: settings, restarts, and per operator what it did."""
    ops: dict[str, dict[str, int]] = {}
    prev = record.start
    for op, spent in zip(record.operators, record.evaluations, strict=True):
        row = ops.setdefault(op, {"steps": 0, "evaluations": 0, "points": 0})
        row["steps"] += 1
        row["evaluations"] += spent - prev
        prev = spent
    for s in sources:
        if s in ops:
            ops[s]["points"] += 1
    return {
        "settings": settings.to_dict(),
        "restarts": record.restarts,
        "steps": len(record.operators),
        "operators": {op: ops[op] for op in OPERATORS if op in ops},
    }


def _trace(record: LoopRecord) -> pd.DataFrame:
    """One row per loop step: the archive's hypervolume after it (final archive's range)."""
    fronts = record.fronts
    final = fronts[-1] if fronts else np.zeros((0, 2))
    if len(final):
        ideal, nadir = bounds_of(final)
        hv = [hypervolume(F, ideal, nadir) if len(F) else 0.0 for F in fronts]
    else:
        hv = [0.0] * len(fronts)
    return pd.DataFrame(
        {
            "generation": np.arange(1, len(fronts) + 1),
            "evaluations": record.evaluations,
            "hv": hv,
            "n_points": [len(F) for F in fronts],
            "operator": record.operators,
        }
    ).astype({"generation": "int64", "evaluations": "int64", "n_points": "int64"})
