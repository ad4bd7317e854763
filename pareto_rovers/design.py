"""The design vector: follower edge weights, then the leader's headings.

Layout (pinned in ``docs/model.md``): the follower rows in agent order, each row's weights
over ``N_i`` (the agent itself and whom it hears) in agent order, then ``h_L(1) .. h_L(T)``.
For the paper's ``m = 4`` complete graph that is ``w_0_0 .. w_2_3`` (12 values) followed by
``heading_1 .. heading_T``. The leader's own row is not a variable: it listens to no one.
"""

from __future__ import annotations

import dataclasses
from functools import cached_property

import numpy as np

from .scenario import Scenario

__all__ = ["DesignLayout"]


@dataclasses.dataclass(frozen=True)
class DesignLayout:
    """Encode and decode design vectors of one scenario.

    Parameters
    ----------
    scenario : Scenario
        The mission whose design space this describes.
    """

    scenario: Scenario

    @cached_property
    def weight_index(self) -> tuple[np.ndarray, np.ndarray]:
        """Row and column (agent) index of every weight variable, in vector order."""
        rows, cols = np.nonzero(self.scenario.neighbours[: self.scenario.n_followers])
        return rows, cols

    @property
    def n_weights(self) -> int:
        """Number of weight variables."""
        return len(self.weight_index[0])

    @property
    def n_var(self) -> int:
        """Length of a design vector."""
        return self.n_weights + self.scenario.steps

    @cached_property
    def names(self) -> tuple[str, ...]:
        """Column names ``w_<i>_<j>`` then ``heading_<t>`` (``t = 1 .. T``)."""
        rows, cols = self.weight_index
        w = [f"w_{i}_{j}" for i, j in zip(rows, cols, strict=True)]
        return tuple(w + [f"heading_{t}" for t in range(1, self.scenario.steps + 1)])

    @property
    def weight_names(self) -> tuple[str, ...]:
        """Names of the weight columns only."""
        return self.names[: self.n_weights]

    @cached_property
    def row_slices(self) -> tuple[slice, ...]:
        """For each follower, the slice of the design vector that holds its weight row."""
        counts = self.scenario.neighbours[: self.scenario.n_followers].sum(axis=1)
        ends = np.cumsum(counts)
        return tuple(slice(int(e - c), int(e)) for c, e in zip(counts, ends, strict=True))

    @property
    def lower(self) -> np.ndarray:
        """Lower bounds: ``weight_min`` for weights, ``-pi`` for headings."""
        s = self.scenario
        return np.concatenate([np.full(self.n_weights, s.weight_min), np.full(s.steps, -np.pi)])

    @property
    def upper(self) -> np.ndarray:
        """Upper bounds: ``weight_max`` for weights, ``pi`` for headings."""
        s = self.scenario
        return np.concatenate([np.full(self.n_weights, s.weight_max), np.full(s.steps, np.pi)])

    def as_batch(self, X: np.ndarray) -> np.ndarray:
        """Return ``X`` as a float ``(n, n_var)`` array (a single vector becomes ``n = 1``).

        Raises
        ------
        ValueError
            If the last dimension is not ``n_var``.
        """
        X = np.asarray(X, dtype=float)
        if X.ndim == 1:
            X = X[None, :]
        if X.ndim != 2 or X.shape[1] != self.n_var:
            raise ValueError(
                f"design must have shape (n, {self.n_var}) for scenario "
                f"{self.scenario.name!r}, got {X.shape}"
            )
        return X

    def weights(self, X: np.ndarray) -> np.ndarray:
        """Full weight matrices, ``(n, m-1, m)``, zero where a follower does not listen."""
        X = self.as_batch(X)
        s = self.scenario
        W = np.zeros((X.shape[0], s.n_followers, s.n_agents))
        rows, cols = self.weight_index
        W[:, rows, cols] = X[:, : self.n_weights]
        return W

    def headings(self, X: np.ndarray) -> np.ndarray:
        """Leader headings ``h_L(1) .. h_L(T)``, ``(n, T)``."""
        return self.as_batch(X)[:, self.n_weights :]

    def encode(self, weights: np.ndarray, headings: np.ndarray) -> np.ndarray:
        """Build design vectors from weight matrices and leader headings.

        Parameters
        ----------
        weights : numpy.ndarray
            ``(m-1, m)`` or ``(n, m-1, m)``; entries outside ``N_i`` are ignored.
        headings : numpy.ndarray
            ``(T,)`` or ``(n, T)``.

        Returns
        -------
        numpy.ndarray
            ``(n_var,)`` for single inputs, else ``(n, n_var)``.
        """
        weights = np.asarray(weights, dtype=float)
        headings = np.asarray(headings, dtype=float)
        single = weights.ndim == 2 and headings.ndim == 1
        W = weights if weights.ndim == 3 else weights[None]
        H = headings if headings.ndim == 2 else headings[None]
        rows, cols = self.weight_index
        X = np.concatenate([W[:, rows, cols], H], axis=1)
        return X[0] if single else X
