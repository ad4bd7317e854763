"""The design vector: follower edge weights, then the leader's headings.

Layout (pinned in ``docs/model.md``): the weight variables, then the heading variables.

- Weights, free (default): the follower rows in agent order, each row's weights over ``N_i``
  (the agent itself and whom it hears) in agent order. For the paper's ``m = 4`` complete
  graph that is ``w_0_0 .. w_2_3`` (12 values). The leader's own row is not a variable: it
  listens to no one.
- Weights, ``symmetric_weights = true``: one variable per edge above the diagonal, row by
  row (``w_i_j`` with ``i < j``: ``w_ij = w_ji`` for two followers, ``w_iL`` for a follower
  hearing the leader); each diagonal is ``1 - `` the rest of its row, so rows sum to one by
  construction.
- Weights, ``fixed_weights``: no variable; every design has the fixed matrix.
- Headings, free path (default): ``h_L(1) .. h_L(T)`` (``heading_1 .. heading_T``).
- Headings, ``path = "periodic"``: ``P = period`` variables ``heading_1 .. heading_P``;
  ``h_L(t) = heading_(((t - 1) mod P) + 1)``.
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
        """Row and column (agent) of every weight variable's entry, in vector order.

        Free weights: every ``(i, j)`` with ``j`` in ``N_i``. Symmetric weights: every
        ``(i, j)`` with ``i < j`` (the variable also sets ``(j, i)`` among followers). Fixed
        weights: none.
        """
        s = self.scenario
        nb = s.neighbours[: s.n_followers]
        if s.fixed_weights is not None:
            return np.zeros(0, dtype=np.int64), np.zeros(0, dtype=np.int64)
        if s.symmetric_weights:
            return np.nonzero(np.triu(nb, k=1))
        return np.nonzero(nb)

    @property
    def n_weights(self) -> int:
        """Number of weight variables."""
        return len(self.weight_index[0])

    @property
    def n_headings(self) -> int:
        """Number of heading variables: ``T``, or the period of a periodic path."""
        s = self.scenario
        return s.period if s.path == "periodic" else s.steps

    @property
    def n_var(self) -> int:
        """Length of a design vector."""
        return self.n_weights + self.n_headings

    @cached_property
    def names(self) -> tuple[str, ...]:
        """Column names ``w_<i>_<j>`` then ``heading_<k>`` (``k = 1 ..``)."""
        rows, cols = self.weight_index
        w = [f"w_{i}_{j}" for i, j in zip(rows, cols, strict=True)]
        return tuple(w + [f"heading_{k}" for k in range(1, self.n_headings + 1)])

    @property
    def weight_names(self) -> tuple[str, ...]:
        """Names of the weight columns only."""
        return self.names[: self.n_weights]

    @property
    def rows_by_construction(self) -> bool:
        """Whether every design's rows sum to one by construction (symmetric or fixed)."""
        s = self.scenario
        return s.symmetric_weights or s.fixed_weights is not None

    @cached_property
    def row_slices(self) -> tuple[slice, ...]:
        """Free weights: for each follower, the slice of the design vector with its row."""
        s = self.scenario
        if self.rows_by_construction:
            return ()
        counts = s.neighbours[: s.n_followers].sum(axis=1)
        ends = np.cumsum(counts)
        return tuple(slice(int(e - c), int(e)) for c, e in zip(counts, ends, strict=True))

    @cached_property
    def heading_of_time(self) -> np.ndarray:
        """``(T,)``: the heading variable (``0 ..``) that sets ``h_L(t)``, ``t = 1 .. T``."""
        return np.arange(self.scenario.steps) % self.n_headings

    @property
    def lower(self) -> np.ndarray:
        """Lower bounds: ``weight_min`` for weights, ``-pi`` for headings."""
        s = self.scenario
        return np.concatenate(
            [np.full(self.n_weights, s.weight_min), np.full(self.n_headings, -np.pi)]
        )

    @property
    def upper(self) -> np.ndarray:
        """Upper bounds: ``weight_max`` for weights, ``pi`` for headings."""
        s = self.scenario
        return np.concatenate(
            [np.full(self.n_weights, s.weight_max), np.full(self.n_headings, np.pi)]
        )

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
        """Full weight matrices, ``(n, m-1, m)``, zero where a follower does not listen.

        A symmetric layout's diagonal is ``1 -`` the row's other entries, summed in agent
        order.
        """
        X = self.as_batch(X)
        s = self.scenario
        f, m = s.n_followers, s.n_agents
        if s.fixed_weights is not None:
            return np.broadcast_to(np.array(s.fixed_weights), (X.shape[0], f, m)).copy()
        W = np.zeros((X.shape[0], f, m))
        rows, cols = self.weight_index
        W[:, rows, cols] = X[:, : self.n_weights]
        if s.symmetric_weights:
            mirror = cols < f  # follower pairs; a leader column has no mirror
            W[:, cols[mirror], rows[mirror]] = X[:, : self.n_weights][:, mirror]
            for i in range(f):
                others = np.zeros(X.shape[0])
                for j in range(m):  # agent order, left to right
                    if j != i:
                        others = others + W[:, i, j]
                W[:, i, i] = 1.0 - others
        return W

    def weight_jacobian(self) -> tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray]:
        """How the weight matrix moves with each weight variable: ``dW[i, j] / dx[v]``.

        Returns
        -------
        (var, row, col, coef) : tuple of numpy.ndarray
            COO entries (constant: the matrix is affine in the variables).
        """
        s = self.scenario
        rows, cols = self.weight_index
        v = np.arange(len(rows))
        if not s.symmetric_weights:
            return v, rows, cols, np.ones(len(rows))
        mirror = cols < s.n_followers
        var = np.concatenate([v, v[mirror], v, v[mirror]])
        row = np.concatenate([rows, cols[mirror], rows, cols[mirror]])
        col = np.concatenate([cols, rows[mirror], rows, cols[mirror]])
        ones = np.ones(len(rows) + int(mirror.sum()))
        return var, row, col, np.concatenate([ones, -ones])

    def headings(self, X: np.ndarray) -> np.ndarray:
        """Leader headings ``h_L(1) .. h_L(T)``, ``(n, T)`` (a periodic pattern repeated)."""
        H = self.as_batch(X)[:, self.n_weights :]
        return H if self.n_headings == self.scenario.steps else H[:, self.heading_of_time]

    def encode(self, weights: np.ndarray, headings: np.ndarray) -> np.ndarray:
        """Build design vectors from weight matrices and heading variables.

        Parameters
        ----------
        weights : numpy.ndarray
            ``(m-1, m)`` or ``(n, m-1, m)``; only the entries that are variables are read
            (none for fixed weights; the upper triangle for symmetric ones).
        headings : numpy.ndarray
            ``(n_headings,)`` or ``(n, n_headings)``: the heading variables (a periodic
            path's pattern).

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
