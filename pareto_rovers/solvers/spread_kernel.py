"""The cell spread of a batch, compiled (numba): :func:`~.cell_spread.cell_spread`'s numbers.

The same operations in the same order as the numpy formulation: each watched pair's kernel
``b(dx) b(dy)``, each position's crowd ``1 +`` its pairs' kernels added in the incidence
matrix's stored order (as scipy's sparse product adds them), and the shares summed over the
positions as numpy sums a row. Designs run in parallel; their bits do not depend on it.
"""

from __future__ import annotations

import numba
import numpy as np

from ..model.kernel import pairwise_sum

__all__ = ["spread_batch", "warm"]


@numba.njit(cache=True, nogil=True, parallel=True)
def spread_batch(xs, ys, cell_size, pairs, indptr, indices, weights, out):  # pragma: no cover
    """Fill ``out`` (``(n,)``) with the spread of every column of ``xs``, ``ys`` (``(K, n)``).

    ``pairs`` ``(P, 2)``, ``indptr``/``indices`` the CSR incidence (positions x pairs) and
    ``weights`` ``(K,)`` are the anchor's (:class:`~.cell_spread.CellAnchor`).
    """
    K, n = xs.shape
    P = pairs.shape[0]
    for d in numba.prange(n):
        kern = np.empty(P)
        for q in range(P):
            i, j = pairs[q, 0], pairs[q, 1]
            u = xs[i, d] / cell_size - xs[j, d] / cell_size
            v = max(1.0 - u * u, 0.0)
            bx = v * v
            u = ys[i, d] / cell_size - ys[j, d] / cell_size
            v = max(1.0 - u * u, 0.0)
            kern[q] = bx * (v * v)
        share = np.empty(K)
        for p in range(K):
            acc = 0.0
            for jj in range(indptr[p], indptr[p + 1]):
                acc += 1.0 * kern[indices[jj]]
            share[p] = weights[p] / (1.0 + acc)
        out[d] = pairwise_sum(share, 0, K)


def warm() -> None:
    """Load :func:`spread_batch` (compiling it on a machine's first use), on tiny inputs."""
    xs = np.zeros((2, 1))
    pairs = np.array([[0, 1]], dtype=np.int64)
    indptr = np.array([0, 1, 2], dtype=np.int64)
    indices = np.zeros(2, dtype=np.int64)
    spread_batch(xs, xs, 1.0, pairs, indptr, indices, np.ones(2), np.empty(1))
