"""Hypervolume of a front and the normalization it is taken in (pymoo underneath).

The functions take *minimized* objective matrices ``(n, 2)`` (see :attr:`Front.F`) and the
ideal and nadir to normalize by (minimized units too): each objective is mapped to
``(F - ideal) / (nadir - ideal)`` so that the ideal is 0 and the nadir 1. The solvers'
traces and every indicator of :mod:`pareto_rovers.analysis.indicators` use them.
"""

from __future__ import annotations

import numpy as np
from pymoo.indicators.hv import HV

from .arrays import unit_spans
from .front import nondominated_mask

__all__ = ["REFERENCE", "bounds_of", "normalize", "hypervolume"]

#: Reference point on every normalized axis.
REFERENCE = 1.1


def bounds_of(*fronts: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """Ideal and nadir (minimized units) of the union of some objective matrices.

    The nadir here is the component-wise worst over the union's non-dominated points, which
    for two objectives equals the worst of each objective over those points.
    """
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
