"""Small array helpers the model, the solvers and the analysis share."""

from __future__ import annotations

import numpy as np

__all__ = ["unit_spans", "evenly_spread", "halfway", "coarse_to_fine"]


def unit_spans(span: np.ndarray) -> np.ndarray:
    """The spans to divide by when normalizing: each positive span, or 1 where it is not.

    A degenerate range (both ends equal) then leaves its coordinate unscaled instead of
    dividing by zero.
    """
    span = np.asarray(span, float)
    return np.where(span > 0, span, 1.0)


def evenly_spread(n: int, k: int) -> np.ndarray:
    """Indices of ``k`` items spread evenly over ``n`` (first and last included, rounded).

    For ``k > n`` some indices repeat; callers that need distinct ones take ``np.unique``.
    """
    return np.linspace(0, n - 1, k).round().astype(int)


def halfway(values, *, descending: bool = False) -> list[float]:
    """The points halfway between consecutive values of ``values`` once sorted.

    Ascending (or ``descending``); a budgeted SLSQP front solves these in its next round.
    """
    v = np.sort(np.asarray(values, float))
    mid = 0.5 * (v[1:] + v[:-1])
    return [float(x) for x in (mid[::-1] if descending else mid)]


def coarse_to_fine(n: int) -> list[int]:
    """The indices ``0 .. n-1`` coarse to fine: the middle, the gaps' middles, the ends last.

    Every prefix of the order spreads over the range as evenly as its length allows, so an
    epsilon-constraint front its budget stops early still spans its front. For ``n = 11``: 5, 2, 7,
    1, 3, 6, 8, 4, 9, then 0 and 10.
    """
    if n <= 2:
        return list(range(n))
    order, gaps = [], [(0, n - 1)]
    while gaps:
        wider = [(lo, hi) for lo, hi in gaps if hi - lo >= 2]
        order += [(lo + hi) // 2 for lo, hi in wider]
        gaps = [g for lo, hi in wider for g in ((lo, (lo + hi) // 2), ((lo + hi) // 2, hi))]
    return [*order, 0, n - 1]
