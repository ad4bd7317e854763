"""Quality indicators of fronts: hypervolume, IGD+, coverage, spacing (pymoo underneath).

All functions take *minimized* objective matrices ``(n, 2)`` (see :attr:`Front.F`) and, where
a scale matters, the ideal and nadir to normalize by (minimized units too): each objective is
mapped to ``(F - ideal) / (nadir - ideal)`` so that the ideal is 0 and the nadir 1.
"""

from __future__ import annotations

import numpy as np
from pymoo.indicators.hv import HV
from pymoo.indicators.igd_plus import IGDPlus

from ..arrays import unit_spans

__all__ = [
    "REFERENCE",
    "normalize",
    "hypervolume",
    "igd_plus",
    "coverage",
    "spacing",
    "bounds_of",
]

#: Reference point on every normalized axis.
REFERENCE = 1.1


def bounds_of(*fronts: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """Ideal and nadir (minimized units) of the union of some objective matrices.

    The nadir here is the component-wise worst over the union's non-dominated points, which
    for two objectives equals the worst of each objective over those points.
    """
    from ..front import nondominated_mask

    F = np.vstack([np.asarray(f, float).reshape(-1, 2) for f in fronts])
    if len(F) == 0:
        raise ValueError("no points to take bounds of")
    nd = F[nondominated_mask(F)]
    return nd.min(axis=0), nd.max(axis=0)


def normalize(F: np.ndarray, ideal: np.ndarray, nadir: np.ndarray) -> np.ndarray:
    """``(F - ideal) / (nadir - ideal)``; a zero range is replaced by 1."""
    ideal = np.asarray(ideal, float)
    span = unit_spans(np.asarray(nadir, float) - ideal)
    return (np.asarray(F, float).reshape(-1, 2) - ideal) / span


def hypervolume(
    F: np.ndarray, ideal: np.ndarray, nadir: np.ndarray, ref: float = REFERENCE
) -> float:
    """Hypervolume of ``F`` after normalization, reference point ``ref`` on each axis.

    Points beyond the reference contribute nothing; an empty front has hypervolume 0.
    """
    Z = normalize(F, ideal, nadir)
    if len(Z) == 0:
        return 0.0
    return float(HV(ref_point=np.full(2, ref)).do(Z))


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
