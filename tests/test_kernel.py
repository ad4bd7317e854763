"""The compiled kernel against the numpy formulation of the model: the same bits."""

from __future__ import annotations

import math
import subprocess
import sys

import numpy as np
import numpy_model
import pytest
from conftest import cli_env
from hypothesis import given, settings
from hypothesis import strategies as st
from test_model_properties import CONFIGS, SCENARIOS, designs

from pareto_rovers import (
    DesignLayout,
    RoverProblem,
    load_scenario,
    parse_scenario,
    repair_weights,
    simulate,
)
from pareto_rovers.model.batch_values import batch_values, column_names, n_columns
from pareto_rovers.model.kernel import pairwise_sum
from pareto_rovers.model.swarm import tangents, trig

KERNEL_SCENARIOS = [
    *SCENARIOS,
    load_scenario(CONFIGS / "sim2.toml").replace(symmetric_weights=True),
    load_scenario(CONFIGS / "sim2_craters.toml"),
    load_scenario(CONFIGS / "sim2.toml").replace(path="periodic", period=5),
    load_scenario(CONFIGS / "swarm8.toml"),
    # cells of 1/64: the visited cells' bounding box is too large to mark, so they are sorted
    load_scenario(CONFIGS / "sim2.toml").replace(cell_size=2.0**-6),
]


@pytest.mark.parametrize("n", [*range(1, 300), 1000, 8191, 8192, 8193, 30_240, 100_001])
def test_pairwise_sum_adds_as_numpy_sums_a_row(n):
    rng = np.random.default_rng(n)
    a = rng.standard_normal(n) * 10.0 ** rng.uniform(-3, 3, n)
    assert pairwise_sum(a, 0, n) == np.stack([a, a]).sum(axis=1)[0]
    if n > 3:  # a run that starts inside the array
        assert pairwise_sum(a, 3, n - 3) == a[3:].sum()


@settings(max_examples=60, deadline=None)
@given(data=st.data(), k=st.integers(0, len(KERNEL_SCENARIOS) - 1))
def test_the_kernel_gives_the_numpy_models_bits(data, k):
    s = KERNEL_SCENARIOS[k]
    X = data.draw(designs(s, n=data.draw(st.integers(1, 6))))
    tr, ob, c = numpy_model.evaluate(s, X)
    kt = simulate(s, X)
    for name in ("h", "x", "y", "weights"):
        np.testing.assert_array_equal(getattr(kt, name), getattr(tr, name), err_msg=name)
    v = batch_values(s, X)
    for name in ("f1", "f2", "area", "n_cells", "cell_value"):
        np.testing.assert_array_equal(getattr(v, name), getattr(ob, name), err_msg=name)
    np.testing.assert_array_equal(v.G, c.G)
    np.testing.assert_array_equal(v.H, c.H)


def test_a_design_at_the_bounds_and_at_headings_zero():
    s = load_scenario(CONFIGS / "sim2.toml")
    lay = DesignLayout(s)
    X = repair_weights(s, np.stack([lay.lower, lay.upper, 0.5 * (lay.lower + lay.upper)]))
    tr, ob, c = numpy_model.evaluate(s, X)
    v = batch_values(s, X)
    np.testing.assert_array_equal(v.f1, ob.f1)
    np.testing.assert_array_equal(v.G, c.G)
    np.testing.assert_array_equal(simulate(s, X).x, tr.x)


@pytest.mark.parametrize("k", range(len(KERNEL_SCENARIOS)))
def test_aggregated_constraints_keep_feasibility_and_the_violation(k):
    s = KERNEL_SCENARIOS[k]
    lay = DesignLayout(s)
    rng = np.random.default_rng(k)
    X = repair_weights(s, rng.uniform(lay.lower, lay.upper, (40, lay.n_var)))
    full, agg = batch_values(s, X), batch_values(s, X, aggregate=True)
    names = column_names(s, True)
    assert agg.G.shape == (len(X), len(names)) == (len(X), n_columns(s, True))
    assert full.G.shape[1] == n_columns(s, False) == len(column_names(s, False))
    np.testing.assert_array_equal(agg.G[:, :2], full.G[:, :2])  # the target, as it is
    np.testing.assert_array_equal((agg.G <= 0).all(axis=1), (full.G <= 0).all(axis=1))
    pos = np.clip(full.G, 0, None)
    np.testing.assert_allclose(np.clip(agg.G, 0, None).sum(axis=1), pos.sum(axis=1), rtol=1e-12)
    n_diag = 2 * s.n_followers if s.symmetric_weights else 0
    if n_diag:
        np.testing.assert_array_equal(agg.G[:, -n_diag:], full.G[:, -n_diag:])
    families = names[2 : len(names) - n_diag]
    per = (full.G.shape[1] - 2 - n_diag) // len(families)
    for j in range(len(families)):  # each family: the sum of its positive parts, in order
        block = pos[:, 2 + j * per : 2 + (j + 1) * per].reshape(len(X), s.steps, -1)
        steps = np.ascontiguousarray(block).sum(axis=2)  # each step over the followers
        np.testing.assert_array_equal(agg.G[:, 2 + j], np.cumsum(steps, axis=1)[:, -1])


def _ring(m: int, steps: int, radius: float, max_spacing: float):
    """Followers on a circle round the leader, the target 0.8 T away (like configs/swarm16)."""
    turn = [2 * math.pi * i / (m - 1) for i in range(m - 1)]
    start = [[radius * math.sin(a), -radius * math.cos(a)] for a in turn]
    d = 0.8 * steps
    return parse_scenario(
        {
            "name": f"ring{m}", "n_agents": m, "steps": steps, "start": [*start, [0.0, 0.0]],
            "target": [d * math.sin(0.4), d * math.cos(0.4)], "min_spacing": 0.1,
            "max_spacing": max_spacing, "weight_min": 0.05, "topology": "ring",
        }
    )  # fmt: skip


def test_a_large_scenario_is_aggregated_by_default():
    s = _ring(32, 240, 3.0, 24.0)
    assert RoverProblem(s).aggregated and not RoverProblem(s, aggregate=False).aggregated
    assert RoverProblem(s).n_ieq_constr == 5
    assert not RoverProblem(load_scenario(CONFIGS / "swarm16.toml")).aggregated


def test_the_thread_count_does_not_change_a_bit(tmp_path):
    # the same batch on two threads (a process of its own: the suite's take one) and here
    s = load_scenario(CONFIGS / "swarm8.toml")
    lay = DesignLayout(s)
    X = repair_weights(s, np.random.default_rng(5).uniform(lay.lower, lay.upper, (33, lay.n_var)))
    np.save(tmp_path / "X.npy", X)
    code = (
        "import numba, numpy as np; from pareto_rovers import load_scenario; "
        "from pareto_rovers.model.batch_values import batch_values; "
        f"s = load_scenario({str(CONFIGS / 'swarm8.toml')!r}); "
        f"v = batch_values(s, np.load({str(tmp_path / 'X.npy')!r})); "
        "assert numba.get_num_threads() == 2; "
        f"np.savez({str(tmp_path / 'two.npz')!r}, G=v.G, f1=v.f1, f2=v.f2)"
    )
    env = {**cli_env(), "NUMBA_NUM_THREADS": "2"}
    subprocess.run([sys.executable, "-c", code], check=True, env=env, timeout=120)
    two = np.load(tmp_path / "two.npz")
    here = batch_values(s, X)
    for name in ("G", "f1", "f2"):
        np.testing.assert_array_equal(two[name], getattr(here, name))
    alone = batch_values(s, X[7])
    np.testing.assert_array_equal(alone.G[0], here.G[7])
    np.testing.assert_array_equal(alone.f1[0], here.f1[7])


def test_sincos_is_within_an_ulp_and_the_numpy_twin_gives_its_bits():
    rng = np.random.default_rng(0)
    h = np.concatenate(
        [
            rng.uniform(-3.5, 3.5, 200_000),
            [0.0, -0.0, np.pi, -np.pi, np.pi / 2, -np.pi / 2, np.pi / 4, 1e-300, 5e-324],
            np.nextafter(np.pi, [0.0, 4.0]),
            np.linspace(-np.pi, np.pi, 10_001),
            rng.uniform(-8e5, 8e5, 10_000),  # far beyond any heading a design has
            [2.0**19 * math.pi / 2, np.nextafter(2.0**19 * math.pi / 2, 1e6), 2e7, -1e300],
        ]
    )
    s, c = trig(h)
    ns, nc = numpy_model.sincos(h)
    np.testing.assert_array_equal(s, ns)
    np.testing.assert_array_equal(c, nc)
    exact_s, exact_c = np.sin(h.astype(np.longdouble)), np.cos(h.astype(np.longdouble))
    for got, want in ((s, exact_s), (c, exact_c)):
        ulp = np.spacing(np.abs(want.astype(float)))
        assert np.max(np.abs(got - want).astype(float) / ulp) < 1.0
    assert trig(np.array([0.0]))[1][0] == 1.0 and trig(np.array([0.0]))[0][0] == 0.0


@pytest.mark.parametrize("k", range(len(KERNEL_SCENARIOS)))
def test_the_compiled_tangents_are_the_numpy_formulations_to_1e_12(k):
    s = KERNEL_SCENARIOS[k]
    lay = DesignLayout(s)
    x = repair_weights(s, np.random.default_rng(k).uniform(lay.lower, lay.upper, lay.n_var))
    tg = tangents(s, x)
    for got, want in zip((tg.dh, tg.dx, tg.dy), numpy_model.tangents(s, x), strict=True):
        scale = max(1.0, float(np.abs(want).max()))
        np.testing.assert_allclose(got, want, rtol=0, atol=1e-12 * scale)
