"""Objective senses: which objective is maximized, and the one sign flip to minimized space.

Every module that needs to compare, normalize or scalarize objectives asks a :class:`Senses`
(like optuna's one ``StudyDirection`` per objective): fronts store their senses, solvers and
indicators work in *minimized* units (pymoo's convention, ``F``), tables and figures show
*natural* units (``f1``, ``f2``; for rovers f1 is an area, maximized). Nothing else flips a
sign.
"""

from __future__ import annotations

from collections.abc import Sequence
from typing import NamedTuple

import numpy as np

__all__ = ["Senses", "ROVER_SENSES", "MIN_SENSES", "KNOWN_SENSES"]


class Senses(NamedTuple):
    """The sense of each of the two objectives, ``"max"`` or ``"min"``.

    A ``NamedTuple``: it compares equal to the plain tuple ``("max", "min")`` and is stored as
    a JSON list.

    Attributes
    ----------
    f1, f2 : {"max", "min"}
        Sense of the first and second objective.
    """

    f1: str
    f2: str

    @classmethod
    def parse(cls, value: Sequence[str]) -> Senses:
        """Senses from a stored pair; ``ValueError`` unless it is one the toolkit's problems have.

        Those are :data:`ROVER_SENSES` and :data:`MIN_SENSES` (a pymoo problem minimizes
        both).
        """
        pair = tuple(value) if isinstance(value, list | tuple) else ()
        if pair not in KNOWN_SENSES:
            known = " or ".join(str(list(k)) for k in KNOWN_SENSES)
            raise ValueError(f"bad senses {value!r} (need {known})")
        return cls(*pair)

    @property
    def signs(self) -> np.ndarray:
        """``(2,)`` factors from natural to minimized units: ``-1`` where maximized."""
        return np.array([-1.0 if s == "max" else 1.0 for s in self])

    def minimized(self, f: np.ndarray) -> np.ndarray:
        """Natural objectives ``(..., 2)`` in minimized units (maximized ones negated)."""
        return np.asarray(f, dtype=float) * self.signs

    def natural(self, F: np.ndarray) -> np.ndarray:
        """Minimized objectives ``(..., 2)`` back in natural units (the inverse flip)."""
        return np.asarray(F, dtype=float) * self.signs

    def minimized_columns(self, f1: np.ndarray, f2: np.ndarray) -> np.ndarray:
        """``(n, 2)`` minimized matrix from two natural columns."""
        return self.minimized(np.column_stack([np.asarray(f1, float), np.asarray(f2, float)]))

    def label(self, k: int) -> str:
        """``"maximize"`` or ``"minimize"`` for objective ``k`` (axis labels)."""
        return "maximize" if self[k] == "max" else "minimize"


#: Rover missions: explored area maximized, consensus error minimized.
ROVER_SENSES = Senses("max", "min")
#: Generic pymoo problems: both objectives minimized.
MIN_SENSES = Senses("min", "min")
#: Every pair of senses a stored front may have.
KNOWN_SENSES = (ROVER_SENSES, MIN_SENSES)
