"""Variation for rover designs: crossover that keeps leader paths smooth.

A leader path is a heading sequence. pymoo's SBX recombines each variable on its own, so a
child's path takes some steps from one parent and some from the other (and is jagged where
they differ); the followers' consensus error punishes every such turn. :class:`PathBlend`
keeps SBX on the weights and blends whole paths: ``a * p1 + (1 - a) * p2`` with one ``a`` per
mating, drawn from ``[-0.25, 1.25]`` (a blend that may also step a little beyond either
parent), and the mirror ``(1 - a) * p1 + a * p2`` for the second child. Smooth parents give
smooth children; the repair then closes each path on the target.
"""

from __future__ import annotations

import numpy as np
from pymoo.core.crossover import Crossover
from pymoo.operators.crossover.sbx import SBX

__all__ = ["PathBlend", "BLEND_RANGE"]

#: The blend factor's range: ``[-0.25, 1.25]``.
BLEND_RANGE = (-0.25, 1.25)


class PathBlend(Crossover):
    """SBX on the weight variables, a whole-path blend on the heading variables.

    Parameters
    ----------
    n_weights : int
        Number of weight variables; the design's remaining variables are the headings.
    """

    def __init__(self, n_weights: int) -> None:
        super().__init__(2, 2)
        self.n_weights = int(n_weights)
        self.sbx = SBX()

    def _do(self, problem, X, *args, random_state=None, **kwargs):  # noqa: D102 - pymoo hook
        Y = self.sbx._do(problem, X, random_state=random_state)
        w, n = self.n_weights, X.shape[1]
        if X.shape[2] == w:
            return Y
        a = random_state.uniform(*BLEND_RANGE, size=(n, 1))
        p1, p2 = X[0, :, w:], X[1, :, w:]
        lo, hi = problem.xl[w:], problem.xu[w:]
        Y[0, :, w:] = np.clip(a * p1 + (1 - a) * p2, lo, hi)
        Y[1, :, w:] = np.clip((1 - a) * p1 + a * p2, lo, hi)
        return Y
