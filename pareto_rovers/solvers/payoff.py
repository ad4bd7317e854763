"""The payoff table: each objective optimized alone under every constraint."""

from __future__ import annotations

import dataclasses
import time
from typing import Any

import numpy as np
from pymoo.core.problem import Problem

from ..model.scenario import Scenario
from ..senses import Senses
from ._slsqp import multistart, slsqp_run
from .budget import Clock
from .options import PayoffOptions
from .search import SearchModel
from .search_models import search_model
from .starts import make_starts
from .streams import Stream

__all__ = ["PayoffTable", "payoff_table"]


@dataclasses.dataclass(frozen=True)
class PayoffTable:
    """Ideal and nadir points of a two-objective problem, natural units.

    Attributes
    ----------
    ideal : tuple of float
        ``(f1*, f2*)``: best f1 alone (largest area for rovers), best f2 alone.
    nadir : tuple of float
        ``(f1 at the f2 optimum, f2 at the f1 optimum)``.
    x_f1, x_f2 : numpy.ndarray
        Designs of the two optima.
    feasible : tuple of bool
        Whether each optimum is feasible.
    nfev : int
        Designs simulated.
    starts : int or None
        SLSQP starts per objective it was computed with (``None``: not known).
    seconds : float
        Wall time.
    senses : Senses
        Senses of the objectives.
    """

    ideal: tuple[float, float]
    nadir: tuple[float, float]
    x_f1: np.ndarray
    x_f2: np.ndarray
    feasible: tuple[bool, bool]
    nfev: int
    seconds: float
    senses: Senses
    starts: int | None = None

    def to_dict(self) -> dict[str, Any]:
        """JSON-ready summary (without the designs)."""
        return {
            "ideal": list(self.ideal),
            "nadir": list(self.nadir),
            "feasible": list(self.feasible),
            "nfev": self.nfev,
            "seconds": self.seconds,
            "senses": list(self.senses),
            "starts": self.starts,
        }


#: The lexicographic refinement's budget in the scaled form (large swarms): a short local
#: solve, since there an iteration is costly and the refinement mostly misses its bound.
SCALED_REFINEMENT = {"options": {"maxiter": 150}, "max_rounds": 2}


def payoff_table(
    target: Scenario | Problem | SearchModel,
    *,
    starts: int = PayoffOptions.starts,
    seed: int = 0,
    clock: Clock | None = None,
) -> PayoffTable:
    """Optimize f1 alone and f2 alone (multistart SLSQP), then refine lexicographically.

    Each single-objective optimum is refined once: at the f1 optimum, f2 is minimized subject
    to keeping f1 at least as good; at the f2 optimum, f1 is optimized subject to f2 within
    ``1e-6`` (relative) of its optimum. Degenerate optima thus give the nadir a fair value.
    In the scaled form (large swarms) a refinement gets :data:`SCALED_REFINEMENT`'s smaller
    budget.

    Parameters
    ----------
    target : Scenario, pymoo Problem or SearchModel
        The problem.
    starts : int
        Starts per objective (the first is the dithered initial guess).
    seed : int
        Seed of the random starts.
    clock : Clock, optional
        The run's clock: once its budget is spent each solve keeps the starts it made (at
        least one, stopped at its current iterate).

    Returns
    -------
    PayoffTable
    """
    t0 = time.perf_counter()
    model = search_model(target)
    nfev = 0
    best = []
    for k in (0, 1):
        xs = make_starts(model, starts, seed, Stream.PAYOFF, k)
        scale = _scale(model, xs[0], k)
        res = multistart(model, xs, lambda F, k=k, s=scale: F[:, k] / s, clock=clock)
        nfev += res.nfev
        # lexicographic refinement: optimize the other objective, keep this one
        o = 1 - k
        F_res = model.senses.minimized([res.f1, res.f2])
        slack = 0.0 if k == 0 else 1e-6 * max(1.0, abs(F_res[k]))
        o_scale = _scale(model, res.x, o)
        ref = slsqp_run(
            model,
            res.x,
            lambda F, o=o, s=o_scale: F[:, o] / s,
            lambda F, k=k, b=F_res[k] + slack, s=scale: ((b - F[:, k]) / s)[:, None],
            **(SCALED_REFINEMENT if model.scaled else {}),
            clock=clock,
        )
        nfev += ref.nfev
        F_ref = model.senses.minimized([ref.f1, ref.f2])
        if ref.feasible and ref.extra_ok and F_ref[o] < F_res[o]:
            res = ref
        best.append(res)
    r1, r2 = best
    return PayoffTable(
        ideal=(r1.f1, r2.f2),
        nadir=(r2.f1, r1.f2),
        x_f1=np.asarray(r1.x),
        x_f2=np.asarray(r2.x),
        feasible=(bool(r1.feasible), bool(r2.feasible)),
        nfev=int(nfev),
        seconds=time.perf_counter() - t0,
        senses=model.senses,
        starts=int(starts),
    )


def _scale(model: SearchModel, x: np.ndarray, k: int) -> float:
    """Magnitude of minimized objective ``k`` near ``x`` (at least 1) to condition SLSQP."""
    F = model.values(np.asarray(x, float)[None]).F
    return float(max(1.0, abs(F[0, k])))
