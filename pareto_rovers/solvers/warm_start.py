"""The skeleton both SLSQP front methods share: a payoff table, then warm-started solves.

The weighted sum walks ``a1`` over ``[0, 1]``, the epsilon-constraint method walks its bound
over the payoff table's f1 range; each solve starts from the previous feasible answer. The
payoff optima are candidates too, and the front is the feasible non-dominated set of all.
Optionally f1 alone is solved again at the end, from the front's own designs
(:func:`reach_starts`).
"""

from __future__ import annotations

import time
from collections.abc import Callable, Sequence
from typing import Any, NamedTuple

import numpy as np
from scipy.optimize import OptimizeResult

from ..front import Front, nondominated_mask
from .options import MethodOptions
from .payoff import PayoffTable, payoff_table
from .search import SearchModel, search_model
from .slsqp import slsqp_run

__all__ = [
    "Candidate",
    "FrontStart",
    "Revisit",
    "previous_answer",
    "reach_starts",
    "start_front",
    "warm_started_front",
]

#: One subproblem: ``(k, parameter, warm start or None) -> result`` with ``x``, ``nfev``,
#: ``feasible``.
Solve = Callable[[int, float, "np.ndarray | None"], OptimizeResult]


class Candidate(NamedTuple):
    """A design met on the way (a start's answer or a payoff optimum), evaluated exactly."""

    x: np.ndarray
    F: np.ndarray  # minimized objectives, (2,)
    feasible: bool


#: Warm start of the next subproblem: ``(parameter, candidates so far, previous feasible
#: answer or the first start) -> design or None``.
ChooseStart = Callable[[float, "list[Candidate]", "np.ndarray | None"], "np.ndarray | None"]


def previous_answer(parameter: float, candidates: list[Candidate], prev):
    """The default warm start: the previous subproblem's feasible answer."""
    return prev


class Revisit(NamedTuple):
    """A second pass over the subproblems, last to first (the weighted sum's).

    A subproblem whose answer is beaten on its own scalar by a feasible design met later is
    solved again from that design; both answers stay in the front.
    """

    scalar: Callable[[float], Callable[[np.ndarray], np.ndarray]]
    """``parameter -> (minimized F (n, 2) -> (n,))``: the subproblem's own objective."""
    solve: Solve
    """Solves one subproblem again from the given design (one start)."""


class FrontStart(NamedTuple):
    """What a front method has before its first subproblem."""

    started: float
    options: Any
    model: SearchModel
    payoff: PayoffTable


def start_front(
    target: Any,
    options_class: type[MethodOptions],
    options: dict[str, Any],
    seed: int,
    payoff: PayoffTable | None,
) -> FrontStart:
    """Start the clock, resolve the options, build the model, compute the payoff table.

    The payoff table uses the method's ``payoff_starts`` and the run's seed, unless one is
    given.
    """
    started = time.perf_counter()
    opts = options_class.from_mapping(options)
    model = search_model(target)
    if payoff is None:
        payoff = payoff_table(model, starts=opts.payoff_starts, seed=seed)
    return FrontStart(started, opts, model, payoff)


def warm_started_front(
    model: SearchModel,
    *,
    method: str,
    seed: int,
    payoff: PayoffTable,
    parameters: Sequence[float],
    parameter_name: str,
    solve: Solve,
    first_start: np.ndarray | None,
    options: dict[str, Any],
    started: float,
    choose_start: ChooseStart = previous_answer,
    revisit: Revisit | None = None,
    n_reach: int = 0,
) -> Front:
    """Solve one subproblem per parameter, each warm-started, and keep the front.

    Parameters
    ----------
    model : SearchModel
        The problem.
    method : str
        Method name stored in the front.
    seed : int
        The run's seed.
    payoff : PayoffTable
        Its optima are candidates; its evaluations are counted.
    parameters : sequence of float
        The subproblems' parameters (``a1`` values, epsilon bounds), in solving order.
    parameter_name : str
        Key under which the parameters are recorded in ``meta``.
    solve : callable
        ``(k, parameter, warm start) -> OptimizeResult``.
    first_start : numpy.ndarray or None
        Warm start of the first subproblem (``None``: the model's initial guess).
    options : dict
        The method's resolved options, recorded in ``meta``.
    started : float
        ``time.perf_counter()`` when the method started (its payoff table included).
    choose_start : callable, optional
        Picks each subproblem's warm start from everything met so far (every start's
        answer and the payoff optima, each with its exact objectives and feasibility);
        default: the previous feasible answer.
    revisit : Revisit, optional
        A second pass, last subproblem to first: each answer beaten on its own scalar by a
        feasible design met afterwards is solved again from that design.
    n_reach : int, optional
        Last, f1 alone is optimized again (SLSQP, one start each, the payoff table's full
        budget) from up to ``n_reach`` of the front's designs (:func:`reach_starts`); the
        answers are candidates too. Deterministic: no random stream.

    Returns
    -------
    Front
        ``meta``: options, payoff table, parameters, evaluations, seconds, with
        ``revisit`` the subproblems solved again (``revisited``), and with ``n_reach > 0``
        the best f1 (natural units) before and after those solves (``reach``).
    """
    nfev = payoff.nfev
    X, prev = [payoff.x_f1, payoff.x_f2], first_start
    # the payoff optima as the table knows them: x_f1 at (ideal f1, nadir f2), x_f2 at
    # (nadir f1, ideal f2), both exact
    (i1, i2), (n1, n2) = payoff.ideal, payoff.nadir
    F_payoff = model.senses.minimized_columns([i1, n1], [n2, i2])
    candidates = [Candidate(x, F_payoff[k], payoff.feasible[k]) for k, x in enumerate(X)]
    answers = []  # each subproblem's answer
    for k, value in enumerate(parameters):
        res = solve(k, float(value), choose_start(float(value), candidates, prev))
        nfev += res.nfev
        F_res = model.senses.minimized_columns([res.f1], [res.f2])[0]
        answers.append(Candidate(res.x, F_res, bool(res.feasible)))
        _meet(model, res, X, candidates)
        prev = res.x if res.feasible else prev  # an infeasible answer is no warm start
    again: list[int] = []
    if revisit is not None:
        for k in reversed(range(len(parameters))):
            value = float(parameters[k])
            f = revisit.scalar(value)
            own = answers[k]
            feasible = [c for c in candidates if c.feasible]
            if not feasible:
                continue
            scores = f(np.array([c.F for c in feasible]))
            best = int(np.argmin(scores))
            if own.feasible and scores[best] >= f(own.F[None])[0]:
                continue
            res = revisit.solve(k, value, feasible[best].x)
            nfev += res.nfev
            again.append(k)
            _meet(model, res, X, candidates)
    reach = None
    if n_reach:
        before = _best_f1(model, candidates)
        scale = max(1.0, abs(float(payoff.ideal[0])))
        for x in reach_starts(candidates, n_reach):
            res = slsqp_run(model, x, lambda F: F[:, 0] / scale)
            nfev += res.nfev
            _meet(model, res, X, candidates)
        reach = {"before": before, "after": _best_f1(model, candidates)}
    meta = {
        "options": options,
        "payoff": payoff.to_dict(),
        parameter_name: [float(v) for v in parameters],
        "evaluations": int(nfev),
        "seconds": time.perf_counter() - started,
    }
    if revisit is not None:
        meta["revisited"] = [float(parameters[k]) for k in again]
    if reach is not None:
        meta["reach"] = reach
    return model.front(np.array(X), method=method, seed=seed, meta=meta)


def reach_starts(candidates: list[Candidate], n: int) -> list[np.ndarray]:
    """Starts for optimizing f1 again: the front's designs in the better half of its f1 range.

    Of the feasible non-dominated candidates (minimized objectives) whose F1 lies in the
    better half of the front's F1 range, up to ``n`` spread evenly by rank along F1, worst
    first; the design with the best F1 is always among them (``n = 1``: only it). A design
    the front's own solves found can start the f1 optimum's search better than the payoff
    table's random starts (measured in docs/methods.md, "The area optimum again").

    Parameters
    ----------
    candidates : list of Candidate
        Everything met so far (each with its exact minimized objectives and feasibility).
    n : int
        At most this many starts (``< 1``: none).

    Returns
    -------
    list of numpy.ndarray
        The designs, worst F1 first.
    """
    ok = [c for c in candidates if c.feasible]
    if not ok or n < 1:
        return []
    F = np.array([c.F for c in ok])
    keep = np.flatnonzero(nondominated_mask(F))  # exact duplicates: the first only
    keep = keep[np.argsort(-F[keep, 0], kind="stable")]  # worst F1 first
    f1 = F[keep, 0]
    upper = keep[f1 <= 0.5 * (f1.min() + f1.max())]
    if n == 1:
        return [ok[upper[-1]].x]
    pick = np.unique(np.linspace(0, len(upper) - 1, min(n, len(upper))).round().astype(int))
    return [ok[i].x for i in upper[pick]]


def _best_f1(model: SearchModel, candidates: list[Candidate]) -> float | None:
    """The best f1 (natural units) of the feasible candidates, None without one."""
    F = [c.F[0] for c in candidates if c.feasible]
    return None if not F else float(model.senses.signs[0] * min(F))


def _meet(model: SearchModel, res: OptimizeResult, X: list, candidates: list[Candidate]) -> None:
    """Every start's answer of one solve becomes a front candidate and a warm-start candidate."""
    for r in res.get("runs", [res]):
        X.append(r.x)
        F = model.senses.minimized_columns([r.f1], [r.f2])[0]
        candidates.append(Candidate(r.x, F, bool(r.feasible)))
