"""Plain per-candidate reference implementation of the rover model.

Written from the project's conventions (the scenario keys, the model and the design-vector
layout), not from the ``pareto_rovers`` code: Python loops, the model's sine and cosine as
docs/model.md states them (:func:`model_sincos`), sets of cell tuples, one design at a time.
It never imports ``pareto_rovers`` and builds every
neighbour set from the topology itself, so it can re-check the vectorized toolkit and, later,
stored results.

A scenario may be given as a mapping of scenario keys (a parsed TOML file; defaults are
filled in) or as any object with those keys as attributes (e.g. ``pareto_rovers.Scenario``).

Main entry point: :func:`reference_evaluate`.
"""

from __future__ import annotations

import math
import random
import tomllib
from collections.abc import Mapping, Sequence
from pathlib import Path
from typing import Any

__all__ = [
    "model_sincos",
    "AMBIGUITY_CELLS",
    "DEFAULTS",
    "ROW_SUM_TOL",
    "design_names",
    "design_pairs",
    "load_reference_scenario",
    "neighbour_sets",
    "reference_evaluate",
    "reference_evaluate_many",
    "reference_recheck",
    "reference_simulate",
    "scenario_values",
    "unreachable_followers",
    "random_rows",
    "random_headings",
    "target_reaching_headings",
    "arc_headings",
    "random_design",
]

#: Largest ``|sum_j w_ij - 1|`` of a feasible weight row.
ROW_SUM_TOL = 1e-9
#: A coordinate closer than this (in cells) to a cell boundary is boundary-ambiguous.
AMBIGUITY_CELLS = 1e-9

#: Defaults of the optional scenario keys (``name``, ``steps``, ``target``, ``min_spacing``,
#: ``max_spacing`` have none).
DEFAULTS: dict[str, Any] = {
    "n_agents": 4,
    "step_length": 1.0,
    "start": [[-1.0, 0.0], [0.0, -1.0], [1.0, 0.0], [0.0, 1.0]],
    "target_tol": 1e-3,
    "spacing_norm": "euclidean",
    "weight_min": 0.1,
    "weight_max": 1.0,
    "cell_size": 1.0,
    "topology": "complete",
    "a1": 0.5,
}
KEYS = (
    "name",
    "n_agents",
    "steps",
    "step_length",
    "start",
    "target",
    "target_tol",
    "min_spacing",
    "max_spacing",
    "spacing_norm",
    "weight_min",
    "weight_max",
    "cell_size",
    "topology",
    "a1",
)


# --------------------------------------------------------------------------------------
# Scenario access
# --------------------------------------------------------------------------------------


# docs/model.md, "Positions": fdlibm's kernels after a reduction by pi/2 in two rounds
_SIN = (
    -1.66666666666666324348e-01,
    8.33333333332248946124e-03,
    -1.98412698298579493134e-04,
    2.75573137070700676789e-06,
    -2.50507602534068634195e-08,
    1.58969099521155010221e-10,
)
_COS = (
    4.16666666666666019037e-02,
    -1.38888888888741095749e-03,
    2.48015872894767294178e-05,
    -2.75573143513906633035e-07,
    2.08757232129817482790e-09,
    -1.13596475577881948265e-11,
)
_PIO2 = (1.57079632673412561417e00, 6.07710050630396597660e-11, 2.02226624879595063154e-21)


def model_sincos(x: float) -> tuple[float, float]:
    """The model's ``(sin x, cos x)``; the platform's beyond ``|x| = 2**19 pi/2``."""
    if abs(x) > 2.0**19 * (math.pi / 2):
        return math.sin(x), math.cos(x)
    fn = float(round(x * 6.36619772367581382433e-01))  # ties to even, as rint
    r = x - fn * _PIO2[0]
    w = fn * _PIO2[1]
    t = r
    r = t - w
    w = fn * _PIO2[2] - ((t - r) - w)
    y0 = r - w
    y1 = (r - y0) - w
    s1, s2, s3, s4, s5, s6 = _SIN
    c1, c2, c3, c4, c5, c6 = _COS
    z = y0 * y0
    zz = z * z
    rs = s2 + z * (s3 + z * s4) + z * zz * (s5 + z * s6)
    v = z * y0
    sin_r = y0 - ((z * (0.5 * y1 - v * rs) - y1) - v * s1)
    rc = z * (c1 + z * (c2 + z * c3)) + zz * zz * (c4 + z * (c5 + z * c6))
    hz = 0.5 * z
    w1 = 1.0 - hz
    cos_r = w1 + (((1.0 - w1) - hz) + (z * rc - y0 * y1))
    q = int(fn) % 4
    return [(sin_r, cos_r), (cos_r, -sin_r), (-sin_r, -cos_r), (-cos_r, sin_r)][q]


def scenario_values(scenario: Any) -> dict[str, Any]:
    """Plain dict of every scenario key (mapping or attribute object; defaults filled in)."""
    out: dict[str, Any] = {}
    for key in KEYS:
        if isinstance(scenario, Mapping):
            if key in scenario:
                out[key] = scenario[key]
            elif key in DEFAULTS:
                out[key] = DEFAULTS[key]
            else:
                raise KeyError(f"scenario has no {key!r}")
        else:
            out[key] = getattr(scenario, key)
    out["n_agents"] = int(out["n_agents"])
    out["steps"] = int(out["steps"])
    out["start"] = [(float(p[0]), float(p[1])) for p in out["start"]]
    out["target"] = (float(out["target"][0]), float(out["target"][1]))
    for key in (
        "step_length",
        "target_tol",
        "min_spacing",
        "max_spacing",
        "weight_min",
        "weight_max",
        "cell_size",
        "a1",
    ):
        out[key] = float(out[key])
    return out


def load_reference_scenario(path: str | Path) -> dict[str, Any]:
    """Read a scenario TOML file with ``tomllib`` and fill in defaults (no validation)."""
    with open(path, "rb") as fh:
        return scenario_values(tomllib.load(fh))


# --------------------------------------------------------------------------------------
# Topology and layout
# --------------------------------------------------------------------------------------


def neighbour_sets(topology: Any, m: int) -> list[tuple[int, ...]]:
    """``N_i`` for every agent, ascending, always holding ``i``; the leader's is ``(m-1,)``.

    "complete": every agent; "ring": ``i-1, i, i+1`` modulo ``m``; "line": ``i-1, i, i+1``
    where they exist; "star": ``i`` and the leader; a matrix: ``i`` and every ``j`` with
    ``row_i[j] == 1``.
    """
    sets: list[tuple[int, ...]] = []
    for i in range(m):
        if i == m - 1:
            sets.append((i,))
            continue
        if isinstance(topology, str):
            if topology == "complete":
                members = set(range(m))
            elif topology == "ring":
                members = {(i - 1) % m, i, (i + 1) % m}
            elif topology == "line":
                members = {i} | ({i - 1} if i > 0 else set()) | ({i + 1} if i < m - 1 else set())
            elif topology == "star":
                members = {i, m - 1}
            else:
                raise ValueError(f"unknown topology {topology!r}")
        else:
            row = list(topology[i])
            if len(row) != m:
                raise ValueError("topology matrix has the wrong shape")
            members = {j for j in range(m) if int(row[j]) == 1} | {i}
        sets.append(tuple(sorted(members)))
    return sets


def unreachable_followers(sets: Sequence[Sequence[int]]) -> list[int]:
    """Followers with no chain ``leader -> ... -> i`` (``j -> i`` when ``i`` hears ``j``)."""
    m = len(sets)
    reached = {m - 1}
    changed = True
    while changed:
        changed = False
        for i in range(m - 1):
            if i not in reached and any(j in reached for j in sets[i] if j != i):
                reached.add(i)
                changed = True
    return [i for i in range(m - 1) if i not in reached]


def design_pairs(scenario: Any) -> list[tuple[int, int]]:
    """``(i, j)`` of every weight variable in design-vector order."""
    s = scenario_values(scenario)
    sets = neighbour_sets(s["topology"], s["n_agents"])
    return [(i, j) for i in range(s["n_agents"] - 1) for j in sets[i]]


def design_names(scenario: Any) -> list[str]:
    """Column names ``w_<i>_<j>`` then ``heading_1 .. heading_T``."""
    s = scenario_values(scenario)
    pairs = design_pairs(s)
    return [f"w_{i}_{j}" for i, j in pairs] + [f"heading_{t}" for t in range(1, s["steps"] + 1)]


def _decode(s: dict[str, Any], x: Sequence[float]):
    m, T = s["n_agents"], s["steps"]
    sets = neighbour_sets(s["topology"], m)
    pairs = [(i, j) for i in range(m - 1) for j in sets[i]]
    x = [float(v) for v in x]
    if len(x) != len(pairs) + T:
        raise ValueError(f"design has {len(x)} values, expected {len(pairs) + T}")
    weights = [dict() for _ in range(m - 1)]
    for (i, j), w in zip(pairs, x[: len(pairs)], strict=True):
        weights[i][j] = w
    leader_headings = x[len(pairs) :]
    return sets, pairs, weights, leader_headings


# --------------------------------------------------------------------------------------
# Dynamics
# --------------------------------------------------------------------------------------


def reference_simulate(scenario: Any, x: Sequence[float]) -> dict[str, Any]:
    """Headings and positions of one design.

    Returns
    -------
    dict
        ``headings[t][i]`` for ``t = 0..T``; ``positions[t][i] = (X, Y)``; ``exact[t][i] =
        (bool, bool)``: whether that coordinate was reached only through steps whose heading
        was exactly zero (``sin 0 = 0``, ``cos 0 = 1`` exactly), so its value does not depend
        on the last bits of any sine or cosine; ``weights`` (list of dicts ``j -> w_ij``).
    """
    s = scenario_values(scenario)
    m, T, alpha = s["n_agents"], s["steps"], s["step_length"]
    sets, _, weights, leader_h = _decode(s, x)
    headings = [[0.0] * m]
    for t in range(T):
        prev = headings[t]
        nxt = [0.0] * m
        for i in range(m - 1):
            acc = 0.0
            for j in sets[i]:  # ascending agent order
                acc += weights[i][j] * prev[j]
            nxt[i] = acc
        nxt[m - 1] = leader_h[t]
        headings.append(nxt)
    positions = [[(float(p[0]), float(p[1])) for p in s["start"]]]
    exact = [[(True, True)] * m]
    for t in range(T):
        row, ex = [], []
        for i in range(m):
            h = headings[t + 1][i]
            px, py = positions[t][i]
            sin_h, cos_h = model_sincos(h)
            row.append((px + alpha * sin_h, py + alpha * cos_h))
            ex_x, ex_y = exact[t][i]
            ex.append((ex_x and h == 0.0, ex_y and h == 0.0))
        positions.append(row)
        exact.append(ex)
    return {"headings": headings, "positions": positions, "exact": exact, "weights": weights}


# --------------------------------------------------------------------------------------
# Objectives, constraints, verdict
# --------------------------------------------------------------------------------------


def _boundary_distance(q: float) -> float:
    return abs(q - round(q))


def reference_evaluate(scenario: Any, x: Sequence[float]) -> dict[str, Any]:
    """Evaluate one design from the conventions.

    Returns
    -------
    dict
        ``f1``, ``f2``, ``area``, ``extent`` ``(dx, dy)``, ``cells`` (set of ``(cx, cy)``),
        ``n_cells``; ``boundary_margin`` (cells: the smallest distance to a cell boundary of
        any coordinate at ``t >= 1`` that is not exact, see :func:`reference_simulate`;
        ``inf`` when there is none), ``ambiguous`` (``boundary_margin < AMBIGUITY_CELLS``),
        ``n_cells_range`` ``(lo, hi)`` the counts another correct implementation may give;
        ``row_sums`` (per follower, ``sum - 1``), ``weight_bounds_ok``, ``heading_bounds_ok``,
        ``target`` ``(|dX| - tol, |dY| - tol)``, ``min_spacing`` (dict ``(t, i) -> value`` for
        Euclidean, or ``(t, i, axis) -> value`` for the axis norm, feasible when ``<= 0``),
        ``max_spacing`` (dict ``(t, i, axis) -> |d| - max_spacing``), ``checks`` (every
        constraint as ``(name, feasible, distance to its threshold)``), ``feasible``,
        ``feasibility_margin`` (smallest distance of any constraint to its threshold), and
        the trajectory (``headings``, ``positions``).
    """
    s = scenario_values(scenario)
    m, T, L = s["n_agents"], s["steps"], s["n_agents"] - 1
    sim = reference_simulate(s, x)
    H, P, E = sim["headings"], sim["positions"], sim["exact"]
    _, pairs, weights, leader_h = _decode(s, x)
    c = s["cell_size"]

    # f1: bounding box times distinct cells, every agent, t = 0..T
    xs = [P[t][i][0] for t in range(T + 1) for i in range(m)]
    ys = [P[t][i][1] for t in range(T + 1) for i in range(m)]
    extent = (max(xs) - min(xs), max(ys) - min(ys))
    area = extent[0] * extent[1]
    cells = {
        (math.floor(P[t][i][0] / c), math.floor(P[t][i][1] / c))
        for t in range(T + 1)
        for i in range(m)
    }
    n_cells = len(cells)
    f1 = area * n_cells

    # boundary ambiguity (coordinates that depend on the last bits of a sine or cosine)
    margin = math.inf
    certain: set[tuple[int, int]] = set()
    candidates: list[set[tuple[int, int]]] = []
    for t in range(T + 1):
        for i in range(m):
            options = []
            for axis in (0, 1):
                q = P[t][i][axis] / c
                d = _boundary_distance(q)
                if t > 0 and not E[t][i][axis]:
                    margin = min(margin, d)
                if t > 0 and not E[t][i][axis] and d < AMBIGUITY_CELLS:
                    n = round(q)
                    options.append({n - 1, n})
                else:
                    options.append({math.floor(q)})
            opts = {(a, b) for a in options[0] for b in options[1]}
            if len(opts) == 1:
                certain |= opts
            else:
                candidates.append(opts)
    union = set(certain)
    for o in candidates:
        union |= o
    lo = max(1, len(certain))
    hi = min(len(certain) + len(candidates), len(union))

    # f2: squared heading disagreement of the followers with the leader, t = 1..T
    f2 = 0.0
    for t in range(1, T + 1):
        for i in range(m - 1):
            f2 += (H[t][i] - H[t][L]) ** 2

    # constraints
    checks: list[tuple[str, bool, float]] = []
    row_sums = []
    for i in range(m - 1):
        total = 0.0
        for j in sorted(weights[i]):
            total += weights[i][j]
        r = total - 1.0
        row_sums.append(r)
        checks.append((f"row_sum_{i}", abs(r) <= ROW_SUM_TOL, abs(abs(r) - ROW_SUM_TOL)))
    wmin, wmax = s["weight_min"], s["weight_max"]
    weight_ok = True
    for i, j in pairs:
        w = weights[i][j]
        ok = wmin <= w <= wmax
        weight_ok &= ok
        checks.append((f"weight_{i}_{j}", ok, min(abs(w - wmin), abs(w - wmax))))
    heading_ok = True
    for t, h in enumerate(leader_h, start=1):
        ok = -math.pi <= h <= math.pi
        heading_ok &= ok
        checks.append((f"heading_{t}", ok, math.pi - abs(h) if ok else abs(h) - math.pi))

    end = P[T][L]
    target = (
        abs(end[0] - s["target"][0]) - s["target_tol"],
        abs(end[1] - s["target"][1]) - s["target_tol"],
    )
    checks.append(("target_x", target[0] <= 0, abs(target[0])))
    checks.append(("target_y", target[1] <= 0, abs(target[1])))

    min_sp: dict[tuple, float] = {}
    max_sp: dict[tuple, float] = {}
    for t in range(1, T + 1):
        lx, ly = P[t][L]
        for i in range(m - 1):
            dx, dy = P[t][i][0] - lx, P[t][i][1] - ly
            if s["spacing_norm"] == "euclidean":
                min_sp[(t, i)] = s["min_spacing"] - math.sqrt(dx * dx + dy * dy)
            elif s["spacing_norm"] == "axis":
                min_sp[(t, i, "x")] = s["min_spacing"] - abs(dx)
                min_sp[(t, i, "y")] = s["min_spacing"] - abs(dy)
            else:
                raise ValueError(f"unknown spacing_norm {s['spacing_norm']!r}")
            max_sp[(t, i, "x")] = abs(dx) - s["max_spacing"]
            max_sp[(t, i, "y")] = abs(dy) - s["max_spacing"]
    for key, g in min_sp.items():
        checks.append((f"min_spacing{key}", g <= 0, abs(g)))
    for key, g in max_sp.items():
        checks.append((f"max_spacing{key}", g <= 0, abs(g)))

    feasible = all(ok for _, ok, _ in checks)
    return {
        "f1": f1,
        "f2": f2,
        "area": area,
        "extent": extent,
        "cells": cells,
        "n_cells": n_cells,
        "boundary_margin": margin,
        "ambiguous": margin < AMBIGUITY_CELLS,
        "n_cells_range": (lo, hi),
        "row_sums": row_sums,
        "weight_bounds_ok": weight_ok,
        "heading_bounds_ok": heading_ok,
        "target": target,
        "min_spacing": min_sp,
        "max_spacing": max_sp,
        "checks": checks,
        "feasible": feasible,
        "feasibility_margin": min(d for _, _, d in checks),
        "headings": H,
        "positions": P,
    }


def reference_evaluate_many(scenario: Any, X: Sequence[Sequence[float]]) -> list[dict[str, Any]]:
    """:func:`reference_evaluate` of every row of ``X``, one at a time."""
    s = scenario_values(scenario)
    return [reference_evaluate(s, x) for x in X]


def reference_recheck(
    scenario: Any,
    x: Sequence[float],
    *,
    f1: float | None = None,
    f2: float | None = None,
    feasible: bool | None = None,
    rtol: float = 1e-12,
    near: float = 1e-10,
) -> list[str]:
    """Re-check stored values of one design against the reference; return the problems.

    ``f1`` must match to ``rtol`` unless the design is boundary-ambiguous, where its cell
    count (``f1 / area``) must lie in ``n_cells_range``; ``f2`` must match to ``rtol``;
    ``feasible`` must equal the reference verdict unless some constraint is within ``near``
    of its threshold. An empty list means the stored values are consistent.
    """
    r = reference_evaluate(scenario, x)
    problems: list[str] = []
    if f1 is not None:
        if not r["ambiguous"]:
            if not math.isclose(f1, r["f1"], rel_tol=rtol, abs_tol=rtol):
                problems.append(f"f1 {f1!r} != reference {r['f1']!r}")
        else:
            lo, hi = r["n_cells_range"]
            cells = f1 / r["area"] if r["area"] > 0 else float(r["n_cells"])
            if not lo - 1e-6 <= cells <= hi + 1e-6:
                problems.append(f"f1 {f1!r} implies {cells:.6g} cells, outside [{lo}, {hi}]")
    if f2 is not None and not math.isclose(f2, r["f2"], rel_tol=rtol, abs_tol=rtol):
        problems.append(f"f2 {f2!r} != reference {r['f2']!r}")
    if feasible is not None and r["feasibility_margin"] >= near:
        if bool(feasible) != r["feasible"]:
            problems.append(f"feasible {bool(feasible)} != reference {r['feasible']}")
    return problems


# --------------------------------------------------------------------------------------
# Design generators (pure Python, seeded ``random.Random``), for tests and benchmarks
# --------------------------------------------------------------------------------------


def random_rows(scenario: Any, rng: random.Random) -> list[float]:
    """Weight part of a design whose every row lies in the bounds and sums to 1 (nearly).

    Each row is ``weight_min + (1 - k weight_min) * d`` with ``d`` a random point of the
    simplex, redrawn (then clamped) until every entry is at most ``weight_max``.
    """
    s = scenario_values(scenario)
    sets = neighbour_sets(s["topology"], s["n_agents"])
    wmin, wmax = s["weight_min"], s["weight_max"]
    out: list[float] = []
    for i in range(s["n_agents"] - 1):
        k = len(sets[i])
        for _ in range(100):
            e = [rng.expovariate(1.0) for _ in range(k)]
            tot = sum(e)
            row = [wmin + (1.0 - k * wmin) * v / tot for v in e]
            if max(row) <= wmax:
                break
        else:
            row = [1.0 / k] * k
        out.extend(min(max(w, wmin), wmax) for w in row)
    return out


def _wrap(h: float) -> float:
    """Angle in ``[-pi, pi]``."""
    w = math.remainder(h, 2.0 * math.pi)
    return max(-math.pi, min(math.pi, w))


def random_headings(scenario: Any, rng: random.Random, spread: float = math.pi) -> list[float]:
    """Leader headings: a random walk ``h_t = h_{t-1} + U(-spread, spread)``, wrapped."""
    s = scenario_values(scenario)
    h, out = 0.0, []
    for _ in range(s["steps"]):
        h = _wrap(h + rng.uniform(-spread, spread))
        out.append(h)
    return out


def target_reaching_headings(
    scenario: Any,
    rng: random.Random,
    spread: float = 1.0,
    offset: tuple[float, float] = (0.0, 0.0),
) -> list[float]:
    """Leader headings whose path ends on ``target + offset`` (up to rounding).

    Steps ``1 .. T-2`` aim at that point with a random deviation in ``[-spread, spread]``
    as long as it stays reachable, the last two steps close the gap exactly.
    """
    s = scenario_values(scenario)
    T, a = s["steps"], s["step_length"]
    px, py = s["start"][-1]
    tx, ty = s["target"][0] + offset[0], s["target"][1] + offset[1]
    out: list[float] = []
    for t in range(1, T - 1):
        aim = math.atan2(tx - px, ty - py)
        left = T - t  # steps left after this one
        h = _wrap(aim + rng.uniform(-spread, spread))
        nx, ny = px + a * math.sin(h), py + a * math.cos(h)
        if math.hypot(tx - nx, ty - ny) > 0.98 * left * a:
            h = aim
            nx, ny = px + a * math.sin(h), py + a * math.cos(h)
        out.append(h)
        px, py = nx, ny
    last = _close_two(px, py, tx, ty, a)
    if last is None:  # only by rounding: aim straight
        aim = math.atan2(tx - px, ty - py)
        last = [aim, aim]
    return out + [_wrap(h) for h in last]


def _close_two(px: float, py: float, tx: float, ty: float, a: float) -> list[float] | None:
    """Two headings of length-``a`` steps from ``(px, py)`` to ``(tx, ty)`` (None if too far)."""
    dx, dy = tx - px, ty - py
    r = math.hypot(dx, dy)
    if r > 2.0 * a:
        return None
    phi = math.atan2(dx, dy)
    delta = math.acos(r / (2.0 * a))
    return [phi + delta, phi - delta]


def arc_headings(
    scenario: Any, rng: random.Random, sign: int = 1, noise: float = 0.0
) -> list[float]:
    """Leader headings along a circular arc from its start to the target.

    The heading turns by a constant ``k`` per step (``h_t = h_0 + k t``, all within
    ``[-pi, pi]`` for the shipped scenarios), solved by Newton's method so that the path of
    exactly ``T`` steps ends on the target; ``sign`` picks the turning direction. With
    ``noise > 0`` steps ``1 .. T-2`` get ``N(0, noise)`` perturbations and the last two steps
    close the gap again (when they can).
    """
    s = scenario_values(scenario)
    T, a = s["steps"], s["step_length"]
    sx, sy = s["start"][-1]
    dx, dy = s["target"][0] - sx, s["target"][1] - sy
    ratio = min(1.0, math.hypot(dx, dy) / (T * a))
    lo, hi = 1e-12, math.pi  # chord / length = sin(x) / x with x = half the turn
    for _ in range(100):
        mid = 0.5 * (lo + hi)
        if math.sin(mid) / mid > ratio:
            lo = mid
        else:
            hi = mid
    theta = 2.0 * lo * (1 if sign >= 0 else -1)
    k = theta / T
    h0 = math.atan2(dx, dy) - theta / 2 - k / 2

    def miss(h0: float, k: float) -> tuple[float, float]:
        ex = sum(a * math.sin(h0 + k * t) for t in range(1, T + 1)) - dx
        ey = sum(a * math.cos(h0 + k * t) for t in range(1, T + 1)) - dy
        return ex, ey

    for _ in range(50):
        f = miss(h0, k)
        if abs(f[0]) + abs(f[1]) < 1e-13:
            break
        e = 1e-7
        fa, fb = miss(h0 + e, k), miss(h0, k + e)
        j00, j01 = (fa[0] - f[0]) / e, (fb[0] - f[0]) / e
        j10, j11 = (fa[1] - f[1]) / e, (fb[1] - f[1]) / e
        det = j00 * j11 - j01 * j10
        h0 -= (j11 * f[0] - j01 * f[1]) / det
        k -= (-j10 * f[0] + j00 * f[1]) / det
    out = [h0 + k * t for t in range(1, T + 1)]
    if noise > 0:
        noisy = [h + rng.gauss(0.0, noise) for h in out[:-2]]
        px, py = sx, sy
        for h in noisy:
            px, py = px + a * math.sin(h), py + a * math.cos(h)
        last = _close_two(px, py, s["target"][0], s["target"][1], a)
        if last is not None:
            out = noisy + last
    return [_wrap(h) for h in out]


def random_design(scenario: Any, rng: random.Random, kind: str = "mixed") -> list[float]:
    """One design: valid weight rows plus leader headings of the given ``kind``.

    ``kind``: ``"uniform"`` (independent headings in ``[-pi, pi]``), ``"walk"`` (a gentle
    random walk), ``"target"`` (ends within ``0.6 * target_tol`` of the target, off any
    cell boundary), ``"target_exact"`` (ends on the target itself, which for an integer
    target is a cell corner), ``"raw"`` (weights uniform in their bounds, rows not summing
    to 1, uniform headings), ``"arc"`` (a perturbed arc to within ``0.6 * target_tol`` of
    the target, see :func:`arc_headings`) or ``"mixed"`` (one of those at random).
    """
    s = scenario_values(scenario)
    if kind == "mixed":
        kinds = ["uniform", "walk", "target", "target", "target_exact", "arc", "arc", "raw"]
        kind = rng.choice(kinds)
    if kind == "raw":
        n_w = len(design_pairs(s))
        w = [rng.uniform(s["weight_min"], s["weight_max"]) for _ in range(n_w)]
        return w + [rng.uniform(-math.pi, math.pi) for _ in range(s["steps"])]
    w = random_rows(s, rng)
    if kind == "uniform":
        return w + [rng.uniform(-math.pi, math.pi) for _ in range(s["steps"])]
    if kind == "walk":
        return w + random_headings(s, rng, spread=rng.choice([0.05, 0.2, 0.6]))
    if kind in ("target", "target_exact"):
        tol = 0.6 * s["target_tol"] if kind == "target" else 0.0
        off = (rng.uniform(-tol, tol), rng.uniform(-tol, tol))
        spread = rng.choice([0.1, 0.5, 1.5])
        return w + target_reaching_headings(s, rng, spread=spread, offset=off)
    if kind == "arc":
        tol = 0.6 * s["target_tol"]
        aim = (s["target"][0] + rng.uniform(-tol, tol), s["target"][1] + rng.uniform(-tol, tol))
        noise = rng.choice([0.0, 0.01, 0.05])
        return w + arc_headings({**s, "target": aim}, rng, sign=rng.choice([1, -1]), noise=noise)
    raise ValueError(f"unknown kind {kind!r}")
