"""The mission's compiled kernel (numba): one design's simulation, objectives and constraints.

Every function here runs one design at a time and, in the batch entry points, every design of
a batch in parallel over the machine's cores (``numba.prange``; a design's numbers never depend
on the batch, the thread count or the order the threads take the designs in). The arithmetic
is the model's convention operation for operation, in the same order as
:mod:`~pareto_rovers.model.swarm`, :mod:`~pareto_rovers.model.objectives` and
:mod:`~pareto_rovers.model.constraints` state it: the consensus sum over neighbour slots left
to right, positions accumulated in time order, f2 and the value-map sum added the way numpy
reduces a contiguous row (pairwise, :func:`pairwise_sum`), so the kernel gives the numpy
formulation's bits (tests/test_kernel.py holds it to them).

Compiled functions are cached on disk (numba's ``cache=True``, next to this file or in
numba's user cache when that is not writable): a process pays the compile once per machine,
then about 0.6 s to load.
"""

from __future__ import annotations

import contextlib
import math
from collections.abc import Iterator

import numba
import numpy as np

__all__ = [
    "sincos",
    "sincos_array",
    "pairwise_sum",
    "simulate_batch",
    "evaluate_batch",
    "tangents_one",
    "spread_batch",
    "warm",
    "threads_for",
    "PARALLEL_FROM",
    "FAMILIES_EUCLIDEAN",
    "FAMILIES_AXIS",
]

#: Constraint families of the aggregated form (``spacing_norm = "euclidean"``), in order.
FAMILIES_EUCLIDEAN = ("min_spacing", "max_spacing_x", "max_spacing_y")
#: Constraint families of the aggregated form (``spacing_norm = "axis"``), in order.
FAMILIES_AXIS = ("min_spacing_x", "min_spacing_y", "max_spacing_x", "max_spacing_y")

#: A batch runs on several threads only with at least this many rover-steps for each: below,
#: starting the threads and sharing the cores with other processes cost more than they save.
PARALLEL_FROM = 100_000

#: A design's visited cells are marked on a grid over its bounding box when that box has at
#: most this many cells per position (else its cell keys are sorted).
_GRID_PER_POSITION = 64


# fdlibm's (musl's) kernels of sin and cos on [-pi/4, pi/4] and its reduction by pi/2 in two
# rounds (good to 118 bits), for |x| up to a few pi: every heading is a convex combination of
# the leader's, in [-pi, pi].
_S1 = -1.66666666666666324348e-01
_S2 = 8.33333333332248946124e-03
_S3 = -1.98412698298579493134e-04
_S4 = 2.75573137070700676789e-06
_S5 = -2.50507602534068634195e-08
_S6 = 1.58969099521155010221e-10
_C1 = 4.16666666666666019037e-02
_C2 = -1.38888888888741095749e-03
_C3 = 2.48015872894767294178e-05
_C4 = -2.75573143513906633035e-07
_C5 = 2.08757232129817482790e-09
_C6 = -1.13596475577881948265e-11
_INVPIO2 = 6.36619772367581382433e-01
_PIO2_1 = 1.57079632673412561417e00  # pi/2: its first 33 bits, the next 33, the rest
_PIO2_2 = 6.07710050630396597660e-11
_PIO2_2T = 2.02226624879595063154e-21
#: Beyond this ``|x|`` (2**19 pi/2) the reduction's first product is not exact: the platform's
#: ``sin``/``cos`` take over. No design within its bounds comes near (headings stay in [-pi, pi]
#: while the weight rows sum to one).
_REDUCED_UP_TO = 2.0**19 * (math.pi / 2)

_jit = numba.njit(cache=True, nogil=True)
_pjit = numba.njit(cache=True, nogil=True, parallel=True)


@numba.njit(cache=True, nogil=True, inline="always")
def sincos(x):
    """``(sin x, cos x)`` to within an ulp, in plain IEEE arithmetic (the same bits anywhere)."""
    fn = np.rint(x * _INVPIO2)
    r = x - fn * _PIO2_1
    w = fn * _PIO2_2
    t = r
    r = t - w
    w = fn * _PIO2_2T - ((t - r) - w)
    y0 = r - w
    y1 = (r - y0) - w
    z = y0 * y0
    ww = z * z
    rs = _S2 + z * (_S3 + z * _S4) + z * ww * (_S5 + z * _S6)
    v = z * y0
    s = y0 - ((z * (0.5 * y1 - v * rs) - y1) - v * _S1)
    rc = z * (_C1 + z * (_C2 + z * _C3)) + ww * ww * (_C4 + z * (_C5 + z * _C6))
    hz = 0.5 * z
    w1 = 1.0 - hz
    c = w1 + (((1.0 - w1) - hz) + (z * rc - y0 * y1))
    q = fn - 4.0 * np.floor(fn * 0.25)  # the quadrant, 0 .. 3
    odd = q == 1.0 or q == 3.0
    sn = c if odd else s
    cs = s if odd else c
    sn = -sn if q >= 2.0 else sn
    cs = -cs if (q == 1.0 or q == 2.0) else cs
    return sn, cs


@_jit
def sincos_array(h, sin_out, cos_out):  # pragma: no cover - compiled
    """The model's sine and cosine of every element of the 1-d array ``h``.

    :func:`sincos` up to ``|h| = 2**19 pi/2``, the platform's beyond (never a design within
    its bounds). Vectorized where no element is beyond.
    """
    n = h.shape[0]
    far = False
    for i in range(n):
        far |= abs(h[i]) > _REDUCED_UP_TO
    if not far:
        for i in range(n):
            sin_out[i], cos_out[i] = sincos(h[i])
        return
    for i in range(n):
        if abs(h[i]) > _REDUCED_UP_TO:
            sin_out[i], cos_out[i] = math.sin(h[i]), math.cos(h[i])
        else:
            sin_out[i], cos_out[i] = sincos(h[i])


@_jit
def _block_sum(a, lo, n):
    """numpy's sum of a short run (at most 128): left to right below 8, else 8 partial sums."""
    if n < 8:
        res = 0.0
        for i in range(lo, lo + n):
            res += a[i]
        return res
    r0, r1, r2, r3 = a[lo], a[lo + 1], a[lo + 2], a[lo + 3]
    r4, r5, r6, r7 = a[lo + 4], a[lo + 5], a[lo + 6], a[lo + 7]
    i = 8
    stop = n - n % 8
    while i < stop:
        j = lo + i
        r0 += a[j]
        r1 += a[j + 1]
        r2 += a[j + 2]
        r3 += a[j + 3]
        r4 += a[j + 4]
        r5 += a[j + 5]
        r6 += a[j + 6]
        r7 += a[j + 7]
        i += 8
    res = ((r0 + r1) + (r2 + r3)) + ((r4 + r5) + (r6 + r7))
    while i < n:
        res += a[lo + i]
        i += 1
    return res


@_jit
def _first_half(n):
    """Length of the first half numpy splits a run of ``n > 128`` into (a multiple of 8)."""
    n2 = n // 2
    return n2 - n2 % 8


@_jit
def pairwise_sum(a, lo, n):
    """Sum of ``a[lo:lo+n]`` in numpy's order for a contiguous row (pairwise, 8 lanes).

    numpy adds up to 8 numbers left to right, up to 128 in 8 interleaved partial sums, and
    a longer run as the sum of its two halves (the first a multiple of 8 long). The halves
    are walked with an explicit stack: numba's disk cache does not hold recursive functions.
    """
    if n <= 128:
        return _block_sum(a, lo, n)
    los = np.empty(64, np.int64)
    ns = np.empty(64, np.int64)
    right = np.zeros(64, np.bool_)  # the node's left half is summed, its right half is next
    left = np.empty(64)
    top = 0
    los[0], ns[0] = lo, n
    while True:
        if ns[top] > 128:  # descend into the left half
            los[top + 1], ns[top + 1], right[top + 1] = los[top], _first_half(ns[top]), False
            top += 1
            continue
        res = _block_sum(a, los[top], ns[top])
        top -= 1
        while top >= 0 and right[top]:  # both halves done: add them, go up
            res = left[top] + res
            top -= 1
        if top < 0:
            return res
        left[top], right[top] = res, True
        n2 = _first_half(ns[top])
        los[top + 1], ns[top + 1], right[top + 1] = los[top] + n2, ns[top] - n2, False
        top += 1


@_jit
def _slot_weights(W, d, idx, used):
    """``(D, m-1)`` design ``d``'s weight in every neighbour slot (0 in a padding slot)."""
    D, f = idx.shape
    w = np.empty((D, f))
    for k in range(D):
        for i in range(f):
            w[k, i] = W[d, i, idx[k, i]] if used[k, i] else 0.0
    return w


@_jit
def _headings_step(w, idx, prev, new, lead):
    """Followers' ``h(t+1)`` from ``prev = h(t)``: slots left to right; the leader's given."""
    D, f = idx.shape
    for i in range(f):
        new[i] = w[0, i] * prev[idx[0, i]]
    for k in range(1, D):
        for i in range(f):
            new[i] += w[k, i] * prev[idx[k, i]]
    new[f] = lead


@_pjit
def simulate_batch(W, HL, idx, used, start, alpha, h, x, y):  # pragma: no cover - compiled
    """Fill ``h``, ``x``, ``y`` (``(T+1, m, n)``) for designs ``W`` (``(n, m-1, m)``), ``HL``.

    ``HL`` is ``(n, T)`` the leader's headings; ``idx``/``used`` the neighbour slots
    (:func:`~pareto_rovers.model.swarm.neighbour_slots`); ``start`` ``(m, 2)``.
    """
    n, T = HL.shape
    m = start.shape[0]
    for d in numba.prange(n):
        w = _slot_weights(W, d, idx, used)
        prev = np.zeros(m)
        new = np.empty(m)
        sn = np.empty(m)
        cs = np.empty(m)
        for a in range(m):
            h[0, a, d] = 0.0
            x[0, a, d] = start[a, 0]
            y[0, a, d] = start[a, 1]
        for t in range(T):
            _headings_step(w, idx, prev, new, HL[d, t])
            sincos_array(new, sn, cs)
            for a in range(m):
                h[t + 1, a, d] = new[a]
                x[t + 1, a, d] = x[t, a, d] + sn[a] * alpha
                y[t + 1, a, d] = y[t, a, d] + cs[a] * alpha
                prev[a] = new[a]


@_jit
def _cells(xs, ys, cell_size, grid, cx0, cy0, default, use_map):
    """Distinct cells of one design's positions, and their value (numpy's bits for the sum).

    Returns ``(count, value)``; without a map the value is the count.
    """
    K = xs.shape[0]
    cx = np.empty(K)
    cy = np.empty(K)
    for p in range(K):
        cx[p] = np.floor(xs[p] if cell_size == 1.0 else xs[p] / cell_size)
        cy[p] = np.floor(ys[p] if cell_size == 1.0 else ys[p] / cell_size)
    xmin, xmax, ymin, ymax = cx[0], cx[0], cy[0], cy[0]
    for p in range(1, K):
        xmin = min(xmin, cx[p])
        xmax = max(xmax, cx[p])
        ymin = min(ymin, cy[p])
        ymax = max(ymax, cy[p])
    ny = ymax - ymin + 1.0
    box = (xmax - xmin + 1.0) * ny
    if not use_map and box <= _GRID_PER_POSITION * K + 4096.0:
        marks = np.zeros(int(box), dtype=np.uint8)
        count = 0
        for p in range(K):
            c = int((cx[p] - xmin) * ny + (cy[p] - ymin))
            if marks[c] == 0:
                marks[c] = 1
                count += 1
        return count, float(count)
    keys = np.empty(K)
    for p in range(K):
        keys[p] = (cx[p] - xmin) * ny + (cy[p] - ymin)
    keys.sort()
    count = 1
    for p in range(1, K):
        if keys[p] != keys[p - 1]:
            count += 1
    if not use_map:
        return count, float(count)
    # the value of each distinct cell in key order, 0 at repeats, summed as numpy sums a row
    nx_map, ny_map = grid.shape
    vals = np.zeros(K)
    w = int(ny)
    for p in range(K):
        if p == 0 or keys[p] != keys[p - 1]:
            k = int(keys[p])
            i = int(k // w + xmin) - cx0
            j = int(k % w + ymin) - cy0
            inside = i >= 0 and i < nx_map and j >= 0 and j < ny_map
            vals[p] = grid[i, j] if inside else default
    return count, pairwise_sum(vals, 0, K)


@_pjit
def evaluate_batch(  # pragma: no cover - compiled
    W, HL, idx, used, start, alpha, consts, euclid, aggregate,
    grid, cx0, cy0, default, use_map,
    area, n_cells, value, f2, G,
):  # fmt: skip
    """Objectives and constraints of every design, without keeping the trajectories.

    ``consts`` is ``(target_x, target_y, target_tol, min_spacing, max_spacing, cell_size)``.
    Fills ``area``, ``n_cells``, ``value``, ``f2`` (``(n,)``) and ``G`` (``(n, columns)``):
    the two target columns, then the spacing ones. Element by element
    (``aggregate = False``) they are those of
    :func:`~pareto_rovers.model.constraints.constraints`, block by block, time-major within a
    block; aggregated, one column per family (:data:`FAMILIES_EUCLIDEAN` or
    :data:`FAMILIES_AXIS`) holding the sum of its positive parts (each time step's over
    the followers as numpy adds a row, those added in time order; 0 when the family holds).
    """
    n, T = HL.shape
    m = start.shape[0]
    f = m - 1
    tx, ty, tol, lo_sp, hi_sp, cell_size = consts
    k = T * f
    for d in numba.prange(n):
        w = _slot_weights(W, d, idx, used)
        prev = np.zeros(m)
        new = np.empty(m)
        K = (T + 1) * m
        xs = np.empty(K)
        ys = np.empty(K)
        sq = np.empty(k)
        sn = np.empty(m)
        cs = np.empty(m)
        for a in range(m):
            xs[a] = start[a, 0]
            ys[a] = start[a, 1]
        # aggregated: each family's positive parts of a time step, summed over the followers
        # as numpy sums a row, then the steps' sums added in time order
        pos = np.empty((4 if aggregate else 0, f))
        family = np.zeros(4)
        for t in range(T):
            _headings_step(w, idx, prev, new, HL[d, t])
            base = (t + 1) * m
            sincos_array(new, sn, cs)
            for a in range(m):
                xs[base + a] = xs[base - m + a] + sn[a] * alpha
                ys[base + a] = ys[base - m + a] + cs[a] * alpha
                prev[a] = new[a]
            xl, yl, hl = xs[base + f], ys[base + f], new[f]
            r0 = t * f
            for i in range(f):
                e = new[i] - hl
                e *= e
                sq[r0 + i] = e
            if euclid:
                for i in range(f):
                    dx = xs[base + i] - xl
                    dy = ys[base + i] - yl
                    g = dx * dx
                    g += dy * dy
                    g0 = lo_sp - math.sqrt(g)
                    g2, g3 = abs(dx) - hi_sp, abs(dy) - hi_sp
                    if aggregate:
                        pos[0, i] = max(g0, 0.0)
                        pos[1, i] = max(g2, 0.0)
                        pos[2, i] = max(g3, 0.0)
                    else:
                        G[d, 2 + r0 + i] = g0
                        G[d, 2 + k + r0 + i] = g2
                        G[d, 2 + 2 * k + r0 + i] = g3
            else:
                for i in range(f):
                    ax = abs(xs[base + i] - xl)
                    ay = abs(ys[base + i] - yl)
                    g0, g1 = lo_sp - ax, lo_sp - ay
                    g2, g3 = ax - hi_sp, ay - hi_sp
                    if aggregate:
                        pos[0, i] = max(g0, 0.0)
                        pos[1, i] = max(g1, 0.0)
                        pos[2, i] = max(g2, 0.0)
                        pos[3, i] = max(g3, 0.0)
                    else:
                        G[d, 2 + r0 + i] = g0
                        G[d, 2 + k + r0 + i] = g1
                        G[d, 2 + 2 * k + r0 + i] = g2
                        G[d, 2 + 3 * k + r0 + i] = g3
            if aggregate:
                for j in range(3 if euclid else 4):
                    family[j] += pairwise_sum(pos[j], 0, f)
        end = T * m + f
        G[d, 0] = abs(xs[end] - tx) - tol
        G[d, 1] = abs(ys[end] - ty) - tol
        if aggregate:
            for j in range(3 if euclid else 4):
                G[d, 2 + j] = family[j]
        f2[d] = pairwise_sum(sq, 0, k)
        xmin, xmax, ymin, ymax = xs[0], xs[0], ys[0], ys[0]
        for p in range(1, K):
            xmin = min(xmin, xs[p])
            xmax = max(xmax, xs[p])
            ymin = min(ymin, ys[p])
            ymax = max(ymax, ys[p])
        area[d] = (xmax - xmin) * (ymax - ymin)
        c, v = _cells(xs, ys, cell_size, grid, cx0, cy0, default, use_map)
        n_cells[d] = c
        value[d] = v


@_jit
def tangents_one(W, h, idx, used, var, row, col, coef, lead_var, alpha, sin_h, cos_h, dh, dx, dy):
    """Forward-mode derivatives of one design's trajectory, into ``dh``, ``dx``, ``dy``.

    ``(T+1, m, n_var)`` each: ``dh(t+1)`` of a follower is its slots' weighted ``dh(t)`` plus
    the weight variables' forcing ``coef * h_col(t)`` (``var``, ``row``, ``col``, ``coef``:
    the layout's weight Jacobian); the leader's is 1 at ``lead_var[t]``. Then
    ``dX(t+1) = dX(t) + alpha cos h(t+1) dh(t+1)`` and ``dY`` with ``-alpha sin``
    (``sin_h``, ``cos_h``: ``(T, m)`` of ``h[1:]``). Derivatives need no fixed summation order.
    """
    T1, m, nv = dh.shape
    f = m - 1
    w = _slot_weights(W[None], 0, idx, used)
    D = idx.shape[0]
    for a in range(m):
        for v in range(nv):
            dh[0, a, v] = 0.0
            dx[0, a, v] = 0.0
            dy[0, a, v] = 0.0
    for t in range(T1 - 1):
        for i in range(f):
            j = idx[0, i]
            for v in range(nv):
                dh[t + 1, i, v] = w[0, i] * dh[t, j, v]
            for k in range(1, D):
                j = idx[k, i]
                wk = w[k, i]
                for v in range(nv):
                    dh[t + 1, i, v] += wk * dh[t, j, v]
        for e in range(var.shape[0]):
            dh[t + 1, row[e], var[e]] += coef[e] * h[t, col[e]]
        for v in range(nv):
            dh[t + 1, f, v] = 0.0
        dh[t + 1, f, lead_var[t]] = 1.0
        for a in range(m):
            c = alpha * cos_h[t, a]
            s = -alpha * sin_h[t, a]
            for v in range(nv):
                g = dh[t + 1, a, v]
                dx[t + 1, a, v] = dx[t, a, v] + g * c
                dy[t + 1, a, v] = dy[t, a, v] + g * s


@_pjit
def spread_batch(xs, ys, cell_size, pairs, indptr, indices, weights, out):  # pragma: no cover
    """The solvers' cell spread of every column of ``xs``, ``ys`` (``(K, n)``), into ``out``.

    The numbers of :func:`~pareto_rovers.solvers.cell_spread.cell_spread`'s numpy
    formulation: each watched pair's kernel ``b(dx) b(dy)``, each position's crowd ``1 +``
    its pairs' kernels in the incidence matrix's stored order (as scipy's sparse product adds
    them), the shares summed as numpy sums a row. ``pairs`` ``(P, 2)``, ``indptr``/``indices``
    the CSR incidence (positions x pairs) and ``weights`` ``(K,)`` are the anchor's
    (:class:`~pareto_rovers.solvers.cell_spread.CellAnchor`). Here, beside
    :func:`pairwise_sum`, so that numba's cache sees a change of either.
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


@contextlib.contextmanager
def threads_for(work: int) -> Iterator[None]:
    """Run the enclosed batch call on as many threads as ``work`` rover-steps pay for.

    At most the calling thread's numba thread count (the cores by default; a sweep's worker
    sets its share), one per :data:`PARALLEL_FROM` rover-steps: the paper's populations run
    on one, so that two processes side by side do not fight over the cores.
    """
    before = numba.get_num_threads()
    want = max(1, min(before, int(work) // PARALLEL_FROM))
    if want == before:
        yield
        return
    numba.set_num_threads(want)
    try:
        yield
    finally:
        numba.set_num_threads(before)


def warm() -> None:
    """Load every compiled function (compiling it on a machine's first use), on tiny inputs.

    A process pays this once, about 0.6 s from numba's disk cache; a caller that is about
    to start a time budget calls it first, so that the budget is not spent loading code.
    """
    W = np.full((1, 1, 2), 0.5)
    HL = np.zeros((1, 1))
    idx = np.zeros((1, 1), dtype=np.int64)
    used = np.ones((1, 1), dtype=np.bool_)
    idx.setflags(write=False)  # as Scenario.slots hands them over
    used.setflags(write=False)
    start = np.array([[1.0, 0.0], [0.0, 0.0]])
    h, x, y = (np.empty((2, 2, 1)) for _ in range(3))
    simulate_batch(W, HL, idx, used, start, 1.0, h, x, y)
    out = [np.empty(1) for _ in range(4)]
    consts = np.array([0.0, 1.0, 1e-3, 0.1, 5.0, 1.0])
    evaluate_batch(
        W, HL, idx, used, start, 1.0, consts, True, False, np.zeros((1, 1)), 0, 0, 0.0, False,
        out[0], np.empty(1, dtype=np.int64), out[1], out[2], np.empty((1, 5)),
    )  # fmt: skip
    sincos_array(np.zeros(1), out[0], out[1])
    d = np.empty((2, 2, 2))
    ij = np.zeros(1, dtype=np.int64)
    tangents_one(
        W[0], np.zeros((2, 2)), idx, used, ij, ij, ij, np.ones(1), ij, 1.0, np.zeros((1, 2)),
        np.ones((1, 2)), d, d.copy(), d.copy(),
    )  # fmt: skip
    pairs = np.array([[0, 1]], dtype=np.int64)
    spread_batch(
        np.zeros((2, 1)), np.zeros((2, 1)), 1.0, pairs, np.array([0, 1, 2], dtype=np.int64),
        np.zeros(2, dtype=np.int64), np.ones(2), np.empty(1),
    )  # fmt: skip
