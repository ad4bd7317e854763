"""The hybrid: NSGA-II seeded with the SLSQP fronts, then a focused run and a push.

1. The payoff table, the weighted-sum front and the epsilon-constraint front, computed
   exactly as the pure methods compute them (same options, same seed, one shared payoff
   table: the same points), or taken from those methods' stored fronts (``stages``), which
   gives the same bits; stored stages made with other options are refused.
2. NSGA-II whose initial population starts with the designs of both fronts (when they are
   more than the population holds, a spread of them along f1, non-dominated ones first).
3. A focused NSGA-II run on the largest-area end, where the fronts lose most: seeded with
   NSGA-II's designs in the top :data:`FOCUS_SHARE` of its front's f1 range and kept there
   by one more constraint (f1 at least the lower edge of that share).
4. A push beyond the largest area found so far: seeded with the designs that hold it, its
   f1 floor that area itself, so that selection climbs the area first (pymoo ranks
   infeasible designs by how far they miss) and then trades consensus among the larger
   areas it reaches.
5. The front: the feasible non-dominated set of everything above. It contains the pure
   SLSQP fronts' points, so its hypervolume is never below theirs.

On a scenario with a ``[robust]`` table, step 1 solves the nominal mission (the perturbed
objectives have no usable derivatives: :mod:`~pareto_rovers.solvers.robust_search`); its
designs are valued at the robust quantiles and seed step 2, and steps 2-5 optimize those.
Step 5's guarantee then holds for the SLSQP fronts' designs valued robustly.

The focused run and the push use half the population and fixed shares of the NSGA-II
run's generations (:data:`STAGE_GENERATIONS`), so a smaller ``n_gen`` shrinks every stage.

With a ``budget`` the stages share it instead, the SLSQP stages first
(:data:`SLSQP_SHARES`), each ending when its own share is spent after the one before: the
payoff table solves each objective from one start first (the probe); when the probe finished
within its share and its cost times ``payoff_starts`` is at most twice the table's share, the
full table follows, else the probe is the table; then the two SLSQP fronts. The evolutionary
stages split what is left (:data:`EVOLUTION_SHARES`, cumulative). A stage that ends early
leaves the rest to the next; the stages' own options keep their grids and starts, but not
their budgets, and the NSGA-II runs go until their share is spent (``n_gen`` is not used). A
budgeted hybrid computes its SLSQP stages itself: its seconds are its own.
"""

from __future__ import annotations

import time
from typing import Any, NamedTuple

import numpy as np
from pymoo.core.problem import Problem

from ..arrays import evenly_spread
from ..front import Front, nondominated_mask
from ..model.scenario import Scenario
from .budget import Clock
from .epsilon import epsilon_constraint_front
from .evolutionary import _evolve
from .options import EvolutionaryOptions, HybridOptions, PayoffOptions
from .payoff import payoff_table
from .search import SearchModel
from .search_models import search_model
from .streams import Stream
from .weighted_sum import weighted_sum_front

__all__ = [
    "FOCUS_SHARE",
    "STAGE_GENERATIONS",
    "SLSQP_SHARES",
    "EVOLUTION_SHARES",
    "hybrid_front",
]

#: The focused run searches the top share of NSGA-II's f1 range (the largest areas).
FOCUS_SHARE = 0.15

#: Generations of the focused run and the push, as shares of the NSGA-II run's ``n_gen``
#: (each at half its population, rounded to the nearest integer, halves to even, at least
#: 1): of the hybrid's evolutionary evaluations NSGA-II spends 16/23, the focused run 4/23
#: and the push 3/23.
STAGE_GENERATIONS = {"focus": 1 / 2, "push": 3 / 8}

#: With a budget, the SLSQP stages one after the other: the share of the budget each may
#: take (the payoff table's one-start probe, the full table, the weighted-sum front, the
#: epsilon-constraint front).
SLSQP_SHARES = {"probe": 0.05, "payoff": 0.25, "weighted_sum": 0.10, "epsilon": 0.15}

#: With a budget, the evolutionary stages: the share of what the SLSQP stages left that is
#: spent when each ends, cumulative.
EVOLUTION_SHARES = {"nsga2": 0.375, "focus": 0.6875, "push": 1.0}


class _Stages(NamedTuple):
    """The SLSQP stages: both fronts and the evaluations they cost (payoff table once).

    Under a budget also the share of it the payoff table's probe took and whether the full
    table followed (``None`` without a budget).
    """

    weighted_sum: Front
    epsilon: Front
    evaluations: int
    probe_share: float | None = None
    full_table: bool | None = None


class _Run(NamedTuple):
    """An evolutionary stage's front (designs, minimized objectives), f1 floor, evaluations."""

    X: np.ndarray
    F: np.ndarray
    floor: float | None
    evaluations: int


def hybrid_front(
    target: Scenario | Problem | SearchModel,
    *,
    seed: int = 0,
    stages: tuple[Front, Front] | None = None,
    payoff_starts: int = PayoffOptions.starts,
    **options: Any,
) -> Front:
    """NSGA-II seeded with the SLSQP fronts, a focused run and a push (module docstring).

    Parameters
    ----------
    target : Scenario, pymoo Problem or SearchModel
        The problem.
    seed : int
        Seed for every stage.
    stages : (Front, Front), optional
        The weighted-sum and epsilon-constraint fronts of this problem and seed, already
        computed with the stage options and ``payoff_starts`` (a sweep passes its stored
        ones); skips step 1.
    payoff_starts : int
        SLSQP starts per objective of the payoff table its SLSQP stages share.
    **options
        :class:`~pareto_rovers.solvers.options.HybridOptions`; ``weighted_sum`` and
        ``epsilon`` are the stages' options, as mappings (pass the pure methods' options to
        reuse their exact points).

    Returns
    -------
    Front
        Method ``"hybrid"``; ``meta`` holds the resolved options, the payoff table,
        evaluations and seconds, and under ``stages`` the points and evaluations of each
        stage, and the f1 floors and generations of the focused run and the push; ``trace``
        is NSGA-II's.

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
        raise ValueError("a budgeted hybrid computes its stages itself (its seconds are its own)")
    st = _slsqp_stages(model, opts, seed, stages, PayoffOptions(payoff_starts), clock)
    seeds, F = _seed_designs(model, st.weighted_sum, st.epsilon)
    left = clock.fraction()  # 0 without a budget

    def end(stage: str) -> float:
        return left + (1 - left) * EVOLUTION_SHARES[stage]

    with clock.stage(end("nsga2")):
        evo = _evolve(
            model,
            "nsga2",
            EvolutionaryOptions(pop_size=opts.pop_size, n_gen=opts.n_gen),
            seed,
            initial=_spread_seeds(seeds, F, opts.pop_size),
            method="hybrid",
            clock=clock,
        )
    focus_opts, push_opts = _side(opts, "focus"), _side(opts, "push")
    with clock.stage(end("focus")):
        focus = _focus(model, evo.X, evo.F, FOCUS_SHARE, focus_opts, seed, Stream.FOCUS, clock)
    so_far = np.vstack([evo.X, focus.X]), np.vstack([evo.F, focus.F])
    push = _focus(model, *so_far, 0.0, push_opts, seed, Stream.PUSH, clock)
    evolved = int(evo.meta["evaluations"])
    meta = {
        "options": opts.to_dict(),
        "payoff": st.weighted_sum.meta["payoff"],
        "evaluations": int(st.evaluations + evolved + focus.evaluations + push.evaluations),
        "seconds": time.perf_counter() - t0,
        "stages": {
            "weighted_sum_points": len(st.weighted_sum),
            "epsilon_points": len(st.epsilon),
            "nsga2_points": len(evo),
            "focus_points": len(focus.X),
            "focus_f1_floor": focus.floor,
            "push_points": len(push.X),
            "push_f1_floor": push.floor,
            "slsqp_evaluations": int(st.evaluations),
            "payoff_probe_share": st.probe_share,
            "payoff_full_table": st.full_table,
            "nsga2_evaluations": evolved,
            "focus_evaluations": focus.evaluations,
            "push_evaluations": push.evaluations,
            "focus_generations": focus_opts.n_gen,
            "push_generations": push_opts.n_gen,
        },
    }
    return model.front(
        np.vstack([seeds, evo.X, focus.X, push.X]),
        method="hybrid",
        seed=seed,
        meta=meta,
        trace=evo.trace,
        progress=clock.progress(model.senses),
    )


def _side(opts: HybridOptions, stage: str) -> EvolutionaryOptions:
    """A side stage's options: half the population, its share of the generations."""
    n_gen = max(1, round(STAGE_GENERATIONS[stage] * opts.n_gen))
    return EvolutionaryOptions(pop_size=max(4, opts.pop_size // 2), n_gen=n_gen)


def _slsqp_stages(
    model: SearchModel,
    opts: HybridOptions,
    seed: int,
    stages: tuple[Front, Front] | None,
    payoff: PayoffOptions,
    clock: Clock,
) -> _Stages:
    """Both SLSQP fronts, computed as the pure methods do, or the stored ones checked.

    They solve the model's gradient model (a robust scenario: the nominal mission). With a
    budget they run on the hybrid's clock, each within its share; without, each on
    its own (its options' budget included, as the pure method runs), and the hybrid's clock
    then counts their evaluations and meets their designs.
    """
    grad = model.gradient_model
    if stages is None and clock.budget is not None:
        return _budgeted_slsqp_stages(grad, opts, seed, payoff, clock)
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
    st = _paid(ws, eps)
    clock.spend(st.evaluations)
    for front in (ws, eps):
        clock.offer(front.X, front.F, np.ones(len(front), bool))
    return st


def _budgeted_slsqp_stages(
    grad: SearchModel, opts: HybridOptions, seed: int, payoff: PayoffOptions, clock: Clock
) -> _Stages:
    """The SLSQP stages on the hybrid's clock, each within its share (module docstring)."""
    ws_opts = {**opts.weighted_sum.to_dict(), "budget": None}
    eps_opts = {**opts.epsilon.to_dict(), "budget": None}
    with clock.stage(SLSQP_SHARES["probe"]):
        table = payoff_table(grad, starts=1, seed=seed, clock=clock)
    probe, probe_nfev = clock.fraction(), table.nfev
    finished = probe < SLSQP_SHARES["probe"]  # within its share, not stopped by it
    full = finished and payoff.starts > 1 and payoff.starts * probe <= 2 * SLSQP_SHARES["payoff"]
    if full:
        with clock.stage(probe + SLSQP_SHARES["payoff"]):
            table = payoff_table(grad, starts=payoff.starts, seed=seed, clock=clock)
    start = clock.fraction()
    with clock.stage(start + SLSQP_SHARES["weighted_sum"]):
        ws = weighted_sum_front(grad, seed=seed, payoff=table, clock=clock, **ws_opts)
    with clock.stage(start + SLSQP_SHARES["weighted_sum"] + SLSQP_SHARES["epsilon"]):
        eps = epsilon_constraint_front(grad, seed=seed, payoff=table, clock=clock,
                                       **eps_opts)  # fmt: skip
    paid = _paid(ws, eps)
    return paid._replace(
        evaluations=paid.evaluations + (probe_nfev if full else 0),
        probe_share=float(probe),
        full_table=bool(full),
    )


def _paid(ws: Front, eps: Front) -> _Stages:
    """Both SLSQP fronts and what they cost together (their one payoff table once)."""
    shared = ws.meta["payoff"]["nfev"]
    return _Stages(ws, eps, int(ws.meta["evaluations"] + eps.meta["evaluations"] - shared))


def _seed_designs(model: SearchModel, *fronts: Front) -> tuple[np.ndarray, np.ndarray]:
    """The distinct designs of some fronts, sorted as ``np.unique`` sorts, and their objectives.

    The objectives (minimized) are those stored with the fronts: no design is simulated
    again; on a robust model the nominal fronts' designs get their robust values.
    """
    X = np.vstack([f.X for f in fronts])
    F = np.vstack([f.F for f in fronts])
    X, first = np.unique(X, axis=0, return_index=True)
    if model.robust and len(X):
        return X, model.senses.minimized_columns(*model.exact(X)[:2])
    return X, F[first]


def _spread_seeds(X: np.ndarray, F: np.ndarray, n: int) -> np.ndarray:
    """At most ``n`` of the seed designs ``X`` (minimized objectives ``F``): all, or a spread.

    With more than ``n``, the non-dominated ones come first; from each group (non-dominated,
    then the rest, as many as still fit) designs are taken evenly along the first objective.
    """
    if len(X) <= n:
        return X
    nd = nondominated_mask(F)
    picked: list[np.ndarray] = []
    for group in (np.flatnonzero(nd), np.flatnonzero(~nd)):
        room = n - sum(len(p) for p in picked)
        if room <= 0 or not len(group):
            continue
        group = group[np.lexsort((F[group, 1], F[group, 0]))]
        picked.append(group[evenly_spread(len(group), min(room, len(group)))])
    return X[np.concatenate(picked)]


def _focus(
    model: SearchModel,
    X: np.ndarray,
    F: np.ndarray,
    share: float,
    opts: EvolutionaryOptions,
    seed: int,
    stream: Stream,
    clock: Clock,
) -> _Run:
    """NSGA-II again on the top ``share`` of the f1 range of ``(X, F)``, seeded from it.

    Its selection is held at f1 at least that share's lower edge (``share = 0``: at least
    the largest area in ``F``, the push); its initial population starts with the designs of
    ``X`` at or above the edge.
    """
    none = _Run(np.zeros((0, model.n_var)), np.zeros((0, 2)), None, 0)
    if len(X) < 2 or clock.exhausted():
        return none
    F1 = F[:, 0]  # minimized: the largest areas are the smallest values
    lo, hi = float(F1.min()), float(F1.max())
    if hi <= lo:
        return none
    edge = lo + share * (hi - lo)
    floor = float(model.senses.signs[0] * edge)  # natural units
    run = _evolve(
        model, "nsga2", opts, seed, initial=X[F1 <= edge], method="hybrid", f1_floor=floor,
        stream=stream, clock=clock,
    )  # fmt: skip
    return _Run(np.asarray(run.X), np.asarray(run.F), floor, int(run.meta["evaluations"]))
