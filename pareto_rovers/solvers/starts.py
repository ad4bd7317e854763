"""Start points for multistart SLSQP, reproducible from a seed."""

from __future__ import annotations

import numpy as np

from .search import SearchModel
from .streams import Stream, child_rng

__all__ = ["make_starts"]


def make_starts(
    model: SearchModel,
    n: int,
    seed: int,
    purpose: Stream,
    index: int = 0,
    x0: np.ndarray | None = None,
) -> list[np.ndarray]:
    """``n`` starts: ``x0`` (or the model's dithered initial guess), then random ones.

    Parameters
    ----------
    model : SearchModel
        Supplies the initial guess and random starts.
    n : int
        Number of starts, ``>= 1``.
    seed : int
        Run seed.
    purpose, index : Stream, int
        The subproblem (a payoff objective, point k of a front, ...): its own streams,
        ``(purpose, index, 0)`` for the dither and ``(purpose, index, 1)`` for the random
        starts (see :mod:`pareto_rovers.solvers.streams`).
    x0 : numpy.ndarray, optional
        Replaces the first start.
    """
    if n < 1:
        raise ValueError(f"starts must be >= 1, got {n}")
    if x0 is None:
        first = model.initial_guess(child_rng(seed, purpose, index, 0))
    else:
        first = np.asarray(x0, float).reshape(model.n_var)
    rest = model.random_starts(n - 1, child_rng(seed, purpose, index, 1)) if n > 1 else []
    return [first, *list(rest)]
