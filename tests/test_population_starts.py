"""Where an evolutionary run starts: random starts, pulled leader-ward on multi-hop topologies."""

from __future__ import annotations

import numpy as np
import pytest
from conftest import CONFIGS_DIR

from pareto_rovers import load_scenario
from pareto_rovers.model.problem import evaluate_designs
from pareto_rovers.model.topology import leader_hops, leader_ward_weights, neighbour_matrix
from pareto_rovers.solvers.search_models import search_model


def test_hops_and_leader_ward_weights_on_a_ring_by_hand():
    nb = neighbour_matrix("ring", 6)  # followers 0-4, leader 5; i hears i-1 and i+1
    np.testing.assert_array_equal(leader_hops(nb), [1, 2, 3, 2, 1, 0])
    W = leader_ward_weights(nb)
    want = np.zeros((5, 6))
    want[0, 5] = want[4, 5] = 1.0  # they hear the leader
    want[1, 0] = 1.0  # one hop nearer: follower 0
    want[2, 1] = want[2, 3] = 0.5  # both neighbours are two hops away
    want[3, 4] = 1.0
    np.testing.assert_array_equal(W, want)


def test_a_line_passes_the_heading_down_the_chain():
    nb = neighbour_matrix("line", 4)  # 0 - 1 - 2 - 3 (leader)
    np.testing.assert_array_equal(leader_hops(nb), [3, 2, 1, 0])
    np.testing.assert_array_equal(
        leader_ward_weights(nb), [[0, 1, 0, 0], [0, 0, 1, 0], [0, 0, 0, 1]]
    )


@pytest.mark.parametrize("topology", ["complete", "star"])
def test_where_every_follower_hears_the_leader_there_is_no_pull(topology):
    assert leader_ward_weights(neighbour_matrix(topology, 5)) is None


def test_on_the_complete_graph_the_population_is_the_random_starts():
    model = search_model(load_scenario(CONFIGS_DIR / "sim2.toml"))
    a = model.population_starts(30, np.random.default_rng(4))
    b = model.random_starts(30, np.random.default_rng(4))
    np.testing.assert_array_equal(a, b)


def test_on_a_16_rover_ring_the_pulled_starts_keep_their_spacing():
    s = load_scenario(CONFIGS_DIR / "swarm16.toml")
    model = search_model(s)
    plain = model.random_starts(50, np.random.default_rng(0))
    pulled = model.population_starts(50, np.random.default_rng(0))
    assert not evaluate_designs(s, plain, margin=False).feasible.any()
    ok = evaluate_designs(s, pulled, margin=False)
    assert ok.feasible.sum() >= 5  # 14 of 50 on this seed
    assert np.abs(ok.constraints.H).max() <= 1e-12  # rows sum to one
    W = model.layout.weights(pulled)
    assert np.all((W >= s.weight_min - 1e-12) | (W == 0))
    # follower 7 (eight hops from the leader) leans on a neighbour nearer the leader
    assert np.all(W[:, 7, 6] + W[:, 7, 8] > W[:, 7, 7])
    np.testing.assert_array_equal(model.layout.headings(pulled), model.layout.headings(plain))
