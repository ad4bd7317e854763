"""The cell spread: the smooth stand-in for f1's cells that SLSQP rounds optimize."""

from __future__ import annotations

import numpy as np
import pytest
from conftest import CONFIGS_DIR
from hypothesis import given, settings
from hypothesis import strategies as st

from pareto_rovers import DesignLayout, evaluate_designs, load_scenario, parse_scenario
from pareto_rovers.model.swarm import Trajectory, simulate, tangents
from pareto_rovers.solvers.cell_spread import (
    RADIUS,
    cell_anchor,
    cell_spread,
    cell_spread_gradient,
)
from pareto_rovers.solvers.epsilon import solve_epsilon
from pareto_rovers.solvers.rover_search import RoverSearchModel

BASE = {"name": "f", "steps": 2, "target": [0.0, 3.0], "min_spacing": 0.2, "max_spacing": 5.0}


def straight_up(**changes):
    """Everyone goes straight up from the diamond for T = 2 (12 positions, 11 cells)."""
    s = parse_scenario({**BASE, **changes})
    return s, DesignLayout(s).encode(np.full((3, 4), 0.25), np.zeros(2))


def points(xy):
    """A one-design trajectory whose positions are ``xy`` (one agent per point, t = 0)."""
    xy = np.asarray(xy, float)
    m = len(xy)
    return Trajectory(
        h=np.zeros((1, m, 1)), x=xy[None, :, :1], y=xy[None, :, 1:], weights=np.zeros((1, 1, m))
    )


def test_spread_by_hand_equals_the_cell_count_on_whole_cells():
    # positions: (-1, 0..2), (0, -1..1), (1, 0..2), (0, 1..3): only (0, 1) is held twice (a
    # follower and the leader's start), every other pair is a whole cell or more apart
    s, x = straight_up()
    tr = simulate(s, x[None])
    anchor = cell_anchor(s, tr, 11.0)
    assert anchor.spread == 10 + 2 * (1 / 2)
    assert anchor.spread == evaluate_designs(s, x).objectives.n_cells[0]


def test_spread_by_hand_with_a_value_map():
    # as test_future_work's map: inside (-1,0)=2, (0,0)=3, (-1,1)=5, (0,1)=7, default 0.5; the
    # shared (0, 1) splits its 7 between its two positions
    vmap = {"origin": [-1.0, 0.0], "cell_size": 1.0, "default": 0.5, "values": [[5, 7], [2, 3]]}
    s, x = straight_up(value_map=vmap)
    tr = simulate(s, x[None])
    anchor = cell_anchor(s, tr, 20.5)
    assert anchor.spread == pytest.approx(2 + 3 + 5 + 7 / 2 + 7 / 2 + 7 * 0.5, abs=1e-12)
    assert anchor.spread == pytest.approx(evaluate_designs(s, x).objectives.cell_value[0])


def test_spread_of_two_positions_half_a_cell_apart():
    s, _ = straight_up()
    # b(0.5) = (1 - 0.25)**2 = 0.5625, b(0) = 1: each position counts 1 / 1.5625 = 0.64
    tr = points([[0.0, 0.0], [0.5, 0.0], [9.0, 9.0]])
    anchor = cell_anchor(s, tr, 3.0)
    assert anchor.pairs.tolist() == [[0, 1]]
    assert anchor.spread == pytest.approx(0.64 + 0.64 + 1.0, abs=1e-15)
    # on another grid size the same positions are a quarter of a cell apart
    s2 = s.replace(cell_size=2.0)
    # b(0.25) = (1 - 1/16)**2 = 0.87890625; positions (9, 9) and (0, 0) are 4.5 cells apart
    assert cell_anchor(s2, tr, 2.0).spread == pytest.approx(2 / 1.87890625 + 1, abs=1e-15)


def test_pairs_are_those_within_the_radius_in_both_coordinates():
    s, _ = straight_up()
    tr = points([[0.0, 0.0], [RADIUS - 0.01, 0.0], [0.0, RADIUS + 0.01], [1.0, 1.0]])
    assert cell_anchor(s, tr, 4.0).pairs.tolist() == [[0, 1], [0, 3], [1, 3], [2, 3]]


def test_anchors_are_equal_when_their_cell_values_are():
    s, _ = straight_up()
    a = cell_anchor(s, points([[0.0, 0.0], [0.5, 0.0]]), 2.0)
    b = cell_anchor(s, points([[0.0, 0.0], [3.0, 0.0]]), 2.0)
    assert a.spread != b.spread and a == b
    assert a != cell_anchor(s, points([[0.0, 0.0], [3.0, 0.0]]), 1.0)


@settings(max_examples=15, deadline=None)
@given(seed=st.integers(0, 2**16), craters=st.booleans())
def test_spread_gradient_is_the_derivative(sim2, seed, craters):
    s = load_scenario(CONFIGS_DIR / "sim2_craters.toml") if craters else sim2
    m = RoverSearchModel(s)
    x = m.random_starts(1, np.random.default_rng(seed))[0]
    anchor = m.anchor(x)
    g = cell_spread_gradient(s, tangents(s, x), anchor)
    h = 1e-6
    E = h * np.eye(len(x))
    S = cell_spread(s, simulate(s, np.vstack([x + E, x - E])), anchor)
    fd = (S[: len(x)] - S[len(x) :]) / (2 * h)
    np.testing.assert_allclose(g, fd, atol=1e-6 * max(1.0, np.abs(fd).max()))


@settings(max_examples=15, deadline=None)
@given(seed=st.integers(0, 2**16))
def test_spread_is_at_most_the_positions_and_the_round_starts_on_the_exact_f1(sim2, seed):
    m = RoverSearchModel(sim2)
    x = m.random_starts(1, np.random.default_rng(seed))[0]
    anchor = m.anchor(x)
    n_positions = (sim2.steps + 1) * sim2.n_agents
    assert 0 < anchor.spread <= n_positions
    ev = evaluate_designs(sim2, x)
    assert anchor.value == ev.objectives.cell_value[0]
    # where a round starts, its smooth f1 is the exact one
    assert -m.values(x[None], anchor).F[0, 0] == pytest.approx(ev.f1[0], rel=1e-12)


def test_an_epsilon_solve_keeps_its_cells(sim2):
    # the failure the spread fixes: from a random design with 106 cells, a search holding the
    # count fixed kept its box and ended on 76 cells, 28% below the bound (25.9k for 36.4k)
    m = RoverSearchModel(sim2)
    X = m.random_starts(5000, np.random.default_rng(1000))
    f1, f2, ok = m.exact(X)
    k = int(np.argmax(np.where(ok, f1, -np.inf)))
    assert evaluate_designs(sim2, X[k]).objectives.n_cells[0] == 106

    class Ranges:
        ideal, nadir = (37000.0, 0.0), (20000.0, 80.0)

    res = solve_epsilon(m, 0.99 * f1[k], payoff=Ranges, x0=X[k], starts=1)
    assert res.feasible and res.extra_ok
    assert res.f2 < f2[k]


def test_spread_of_a_design_has_the_same_bits_alone_and_in_a_batch(sim2):
    m = RoverSearchModel(sim2)
    X = m.random_starts(40, np.random.default_rng(5))
    anchor = m.anchor(X[0])
    together = cell_spread(sim2, simulate(sim2, X), anchor)
    alone = [cell_spread(sim2, simulate(sim2, x[None]), anchor)[0] for x in X]
    np.testing.assert_array_equal(together, alone)


def test_values_without_an_anchor_smooth_like_a_round_starting_at_row_0(sim2):
    m = RoverSearchModel(sim2)
    X = m.random_starts(6, np.random.default_rng(9))
    free, held = m.values(X), m.values(X, m.anchor(X[0]))
    np.testing.assert_array_equal(free.F_smooth[1:], held.F[1:])
    np.testing.assert_array_equal(free.F_smooth[0], free.F[0])
    assert free.F_smooth[0, 0] == pytest.approx(held.F[0, 0], rel=1e-15)


@pytest.mark.parametrize("craters", [False, True])
def test_the_compiled_spread_gives_the_numpy_formulations_bits(sim2, craters):
    from pareto_rovers.solvers.cell_spread import _shares

    s = load_scenario(CONFIGS_DIR / "sim2_craters.toml") if craters else sim2
    m = RoverSearchModel(s)
    X = m.random_starts(30, np.random.default_rng(7))
    tr = simulate(s, X)
    for k in (0, 11):  # anchors at two designs, each with its own watched pairs
        anchor = m.anchor(X[k])
        crowd, _ = _shares(s, tr, anchor)
        want = np.ascontiguousarray((anchor.weights[:, None] / crowd).T).sum(axis=1)
        np.testing.assert_array_equal(cell_spread(s, tr, anchor), want)
