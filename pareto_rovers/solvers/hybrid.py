"""The hybrid: NSGA-II seeded with the SLSQP fronts, its front polished by epsilon SLSQP.

1. The payoff table, the weighted-sum front and the epsilon-constraint front, computed
   exactly as the pure methods compute them (same options, same seed: the same points), or
   taken from those methods' stored fronts (``stages``), which gives the same bits; stored
   stages made with other options are refused.
2. NSGA-II whose initial population starts with the designs of both fronts (when they are
   more than the population holds, a spread of them along f1, non-dominated ones first).
3. A focused NSGA-II run (``n_focus`` generations, population ``pop_size // 2``) on the
   largest-area end, where the fronts lose most: seeded with NSGA-II's designs in the top
   :data:`FOCUS_SHARE` of its front's f1 range and kept there by one more constraint (f1 at
   least the lower edge of that share).
4. A push (``n_push`` generations, population ``pop_size // 2``) beyond the largest area
   found so far: seeded with the designs that hold it, its f1 floor that area itself, so
   that selection climbs the area first (pymoo ranks infeasible designs by how far they
   miss) and then trades consensus among the larger areas it reaches.
5. Optionally (``n_polish``, off by default), up to ``n_polish`` points of NSGA-II's front,
   evenly spread along f1, each polished by an epsilon-constraint SLSQP solve started from it
   with its own f1 as the bound. On the paper's scenarios these solves mostly end below
   their bound (the cell count changes under them) and no polished point reached the front
   (``meta["stages"]["polished_in_front"]`` counts them), so the default spends that time
   on NSGA-II generations instead.
6. The front: the feasible non-dominated set of everything above. It contains the pure
   SLSQP fronts' points, so its hypervolume is never below theirs.
"""

from __future__ import annotations

import dataclasses
import time
from typing import Any, NamedTuple

import numpy as np
from pymoo.core.problem import Problem

from ..front import Front, nondominated_mask
from ..model.scenario import Scenario
from .epsilon import epsilon_constraint_front, solve_epsilon
from .evolutionary import evolve_front
from .options import HybridOptions
from .payoff import payoff_table
from .search import SearchModel, search_model
from .streams import Stream
from .weighted_sum import weighted_sum_front

__all__ = ["hybrid_front"]

#: The focused run searches the top share of NSGA-II's f1 range (the largest areas).
FOCUS_SHARE = 0.15

#: A polish is a local improvement: fewer iterations and rounds than a full solve.
POLISH_OPTIONS = {"maxiter": 100}


class _Bounds(NamedTuple):
    """The ideal and nadir a polish normalizes by (what it needs of a payoff table)."""

    ideal: tuple[float, float]
    nadir: tuple[float, float]


class _Stages(NamedTuple):
    """The SLSQP stages: both fronts, the polish's normalization, evaluations paid."""

    weighted_sum: Front
    epsilon: Front
    bounds: _Bounds
    evaluations: int


def hybrid_front(
    target: Scenario | Problem | SearchModel,
    *,
    seed: int = 0,
    stages: tuple[Front, Front] | None = None,
    **options: Any,
) -> Front:
    """NSGA-II seeded with the SLSQP fronts (optionally polished); see the module docstring.

    Parameters
    ----------
    target : Scenario, pymoo Problem or SearchModel
        The problem.
    seed : int
        Seed for every stage.
    stages : (Front, Front), optional
        The weighted-sum and epsilon-constraint fronts of this problem and seed, already
        computed with the stage options (a sweep passes its stored ones); skips step 1.
    **options
        :class:`~pareto_rovers.solvers.options.HybridOptions`: ``pop_size`` (200), ``n_gen``
        (400), ``n_focus`` (200), ``n_push`` (150), ``n_polish`` (0), ``weighted_sum`` and
        ``epsilon`` (the stages' options, as mappings; pass the pure methods' options to
        reuse their exact points). The payoff table uses the weighted sum's
        ``payoff_starts``.

    Returns
    -------
    Front
        Method ``"hybrid"``; ``meta`` holds the resolved options, the payoff table,
        evaluations and seconds of every stage, and under ``stages`` the points of each
        stage, ``polished`` (polish solves run) and ``polished_in_front`` (polished designs,
        new to the run, that made it into the front); ``trace`` is NSGA-II's.

    Raises
    ------
    OptionError
        An unknown option or a bad value.
    ValueError
        ``stages`` computed with other options than the stage options.
    """
    t0 = time.perf_counter()
    opts = HybridOptions.from_mapping(options)
    model = search_model(target)
    st = _slsqp_stages(model, opts, seed, stages)
    all_seeds, F = _seed_designs(st.weighted_sum, st.epsilon)
    evo = evolve_front(
        model,
        algorithm="nsga2",
        seed=seed,
        method="hybrid",
        pop_size=opts.pop_size,
        n_gen=opts.n_gen,
        initial=_spread_seeds(all_seeds, F, opts.pop_size),
    )
    half = max(4, opts.pop_size // 2)
    focus = _focus(model, evo.X, evo.F, FOCUS_SHARE, opts.n_focus, half, seed, Stream.FOCUS)
    so_far = np.vstack([evo.X, focus.X]), np.vstack([evo.F, focus.F])
    push = _focus(model, *so_far, 0.0, opts.n_push, half, seed, Stream.PUSH)
    polished, polish_evals = _polish(model, evo, st.bounds, opts.n_polish, seed)
    meta = {
        "options": opts.to_dict(),
        "payoff": st.weighted_sum.meta["payoff"],
        "evaluations": int(
            st.evaluations
            + evo.meta["evaluations"]
            + focus.evaluations
            + push.evaluations
            + polish_evals
        ),
        "seconds": time.perf_counter() - t0,
        "stages": {
            "weighted_sum_points": len(st.weighted_sum),
            "epsilon_points": len(st.epsilon),
            "nsga2_points": len(evo),
            "focus_points": len(focus.X),
            "focus_f1_floor": focus.floor,
            "push_points": len(push.X),
            "push_f1_floor": push.floor,
            "polished": len(polished),
            "slsqp_evaluations": int(st.evaluations),
        },
    }
    known = np.vstack([all_seeds, evo.X, focus.X, push.X])
    candidates = np.vstack([known, *([np.array(polished)] if polished else [])])
    front = model.front(
        candidates,
        method="hybrid",
        seed=seed,
        meta=meta,
        trace=evo.trace,
        trace_points=evo.trace_points,
    )
    counted = _new_in_front(polished, known, front.X)
    stages_meta = {**front.meta["stages"], "polished_in_front": counted}
    return dataclasses.replace(front, meta={**front.meta, "stages": stages_meta})


def _row_key(x: np.ndarray) -> bytes:
    """A design's bits, as a set key."""
    return np.ascontiguousarray(x, dtype=float).tobytes()


def _row_keys(X: np.ndarray) -> set[bytes]:
    return {_row_key(x) for x in X}


def _new_in_front(polished: list[np.ndarray], known: np.ndarray, front_X: np.ndarray) -> int:
    """How many polished designs are in the front and were not there before the polish.

    Bit for bit; a polish that ends on its own start (or on any design the run already had)
    added nothing and is not counted.
    """
    before, kept = _row_keys(known), _row_keys(front_X)
    return len(({_row_key(p) for p in polished} - before) & kept)


def _slsqp_stages(
    model: SearchModel, opts: HybridOptions, seed: int, stages: tuple[Front, Front] | None
) -> _Stages:
    """Both SLSQP fronts, computed as the pure methods do, or the stored ones checked."""
    ws_opts, eps_opts = opts.weighted_sum, opts.epsilon
    # each pure method computes its payoff table with its own payoff_starts; when those agree
    # the table is the same and is paid for once
    same_payoff = ws_opts.payoff_starts == eps_opts.payoff_starts
    if stages is None:
        payoff = payoff_table(model, starts=ws_opts.payoff_starts, seed=seed)
        ws = weighted_sum_front(model, seed=seed, payoff=payoff, **ws_opts.to_dict())
        eps_payoff = payoff if same_payoff else None
        eps = epsilon_constraint_front(model, seed=seed, payoff=eps_payoff, **eps_opts.to_dict())
    else:
        ws, eps = stages
        for name, front, want in (("weighted-sum", ws, ws_opts), ("epsilon", eps, eps_opts)):
            if front.meta.get("options") != want.to_dict():
                raise ValueError(
                    f"the stored {name} stage was computed with options "
                    f"{front.meta.get('options')}, not the hybrid's {want.to_dict()}"
                )
    shared = ws.meta["payoff"]["nfev"] if same_payoff else 0
    p = ws.meta["payoff"]
    return _Stages(
        weighted_sum=ws,
        epsilon=eps,
        bounds=_Bounds(tuple(p["ideal"]), tuple(p["nadir"])),
        evaluations=int(ws.meta["evaluations"] + eps.meta["evaluations"] - shared),
    )


def _seed_designs(*fronts: Front) -> tuple[np.ndarray, np.ndarray]:
    """The distinct designs of some fronts, sorted as ``np.unique`` sorts, and their objectives.

    The objectives (minimized) are those stored with the fronts: no design is simulated
    again.
    """
    X = np.vstack([f.X for f in fronts])
    F = np.vstack([f.F for f in fronts])
    X, first = np.unique(X, axis=0, return_index=True)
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
        take = min(room, len(group))
        picked.append(group[np.linspace(0, len(group) - 1, take).round().astype(int)])
    return X[np.concatenate(picked)]


class _Focus(NamedTuple):
    """A focused run's front (designs, minimized objectives), its f1 floor, evaluations."""

    X: np.ndarray
    F: np.ndarray
    floor: float | None
    evaluations: int


def _focus(
    model: SearchModel,
    X: np.ndarray,
    F: np.ndarray,
    share: float,
    n_gen: int,
    pop_size: int,
    seed: int,
    stream: Stream,
) -> _Focus:
    """NSGA-II again on the top ``share`` of the f1 range of ``(X, F)``, seeded from it.

    Its selection is held at f1 at least that share's lower edge (``share = 0``: at least
    the largest area in ``F``, the push); its initial population starts with the designs of
    ``X`` at or above the edge.
    """
    none = _Focus(np.zeros((0, model.n_var)), np.zeros((0, 2)), None, 0)
    if not (n_gen and len(X) > 1):
        return none
    F1 = F[:, 0]  # minimized: the largest areas are the smallest values
    lo, hi = float(F1.min()), float(F1.max())
    if hi <= lo:
        return none
    edge = lo + share * (hi - lo)
    floor = model.senses.signs[0] * edge  # natural units
    run = evolve_front(
        model,
        algorithm="nsga2",
        seed=seed,
        method="hybrid",
        pop_size=pop_size,
        n_gen=n_gen,
        initial=X[F1 <= edge],
        f1_floor=floor,
        stream=stream,
    )
    return _Focus(np.asarray(run.X), np.asarray(run.F), float(floor), int(run.meta["evaluations"]))


def _polish(
    model: SearchModel, evo: Front, bounds: _Bounds, n_polish: int, seed: int
) -> tuple[list[np.ndarray], int]:
    """Epsilon-constraint polish of up to ``n_polish`` points spread along NSGA-II's front."""
    polished, evaluations = [], 0
    if not (len(evo) and n_polish):
        return polished, evaluations
    pick = np.unique(np.linspace(0, len(evo) - 1, min(n_polish, len(evo))).round())
    for k, i in enumerate(pick.astype(int)):
        res = solve_epsilon(
            model,
            float(evo.f1[i]),
            payoff=bounds,
            x0=evo.X[i],
            starts=1,
            seed=seed,
            stream=(Stream.POLISH, k),
            options=POLISH_OPTIONS,
            max_rounds=2,
        )
        evaluations += res.nfev
        polished.append(res.x)
    return polished, evaluations
