"""The weight repair: the capped-simplex projection against brute references, and in pymoo."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest
from pymoo.algorithms.moo.nsga2 import NSGA2
from pymoo.core.population import Population
from pymoo.optimize import minimize as pymoo_minimize
from scipy.optimize import brentq
from scipy.optimize import minimize as scipy_minimize

from pareto_rovers import (
    DesignLayout,
    RoverProblem,
    WeightRepair,
    evaluate_designs,
    load_scenario,
    parse_scenario,
    project_capped_simplex,
    repair_weights,
)

CONFIGS = Path(__file__).resolve().parent.parent / "configs"


def clip_sum(v, tau, lo, hi):
    return sum(min(max(x - tau, lo), hi) for x in v)


def bisection_projection(v, lo, hi):
    """Pure-Python projection: bisection on tau for sum(clip(v - tau, lo, hi)) = 1."""
    a, b = min(v) - hi, max(v) - lo  # g(a) = k hi >= 1 >= k lo = g(b)
    for _ in range(200):
        mid = 0.5 * (a + b)
        if clip_sum(v, mid, lo, hi) >= 1.0:
            a = mid
        else:
            b = mid
    tau = 0.5 * (a + b)
    return np.array([min(max(x - tau, lo), hi) for x in v])


def brentq_projection(v, lo, hi):
    """scipy's root finder on the same piecewise-linear function."""
    f = lambda tau: clip_sum(v, tau, lo, hi) - 1.0  # noqa: E731
    a, b = min(v) - hi, max(v) - lo
    if f(a) == 0:
        tau = a
    elif f(b) == 0:
        tau = b
    else:
        tau = brentq(f, a, b, xtol=1e-15, rtol=4 * np.finfo(float).eps, maxiter=500)
    return np.clip(np.asarray(v) - tau, lo, hi)


BOUNDS = [
    (4, 0.1, 1.0),  # the paper's rows (complete graph, m = 4)
    (3, 0.1, 1.0),  # ring / line rows
    (2, 0.1, 1.0),  # star rows
    (3, 0.0, 1.0),  # the plain simplex
    (5, 0.0, 0.5),
    (6, 0.1, 0.5),
    (2, 0.2, 0.8),
    (8, 0.05, 0.3),
]


@pytest.mark.parametrize(("k", "lo", "hi"), BOUNDS)
def test_projection_matches_bisection_and_brentq(k, lo, hi):
    rng = np.random.default_rng(k * 1000 + int(hi * 10))
    V = np.concatenate(
        [
            rng.uniform(lo, hi, (100, k)),  # what crossover/mutation produce
            rng.normal(0.0, 1.0, (100, k)),
            rng.normal(0.0, 50.0, (50, k)),
            np.round(rng.normal(0.0, 1.0, (50, k)), 1),  # ties and exact breakpoints
        ]
    )
    W = project_capped_simplex(V, lo, hi)
    assert W.shape == V.shape
    for v, w in zip(V, W, strict=True):
        np.testing.assert_allclose(w, bisection_projection(list(v), lo, hi), rtol=0, atol=1e-9)
        np.testing.assert_allclose(w, brentq_projection(list(v), lo, hi), rtol=0, atol=1e-9)
    np.testing.assert_allclose(W.sum(axis=1), 1.0, rtol=0, atol=1e-12)
    assert np.all(W >= lo - 1e-15) and np.all(W <= hi + 1e-15)


def test_projection_is_the_nearest_point_scipy():
    """On a few rows, no point scipy's SLSQP finds in the set is nearer than the projection."""
    rng = np.random.default_rng(11)
    k, lo, hi = 4, 0.1, 1.0
    for v in rng.normal(0.3, 1.0, (10, k)):
        w = project_capped_simplex(v[None], lo, hi)[0]
        res = scipy_minimize(
            lambda z, v=v: np.sum((z - v) ** 2),
            x0=np.full(k, 1.0 / k),
            jac=lambda z, v=v: 2 * (z - v),
            bounds=[(lo, hi)] * k,
            constraints=[{"type": "eq", "fun": lambda z: z.sum() - 1.0}],
            method="SLSQP",
            options={"ftol": 1e-14, "maxiter": 200},
        )
        assert res.success
        assert np.sum((w - v) ** 2) <= res.fun + 1e-10
        np.testing.assert_allclose(w, res.x, atol=1e-5)


def test_projection_hand_examples():
    # Already feasible: unchanged.
    np.testing.assert_allclose(
        project_capped_simplex(np.array([[0.25, 0.25, 0.25, 0.25]]), 0.1, 1.0), [[0.25] * 4]
    )
    # A uniform shift is removed: (1, 1, 1, 1) - 0.75 = 0.25 each.
    np.testing.assert_allclose(
        project_capped_simplex(np.array([[1.0, 1.0, 1.0, 1.0]]), 0.1, 1.0), [[0.25] * 4]
    )
    # (2, 0, 0, 0): the zeros clip at 0.1 (0 - tau < 0.1 for tau > -0.1), so
    # (2 - tau) + 3 * 0.1 = 1  =>  tau = 1.3, w = (0.7, 0.1, 0.1, 0.1).
    np.testing.assert_allclose(
        project_capped_simplex(np.array([[2.0, 0.0, 0.0, 0.0]]), 0.1, 1.0),
        [[0.7, 0.1, 0.1, 0.1]],
        atol=1e-15,
    )
    # Upper bound binds: (5, 5, 0) with hi = 0.45 -> (0.45, 0.45, 0.1).
    np.testing.assert_allclose(
        project_capped_simplex(np.array([[5.0, 5.0, 0.0]]), 0.0, 0.45),
        [[0.45, 0.45, 0.1]],
        atol=1e-15,
    )


@pytest.mark.parametrize(
    ("V", "lo", "hi"),
    [
        # A solution on a corner of the box: the residual spread must not add the rounding
        # residue to entries within rounding of a bound and push them past it.
        # k * hi == 1: the only feasible row is (1/3, 1/3, 1/3), not 1/3 + 5.6e-17.
        ([-1.0, -1.0, 0.0], 0.0, 1.0 / 3.0),
        # k * lo == 1 (0.2 * 5): one entry comes out 0.2 - 5.6e-17.
        ([-2.0, -2.0, 3.0, 0.0, 0.0], 0.2, 1.0),
        # a loose box, solution (0.1, 0.5, 0.1, ...) on a corner: 0.1 - 1.1e-16
        ([-2.0, 0.1, 0.5, -5.0, -5.0, -5.0], 0.1, 0.5),
    ],
)
def test_projection_stays_inside_the_bounds_on_corners(V, lo, hi):
    W = project_capped_simplex(np.array([V]), lo, hi)
    assert np.all(W >= lo), (W - lo).min()
    assert np.all(W <= hi), (W - hi).max()
    assert abs(W.sum() - 1.0) <= 1e-12


def test_repaired_design_keeps_its_bounds():
    """Scenario-level form of the corner bug: weight_max = 1/3 on a 3-agent complete graph."""
    s = parse_scenario(
        {
            "name": "third",
            "n_agents": 3,
            "steps": 2,
            "start": [[-1.0, 0.0], [1.0, 0.0], [0.0, 1.0]],
            "target": [0.0, 3.0],
            "min_spacing": 0.1,
            "max_spacing": 5.0,
            "weight_min": 0.0,
            "weight_max": 1.0 / 3.0,
        }
    )
    x = np.array([-1.0, -1.0, 0.0, 1 / 3, 1 / 3, 1 / 3, 0.0, 0.0])
    r = repair_weights(s, x)
    ev = evaluate_designs(s, r)
    assert np.all(ev.constraints.G <= 0)  # straight up to (0, 3): on target, well spaced
    assert ev.constraints.bounds_ok[0], r[:6] - 1 / 3
    assert ev.feasible[0]


@pytest.mark.parametrize(("k", "lo", "hi"), [(4, 0.3, 1.0), (4, 0.0, 0.2), (2, 0.6, 1.0)])
def test_projection_refuses_empty_sets(k, lo, hi):
    with pytest.raises(ValueError):
        project_capped_simplex(np.zeros((1, k)), lo, hi)


@pytest.mark.parametrize("config", ["sim1", "sim2"])
def test_repair_weights_on_random_designs(config):
    s = load_scenario(CONFIGS / f"{config}.toml")
    lay = DesignLayout(s)
    rng = np.random.default_rng(5)
    X = rng.uniform(lay.lower, lay.upper, (2000, lay.n_var))
    R = repair_weights(s, X)
    np.testing.assert_array_equal(R[:, 12:], X[:, 12:])
    for sl in lay.row_slices:
        np.testing.assert_allclose(R[:, sl].sum(axis=1), 1.0, rtol=0, atol=1e-12)
        assert np.all(R[:, sl] >= 0.1) and np.all(R[:, sl] <= 1.0)
    assert np.all(evaluate_designs(s, R).constraints.bounds_ok)
    # a single vector keeps its shape
    np.testing.assert_array_equal(repair_weights(s, X[3]), R[3])
    # and a repaired design is a fixed point
    np.testing.assert_allclose(repair_weights(s, R), R, rtol=0, atol=1e-12)


class CountingRepair(WeightRepair):
    calls = 0

    def _do(self, problem, X, **kwargs):
        CountingRepair.calls += 1
        return super()._do(problem, X, **kwargs)


def test_weight_repair_inside_nsga2():
    s = load_scenario(CONFIGS / "sim1.toml")
    problem = RoverProblem(s)
    CountingRepair.calls = 0
    algorithm = NSGA2(pop_size=20, repair=CountingRepair(s))
    res = pymoo_minimize(problem, algorithm, ("n_gen", 2), seed=1, verbose=False)
    assert CountingRepair.calls >= 2  # the initial sampling and the offspring
    assert res.algorithm.n_gen >= 2
    X = res.pop.get("X")
    assert X.shape == (20, 32)
    for sl in DesignLayout(s).row_slices:
        np.testing.assert_allclose(X[:, sl].sum(axis=1), 1.0, rtol=0, atol=1e-12)
        assert np.all(X[:, sl] >= 0.1) and np.all(X[:, sl] <= 1.0)
    H = res.pop.get("H")
    assert np.all(np.abs(H) <= 1e-12)
    # what pymoo stored is what the toolkit computes
    ev = evaluate_designs(s, X)
    np.testing.assert_array_equal(res.pop.get("F"), ev.F)


def test_weight_repair_do_on_a_population():
    s = load_scenario(CONFIGS / "sim2.toml")
    lay = DesignLayout(s)
    X = np.random.default_rng(2).uniform(lay.lower, lay.upper, (7, lay.n_var))
    pop = WeightRepair(s).do(RoverProblem(s), Population.new(X=X))
    Xr = pop.get("X")
    np.testing.assert_allclose(Xr, repair_weights(s, X), rtol=0, atol=0)
    for sl in lay.row_slices:
        np.testing.assert_allclose(Xr[:, sl].sum(axis=1), 1.0, rtol=0, atol=1e-12)
