"""Weighted-sum and epsilon-constraint SLSQP: feasibility, endpoints, determinism, fronts."""

import numpy as np
import pytest
from pymoo.core.problem import Problem
from pymoo.problems import get_problem
from reference_model import reference_evaluate

from pareto_rovers import DesignLayout, evaluate_designs
from pareto_rovers.front import KEY_COLUMNS, nondominated_mask
from pareto_rovers.solvers import (
    epsilon_constraint_front,
    payoff_table,
    solve_weighted_sum,
    weighted_sum_front,
)
from pareto_rovers.solvers._slsqp import BatchedProblem, slsqp_run
from pareto_rovers.solvers.rover_search import RoverSearchModel
from pareto_rovers.solvers.search import PymooSearchModel
from pareto_rovers.solvers.starts import make_starts
from pareto_rovers.solvers.streams import Stream


@pytest.fixture(scope="module")
def payoff1(sim1):
    return payoff_table(sim1, starts=2, seed=0)


def assert_exactly_feasible(scenario, x):
    """The toolkit's rule, the issue's tighter solver tolerances, and the plain reference."""
    ev = evaluate_designs(scenario, x)
    assert ev.feasible[0]
    end = ev.trajectory.end(scenario.leader)[0]
    assert np.all(np.abs(end - scenario.target_array) <= 1e-6)
    W = DesignLayout(scenario).weights(x)[0]
    assert np.all(np.abs(W.sum(axis=1) - 1.0) <= 1e-9)
    ref = reference_evaluate(scenario, list(x))
    assert ref["feasible"], [c for c in ref["checks"] if not c[1]][:3]


def test_initial_guess_is_the_dithered_paper_guess(sim1):
    model = RoverSearchModel(sim1)
    x0 = make_starts(model, 3, seed=5, purpose=Stream.SOLVE)[0]
    layout = DesignLayout(sim1)
    np.testing.assert_allclose(layout.weights(x0)[0], np.full((3, 4), 0.25))
    h = layout.headings(x0)[0]
    assert np.all(h != 0.0) and np.max(np.abs(h)) < 0.1  # dithered, not exactly 0


@pytest.mark.slow
def test_payoff_table(sim1, payoff1):
    p = payoff1
    assert p.feasible == (True, True)
    assert p.ideal[0] >= p.nadir[0]  # more area at the f1 optimum
    assert p.ideal[1] <= p.nadir[1]  # less disagreement at the f2 optimum
    for x in (p.x_f1, p.x_f2):
        assert_exactly_feasible(sim1, x)
    f1, f2, _ = RoverSearchModel(sim1).exact(np.vstack([p.x_f1, p.x_f2]))
    assert (f1[0], f2[1]) == p.ideal
    assert (f1[1], f2[0]) == p.nadir


def test_solve_is_feasible_exact_and_reports_its_fields(sim1, payoff1):
    res = solve_weighted_sum(sim1, payoff=payoff1, starts=2, seed=0)
    assert res.success and res.feasible
    assert_exactly_feasible(sim1, res.x)
    ev = evaluate_designs(sim1, res.x)
    assert res.f1 == ev.f1[0] and res.f2 == ev.f2[0]  # exact objectives, not a surrogate's
    for key in ("fun", "message", "nit", "nfev", "seconds", "ideal", "nadir", "headings"):
        assert key in res
    assert res.weights.shape == (3, 4) and res.headings.shape == (20,)
    assert res.a1 == sim1.a1
    assert res.nfev > res.nit > 0
    assert res.target_error <= 1e-6 and res.spacing_slack >= 0


def test_same_seed_same_result_other_seed_other_result(sim1, payoff1):
    a = solve_weighted_sum(sim1, 0.5, payoff=payoff1, starts=2, seed=3)
    b = solve_weighted_sum(sim1, 0.5, payoff=payoff1, starts=2, seed=3)
    c = solve_weighted_sum(sim1, 0.5, payoff=payoff1, starts=2, seed=4)
    assert np.array_equal(a.x, b.x) and a.f1 == b.f1 and a.f2 == b.f2
    assert not np.array_equal(a.x, c.x)


def test_endpoints_reproduce_the_payoff_table(sim1, payoff1):
    p = payoff1
    hi = solve_weighted_sum(sim1, 1.0, payoff=p, x0=p.x_f1, starts=1)
    lo = solve_weighted_sum(sim1, 0.0, payoff=p, x0=p.x_f2, starts=1)
    assert hi.feasible and lo.feasible
    assert hi.f1 >= 0.99 * p.ideal[0]
    assert lo.f2 <= p.ideal[1] * (1 + 1e-3) + 1e-9


def test_paper_scalarization_solves(sim1, payoff1):
    res = solve_weighted_sum(sim1, payoff=payoff1, starts=1, scalarization="paper")
    assert res.feasible and res.scalarization == "paper"
    f1, f2 = res.f1, res.f2
    expected = 0.5 * payoff1.ideal[0] / f1 + 0.5 * abs(f2 - payoff1.ideal[1]) / payoff1.ideal[1]
    assert res.fun == pytest.approx(expected)


@pytest.mark.slow
def test_rover_fronts_are_feasible_and_nondominated(sim1, payoff1):
    for front in (
        weighted_sum_front(sim1, n_weights=3, starts=1, payoff=payoff1),
        epsilon_constraint_front(sim1, n_points=3, starts=1, payoff=payoff1),
    ):
        assert len(front) >= 2
        assert front.data["feasible"].all()
        assert nondominated_mask(front.F).all()
        assert list(front.data.columns[:6]) == list(KEY_COLUMNS)
        assert front.design_columns == list(DesignLayout(sim1).names)
        for x in front.X:
            assert_exactly_feasible(sim1, x)
        ev = evaluate_designs(sim1, front.X)
        np.testing.assert_array_equal(ev.f1, front.f1)
        np.testing.assert_array_equal(ev.f2, front.f2)
        assert front.meta["payoff"]["ideal"] == list(payoff1.ideal)


def test_generic_fronts_on_zdt1_lie_on_the_analytic_front():
    problem = get_problem("zdt1", n_var=5)
    for front in (
        weighted_sum_front(problem, n_weights=5, starts=2),
        epsilon_constraint_front(problem, n_points=5, starts=2),
    ):
        assert len(front) >= 4
        assert front.senses == ("min", "min")
        assert front.design_columns == [f"x_{k}" for k in range(5)]
        np.testing.assert_allclose(front.f2, 1 - np.sqrt(front.f1), atol=2e-3)


class Quadratic(Problem):
    """f1 = sum (x - 1)^2, f2 = sum x^2 + x0 x1 on [-2, 2]^2 (smooth, analytic gradients)."""

    def __init__(self):
        super().__init__(n_var=2, n_obj=2, xl=-2.0, xu=2.0)

    def _evaluate(self, x, out, *args, **kwargs):
        out["F"] = np.column_stack(
            [((x - 1) ** 2).sum(axis=1), (x**2).sum(axis=1) + x[:, 0] * x[:, 1]]
        )


def test_batched_finite_differences_match_analytic_gradient():
    model = PymooSearchModel(Quadratic())
    bp = BatchedProblem(model, lambda F: 0.3 * F[:, 0] + 0.7 * F[:, 1])
    x = np.array([0.4, -1.1])
    g_expected = 0.3 * 2 * (x - 1) + 0.7 * np.array([2 * x[0] + x[1], 2 * x[1] + x[0]])
    np.testing.assert_allclose(bp.grad(x), g_expected, atol=1e-6)
    assert bp.n_batches == 1 and bp.n_designs == 3  # one batch: base + 2 perturbed
    bp.fun(x)
    assert bp.n_batches == 1  # value at the same point comes from the cache


def test_generic_solve_finds_the_analytic_optimum():
    model = PymooSearchModel(Quadratic())
    res = slsqp_run(model, np.array([-1.5, 1.5]), lambda F: F[:, 0])
    np.testing.assert_allclose(res.x, [1.0, 1.0], atol=1e-5)
    assert res.rounds == 1  # no anchor: one round


def test_rover_cell_count_continuation_rounds(sim1, payoff1):
    model = RoverSearchModel(sim1)
    from pareto_rovers.solvers.scalarize import make_scalar

    scalar = make_scalar("normalized", 0.5, payoff1.ideal, payoff1.nadir, model.senses)
    runs = [
        slsqp_run(model, x0, scalar) for x0 in make_starts(model, 3, seed=0, purpose=Stream.SOLVE)
    ]
    assert all(1 <= r.rounds <= 4 for r in runs)
    assert any(r.feasible for r in runs)
    for res in runs:  # the reported value is the exact scalar of the returned design
        f1, f2, ok = model.exact(res.x[None])
        assert res.fun == scalar(np.array([[-f1[0], f2[0]]]))[0] and res.feasible == ok[0]
