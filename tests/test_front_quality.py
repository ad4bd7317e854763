"""What decides front quality: smooth path closing, epsilon walking down from the f1 optimum,
and the best-known front tooling of benchmarks/."""

from __future__ import annotations

import sys
from pathlib import Path

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from pareto_rovers import load_scenario, parse_scenario, simulate
from pareto_rovers.model.repair import RoverRepair, bend_leader_path, close_leader_path
from pareto_rovers.solvers import RoverSearchModel, epsilon_constraint_front
from pareto_rovers.solvers.epsilon import _meeting_the_bound
from pareto_rovers.solvers.evolutionary import _pymoo_problem
from pareto_rovers.solvers.warm_start import Candidate

ROOT = Path(__file__).resolve().parents[1]
SIM1 = load_scenario(ROOT / "configs" / "sim1.toml")


def _wandering(s, n, seed, scale=0.2):
    rng = np.random.default_rng(seed)
    k = s.steps
    W = np.full((n, 12), 0.25)
    return np.c_[W, np.cumsum(scale * rng.standard_normal((n, k)), axis=1)]


def _end(s, x):
    return simulate(s, x).positions[0, -1, s.leader]


@settings(max_examples=30, deadline=None)
@given(seed=st.integers(0, 2**31), scale=st.floats(0.01, 0.6))
def test_smooth_closing_ends_on_the_target(seed, scale):
    X = _wandering(SIM1, 4, seed, scale)
    Y = close_leader_path(SIM1, X, smooth=True)
    for y in Y:
        np.testing.assert_allclose(_end(SIM1, y), SIM1.target_array, atol=1e-9)
    # weights untouched
    np.testing.assert_array_equal(Y[:, :12], X[:, :12])


def test_smooth_closing_keeps_a_smooth_path_smooth():
    """The largest turn between steps stays near the path's own, unlike the plain closing."""
    X = _wandering(SIM1, 50, 0, 0.1)
    own = np.abs(np.diff(X[:, 12:], axis=1)).max(axis=1)
    smooth = np.abs(np.diff(close_leader_path(SIM1, X, smooth=True)[:, 12:], axis=1)).max(1)
    plain = np.abs(np.diff(close_leader_path(SIM1, X)[:, 12:], axis=1)).max(axis=1)
    assert np.median(smooth) < 2 * np.median(own)
    assert np.median(plain) > 5 * np.median(smooth)


def test_bend_is_a_rotation_plus_a_uniform_bend():
    """Hand check: the change of the headings is affine in t (c0 + c1 (t/(k-1) - 1/2))."""
    X = _wandering(SIM1, 3, 1)
    d = bend_leader_path(SIM1, X)[:, 12:] - X[:, 12:]
    second = np.diff(d, n=2, axis=1)
    np.testing.assert_allclose(second, 0.0, atol=1e-12)


def test_smooth_closing_leaves_paths_on_target_alone():
    X = close_leader_path(SIM1, _wandering(SIM1, 5, 2), smooth=True)
    np.testing.assert_allclose(close_leader_path(SIM1, X, smooth=True), X, atol=1e-12)


def test_smooth_closing_of_a_periodic_path_reaches_the_target():
    s = parse_scenario(
        {
            "name": "p",
            "steps": 20,
            "path": "periodic",
            "period": 5,
            "target": [4.0, 14.0],
            "min_spacing": 0.1,
            "max_spacing": 5.0,
        }
    )
    rng = np.random.default_rng(3)
    x = np.r_[np.full(12, 0.25), np.cumsum(0.3 * rng.standard_normal(5))]
    y = close_leader_path(s, x, smooth=True)
    np.testing.assert_allclose(_end(s, y), s.target_array, atol=1e-9)


def test_evolutionary_repair_closes_smoothly():
    _, repair = _pymoo_problem(RoverSearchModel(SIM1), SIM1)
    assert isinstance(repair, RoverRepair) and repair.smooth


def test_epsilon_warm_start_meets_its_bound():
    """Of the feasible candidates meeting f1 >= eps, the one with the best f2 (minimized)."""
    a, b, c, d = (np.full(2, v) for v in (1.0, 2.0, 3.0, 4.0))
    cands = [
        Candidate(a, np.array([-100.0, 9.0]), True),  # f1 100, f2 9
        Candidate(b, np.array([-80.0, 5.0]), True),  # f1 80, f2 5
        Candidate(c, np.array([-90.0, 1.0]), False),  # infeasible
        Candidate(d, np.array([-60.0, 2.0]), True),  # f1 60: misses 70
    ]
    # f1 maximized: F1 = -f1, the bound f1 >= 70 is F1 <= -70
    np.testing.assert_array_equal(_meeting_the_bound(cands, -70.0, None), b)
    np.testing.assert_array_equal(_meeting_the_bound(cands, -95.0, None), a)
    prev = np.zeros(2)
    assert _meeting_the_bound(cands, -200.0, prev) is prev


def test_epsilon_bounds_go_coarse_to_fine_over_the_payoff_range():
    s = parse_scenario(
        {"name": "small", "steps": 8, "target": [2.0, 6.0], "min_spacing": 0.1, "max_spacing": 3.0}
    )
    front = epsilon_constraint_front(s, seed=0, n_points=5, starts=1, payoff_starts=1)
    eps = front.meta["eps"]
    p = front.meta["payoff"]
    grid = np.linspace(p["ideal"][0], p["nadir"][0], 5)  # from the area optimum down
    # by hand: the middle, the middles of the two halves, then the two ends
    assert eps == [grid[2], grid[1], grid[3], grid[0], grid[4]]
    assert len(front) >= 2


def test_best_known_tools_score_a_front(tmp_path, monkeypatch):
    """bench_fronts' convex hull: supported points of a front with a dent."""
    sys.path.insert(0, str(ROOT / "benchmarks"))
    try:
        from bench_fronts import ceiling, supported
    finally:
        sys.path.remove(str(ROOT / "benchmarks"))
    F = np.array([[0.0, 1.0], [0.4, 0.7], [0.5, 0.4], [1.0, 0.0]])  # (0.4, 0.7) is in a dent
    H = supported(F)
    assert [tuple(p) for p in H] == [(0.0, 1.0), (0.5, 0.4), (1.0, 0.0)]
    # the ceiling at a front's reach: the best-known points with f1 held at its best f1;
    # reach 0.5: (0.5, 0.4) and (1, 0) count on the unit box, reference 1.1: 0.6 * 0.7 +
    # 0.1 * 0.4; reach 0.3: (0, 1) held at (0.3, 1) adds its strip, 0.8 * 0.1 + 0.6 * 0.6 +
    # 0.1 * 0.4
    front = np.array([[0.5, 0.6], [0.9, 0.2]])
    assert ceiling(H, front, (0.0, 0.0), (1.0, 1.0)) == pytest.approx(0.46)
    assert ceiling(H, front - [0.2, 0.0], (0.0, 0.0), (1.0, 1.0)) == pytest.approx(0.48)
    assert ceiling(H, front[:0], (0.0, 0.0), (1.0, 1.0)) == 0.0


def test_path_blend_keeps_paths_whole():
    """Each child's path is a * p1 + (1 - a) * p2 (one a per mating), clipped to the bounds."""
    from pareto_rovers.model.problem import RoverProblem
    from pareto_rovers.solvers.operators import BLEND_RANGE, PathBlend

    problem = RoverProblem(SIM1)
    rng = np.random.default_rng(5)
    P = close_leader_path(SIM1, _wandering(SIM1, 8, 4, 0.1), smooth=True)
    X = np.stack([P[:4], P[4:]])  # (2 parents, 4 matings, n_var)
    Y = PathBlend(12)._do(problem, X, random_state=rng)
    assert Y.shape == X.shape
    for k in range(4):
        p1, p2, c1, c2 = X[0, k, 12:], X[1, k, 12:], Y[0, k, 12:], Y[1, k, 12:]
        a = np.linalg.lstsq((p1 - p2)[:, None], c1 - p2, rcond=None)[0][0]
        np.testing.assert_allclose(c1, a * p1 + (1 - a) * p2, atol=1e-12)
        np.testing.assert_allclose(c2, (1 - a) * p1 + a * p2, atol=1e-12)
        assert BLEND_RANGE[0] <= a <= BLEND_RANGE[1]
    assert np.all(Y[..., :12] >= problem.xl[:12]) and np.all(Y[..., :12] <= problem.xu[:12])
    same = PathBlend(12)._do(problem, np.stack([P[:2], P[:2]]), random_state=rng)
    np.testing.assert_allclose(same[:, :, 12:], np.stack([P[:2, 12:]] * 2), atol=1e-12)


def test_rover_runs_use_path_blend():
    from pareto_rovers.solvers.evolutionary import _crossover
    from pareto_rovers.solvers.operators import PathBlend

    assert isinstance(_crossover(RoverSearchModel(SIM1)), PathBlend)


def test_scaled_refinement_budget_only_in_the_scaled_form(monkeypatch):
    """The payoff's refinements get SCALED_REFINEMENT in the scaled form, nothing otherwise."""
    import pareto_rovers.solvers.payoff as P

    seen = []
    real = P.slsqp_run

    def spy(*args, **kwargs):
        seen.append({k: kwargs[k] for k in ("options", "max_rounds") if k in kwargs})
        return real(*args, **kwargs)

    monkeypatch.setattr(P, "slsqp_run", spy)
    small = parse_scenario(
        {"name": "small", "steps": 6, "target": [1.0, 5.0], "min_spacing": 0.1, "max_spacing": 3.0}
    )
    P.payoff_table(RoverSearchModel(small, scaled=False), starts=1, seed=0)
    assert seen == [{}, {}]
    seen.clear()
    P.payoff_table(RoverSearchModel(small, scaled=True), starts=1, seed=0)
    assert seen == [P.SCALED_REFINEMENT, P.SCALED_REFINEMENT]
