"""What both SLSQP front methods share: the designs met on the way, and f1 solved again.

The weighted sum walks ``a1`` over ``[0, 1]``, the epsilon-constraint method solves its bounds
over the payoff table's f1 range coarse to fine; each solve is warm-started from a design met
before. A :class:`Walk` holds every design met before the run's budget was spent (every
start's answer of every solve, and the payoff optima) with its exact objectives; the front is
the feasible non-dominated set of all of them. :func:`reach_again` solves f1 alone again from
the front's own designs.
"""

from __future__ import annotations

from typing import NamedTuple

import numpy as np
from scipy.optimize import OptimizeResult

from ..arrays import evenly_spread
from ..front import Front, nondominated_mask
from ._slsqp import slsqp_run
from .budget import Clock
from .payoff import PayoffTable
from .search import SearchModel

__all__ = ["Candidate", "Walk", "reach_again", "reach_starts"]


class Candidate(NamedTuple):
    """A design met on the way (a start's answer or a payoff optimum), evaluated exactly."""

    x: np.ndarray
    F: np.ndarray  # minimized objectives, (2,)
    feasible: bool


class Walk:
    """Every design an SLSQP front method met, and the evaluations it paid.

    Starts with the payoff table's two optima (at their exact objectives as the table
    knows them: ``x_f1`` at (ideal f1, nadir f2), ``x_f2`` at (nadir f1, ideal f2)) and its
    evaluations. What is met once the run's whole budget is spent is counted but not kept.

    Parameters
    ----------
    model : SearchModel
        The problem.
    payoff : PayoffTable
        The payoff table the method started from.
    clock : Clock, optional
        The run's clock: every design met is offered to its archive (default: a clock of
        its own, without a budget).

    Attributes
    ----------
    X : list of numpy.ndarray
        Every design met, in the order met (front candidates).
    candidates : list of Candidate
        The same designs with their exact minimized objectives and feasibility.
    nfev : int
        Designs simulated so far, the payoff table's included.
    """

    def __init__(self, model: SearchModel, payoff: PayoffTable, clock: Clock | None = None) -> None:
        self.model = model
        self.clock = Clock(None, model.n_var) if clock is None else clock
        self.nfev = payoff.nfev
        (i1, i2), (n1, n2) = payoff.ideal, payoff.nadir
        F = model.senses.minimized_columns([i1, n1], [n2, i2])
        xs = [payoff.x_f1, payoff.x_f2]
        self.X: list[np.ndarray] = []
        self.candidates: list[Candidate] = []
        if self.clock.offer(np.array(xs), F, np.array(payoff.feasible)):
            self.X = list(xs)
            self.candidates = [Candidate(x, F[k], payoff.feasible[k]) for k, x in enumerate(xs)]

    def answer(self, res: OptimizeResult) -> Candidate:
        """A solve's best answer as a candidate (its exact objectives, its feasibility)."""
        F = self.model.senses.minimized_columns([res.f1], [res.f2])[0]
        return Candidate(res.x, F, bool(res.feasible))

    def meet(self, res: OptimizeResult) -> None:
        """Every start's answer of one solve becomes a candidate; its evaluations count.

        A solve that ended after the run's whole budget was spent (:meth:`Clock.late`)
        brings no candidate: it was cut short where a larger budget goes on.
        """
        self.nfev += res.nfev
        met = [self.answer(r) for r in res.get("runs", [res])]
        taken = self.clock.offer(
            np.array([c.x for c in met]), np.array([c.F for c in met]),
            np.array([c.feasible for c in met]),
        )  # fmt: skip
        if taken:
            self.X += [c.x for c in met]
            self.candidates += met

    def feasible(self) -> list[Candidate]:
        """The feasible candidates, in the order met."""
        return [c for c in self.candidates if c.feasible]

    def best_f1(self) -> float | None:
        """The best f1 (natural units) of the feasible candidates, None without one."""
        F = [c.F[0] for c in self.feasible()]
        return None if not F else float(self.model.senses.signs[0] * min(F))

    def front(self, method: str, seed: int, meta: dict) -> Front:
        """The feasible non-dominated set of every design met, with the run's progress.

        When the run's budget ran out before its payoff table was done (nothing met yet),
        ``meta["message"]`` says so: nothing of a cut solve is kept.
        """
        progress = self.clock.progress(self.model.senses)
        if not self.candidates and self.clock.late():
            meta = {
                **meta,
                "message": f"the budget ran out before the payoff table was done ({self.nfev} "
                "evaluations spent): nothing of a cut solve is kept; a larger budget keeps "
                "what it finds",
            }
        return self.model.front(
            np.array(self.X), method=method, seed=seed, meta=meta, progress=progress
        )


def reach_again(walk: Walk, payoff: PayoffTable, n: int) -> dict[str, float | None]:
    """Optimize f1 alone again (SLSQP, one start each) from ``n`` of the front's designs.

    The starts are :func:`reach_starts`; the answers become candidates of ``walk``.
    Deterministic: no random stream.

    Parameters
    ----------
    walk : Walk
        What the method met so far; the answers join it.
    payoff : PayoffTable
        Scales f1 (by its ideal).
    n : int
        At most this many solves.

    Returns
    -------
    dict
        ``before`` and ``after``: the best feasible f1 (natural units), ``None`` without one.
    """
    before = walk.best_f1()
    scale = max(1.0, abs(float(payoff.ideal[0])))

    def f1_alone(F: np.ndarray) -> np.ndarray:
        return F[:, 0] / scale

    for x in reach_starts(walk.candidates, n):
        if walk.clock.exhausted():
            break
        walk.meet(slsqp_run(walk.model, x, f1_alone, clock=walk.clock))
    return {"before": before, "after": walk.best_f1()}


def reach_starts(candidates: list[Candidate], n: int) -> list[np.ndarray]:
    """Starts for optimizing f1 again: the front's designs in the better half of its f1 range.

    Of the feasible non-dominated candidates (minimized objectives) whose F1 lies in the
    better half of the front's F1 range, up to ``n`` spread evenly by rank along F1, worst
    first; the design with the best F1 is always among them (``n = 1``: only it). A design
    the front's own solves found can start the f1 optimum's search better than the payoff
    table's random starts.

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
    pick = np.unique(evenly_spread(len(upper), min(n, len(upper))))
    return [ok[i].x for i in upper[pick]]
