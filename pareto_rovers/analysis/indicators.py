"""Quality indicators of fronts: hypervolume, IGD+, coverage, spacing (pymoo underneath).

All functions take *minimized* objective matrices ``(n, 2)`` (see :attr:`Front.F`) and, where
a scale matters, the ideal and nadir to normalize by (minimized units too): each objective is
mapped to ``(F - ideal) / (nadir - ideal)`` so that the ideal is 0 and the nadir 1.

The hypervolume and the normalization (:data:`REFERENCE`, :func:`bounds_of`,
:func:`normalize`, :func:`hypervolume`) live in :mod:`pareto_rovers.hypervolume`, below the
solvers, whose traces use them too; this module re-exports them.
"""

from __future__ import annotations

import numpy as np
from pymoo.indicators.igd_plus import IGDPlus

from ..hypervolume import REFERENCE, bounds_of, hypervolume, normalize

__all__ = [
    "REFERENCE",
    "normalize",
    "hypervolume",
    "igd_plus",
    "coverage",
    "spacing",
    "bounds_of",
]


def igd_plus(F: np.ndarray, reference: np.ndarray, ideal: np.ndarray, nadir: np.ndarray) -> float:
    """IGD+ of ``F`` against a reference set, both normalized; ``inf`` for an empty ``F``."""
    Z = normalize(F, ideal, nadir)
    if len(Z) == 0:
        return float("inf")
    return float(IGDPlus(normalize(reference, ideal, nadir)).do(Z))


def coverage(A: np.ndarray, B: np.ndarray) -> float:
    """Zitzler's C(A, B): the fraction of B weakly dominated by some point of A.

    ``nan`` when B is empty; 0 when A is empty and B is not.
    """
    A = np.asarray(A, float).reshape(-1, 2)
    B = np.asarray(B, float).reshape(-1, 2)
    if len(B) == 0:
        return float("nan")
    if len(A) == 0:
        return 0.0
    weak = np.all(A[:, None, :] <= B[None, :, :], axis=2)  # (|A|, |B|)
    return float(np.mean(weak.any(axis=0)))


def spacing(F: np.ndarray, ideal: np.ndarray, nadir: np.ndarray) -> float:
    """Schott's spacing on normalized objectives: spread of nearest-neighbour L1 distances.

    ``sqrt(sum (mean(d) - d_i)^2 / (n - 1))`` with ``d_i`` the L1 distance from point ``i`` to
    its nearest other point; 0 for evenly spaced points, ``nan`` for fewer than two.
    """
    Z = normalize(F, ideal, nadir)
    n = len(Z)
    if n < 2:
        return float("nan")
    D = np.abs(Z[:, None, :] - Z[None, :, :]).sum(axis=2)
    np.fill_diagonal(D, np.inf)
    d = D.min(axis=1)
    return float(np.sqrt(np.sum((d.mean() - d) ** 2) / (n - 1)))
