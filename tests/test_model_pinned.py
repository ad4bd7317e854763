"""Hand-computed values: closed forms, a worked example, layouts, counts, topologies."""

from __future__ import annotations

import math
from pathlib import Path

import numpy as np
import pytest
import reference_model as ref

from pareto_rovers import (
    DesignLayout,
    RoverProblem,
    constraint_names,
    evaluate_designs,
    load_scenario,
    parse_scenario,
    simulate,
)

CONFIGS = Path(__file__).resolve().parent.parent / "configs"
SQRT2 = math.sqrt(2.0)


def sim1(**changes):
    return load_scenario(CONFIGS / "sim1.toml").replace(**changes)


def uniform_rows(s):
    """Weights 1/k on every row (0.25 for the m = 4 complete graph)."""
    lay = DesignLayout(s)
    w = np.empty(lay.n_weights)
    for sl in lay.row_slices:
        w[sl] = 1.0 / (sl.stop - sl.start)
    return w


def straight(s, w=None):
    """Every leader heading 0: with h(0) = 0 every follower heading stays 0 too."""
    w = uniform_rows(s) if w is None else np.asarray(w, dtype=float)
    return np.concatenate([w, np.zeros(s.steps)])


# --------------------------------------------------------------------------------------
# The straight diamond: X range 2, Y range T + 2, 3T + 5 cells
# --------------------------------------------------------------------------------------
# Start (-1, 0), (0, -1), (1, 0), leader (0, 1); every agent steps (0, 1) each time.
# X stays at -1, 0, 1: range 2. Y runs from -1 (agent 1 at t = 0) to T + 1 (the leader at
# t = T): range T + 2. Cells: column -1 holds y = 0..T (T + 1 cells), column 1 the same,
# column 0 holds agent 1 at y = -1..T-1 and the leader at y = 1..T+1: T + 3 cells.
# f1 = 2 (T + 2)(3T + 5); T = 20: 2 * 22 * 65 = 2860; T = 30: 2 * 32 * 95 = 6080.


@pytest.mark.parametrize(
    ("T", "f1", "cells"), [(2, 88.0, 11), (5, 280.0, 20), (20, 2860.0, 65), (30, 6080.0, 95)]
)
def test_straight_diamond_closed_form(T, f1, cells):
    assert f1 == 2 * (T + 2) * (3 * T + 5) and cells == 3 * T + 5
    s = sim1(steps=T, target=[0.0, T + 1.0])  # the straight path's end, always reachable
    ev = evaluate_designs(s, straight(s))
    assert ev.feasible[0]
    assert ev.f1[0] == f1
    assert ev.objectives.n_cells[0] == cells
    assert ev.objectives.area[0] == 2.0 * (T + 2)
    assert ev.f2[0] == 0.0
    np.testing.assert_array_equal(ev.trajectory.headings, 0.0)
    P = ev.trajectory.positions[0]
    np.testing.assert_array_equal(P[T], [[-1.0, T], [0.0, T - 1.0], [1.0, T], [0.0, T + 1.0]])
    r = ref.reference_evaluate(s, straight(s))
    assert (r["f1"], r["n_cells"], r["f2"]) == (f1, cells, 0.0)
    assert not r["ambiguous"]  # every coordinate is exact


def test_straight_diamond_f2_is_zero_for_any_weights():
    s = sim1()
    rows = np.array([0.1, 0.2, 0.3, 0.4, 0.7, 0.1, 0.1, 0.1, 0.25, 0.25, 0.4, 0.1])
    ev = evaluate_designs(s, straight(s, rows))
    assert ev.f2[0] == 0.0 and ev.f1[0] == 2860.0


@pytest.mark.parametrize(
    ("changes", "f1", "cells"),
    [
        # cell_size 0.5: every position keeps its own cell, as with 1: 65 cells, f1 2860.
        ({"cell_size": 0.5}, 2860.0, 65),
        # cell_size 2: X -1 -> column -1, X 0 and 1 -> column 0. Column -1: y 0..20 ->
        # floor(y/2) 0..10, 11 cells; column 0: y -1..21 -> -1..10, 12 cells. 23 cells,
        # f1 = 2 * 22 * 23 = 1012.
        ({"cell_size": 2.0}, 1012.0, 23),
        # step_length 0.5: Y range 10 + 2 = 12, columns -1 and 1: y 0..10 (11 cells each),
        # column 0: y -1..11 (13 cells): 35 cells, f1 = 2 * 12 * 35 = 840.
        ({"step_length": 0.5, "target": [0.0, 11.0]}, 840.0, 35),
    ],
)
def test_straight_diamond_other_grids(changes, f1, cells):
    s = sim1(**changes)
    ev = evaluate_designs(s, straight(s))
    assert ev.f1[0] == f1 and ev.objectives.n_cells[0] == cells
    assert ref.reference_evaluate(s, straight(s))["f1"] == f1


def test_straight_diamond_constraints_euclidean():
    s = sim1()  # target (-3, 11), minTol 0.2, maxTol 5
    ev = evaluate_designs(s, straight(s))
    G = dict(zip(constraint_names(s), ev.constraints.G[0], strict=True))
    # the leader ends at (0, 21): |0 + 3| - 0.001 and |21 - 11| - 0.001
    assert G["target_x"] == pytest.approx(2.999, abs=1e-12)
    assert G["target_y"] == pytest.approx(9.999, abs=1e-12)
    for t in range(1, 21):
        # follower - leader offsets stay (-1, -1), (0, -2), (1, -1)
        assert G[f"min_spacing_t{t}_a0"] == pytest.approx(0.2 - SQRT2, abs=1e-12)
        assert G[f"min_spacing_t{t}_a1"] == pytest.approx(0.2 - 2.0, abs=1e-12)
        assert G[f"min_spacing_t{t}_a2"] == pytest.approx(0.2 - SQRT2, abs=1e-12)
        assert [G[f"max_spacing_x_t{t}_a{i}"] for i in range(3)] == [-4.0, -5.0, -4.0]
        assert [G[f"max_spacing_y_t{t}_a{i}"] for i in range(3)] == [-4.0, -3.0, -4.0]
    np.testing.assert_array_equal(ev.constraints.H, 0.0)
    assert not ev.feasible[0]  # only the target fails
    assert ev.constraints.violation[0] == pytest.approx(2.999 + 9.999, abs=1e-12)


def test_axis_norm_rejects_the_straight_diamond():
    # Target (0, 21) is exactly steps * step_length = 20 from the leader's start: allowed,
    # and the straight design ends on it. Euclidean: feasible. Axis: follower 1 shares the
    # leader's X at every t (|dX| = 0 < 0.2), 20 violations of 0.2 each.
    euclid = sim1(target=[0.0, 21.0])
    axis = sim1(target=[0.0, 21.0], spacing_norm="axis")
    ev_e = evaluate_designs(euclid, straight(euclid))
    ev_a = evaluate_designs(axis, straight(axis))
    assert ev_e.feasible[0] and ev_e.constraints.violation[0] == 0.0
    assert not ev_a.feasible[0]
    G = dict(zip(constraint_names(axis), ev_a.constraints.G[0], strict=True))
    for t in range(1, 21):
        assert G[f"min_spacing_x_t{t}_a1"] == pytest.approx(0.2, abs=1e-15)
        assert G[f"min_spacing_x_t{t}_a0"] == pytest.approx(-0.8, abs=1e-15)
        assert G[f"min_spacing_y_t{t}_a0"] == pytest.approx(-0.8, abs=1e-15)
        assert G[f"min_spacing_y_t{t}_a1"] == pytest.approx(-1.8, abs=1e-15)
    bad = [n for n, g in G.items() if g > 0]
    assert bad == [f"min_spacing_x_t{t}_a1" for t in range(1, 21)]
    assert ev_a.constraints.violation[0] == pytest.approx(20 * 0.2, abs=1e-12)
    assert ref.reference_evaluate(euclid, straight(euclid))["feasible"]
    assert not ref.reference_evaluate(axis, straight(axis))["feasible"]


@pytest.mark.parametrize(
    ("target", "feasible", "gx"),
    [((0.0009, 20.9991), True, -0.0001), ((0.0011, 20.9991), False, 0.0001)],
)
def test_target_band(target, feasible, gx):
    s = sim1(target=list(target))
    ev = evaluate_designs(s, straight(s))
    assert ev.feasible[0] == feasible
    assert ev.constraints.G[0, 0] == pytest.approx(gx, abs=1e-12)
    assert ev.constraints.G[0, 1] == pytest.approx(0.0009 - 0.001, abs=1e-12)


@pytest.mark.parametrize(
    ("delta", "feasible"), [(0.0, True), (5e-10, True), (-5e-10, True), (2e-9, False)]
)
def test_row_sum_tolerance(delta, feasible):
    # headings stay 0 whatever the weights, so only the row sum decides
    s = sim1(target=[0.0, 21.0])
    x = straight(s)
    x[0] += delta
    ev = evaluate_designs(s, x)
    assert ev.constraints.H[0, 0] == pytest.approx(delta, abs=1e-16)
    assert ev.feasible[0] == feasible
    assert ref.reference_evaluate(s, x)["feasible"] == feasible


def test_weight_bounds_make_a_design_infeasible():
    s = sim1(target=[0.0, 21.0])
    rows = [0.05, 0.45, 0.25, 0.25] + [0.25] * 8  # sums to 1, but 0.05 < weight_min
    ev = evaluate_designs(s, straight(s, rows))
    assert np.all(ev.constraints.G[0] <= 0) and np.all(ev.constraints.H[0] == 0)
    assert not ev.constraints.bounds_ok[0] and not ev.feasible[0]


def test_heading_bounds():
    s = sim1()
    x = np.concatenate([uniform_rows(s), np.zeros(20)])
    x[-1] = math.pi
    x[-2] = -math.pi
    assert evaluate_designs(s, x).constraints.bounds_ok[0]
    x[-1] = 3.2
    assert not evaluate_designs(s, x).constraints.bounds_ok[0]


# --------------------------------------------------------------------------------------
# A worked three-step example, m = 3 (two followers and the leader), complete graph
# --------------------------------------------------------------------------------------
# Weights (rows over N_i = {0, 1, 2}):  follower 0: 0.5, 0.25, 0.25
#                                        follower 1: 0.25, 0.25, 0.5
# Leader headings h_L(1..3) = 1.0, 0.5, -0.25; start (-1, 0), (1, 0), leader (0, 1).
#
# t = 0: h = (0, 0, 0)
# t = 1: h0 = 0.5*0 + 0.25*0 + 0.25*0 = 0;  h1 = 0;  hL = 1.0
# t = 2: h0 = 0.5*0 + 0.25*0 + 0.25*1.0 = 0.25;  h1 = 0.25*0 + 0.25*0 + 0.5*1.0 = 0.5;
#        hL = 0.5
# t = 3: h0 = 0.5*0.25 + 0.25*0.5 + 0.25*0.5 = 0.375;
#        h1 = 0.25*0.25 + 0.25*0.5 + 0.5*0.5 = 0.4375;  hL = -0.25
# (all exact in binary.)
# f2 = (0-1)^2 + (0-1)^2 + (0.25-0.5)^2 + (0.5-0.5)^2 + (0.375+0.25)^2 + (0.4375+0.25)^2
#    = 2 + 0.0625 + 0 + 0.390625 + 0.47265625 = 2.92578125
#
# sin/cos: sin 1 = 0.841470984808, cos 1 = 0.540302305868; sin .5 = 0.479425538604,
# cos .5 = 0.877582561890; sin .25 = 0.247403959255, cos .25 = 0.968912421711;
# sin .375 = 0.366272529086, cos .375 = 0.930507621912; sin .4375 = 0.423676257204,
# cos .4375 = 0.905813683426.
# Follower 0: (-1, 0) -> (-1, 1) -> (-1 + .247403959255, 1 + .968912421711)
#             = (-0.752596040745, 1.968912421711) -> (-0.386323511659, 2.899420043623)
# Follower 1: (1, 0) -> (1, 1) -> (1.479425538604, 1.877582561890)
#             -> (1.903101795808, 2.783396245316)
# Leader:     (0, 1) -> (0.841470984808, 1.540302305868) -> (1.320896523412, 2.417884867759)
#             -> (1.320896523412 - .247403959255, 2.417884867759 + .968912421711)
#             = (1.073492564158, 3.386797289469)
# Bounding box: X from -1 to 1.903101795808 (2.903101795808), Y from 0 to 3.386797289469.
# Cells: follower 0 (-1,0) (-1,1) (-1,1) (-1,2); follower 1 (1,0) (1,1) (1,1) (1,2);
#        leader (0,1) (0,1) (1,2) (1,3)  ->  8 distinct cells.
# f1 = 2.903101795808 * 3.386797289469 * 8 = 78.6577383448

WORKED = {
    "name": "worked",
    "n_agents": 3,
    "steps": 3,
    "start": [[-1.0, 0.0], [1.0, 0.0], [0.0, 1.0]],
    "target": [1.0, 3.0],
    "min_spacing": 0.1,
    "max_spacing": 5.0,
}
WORKED_W = [[0.5, 0.25, 0.25], [0.25, 0.25, 0.5]]
WORKED_H = [1.0, 0.5, -0.25]


def test_worked_example_headings_positions_objectives():
    s = parse_scenario(WORKED)
    lay = DesignLayout(s)
    x = lay.encode(np.array(WORKED_W), np.array(WORKED_H))
    np.testing.assert_array_equal(x, [0.5, 0.25, 0.25, 0.25, 0.25, 0.5, 1.0, 0.5, -0.25])
    traj = simulate(s, x)
    np.testing.assert_array_equal(
        traj.headings[0],
        [[0, 0, 0], [0, 0, 1.0], [0.25, 0.5, 0.5], [0.375, 0.4375, -0.25]],
    )
    expected = [
        [(-1.0, 0.0), (1.0, 0.0), (0.0, 1.0)],
        [(-1.0, 1.0), (1.0, 1.0), (0.841470984808, 1.540302305868)],
        [
            (-0.752596040745, 1.968912421711),
            (1.479425538604, 1.877582561890),
            (1.320896523412, 2.417884867759),
        ],
        [
            (-0.386323511659, 2.899420043623),
            (1.903101795808, 2.783396245316),
            (1.073492564158, 3.386797289469),
        ],
    ]
    np.testing.assert_allclose(traj.positions[0], expected, rtol=0, atol=1e-12)
    ev = evaluate_designs(s, x)
    assert ev.f2[0] == 2.92578125
    assert ev.objectives.n_cells[0] == 8
    assert ev.objectives.area[0] == pytest.approx(2.903101795808 * 3.386797289469, abs=1e-11)
    assert ev.f1[0] == pytest.approx(78.6577383448, abs=1e-9)
    np.testing.assert_array_equal(ev.F[0], [-ev.f1[0], 2.92578125])
    r = ref.reference_evaluate(WORKED, x)
    assert r["f2"] == 2.92578125 and r["n_cells"] == 8
    assert r["cells"] == {(-1, 0), (-1, 1), (-1, 2), (1, 0), (1, 1), (1, 2), (0, 1), (1, 3)}
    assert r["f1"] == pytest.approx(78.6577383448, abs=1e-9)


# --------------------------------------------------------------------------------------
# Constant leader heading c: closed-form f2
# --------------------------------------------------------------------------------------
# Complete graph, m = 4, every weight 1/4: by symmetry all followers share h_F(t), and
#   h_F(t+1) = 3/4 h_F(t) + 1/4 c,  h_F(1) = 0   =>   c - h_F(t) = c (3/4)^(t-1).
# f2 = sum_{t=1..T} 3 c^2 (9/16)^(t-1) = 3 c^2 (1 - (9/16)^T) / (7/16).
# Star, m = 5, w_ii = w_iL = 1/2:  c - h_F(t) = c (1/2)^(t-1),
# f2 = 4 c^2 (1 - (1/4)^T) / (3/4).


@pytest.mark.parametrize("c", [1.0, -0.5, 2.0])
def test_constant_heading_complete(c):
    s = sim1()
    x = np.concatenate([uniform_rows(s), np.full(20, c)])
    traj = simulate(s, x)
    t = np.arange(1, 21)
    np.testing.assert_allclose(
        traj.headings[0, 1:, :3], (c * (1 - 0.75 ** (t - 1)))[:, None] * np.ones(3), atol=1e-14
    )
    f2 = 3 * c**2 * (1 - 0.5625**20) / 0.4375
    assert evaluate_designs(s, x).f2[0] == pytest.approx(f2, rel=1e-13)
    assert ref.reference_evaluate(s, x)["f2"] == pytest.approx(f2, rel=1e-13)
    # T = 20, c = 1: 6.857073897701748 (the series 3 (1 + 9/16 + (9/16)^2 + ...))
    if c == 1.0:
        assert f2 == pytest.approx(6.857073897701748, rel=1e-15)


def test_constant_heading_star():
    s = parse_scenario(
        {
            "name": "star5",
            "n_agents": 5,
            "steps": 10,
            "topology": "star",
            "start": [[-2.0, 0.0], [-1.0, 0.0], [1.0, 0.0], [2.0, 0.0], [0.0, 1.0]],
            "target": [0.0, 5.0],
            "min_spacing": 0.1,
            "max_spacing": 5.0,
        }
    )
    c = 0.75
    x = np.concatenate([np.full(8, 0.5), np.full(10, c)])
    ev = evaluate_designs(s, x)
    t = np.arange(1, 11)
    np.testing.assert_allclose(ev.trajectory.headings[0, 1:, 0], c * (1 - 0.5 ** (t - 1)))
    assert ev.f2[0] == pytest.approx(4 * c**2 * (1 - 0.25**10) / 0.75, rel=1e-13)


# --------------------------------------------------------------------------------------
# Design vector layout and names
# --------------------------------------------------------------------------------------


def test_sim1_layout():
    s = sim1()
    lay = DesignLayout(s)
    assert lay.n_var == 32 and lay.n_weights == 12
    names = [f"w_{i}_{j}" for i in range(3) for j in range(4)]
    names += [f"heading_{t}" for t in range(1, 21)]
    assert list(lay.names) == names
    assert lay.names[0] == "w_0_0" and lay.names[11] == "w_2_3" and lay.names[12] == "heading_1"
    assert lay.row_slices == (slice(0, 4), slice(4, 8), slice(8, 12))
    np.testing.assert_array_equal(lay.lower, [0.1] * 12 + [-math.pi] * 20)
    np.testing.assert_array_equal(lay.upper, [1.0] * 12 + [math.pi] * 20)
    p = RoverProblem(s)
    assert p.n_var == 32 and p.n_obj == 2
    assert p.n_ieq_constr == 182 and p.n_eq_constr == 3
    assert list(p.var_names) == names
    np.testing.assert_array_equal(p.xl, lay.lower)
    np.testing.assert_array_equal(p.xu, lay.upper)


@pytest.mark.parametrize(
    ("topology", "m", "names"),
    [
        # ring m = 4: N_0 = {3, 0, 1}, N_1 = {0, 1, 2}, N_2 = {1, 2, 3}
        (
            "ring",
            4,
            ["w_0_0", "w_0_1", "w_0_3", "w_1_0", "w_1_1", "w_1_2", "w_2_1", "w_2_2", "w_2_3"],
        ),
        # line m = 4: N_0 = {0, 1}, N_1 = {0, 1, 2}, N_2 = {1, 2, 3}
        ("line", 4, ["w_0_0", "w_0_1", "w_1_0", "w_1_1", "w_1_2", "w_2_1", "w_2_2", "w_2_3"]),
        ("star", 4, ["w_0_0", "w_0_3", "w_1_1", "w_1_3", "w_2_2", "w_2_3"]),
        # ring m = 3: i - 1 and i + 1 wrap onto all three agents
        ("ring", 3, ["w_0_0", "w_0_1", "w_0_2", "w_1_0", "w_1_1", "w_1_2"]),
        ("complete", 2, ["w_0_0", "w_0_1"]),
    ],
)
def test_named_layouts(topology, m, names):
    start = [[float(i), 0.0] for i in range(m - 1)] + [[0.0, 1.0]]
    s = parse_scenario(
        {
            "name": "lay",
            "n_agents": m,
            "steps": 3,
            "start": start,
            "target": [0.0, 2.0],
            "min_spacing": 0.1,
            "max_spacing": 5.0,
            "topology": topology,
        }
    )
    lay = DesignLayout(s)
    assert list(lay.names) == names + ["heading_1", "heading_2", "heading_3"]
    assert lay.n_weights == len(names) and lay.n_var == len(names) + 3
    assert list(lay.names) == ref.design_names(s)
    rows, cols = lay.weight_index
    assert [f"w_{i}_{j}" for i, j in zip(rows, cols, strict=True)] == names
    # decode/encode round trip; zero where a follower does not listen
    x = np.arange(1, lay.n_var + 1, dtype=float)
    W = lay.weights(x)
    assert W.shape == (1, m - 1, m)
    for k, (i, j) in enumerate(zip(rows, cols, strict=True)):
        assert W[0, i, j] == k + 1
    assert np.count_nonzero(W) == len(names)
    np.testing.assert_array_equal(lay.headings(x)[0], x[len(names) :])
    np.testing.assert_array_equal(lay.encode(W[0], lay.headings(x)[0]), x)


def test_ring4_row_slices():
    s = sim1(topology="ring")
    lay = DesignLayout(s)
    assert lay.row_slices == (slice(0, 3), slice(3, 6), slice(6, 9))
    assert lay.n_var == 9 + 20


# --------------------------------------------------------------------------------------
# Constraint counts
# --------------------------------------------------------------------------------------


@pytest.mark.parametrize(
    ("config", "norm", "n_g"),
    [
        # 2 target + (m-1) T min spacing (x2 for the axis norm) + 2 (m-1) T max spacing
        ("sim1", "euclidean", 2 + 60 + 120),
        ("sim1", "axis", 2 + 120 + 120),
        ("sim2", "euclidean", 2 + 90 + 180),
        ("sim2", "axis", 2 + 180 + 180),
        ("sim3", "euclidean", 272),
    ],
)
def test_constraint_counts(config, norm, n_g):
    s = load_scenario(CONFIGS / f"{config}.toml").replace(spacing_norm=norm)
    names = constraint_names(s)
    assert len(names) == n_g and len(set(names)) == n_g
    assert names[:2] == ("target_x", "target_y")
    ev = evaluate_designs(s, straight(s))
    assert ev.constraints.G.shape == (1, n_g)
    assert ev.constraints.H.shape == (1, 3)
    p = RoverProblem(s)
    out = p.evaluate(straight(s)[None], return_as_dictionary=True)
    assert out["G"].shape == (1, n_g) and out["H"].shape == (1, 3) and out["F"].shape == (1, 2)
    n_min = sum(n.startswith("min_spacing") for n in names)
    assert n_min == (2 if norm == "axis" else 1) * 3 * s.steps
    assert sum(n.startswith("max_spacing") for n in names) == 2 * 3 * s.steps


def test_constraint_count_m5():
    s = parse_scenario(
        {
            "name": "m5",
            "n_agents": 5,
            "steps": 10,
            "topology": "line",
            "start": [[-2.0, 0.0], [-1.0, 0.0], [1.0, 0.0], [2.0, 0.0], [0.0, 1.0]],
            "target": [0.0, 5.0],
            "min_spacing": 0.1,
            "max_spacing": 5.0,
        }
    )
    assert len(constraint_names(s)) == 2 + 40 + 80
    assert len(constraint_names(s.replace(spacing_norm="axis"))) == 2 + 80 + 80
    assert RoverProblem(s).n_eq_constr == 4


def test_reach_margin():
    s = load_scenario(CONFIGS / "sim1.toml")
    assert s.reach_margin == pytest.approx(20 - math.sqrt(109), abs=1e-12)  # 9.5597...
    s2 = load_scenario(CONFIGS / "sim2.toml")
    assert s2.reach_margin == pytest.approx(30 - math.hypot(5, 23), abs=1e-12)


# --------------------------------------------------------------------------------------
# Named topologies' neighbour sets (row i = i and whom agent i hears; leader: itself)
# --------------------------------------------------------------------------------------

NEIGHBOURS = {
    ("complete", 4): [{0, 1, 2, 3}, {0, 1, 2, 3}, {0, 1, 2, 3}, {3}],
    ("ring", 4): [{3, 0, 1}, {0, 1, 2}, {1, 2, 3}, {3}],
    ("line", 4): [{0, 1}, {0, 1, 2}, {1, 2, 3}, {3}],
    ("star", 4): [{0, 3}, {1, 3}, {2, 3}, {3}],
    ("complete", 5): [set(range(5))] * 4 + [{4}],
    ("ring", 5): [{4, 0, 1}, {0, 1, 2}, {1, 2, 3}, {2, 3, 4}, {4}],
    ("line", 5): [{0, 1}, {0, 1, 2}, {1, 2, 3}, {2, 3, 4}, {4}],
    ("star", 5): [{0, 4}, {1, 4}, {2, 4}, {3, 4}, {4}],
}


@pytest.mark.parametrize(("topology", "m"), sorted(NEIGHBOURS))
def test_named_topology_neighbours(topology, m):
    start = [[float(i) - 2.0, 0.0] for i in range(m - 1)] + [[0.0, 1.0]]
    s = parse_scenario(
        {
            "name": "topo",
            "n_agents": m,
            "steps": 5,
            "start": start,
            "target": [0.0, 4.0],
            "min_spacing": 0.1,
            "max_spacing": 5.0,
            "topology": topology,
        }
    )
    got = [set(np.flatnonzero(row).tolist()) for row in s.neighbours]
    assert got == NEIGHBOURS[(topology, m)]
    assert [set(n) for n in ref.neighbour_sets(topology, m)] == NEIGHBOURS[(topology, m)]
    assert s.neighbours.dtype == bool and s.neighbours.shape == (m, m)


def test_custom_matrix_diagonal_implied_leader_row_ignored():
    matrix = [[0, 0, 0, 1], [1, 0, 0, 0], [0, 1, 0, 0], [1, 1, 1, 1]]
    s = sim1(topology=matrix)
    got = [set(np.flatnonzero(row).tolist()) for row in s.neighbours]
    assert got == [{0, 3}, {0, 1}, {1, 2}, {3}]
    assert list(DesignLayout(s).weight_names) == [
        "w_0_0",
        "w_0_3",
        "w_1_0",
        "w_1_1",
        "w_2_1",
        "w_2_2",
    ]
