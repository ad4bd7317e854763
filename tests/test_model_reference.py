"""The vectorized toolkit against the plain per-candidate reference, on random designs."""

from __future__ import annotations

import math
import random
import re
from pathlib import Path

import numpy as np
import pytest
import reference_model as ref

from pareto_rovers import (
    DesignLayout,
    constraint_names,
    evaluate_designs,
    load_scenario,
    parse_scenario,
)

CONFIGS_DIR = Path(__file__).resolve().parent.parent / "configs"

BASE = {"name": "ref", "steps": 12, "min_spacing": 0.1, "max_spacing": 4.0}

#: name -> scenario mapping (given as-is to the reference, parsed for the toolkit).
SCENARIOS = {
    "sim1": ref.load_reference_scenario(CONFIGS_DIR / "sim1.toml"),
    "sim2": ref.load_reference_scenario(CONFIGS_DIR / "sim2.toml"),
    "sim1_axis": {
        **ref.load_reference_scenario(CONFIGS_DIR / "sim1.toml"),
        "spacing_norm": "axis",
        "min_spacing": 0.05,
        "start": [[-1.0, 0.0], [-0.5, -1.0], [1.0, 0.0], [0.0, 1.0]],
        "target": [1.0, 18.0],
    },
    "ring4": {
        **BASE,
        "topology": "ring",
        "start": [[-1.5, 0.2], [0.3, -1.1], [1.2, 0.4], [0.1, 0.9]],
        "target": [2.0, 8.0],
    },
    "line5_small_cells": {
        **BASE,
        "n_agents": 5,
        "steps": 15,
        "step_length": 0.7,
        "cell_size": 0.5,
        "topology": "line",
        "start": [[-2.0, 0.0], [-1.0, 0.5], [1.0, 0.5], [2.0, 0.0], [0.0, 1.0]],
        "target": [1.5, 8.5],
        "max_spacing": 6.0,
    },
    "star3_axis_big_cells": {
        **BASE,
        "n_agents": 3,
        "steps": 10,
        "step_length": 1.5,
        "cell_size": 2.5,
        "topology": "star",
        "spacing_norm": "axis",
        "weight_min": 0.2,
        "weight_max": 0.8,
        "start": [[-1.0, 0.0], [1.0, 0.0], [0.0, 1.0]],
        "target": [-4.0, 10.0],
        "min_spacing": 0.05,
        "max_spacing": 5.0,
    },
    "custom5": {
        **BASE,
        "n_agents": 5,
        "steps": 18,
        "step_length": 1.3,
        "cell_size": 0.75,
        "topology": [
            [0, 1, 0, 0, 0],
            [0, 0, 1, 0, 0],
            [0, 0, 0, 0, 1],
            [1, 0, 0, 0, 1],
            [1, 1, 1, 1, 1],
        ],
        "start": [[-1.2, -0.4], [0.6, -1.0], [1.1, 0.3], [-0.2, 1.7], [0.0, 0.6]],
        "target": [6.0, 15.0],
        "max_spacing": 6.0,
    },
    "pair2": {
        **BASE,
        "n_agents": 2,
        "steps": 8,
        "start": [[0.5, -0.5], [0.0, 0.0]],
        "target": [1.0, 6.0],
        "min_spacing": 0.05,
        "max_spacing": 3.0,
    },
    "ring5_capped": {
        **BASE,
        "n_agents": 5,
        "steps": 14,
        "step_length": 1.25,
        "cell_size": 1.5,
        "topology": "ring",
        "weight_min": 0.0,
        "weight_max": 0.5,
        "start": [[-1.0, 0.0], [-0.5, -1.0], [0.5, -1.0], [1.0, 0.0], [0.0, 1.0]],
        "target": [-5.0, 12.0],
        "max_spacing": 6.0,
    },
}

NEAR = 1e-10  # distance to a constraint threshold below which verdicts may differ
N_RANDOM = 400  # per scenario; with the special designs about 3,700 designs in all


def _g_key(name: str):
    """Map a toolkit G column name to the reference's (kind, key)."""
    if name in ("target_x", "target_y"):
        return ("target", 0 if name.endswith("x") else 1)
    m = re.fullmatch(r"(min|max)_spacing(?:_(x|y))?_t(\d+)_a(\d+)", name)
    assert m, f"unexpected constraint name {name!r}"
    kind, axis, t, i = m.group(1), m.group(2), int(m.group(3)), int(m.group(4))
    if kind == "min":
        return ("min_spacing", (t, i) if axis is None else (t, i, axis))
    assert axis is not None, name
    return ("max_spacing", (t, i, axis))


def _special_designs(mapping, layout):
    """Designs on purpose on cell boundaries: headings 0 and multiples of pi/2."""
    s = ref.scenario_values(mapping)
    w = ref.random_rows(s, random.Random(7))
    T = s["steps"]
    out = [w + [0.0] * T]
    for c in (math.pi / 2, -math.pi / 2, math.pi, -math.pi):
        out.append(w + [c] * T)
    out.append(w + [(math.pi / 2) * ((t % 4) - 1) for t in range(T)])
    return out


def _designs(key: str, mapping, layout):
    rng = random.Random(f"model-reference-{key}")
    X = [ref.random_design(mapping, rng) for _ in range(N_RANDOM)]
    return X + _special_designs(mapping, layout)


@pytest.fixture(scope="module", params=sorted(SCENARIOS))
def comparison(request):
    key = request.param
    mapping = SCENARIOS[key]
    scenario = parse_scenario(mapping, source=key)
    layout = DesignLayout(scenario)
    X = _designs(key, mapping, layout)
    refs = [ref.reference_evaluate(mapping, x) for x in X]
    ev = evaluate_designs(scenario, np.array(X))
    return key, mapping, scenario, np.array(X), refs, ev


@pytest.mark.slow
def test_layout_matches_reference(comparison):
    _, mapping, scenario, X, _, _ = comparison
    layout = DesignLayout(scenario)
    assert list(layout.names) == ref.design_names(mapping)
    assert layout.n_var == X.shape[1]
    sets = ref.neighbour_sets(mapping.get("topology", "complete"), scenario.n_agents)
    for i in range(scenario.n_agents):
        assert tuple(np.flatnonzero(scenario.neighbours[i])) == sets[i]


def test_headings_and_positions(comparison):
    _, _, scenario, X, refs, ev = comparison
    H = np.array([r["headings"] for r in refs])
    P = np.array([r["positions"] for r in refs])
    assert ev.trajectory.headings.shape == H.shape
    assert ev.trajectory.positions.shape == P.shape
    # Headings are sums of products in the same order: the same IEEE operations.
    np.testing.assert_array_equal(ev.trajectory.headings, H)
    np.testing.assert_allclose(ev.trajectory.positions, P, rtol=0, atol=1e-11)
    # Positions accumulate step by step in time order; where numpy's sin/cos give the same
    # bits as math's (they may differ by an ulp on other CPUs), so must the positions.
    h = H[:, 1:].ravel()
    same_trig = np.array_equal(np.sin(h), [math.sin(v) for v in h]) and np.array_equal(
        np.cos(h), [math.cos(v) for v in h]
    )
    if same_trig:
        np.testing.assert_array_equal(ev.trajectory.positions, P)
    start = np.broadcast_to(np.array(scenario.start), P[:, 0].shape)
    np.testing.assert_array_equal(ev.trajectory.positions[:, 0], start)


def test_f2(comparison):
    _, _, _, _, refs, ev = comparison
    f2 = np.array([r["f2"] for r in refs])
    assert np.all(ev.f2 >= 0)
    np.testing.assert_allclose(ev.f2, f2, rtol=1e-12, atol=1e-12)


def test_f1_exact_off_boundaries(comparison):
    key, _, _, _, refs, ev = comparison
    amb = np.array([r["ambiguous"] for r in refs])
    n_cells = np.array([r["n_cells"] for r in refs])
    area = np.array([r["area"] for r in refs])
    f1 = np.array([r["f1"] for r in refs])
    clear = ~amb
    # The special designs are built on boundaries; random designs only rarely are (the
    # "target_exact" ones end on an integer target).
    assert clear.sum() >= 0.7 * N_RANDOM, key
    np.testing.assert_array_equal(ev.objectives.n_cells[clear], n_cells[clear])
    np.testing.assert_allclose(ev.objectives.area, area, rtol=1e-12, atol=1e-12)
    np.testing.assert_allclose(ev.f1[clear], f1[clear], rtol=1e-12, atol=1e-12)
    np.testing.assert_array_equal(ev.f1, ev.objectives.area * ev.objectives.n_cells)


def test_f1_within_boundary_allowance(comparison):
    _, _, _, _, refs, ev = comparison
    lo = np.array([r["n_cells_range"][0] for r in refs])
    hi = np.array([r["n_cells_range"][1] for r in refs])
    n = ev.objectives.n_cells
    bad = np.flatnonzero((n < lo) | (n > hi))
    assert bad.size == 0, [(int(i), int(n[i]), int(lo[i]), int(hi[i])) for i in bad[:5]]


def test_constraint_values(comparison):
    _, _, scenario, _, refs, ev = comparison
    names = constraint_names(scenario)
    assert ev.constraints.G.shape == (len(refs), len(names))
    assert len(set(names)) == len(names)
    keys = [_g_key(nm) for nm in names]
    r0 = refs[0]
    assert len(keys) == 2 + len(r0["min_spacing"]) + len(r0["max_spacing"])
    assert {k for kind, k in keys if kind == "min_spacing"} == set(r0["min_spacing"])
    assert {k for kind, k in keys if kind == "max_spacing"} == set(r0["max_spacing"])
    G = np.array([[r[kind][k] for kind, k in keys] for r in refs])
    np.testing.assert_allclose(ev.constraints.G, G, rtol=0, atol=1e-10)
    Hrow = np.array([r["row_sums"] for r in refs])
    np.testing.assert_allclose(ev.constraints.H, Hrow, rtol=0, atol=1e-13)


def test_feasibility_verdict(comparison):
    key, _, _, _, refs, ev = comparison
    verdict = np.array([r["feasible"] for r in refs])
    margin = np.array([r["feasibility_margin"] for r in refs])
    # "Near a boundary": within 1e-10 of a threshold (a row summing to 1 up to rounding
    # sits 1e-9 - 1e-16 from the |sum - 1| <= 1e-9 threshold and is clear).
    clear = margin >= NEAR
    assert clear.sum() >= 0.9 * len(refs)
    mismatch = np.flatnonzero(clear & (verdict != ev.feasible))
    assert mismatch.size == 0, [(int(i), bool(verdict[i])) for i in mismatch[:5]]
    # both verdicts occur, so the comparison says something
    assert verdict[clear].any() and not verdict[clear].all(), key
    bounds = np.array([r["weight_bounds_ok"] and r["heading_bounds_ok"] for r in refs])
    np.testing.assert_array_equal(ev.constraints.bounds_ok, bounds)


def test_violation_is_zero_exactly_when_feasible(comparison):
    _, _, _, _, refs, ev = comparison
    v = ev.constraints.violation
    assert np.all(v >= 0)
    assert np.all(v[ev.feasible] == 0)
    margin = np.array([r["feasibility_margin"] for r in refs])
    bounds = np.array([r["weight_bounds_ok"] and r["heading_bounds_ok"] for r in refs])
    # an infeasible design that keeps its bounds violates some G or H by a visible amount
    infeasible = ~ev.feasible & bounds & (margin >= NEAR)
    assert np.all(v[infeasible] > 0)


def test_reference_agrees_when_read_through_the_toolkit_scenario():
    """The reference reads a Scenario object the same as the raw TOML mapping."""
    s = load_scenario(CONFIGS_DIR / "sim1.toml")
    mapping = SCENARIOS["sim1"]
    rng = random.Random(3)
    for _ in range(20):
        x = ref.random_design(mapping, rng)
        a, b = ref.reference_evaluate(s, x), ref.reference_evaluate(mapping, x)
        assert (a["f1"], a["f2"], a["feasible"]) == (b["f1"], b["f2"], b["feasible"])


def test_boundary_margin_flags_every_last_bit_design(comparison):
    """Objectives.boundary_margin flags (< 1e-9) every design the reference finds ambiguous."""
    _, _, _, _, refs, ev = comparison
    ref_amb = np.array([r["ambiguous"] for r in refs])
    assert ref_amb.any()  # the special designs, at least
    assert np.all(ev.objectives.boundary_margin[ref_amb] < 1e-9)


def test_boundary_margin_ignores_exactly_computed_coordinates():
    """A coordinate reached only by exact steps (heading exactly 0) is not last-bit ambiguous.

    At t = 1 every follower heading is exactly 0 (h(0) = 0), so a diamond follower steps from
    (-1, 0) to (-1, 0 + cos 0) = (-1, 1.0) exactly, on a cell corner, in every design. A
    margin counting such coordinates is 0 for every design of sim1/sim2/sim3, and useless for
    telling which cell counts depend on the last bits of the arithmetic.
    """
    s = load_scenario(CONFIGS_DIR / "sim1.toml")
    mapping = SCENARIOS["sim1"]
    rng = random.Random(12)
    X = np.array([ref.random_design(mapping, rng, "uniform") for _ in range(50)])
    X = np.vstack([X, np.concatenate([np.full(12, 0.25), np.zeros(20)])])  # straight diamond
    refs = [ref.reference_evaluate(mapping, x) for x in X]
    assert not any(r["ambiguous"] for r in refs)
    margin = evaluate_designs(s, X).objectives.boundary_margin
    flagged = int(np.sum(margin < 1e-9))
    assert flagged == 0, f"{flagged} of {len(X)} designs flagged; margins {margin[:3]}"


def test_reference_recheck_of_stored_values():
    """The re-check helper accepts the toolkit's values and catches a tampered one."""
    s = load_scenario(CONFIGS_DIR / "sim2.toml")
    mapping = SCENARIOS["sim2"]
    rng = random.Random(21)
    X = np.array([ref.random_design(mapping, rng) for _ in range(40)])
    ev = evaluate_designs(s, X)
    for i, x in enumerate(X):
        stored = {"f1": float(ev.f1[i]), "f2": float(ev.f2[i]), "feasible": bool(ev.feasible[i])}
        assert ref.reference_recheck(mapping, x, **stored) == []
    bad = ref.reference_recheck(mapping, X[0], f2=float(ev.f2[0]) * (1 + 1e-9))
    assert len(bad) == 1 and bad[0].startswith("f2")
    bad = ref.reference_recheck(mapping, X[0], feasible=not ev.feasible[0])
    assert len(bad) == 1 and bad[0].startswith("feasible")
