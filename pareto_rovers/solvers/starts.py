"""Start points for multistart SLSQP, reproducible from a seed."""

from __future__ import annotations

import numpy as np

from .search import SearchModel
from .slsqp import child_rng

__all__ = ["make_starts"]


def make_starts(
    model: SearchModel, n: int, seed: int, stage: int, x0: np.ndarray | None = None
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
    stage : int
        Distinguishes the subproblems of one run (payoff solves, each front point), so that
        each has its own reproducible stream whatever order they run in.
    x0 : numpy.ndarray, optional
        Replaces the first start.
    """
    if n < 1:
        raise ValueError(f"starts must be >= 1, got {n}")
    first = (
        model.initial_guess(child_rng(seed, stage, 0))
        if x0 is None
        else np.asarray(x0, float).reshape(model.n_var)
    )
    rest = model.random_starts(n - 1, child_rng(seed, stage, 1)) if n > 1 else []
    return [first, *list(rest)]
