"""Scalarizations of two objectives for the weighted-sum method (``a2 = 1 - a1``).

Both work on *minimized* objectives ``F = (F1, F2)``; for rovers ``F1 = -f1`` (f1 the
explored area) and ``F2 = f2``. ``ideal`` and ``nadir`` are given in natural units (f1 a
positive area for rovers) as the payoff table stores them.
"""

from __future__ import annotations

from collections.abc import Sequence

import numpy as np

from ..arrays import unit_spans
from ..senses import ROVER_SENSES, Senses
from .constants import SCALARIZATIONS

__all__ = ["SCALARIZATIONS", "normalized", "paper", "make_scalar"]


def normalized(F, a1, ideal_min, nadir_min):
    """``a1 (F1 - I1) / (N1 - I1) + a2 (F2 - I2) / (N2 - I2)`` on minimized objectives.

    For rovers this is ``a1 (f1* - f1) / (f1* - f1_nadir) + a2 (f2 - f2*) / (f2_nadir - f2*)``.
    A degenerate range (``N_k == I_k``) is replaced by 1.

    Parameters
    ----------
    F : array_like
        ``(n, 2)`` minimized objectives.
    a1 : float
        Weight of the first objective.
    ideal_min, nadir_min : sequence of float
        Ideal and nadir in minimized units.

    Returns
    -------
    numpy.ndarray
        ``(n,)`` values, 0 at the ideal point, 1 at the nadir.
    """
    F = np.asarray(F, float)
    I = np.asarray(ideal_min, float)  # noqa: E741
    span = unit_spans(np.asarray(nadir_min, float) - I)
    Z = (F - I) / span
    return a1 * Z[:, 0] + (1.0 - a1) * Z[:, 1]


def paper(f, a1, f1_star, f2_star):
    """The paper's ``a1 phi1 + a2 phi2`` on natural rover objectives.

    ``phi2 = |f2 - f2*| / f2*`` as printed. The paper prints ``phi1 = f1* / |f1 - f1*|``,
    which is singular at the utopia point and, read literally, rewards *less* area; the
    reading used is the reciprocal of the area ratio, ``phi1 = f1* / f1`` (1 at the utopia
    point, growing as the area shrinks), which is what the paper's text describes ("a
    reciprocal ... because of the maximization/minimization difference").

    Parameters
    ----------
    f : array_like
        ``(n, 2)`` natural objectives ``(f1, f2)``, f1 > 0.
    a1 : float
        Weight of explored area.
    f1_star, f2_star : float
        Utopia values (largest area, smallest consensus error); ``f2_star > 0``.

    Returns
    -------
    numpy.ndarray
        ``(n,)`` values; ``inf`` where ``f1 <= 0``.
    """
    f = np.asarray(f, float)
    if not f2_star > 0:
        raise ValueError(f"the paper's scalarization needs f2* > 0, got {f2_star}")
    with np.errstate(divide="ignore"):
        phi1 = np.where(f[:, 0] > 0, f1_star / f[:, 0], np.inf)
    phi2 = np.abs(f[:, 1] - f2_star) / f2_star
    return a1 * phi1 + (1.0 - a1) * phi2


def make_scalar(name: str, a1: float, ideal: Sequence[float], nadir: Sequence[float], senses):
    """A ``(n, 2)`` minimized-objectives -> ``(n,)`` function for the named scalarization.

    Parameters
    ----------
    name : {"normalized", "paper"}
        The scalarization.
    a1 : float
        Weight of the first objective, in ``[0, 1]``.
    ideal, nadir : sequence of float
        Natural-unit ideal and nadir points.
    senses : Senses
        Senses of the objectives (the natural-to-minimized flip).

    Raises
    ------
    ValueError
        Unknown name, ``a1`` outside ``[0, 1]``, or "paper" on a problem without a maximized
        positive first objective.
    """
    if name not in SCALARIZATIONS:
        choices = ", ".join(SCALARIZATIONS)
        raise ValueError(f"unknown scalarization {name!r} (choose from {choices})")
    if not 0.0 <= a1 <= 1.0:
        raise ValueError(f"a1 must be in [0, 1], got {a1}")
    senses = Senses.parse(senses)
    if name == "normalized":
        ideal_min, nadir_min = senses.minimized(ideal), senses.minimized(nadir)
        return lambda F: normalized(F, a1, ideal_min, nadir_min)
    if senses != ROVER_SENSES:
        raise ValueError("the paper's scalarization is defined for rover problems only")
    if not ideal[1] > 0:
        raise ValueError(f"the paper's scalarization needs f2* > 0, got f2* = {ideal[1]}")
    return lambda F: paper(senses.natural(F), a1, ideal[0], ideal[1])
