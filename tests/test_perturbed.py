"""The perturbed mission: nominal bits, stochastic rows, lost rovers, reproducible trials."""

from __future__ import annotations

import concurrent.futures

import numpy as np
import pytest
from conftest import CONFIGS_DIR
from hypothesis import given, settings
from hypothesis import strategies as st

from pareto_rovers import load_scenario
from pareto_rovers.model.design import DesignLayout
from pareto_rovers.model.perturbation import Perturbation, PerturbationError
from pareto_rovers.model.perturbed import (
    drop_down_edges,
    simulate_trials,
    trial_rng,
)
from pareto_rovers.model.swarm import simulate
from pareto_rovers.solvers.search_models import search_model


@pytest.fixture(scope="module")
def ring8():
    return load_scenario(CONFIGS_DIR / "swarm8.toml")


def designs(scenario, n, seed=0):
    return search_model(scenario).random_starts(n, np.random.default_rng(seed))


def column(trials, d, k):
    """Design ``d`` in trial ``k`` of a Trials batch: its (h, x, y)."""
    c = d * trials.trials + k
    tr = trials.trajectory
    return tr.h[:, :, c], tr.x[:, :, c], tr.y[:, :, c]


# -- nothing perturbed: the nominal model, bit for bit --------------------------------------


@pytest.mark.parametrize("n_trials", [3, 300])  # both of simulate's integration branches
@pytest.mark.parametrize("name", ["sim2", "ring8"])
def test_nothing_perturbed_is_the_nominal_trajectory_bit_for_bit(request, name, n_trials):
    scenario = request.getfixturevalue(name)
    X = designs(scenario, 2)
    nominal = simulate(scenario, X)
    trials = simulate_trials(scenario, X, Perturbation(), trials=n_trials, seed=7)
    for d in range(2):
        for k in (0, n_trials - 1):
            h, x, y = column(trials, d, k)
            np.testing.assert_array_equal(h, nominal.h[:, :, d])
            np.testing.assert_array_equal(x, nominal.x[:, :, d])
            np.testing.assert_array_equal(y, nominal.y[:, :, d])
    assert (trials.stop == scenario.steps).all()


# -- conventions by hand -------------------------------------------------------------------


def test_heading_noise_is_added_to_every_executed_heading(sim2):
    x = designs(sim2, 1)[0]
    sigma, seed = 0.05, 3
    trials = simulate_trials(sim2, x, Perturbation(heading_noise=sigma), trials=2, seed=seed)
    T, m = sim2.steps, sim2.n_agents
    eps = trial_rng(seed, 1, 0).standard_normal((T, m)) * sigma  # trial 1's noise stream
    h, px, py = column(trials, 0, 1)
    W = DesignLayout(sim2).weights(x[None])[0]  # (f, m)
    lead = DesignLayout(sim2).headings(x[None])[0]
    # step 1: every heading starts at 0, so each follower's command is 0, the leader's its own
    np.testing.assert_allclose(h[1, :-1], eps[0, :-1], rtol=0, atol=1e-15)
    np.testing.assert_allclose(h[1, -1], lead[0] + eps[0, -1], rtol=0, atol=1e-15)
    # step 2: a follower averages what its neighbours executed at step 1, then its own noise
    np.testing.assert_allclose(h[2, :-1], W @ h[1] + eps[1, :-1], rtol=0, atol=1e-12)
    # the positions integrate the executed headings
    a = sim2.step_length
    np.testing.assert_allclose(px[1], sim2.start_array[:, 0] + a * np.sin(h[1]), atol=1e-12)
    np.testing.assert_allclose(py[1], sim2.start_array[:, 1] + a * np.cos(h[1]), atol=1e-12)


def test_every_link_down_leaves_each_follower_on_its_own_heading(sim2):
    X = designs(sim2, 2)
    trials = simulate_trials(sim2, X, Perturbation(link_loss=1.0), trials=2, seed=0)
    h = trials.trajectory.h
    assert (h[:, :-1] == 0).all()  # they start at heading 0 and hear nobody else
    np.testing.assert_array_equal(h[:, -1], simulate(sim2, np.repeat(X, 2, axis=0)).h[:, -1])


def test_a_lost_rover_never_moves_again_and_nobody_hears_it(ring8):
    X = designs(ring8, 2)
    K = 3
    p = Perturbation(rover_loss=K)
    trials = simulate_trials(ring8, X, p, trials=40, seed=1)
    T, m = ring8.steps, ring8.n_agents
    tr = trials.trajectory
    assert ((trials.stop < T).sum(axis=1) == K).all()  # K rovers lost in every trial
    assert (trials.stop[:, -1] == T).all()  # never the leader
    for k in range(trials.trials):
        for r in np.flatnonzero(trials.stop[k] < T):
            s = trials.stop[k, r]
            for d in range(2):
                c = d * trials.trials + k
                assert (tr.x[s:, r, c] == tr.x[s, r, c]).all()
                assert (tr.y[s:, r, c] == tr.y[s, r, c]).all()
                assert (tr.h[s:, r, c] == tr.h[s, r, c]).all()
    # with leader_can_fail the leader may be among them
    both = simulate_trials(ring8, X, Perturbation(rover_loss=m - 1, leader_can_fail=True),
                           trials=30, seed=2)  # fmt: skip
    assert (both.stop[:, -1] < T).any()


def test_nobody_hears_a_lost_rover(sim2):
    # a lost follower on the complete graph: another follower's heading from its stop on is
    # what the same trial gives with that rover's weight on the other's own heading
    X = designs(sim2, 1)
    trials = simulate_trials(sim2, X, Perturbation(rover_loss=1), trials=20, seed=4)
    k = int(np.argmax(trials.stop.min(axis=1) < sim2.steps - 5))
    r = int(np.argmin(trials.stop[k]))
    s = int(trials.stop[k, r])
    h = trials.trajectory.h[:, :, k]
    W = DesignLayout(sim2).weights(X)[0].copy()
    for i in range(sim2.n_followers):
        if i == r:
            continue
        w = W[i].copy()
        w[i] += w[r]
        w[r] = 0.0
        np.testing.assert_allclose(h[s + 1 :, i], (h[s:-1] @ w), atol=1e-12)


# -- invariants ----------------------------------------------------------------------------


@settings(max_examples=60, deadline=None)
@given(
    seed=st.integers(0, 2**31 - 1),
    D=st.integers(2, 6),
    f=st.integers(1, 6),
    n=st.integers(1, 5),
    p=st.floats(0.0, 1.0),
)
def test_rows_stay_stochastic_under_any_loss_pattern(seed, D, f, n, p):
    rng = np.random.default_rng(seed)
    w = rng.random((D, f, n))
    w /= w.sum(axis=0, keepdims=True)
    own = np.zeros((D, f), bool)
    own[rng.integers(0, D, size=f), np.arange(f)] = True
    up = rng.random((D, f, n)) >= p
    wt = drop_down_edges(w, up, own)
    np.testing.assert_allclose(wt.sum(axis=0), 1.0, rtol=0, atol=1e-12)
    assert (wt >= 0).all()
    down = ~up & ~own[:, :, None]
    assert (wt[down] == 0).all()
    keep = up & ~own[:, :, None]
    np.testing.assert_array_equal(wt[keep], w[keep])


def test_the_same_seed_gives_the_same_trials_in_any_chunk_and_batch(ring8):
    X = designs(ring8, 3)
    p = Perturbation(heading_noise=0.02, link_loss=0.2, rover_loss=2)
    whole = simulate_trials(ring8, X, p, trials=10, seed=5)
    first = simulate_trials(ring8, X, p, trials=4, seed=5)
    rest = simulate_trials(ring8, X, p, trials=6, seed=5, first_trial=4)
    alone = simulate_trials(ring8, X[1], p, trials=10, seed=5)
    np.testing.assert_array_equal(whole.stop, np.vstack([first.stop, rest.stop]))
    for k in range(10):
        for got, want in zip(
            column(first, 2, k) if k < 4 else column(rest, 2, k - 4),
            column(whole, 2, k),
            strict=True,
        ):
            np.testing.assert_array_equal(got, want)
        for got, want in zip(column(alone, 0, k), column(whole, 1, k), strict=True):
            np.testing.assert_array_equal(got, want)
    other = simulate_trials(ring8, X, p, trials=10, seed=6)
    assert not np.array_equal(other.trajectory.x, whole.trajectory.x)


def _run_in_worker(args):
    scenario, X, p = args
    return simulate_trials(scenario, X, p, trials=5, seed=9).trajectory.x


def test_the_same_seed_gives_the_same_trials_in_another_process(sim2):
    X = designs(sim2, 2)
    p = Perturbation(heading_noise=0.1, link_loss=0.3, rover_loss=1)
    with concurrent.futures.ProcessPoolExecutor(1) as pool:
        there = pool.submit(_run_in_worker, (sim2, X, p)).result()
    np.testing.assert_array_equal(there, _run_in_worker((sim2, X, p)))


# -- bad values ----------------------------------------------------------------------------


@pytest.mark.parametrize(
    ("kwargs", "key"),
    [
        ({"heading_noise": -0.1}, "heading_noise"),
        ({"heading_noise": float("nan")}, "heading_noise"),
        ({"heading_noise": "0.1"}, "heading_noise"),
        ({"link_loss": 1.5}, "link_loss"),
        ({"link_loss": -0.01}, "link_loss"),
        ({"rover_loss": -1}, "rover_loss"),
        ({"rover_loss": 1.5}, "rover_loss"),
        ({"rover_loss": True}, "rover_loss"),
        ({"leader_can_fail": 1}, "leader_can_fail"),
    ],
)
def test_bad_perturbations_are_refused_naming_the_key(kwargs, key):
    with pytest.raises(PerturbationError) as e:
        Perturbation(**kwargs)
    assert e.value.key == key


def test_too_many_lost_rovers_are_refused(sim2):
    X = designs(sim2, 1)
    m = sim2.n_agents
    for p in (Perturbation(rover_loss=m), Perturbation(rover_loss=m, leader_can_fail=True)):
        with pytest.raises(PerturbationError) as e:
            simulate_trials(sim2, X, p, trials=1)
        assert e.value.key == "rover_loss"
    every = simulate_trials(sim2, X, Perturbation(rover_loss=m - 1), trials=3)  # every follower
    assert (every.stop[:, :-1] < sim2.steps).all() and (every.stop[:, -1] == sim2.steps).all()
    with pytest.raises(PerturbationError) as e:
        simulate_trials(sim2, X, Perturbation(), trials=0)
    assert e.value.key == "trials"
