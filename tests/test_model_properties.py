"""Properties of the model and the repair, checked with hypothesis."""

from __future__ import annotations

import math
from pathlib import Path

import numpy as np
import pytest
import reference_model as ref
from hypothesis import assume, example, given
from hypothesis import strategies as st
from hypothesis.extra import numpy as hnp

from pareto_rovers import (
    DesignLayout,
    RoverProblem,
    evaluate_designs,
    load_scenario,
    parse_scenario,
    project_capped_simplex,
    repair_weights,
    simulate,
)
from pareto_rovers.model.constraints import constraint_names, constraints

CONFIGS = Path(__file__).resolve().parent.parent / "configs"


def _scn(**kw):
    base = {"name": "prop", "steps": 8, "min_spacing": 0.1, "max_spacing": 5.0}
    return parse_scenario({**base, **kw})


# Starts are multiples of 1/8 and cell sizes powers of two, so that shifting by whole cells
# is exact (see test_whole_cell_shift_keeps_f1).
SCENARIOS = [
    load_scenario(CONFIGS / "sim1.toml"),
    load_scenario(CONFIGS / "sim2.toml").replace(spacing_norm="axis"),
    _scn(
        topology="ring",
        start=[[-1.5, 0.25], [0.375, -1.125], [1.25, 0.5], [0.125, 0.875]],
        target=[2.0, 6.0],
    ),
    _scn(
        n_agents=5,
        topology="line",
        step_length=0.7,
        cell_size=0.5,
        start=[[-2.0, 0.0], [-1.0, 0.5], [1.0, 0.5], [2.0, 0.0], [0.0, 1.0]],
        target=[1.0, 5.0],
    ),
    _scn(
        n_agents=3,
        topology="star",
        step_length=1.5,
        cell_size=2.0,
        weight_min=0.2,
        weight_max=0.8,
        start=[[-1.0, 0.0], [1.0, 0.0], [0.0, 1.0]],
        target=[-4.0, 9.0],
    ),
    _scn(
        n_agents=2,
        start=[[0.5, -0.5], [0.0, 0.0]],
        target=[1.0, 6.0],
        weight_min=0.0,
    ),
    _scn(
        n_agents=5,
        topology=[[0, 1, 0, 0, 0], [0, 0, 1, 0, 0], [0, 0, 0, 0, 1], [1, 0, 0, 0, 1], [0] * 5],
        cell_size=0.25,
        weight_max=0.9,
        start=[[-1.25, -0.5], [0.625, -1.0], [1.125, 0.25], [-0.25, 1.75], [0.0, 0.625]],
        target=[3.0, 6.0],
    ),
]

scenarios = st.sampled_from(SCENARIOS)


@st.composite
def designs(draw, scenario, n=None, repaired=True):
    """A batch of designs of ``scenario``: weights in their bounds, headings in [-pi, pi]."""
    lay = DesignLayout(scenario)
    n = draw(st.integers(1, 6)) if n is None else n
    cols = [st.floats(lo, hi, allow_nan=False) for lo, hi in zip(lay.lower, lay.upper, strict=True)]
    X = np.array([[draw(c) for c in cols] for _ in range(n)], dtype=float)
    return repair_weights(scenario, X) if repaired else X


@given(data=st.data(), scenario=scenarios)
def test_follower_headings_are_convex_combinations(data, scenario):
    X = data.draw(designs(scenario))
    traj = simulate(scenario, X)
    H = traj.headings
    prev, nxt = H[:, :-1, :], H[:, 1:, : scenario.n_followers]
    lo = prev.min(axis=2, keepdims=True)
    hi = prev.max(axis=2, keepdims=True)
    slack = 1e-12 * (1.0 + np.abs(prev).max(axis=2, keepdims=True))
    assert np.all(nxt >= lo - slack) and np.all(nxt <= hi + slack)
    # ... and so within the span of N_i's own previous headings
    nb = scenario.neighbours
    for i in range(scenario.n_followers):
        sub = prev[:, :, nb[i]]
        s_i = 1e-12 * (1.0 + np.abs(sub).max(axis=2))
        assert np.all(H[:, 1:, i] >= sub.min(axis=2) - s_i)
        assert np.all(H[:, 1:, i] <= sub.max(axis=2) + s_i)
    # every heading stays within the leader's bounds
    assert np.all(np.abs(H) <= math.pi + 1e-12)


@given(data=st.data(), scenario=scenarios)
def test_objective_ranges(data, scenario):
    X = data.draw(designs(scenario, repaired=data.draw(st.booleans())))
    ev = evaluate_designs(scenario, X)
    T, m, a = scenario.steps, scenario.n_agents, scenario.step_length
    assert np.all(ev.f2 >= 0)
    assert np.all(ev.f1 >= 0)
    assert np.all(ev.objectives.n_cells >= 1) and np.all(ev.objectives.n_cells <= (T + 1) * m)
    # every agent moves exactly step_length per step
    steps = np.diff(ev.trajectory.positions, axis=1)
    np.testing.assert_allclose(np.hypot(steps[..., 0], steps[..., 1]), a, rtol=1e-12)
    np.testing.assert_array_equal(ev.trajectory.headings[:, 0], 0.0)
    np.testing.assert_array_equal(
        ev.trajectory.headings[:, 1:, -1], DesignLayout(scenario).headings(X)
    )


@given(
    data=st.data(),
    scenario=scenarios,
    kx=st.integers(-8, 8),
    ky=st.integers(-8, 8),
)
def test_whole_cell_shift_keeps_f1(data, scenario, kx, ky):
    X = data.draw(designs(scenario, n=1))
    c = scenario.cell_size
    dx, dy = kx * c, ky * c  # exact: c is a power of two
    start = [[x + dx, y + dy] for x, y in scenario.start]
    target = [scenario.target[0] + dx, scenario.target[1] + dy]
    for (x0, y0), (x1, y1) in zip(scenario.start, start, strict=True):
        assert x1 - dx == x0 and y1 - dy == y0  # the shift is exact
    moved = scenario.replace(start=start, target=target)
    a, b = evaluate_designs(scenario, X), evaluate_designs(moved, X)
    np.testing.assert_array_equal(a.f2, b.f2)
    np.testing.assert_allclose(b.objectives.area, a.objectives.area, rtol=1e-12, atol=1e-12)
    np.testing.assert_allclose(b.constraints.G, a.constraints.G, rtol=0, atol=1e-11)
    r = ref.reference_evaluate(scenario, X[0])
    if not r["ambiguous"]:
        assert b.objectives.n_cells[0] == a.objectives.n_cells[0]
        np.testing.assert_allclose(b.f1, a.f1, rtol=1e-12)
    else:
        lo, hi = r["n_cells_range"]
        assert lo <= b.objectives.n_cells[0] <= hi


def test_whole_cell_shift_of_the_straight_diamond_is_exact():
    # Integer start and integer steps: everything is exact, so f1 is bit-identical.
    s = load_scenario(CONFIGS / "sim1.toml")
    x = np.concatenate([np.full(12, 0.25), np.zeros(20)])
    base = evaluate_designs(s, x).f1[0]
    assert base == 2860.0
    for k in (-5, -1, 3, 100):
        moved = s.replace(
            start=[[px + k, py - 2 * k] for px, py in s.start],
            target=[s.target[0] + k, s.target[1] - 2 * k],
        )
        assert evaluate_designs(moved, x).f1[0] == 2860.0


# --------------------------------------------------------------------------------------
# The repair
# --------------------------------------------------------------------------------------


@st.composite
def rows_and_bounds(draw):
    k = draw(st.integers(1, 8))
    lower = draw(st.one_of(st.just(0.0), st.just(1.0 / k), st.floats(0.0, 1.0 / k)))
    upper = draw(st.one_of(st.just(1.0), st.just(1.0 / k), st.floats(1.0 / k, 1.0)))
    assume(k * lower <= 1.0 <= k * upper)
    n = draw(st.integers(1, 5))
    elems = st.floats(-1e3, 1e3, allow_nan=False, allow_subnormal=False)
    V = draw(hnp.arrays(np.float64, (n, k), elements=elems))
    return V, lower, upper


@given(rows_and_bounds())
# found while writing these tests (package bug): the residual spread pushes entries past a
# bound when the solution sits on a corner of the box
@example((np.array([[-1.0, -1.0, 0.0]]), 0.0, 1.0 / 3.0))
@example((np.array([[-2.0, 0.1, 0.5, -5.0, -5.0, -5.0]]), 0.1, 0.5))
def test_repair_output_satisfies_the_row_constraints(case):
    V, lower, upper = case
    W = project_capped_simplex(V, lower, upper)
    assert W.shape == V.shape
    assert np.all(W >= lower), (W - lower).min()
    assert np.all(W <= upper), (W - upper).max()
    np.testing.assert_allclose(W.sum(axis=1), 1.0, rtol=0, atol=1e-12)


@given(rows_and_bounds())
def test_repair_keeps_a_feasible_row(case):
    V, lower, upper = case
    W = project_capped_simplex(V, lower, upper)
    assume(np.all(W >= lower) and np.all(W <= upper))
    np.testing.assert_allclose(project_capped_simplex(W, lower, upper), W, rtol=0, atol=1e-12)


@given(
    k=st.integers(1, 8),
    frac=st.floats(0.0, 1.0),
    d=st.lists(st.floats(0.0, 1.0), min_size=8, max_size=8),
)
def test_repair_leaves_an_interior_feasible_row_in_place(k, frac, d):
    lower = frac / k  # k * lower <= 1
    upper = 1.0
    e = np.array(d[:k]) + 1e-3
    row = lower + (1.0 - k * lower) * e / e.sum()
    assume(abs(row.sum() - 1.0) <= 1e-15 and np.all(row >= lower))
    W = project_capped_simplex(row[None], lower, upper)
    np.testing.assert_allclose(W[0], row, rtol=0, atol=1e-12)


@given(data=st.data(), scenario=scenarios)
def test_repair_weights_rows(data, scenario):
    X = data.draw(designs(scenario, repaired=False))
    lay = DesignLayout(scenario)
    R = repair_weights(scenario, X)
    np.testing.assert_array_equal(R[:, lay.n_weights :], X[:, lay.n_weights :])
    for sl in lay.row_slices:
        np.testing.assert_allclose(R[:, sl].sum(axis=1), 1.0, rtol=0, atol=1e-12)
        assert np.all(R[:, sl] >= scenario.weight_min)
        assert np.all(R[:, sl] <= scenario.weight_max)
    ev = evaluate_designs(scenario, R)
    assert np.all(np.abs(ev.constraints.H) <= 1e-12)
    assert np.all(ev.constraints.bounds_ok)


# --------------------------------------------------------------------------------------
# pymoo problem and batch invariance
# --------------------------------------------------------------------------------------


@given(data=st.data(), scenario=scenarios)
def test_rover_problem_equals_evaluate_designs(data, scenario):
    X = data.draw(designs(scenario, repaired=data.draw(st.booleans())))
    out = RoverProblem(scenario).evaluate(X, return_as_dictionary=True)
    ev = evaluate_designs(scenario, X)
    np.testing.assert_array_equal(out["F"], ev.F)
    np.testing.assert_array_equal(out["G"], ev.constraints.G)
    np.testing.assert_array_equal(out["H"], ev.constraints.H)
    np.testing.assert_array_equal(out["F"][:, 0], -ev.f1)
    np.testing.assert_array_equal(out["F"][:, 1], ev.f2)


CHUNK_SCENARIOS = [
    *SCENARIOS,
    load_scenario(CONFIGS / "sim2.toml").replace(symmetric_weights=True),
    load_scenario(CONFIGS / "sim2_craters.toml"),
]


@pytest.mark.parametrize("k", range(len(CHUNK_SCENARIOS)))
def test_rover_problem_gives_evaluate_designs_bits(k):
    # RoverProblem evaluates with the fused kernel (no trajectories), evaluate_designs from
    # the trajectory: the same bits (and those of one design alone, test_batch_invariance)
    s = CHUNK_SCENARIOS[k]
    lay = DesignLayout(s)
    X = repair_weights(s, np.random.default_rng(3).uniform(lay.lower, lay.upper, (7, lay.n_var)))
    ev = evaluate_designs(s, X)
    out = RoverProblem(s).evaluate(X, return_as_dictionary=True)
    for key, want in (("F", ev.F), ("G", ev.constraints.G), ("H", ev.constraints.H)):
        np.testing.assert_array_equal(out[key], want)


def test_constraints_out_must_have_the_constraint_major_shape():
    s = SCENARIOS[0]
    x = DesignLayout(s).lower[None]
    traj = simulate(s, x)
    n_con = len(constraint_names(s))
    G = constraints(s, traj, x, out=np.empty((n_con, 1))).G
    np.testing.assert_array_equal(G, evaluate_designs(s, x).constraints.G)
    with pytest.raises(ValueError, match="out must be float64 of shape"):
        constraints(s, traj, x, out=np.empty((1, n_con)))
    with pytest.raises(ValueError, match="out must be float64"):
        constraints(s, traj, x, out=np.empty((n_con, 1), dtype=np.float32))


@given(data=st.data(), scenario=scenarios)
def test_batch_invariance(data, scenario):
    X = data.draw(designs(scenario, n=data.draw(st.integers(2, 12))))
    i = data.draw(st.integers(0, len(X) - 1))
    batch = evaluate_designs(scenario, X)
    alone = evaluate_designs(scenario, X[i])
    np.testing.assert_array_equal(alone.F[0], batch.F[i])
    np.testing.assert_array_equal(alone.constraints.G[0], batch.constraints.G[i])
    np.testing.assert_array_equal(alone.constraints.H[0], batch.constraints.H[i])
    assert alone.feasible[0] == batch.feasible[i]
    perm = np.array(data.draw(st.permutations(range(len(X)))))
    shuffled = evaluate_designs(scenario, X[perm])
    np.testing.assert_array_equal(shuffled.F, batch.F[perm])
    np.testing.assert_array_equal(shuffled.constraints.G, batch.constraints.G[perm])


def test_same_design_twice_in_a_batch_gives_the_same_bits_as_alone():
    # Deterministic form of test_batch_invariance (a package bug when it fails): f2 must not
    # depend on what else is in the batch, or a stored f2 cannot be re-derived bit for bit by
    # replaying its design alone.
    s = SCENARIOS[0]
    lay = DesignLayout(s)
    X = repair_weights(s, np.random.default_rng(0).uniform(lay.lower, lay.upper, (2, lay.n_var)))
    for x in X:
        alone = evaluate_designs(s, x)
        twice = evaluate_designs(s, np.vstack([x, x]))
        np.testing.assert_array_equal(twice.F[0], twice.F[1])
        np.testing.assert_array_equal(twice.F[0], alone.F[0])
        np.testing.assert_array_equal(twice.constraints.G[0], alone.constraints.G[0])


def test_empty_batch():
    # A vectorized evaluation of no designs should give empty results, not raise.
    s = SCENARIOS[0]
    ev = evaluate_designs(s, np.empty((0, DesignLayout(s).n_var)))
    assert ev.F.shape == (0, 2)
    assert ev.constraints.G.shape[0] == 0 and ev.feasible.shape == (0,)
