"""The paper's future work and the scaled solver: conventions pinned by hand.

Value maps, periodic paths, symmetric and fixed weights (Metropolis), exact derivatives,
and the scaled SLSQP form against the plain one.
"""

from __future__ import annotations

import tomllib

import numpy as np
import pytest
from conftest import CONFIGS_DIR
from hypothesis import given
from hypothesis import strategies as st
from reference_model import reference_evaluate

from pareto_rovers import DesignLayout, evaluate_designs, load_scenario, parse_scenario
from pareto_rovers.model.constraints import constraint_jacobian, constraint_names, row_sum_jacobian
from pareto_rovers.model.objectives import (
    area_gradient,
    bounding_area,
    consensus_error,
    consensus_error_gradient,
)
from pareto_rovers.model.repair import close_leader_path, repair_weights
from pareto_rovers.model.swarm import simulate, tangents
from pareto_rovers.model.value_map import read_value_map
from pareto_rovers.solvers._slsqp import slsqp_run
from pareto_rovers.solvers.fixed_weights import fixed_weight_matrix, fixed_weights_front
from pareto_rovers.solvers.rover_search import RoverSearchModel
from pareto_rovers.solvers.scalarize import make_scalar
from pareto_rovers.solvers.starts import make_starts
from pareto_rovers.solvers.streams import Stream

BASE = {"name": "f", "steps": 20, "target": [-3.0, 11.0], "min_spacing": 0.2, "max_spacing": 5.0}


def scenario(**changes):
    return parse_scenario({**BASE, **changes})


def designs(s, n=40, seed=0):
    return RoverSearchModel(s).random_starts(n, np.random.default_rng(seed))


# ---------------------------------------------------------------------------------------
# value maps
# ---------------------------------------------------------------------------------------


def test_a_value_map_of_ones_is_the_cell_count():
    plain = scenario()
    ones = scenario(value_map={"origin": [-30, -30], "cell_size": 1.0, "default": 1.0,
                               "values": [[1.0] * 60] * 60})  # fmt: skip
    X = designs(plain)
    a, b = evaluate_designs(plain, X), evaluate_designs(ones, X)
    np.testing.assert_array_equal(a.objectives.n_cells, b.objectives.cell_value)
    np.testing.assert_array_equal(a.f1, b.f1)


def test_value_map_sum_by_hand():
    # everyone goes straight up from the diamond for T = 2: positions (-1, 0..2), (0, -1..1),
    # (1, 0..2), (0, 1..3): cells x = -1: y 0, 1, 2; x = 0: y -1, 0, 1, 2, 3; x = 1: y 0, 1, 2
    s0 = parse_scenario({**BASE, "steps": 2, "target": [0.0, 3.0]})
    x = DesignLayout(s0).encode(np.full((3, 4), 0.25), np.zeros(2))
    assert evaluate_designs(s0, x).objectives.n_cells[0] == 11
    # a map over x in [-1, 1), y in [0, 2): north row first: y = 1 is [5, 7], y = 0 is [2, 3]
    vmap = {"origin": [-1.0, 0.0], "cell_size": 1.0, "default": 0.5, "values": [[5, 7], [2, 3]]}
    s = s0.replace(value_map=vmap)
    ob = evaluate_designs(s, x).objectives
    # inside: (-1,0)=2, (0,0)=3, (-1,1)=5, (0,1)=7; outside (default 0.5): the other 7 cells
    assert ob.cell_value[0] == 2 + 3 + 5 + 7 + 7 * 0.5
    assert ob.f1[0] == ob.area[0] * ob.cell_value[0]


def test_value_map_file_reads_north_first(tmp_path):
    path = tmp_path / "m.csv"
    path.write_text("# pareto_rovers value map\n# origin = -1, 0\n# cell_size = 1\n"
                    "# default = 0.5\n5, 7\n2, 3\n")  # fmt: skip
    vm = read_value_map(path, 1.0)
    assert vm.values == ((5.0, 7.0), (2.0, 3.0)) and vm.default == 0.5
    np.testing.assert_array_equal(vm.lookup(np.array([-1, 0, -1, 0, 5]), np.array([0, 0, 1, 1, 0])),
                                  [2.0, 3.0, 5.0, 7.0, 0.5])  # fmt: skip


def test_shipped_map_config_loads_and_round_trips():
    s = load_scenario(CONFIGS_DIR / "sim2_craters.toml")
    assert s.value_map is not None
    back = parse_scenario(tomllib.loads(s.to_toml()))
    assert back == s and back.to_toml() == s.to_toml()


# ---------------------------------------------------------------------------------------
# periodic paths
# ---------------------------------------------------------------------------------------


def test_a_periodic_path_with_period_t_is_the_free_path():
    free, per = scenario(), scenario(path="periodic", period=20)
    X = designs(free)
    a, b = evaluate_designs(free, X), evaluate_designs(per, X)
    for k in ("f1", "f2"):
        np.testing.assert_array_equal(getattr(a, k), getattr(b, k))
    np.testing.assert_array_equal(a.constraints.G, b.constraints.G)
    np.testing.assert_array_equal(close_leader_path(free, X), close_leader_path(per, X))


def test_a_periodic_pattern_repeats_by_hand():
    s = scenario(path="periodic", period=4)
    lay = DesignLayout(s)
    assert lay.n_headings == 4 and lay.n_var == 12 + 4
    assert lay.names[-4:] == ("heading_1", "heading_2", "heading_3", "heading_4")
    x = lay.encode(np.full((3, 4), 0.25), [0.1, 0.2, 0.3, 0.4])
    np.testing.assert_array_equal(lay.headings(x)[0], [0.1, 0.2, 0.3, 0.4] * 5)
    h = simulate(s, x).h[1:, s.leader, 0]
    np.testing.assert_array_equal(h, [0.1, 0.2, 0.3, 0.4] * 5)


def test_a_closed_periodic_path_ends_on_the_target():
    s = scenario(path="periodic", period=5)
    X = close_leader_path(s, designs(s))
    end = simulate(s, X).end(s.leader)
    assert np.abs(end - s.target_array).max() < 1e-12


# ---------------------------------------------------------------------------------------
# symmetric and fixed weights
# ---------------------------------------------------------------------------------------


@given(st.integers(0, 2**31 - 1))
def test_symmetric_weights_stay_symmetric_and_row_stochastic(seed):
    s = scenario(symmetric_weights=True, weight_min=0.05)
    lay = DesignLayout(s)
    assert lay.n_weights == 6  # 3 follower pairs + 3 leader edges, each once
    X = repair_weights(s, np.random.default_rng(seed).uniform(-1, 2, size=(5, lay.n_var)))
    W = lay.weights(X)
    np.testing.assert_array_equal(W[:, :, :3], W[:, :, :3].transpose(0, 2, 1))
    assert np.abs(W.sum(axis=2) - 1).max() <= 1e-15
    assert W.min() >= s.weight_min and W.max() <= s.weight_max  # the diagonals too
    assert evaluate_designs(s, X).constraints.G[:, -6:].max() <= 0  # diagonal rows


def test_metropolis_weights_match_the_formula_on_a_ring():
    # ring of 4 (leader 3): every agent has degree 2 undirected, so every edge weighs
    # 1 / (1 + 2) and every diagonal 1 - 2/3
    s = scenario(topology="ring")
    W = fixed_weight_matrix(s, "metropolis")
    third = 1.0 / 3.0
    np.testing.assert_allclose(
        W,
        [[1 - 2 * third, third, 0, third], [third, 1 - 2 * third, third, 0],
         [0, third, 1 - 2 * third, third]],
        atol=1e-15,
    )  # fmt: skip
    # a star (followers hear only the leader, degree 1; the leader degree 3): 1 / (1 + 3)
    star = fixed_weight_matrix(scenario(topology="star"), "metropolis")
    np.testing.assert_allclose(star, [[0.75, 0, 0, 0.25], [0, 0.75, 0, 0.25], [0, 0, 0.75, 0.25]])


@pytest.mark.slow
def test_fixed_weights_front_carries_the_fixed_matrix():
    s = load_scenario(CONFIGS_DIR / "sim2.toml")
    front = fixed_weights_front(
        s, seed=0, weights="paper", payoff_starts=1,
        hybrid={"pop_size": 12, "evaluations": 60, "weighted_sum": {"n_weights": 2, "starts": 1},
                "epsilon": {"n_points": 2, "starts": 1}},
    )  # fmt: skip
    assert len(front) > 0 and set(front.data["method"]) == {"fixed-weights"}
    W = DesignLayout(s).weights(front.X)
    np.testing.assert_array_equal(W, np.broadcast_to(fixed_weight_matrix(s, "paper"), W.shape))
    ev = evaluate_designs(s, front.X)
    assert ev.feasible.all()
    np.testing.assert_array_equal(ev.f1, front.f1)
    for x in front.X[:3]:
        assert reference_evaluate(s, list(x))["feasible"]


# ---------------------------------------------------------------------------------------
# exact derivatives
# ---------------------------------------------------------------------------------------


@pytest.mark.parametrize(
    "changes",
    [
        {},
        {"path": "periodic", "period": 5},
        {"symmetric_weights": True},
        {"topology": "ring"},
        {"spacing_norm": "axis"},
    ],  # fmt: skip
    ids=["free", "periodic", "symmetric", "ring", "axis"],
)
def test_tangents_match_central_differences(changes):
    s = scenario(**changes)
    x = designs(s, 1, seed=3)[0]
    tg = tangents(s, x)
    h = 1e-7
    E = np.eye(len(x))
    X = np.vstack([x + h * E, x - h * E])
    n = len(x)

    def fd(a):
        return (a[:n] - a[n:]) / (2 * h)

    tr = simulate(s, X)
    ev = evaluate_designs(s, X)
    np.testing.assert_allclose(area_gradient(tg), fd(bounding_area(tr)), rtol=1e-6, atol=1e-4)
    np.testing.assert_allclose(consensus_error_gradient(tg), fd(consensus_error(tr)), atol=1e-5)
    cols = np.arange(2, len(constraint_names(s)))  # the target rows sit on an abs kink here
    np.testing.assert_allclose(constraint_jacobian(s, tg, cols), fd(ev.constraints.G).T[2:],
                               atol=1e-5)  # fmt: skip
    np.testing.assert_allclose(row_sum_jacobian(s), fd(ev.constraints.H).T, atol=1e-6)


# ---------------------------------------------------------------------------------------
# the scaled SLSQP form on small cases
# ---------------------------------------------------------------------------------------


@pytest.mark.slow
@pytest.mark.parametrize("name", ["sim1", "sim2"])
def test_scaled_form_is_feasible_on_the_full_set_and_as_good(name):
    """Forced on the paper's small cases: every answer passes the full constraint set (and
    the plain-loop reference), and the best of four starts is as good as the plain form's
    best (within 2 % of the normalized scale)."""
    s = load_scenario(CONFIGS_DIR / f"{name}.toml")
    best = {}
    for scaled in (False, True):
        model = RoverSearchModel(s, scaled=scaled)
        x0 = make_starts(model, 1, 0, Stream.SOLVE)[0]
        f1 = float(model.exact(x0[None])[0][0])
        scalar = make_scalar("normalized", 0.5, (3.6 * f1, 0.0), (f1, 50.0), model.senses)
        runs = [slsqp_run(model, x, scalar) for x in make_starts(model, 4, 0, Stream.SOLVE)]
        for r in runs:
            ev = evaluate_designs(s, r.x)
            assert r.feasible == bool(ev.feasible[0])
            if scaled and r.feasible:
                assert reference_evaluate(s, list(r.x))["feasible"]
        best[scaled] = min(r.fun for r in runs if r.feasible)
    assert best[True] <= best[False] + 0.02


def test_the_value_map_is_drawn_under_the_paths_and_the_animation():
    import matplotlib.pyplot as plt

    from pareto_rovers.plots.animation import animation_data, render_animation
    from pareto_rovers.plots.paths import draw_value_map, path_data

    s = load_scenario(CONFIGS_DIR / "sim2_craters.toml")
    x = DesignLayout(s).lower + 0.0
    d = path_data(s, x)
    fig, ax = plt.subplots()
    draw_value_map(d, ax)
    assert len(ax.images) == 1 and ax.images[0].get_zorder() < 0  # under everything else
    plain = d._replace(value_map=None)
    fig2, ax2 = plt.subplots()
    draw_value_map(plain, ax2)
    assert not ax2.images
    plt.close(fig)
    plt.close(fig2)
    short = d._replace(positions=d.positions[:3])
    with_map = render_animation(animation_data(short))
    without = render_animation(animation_data(short._replace(value_map=None)))
    assert with_map[:6] == b"GIF89a" and with_map != without
