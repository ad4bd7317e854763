"""The robust problem: quantile objectives over common trials, the share-of-trials rule."""

from __future__ import annotations

import numpy as np
import pytest

from pareto_rovers import RoverProblem
from pareto_rovers.analysis.robust import robust_front
from pareto_rovers.model.perturbation import PerturbationError
from pareto_rovers.model.repair import RoverRepair
from pareto_rovers.model.robust import RobustRoverProblem, RobustSettings
from pareto_rovers.solvers.search_models import search_model


def designs(scenario, n, seed=0):
    return search_model(scenario).random_starts(n, np.random.default_rng(seed))


def test_nothing_perturbed_is_the_nominal_problem(sim2):
    X = designs(sim2, 30)
    robust = RobustRoverProblem(sim2, RobustSettings(trials=3)).evaluate(
        X, return_as_dictionary=True
    )
    nominal = RoverProblem(sim2).evaluate(X, return_as_dictionary=True)
    np.testing.assert_array_equal(robust["F"], nominal["F"])
    np.testing.assert_array_equal(robust["G"][:, :-1], nominal["G"])
    np.testing.assert_array_equal(robust["H"], nominal["H"])
    feasible = np.all(nominal["G"] <= 0, axis=1) & np.all(np.abs(nominal["H"]) <= 1e-9, axis=1)
    np.testing.assert_array_equal(robust["G"][:, -1], np.where(feasible, 0.9 - 1.0, 0.9))


def test_a_designs_values_do_not_depend_on_its_batch(sim2):
    st = RobustSettings(trials=16, heading_noise=0.03, link_loss=0.2, target_tol=1.0, seed=4)
    X = designs(sim2, 9)
    whole = RobustRoverProblem(sim2, st).robust_values(X)
    for k in (0, 4, 8):
        alone = RobustRoverProblem(sim2, st).robust_values(X[k])  # nothing remembered
        for key in ("f1", "f2", "kept"):
            assert alone[key][0] == whole[key][k]


def test_the_values_are_the_robust_fronts_quantiles_of_the_same_trials(sim2):
    st = RobustSettings(trials=20, heading_noise=0.02, rover_loss=1, target_tol=1.0, seed=2,
                        quantile=0.25)  # fmt: skip
    X = designs(sim2, 5)
    got = RobustRoverProblem(sim2, st).robust_values(X)
    rf = robust_front(sim2, X, st.perturbation, trials=20, seed=2, target_tol=1.0, quantile=0.25)
    np.testing.assert_array_equal(got["f1"], rf.points["f1_robust"])
    np.testing.assert_array_equal(got["f2"], rf.points["f2_robust"])
    np.testing.assert_array_equal(got["kept"], rf.points["feasible_share"])


def test_nsga2_on_it_finds_designs_that_keep_the_rule(sim2):
    from pymoo.algorithms.moo.nsga2 import NSGA2
    from pymoo.optimize import minimize

    st = RobustSettings(trials=8, heading_noise=0.01, target_tol=2.0, min_share=0.75)
    problem = RobustRoverProblem(sim2, st)
    alg = NSGA2(pop_size=24, sampling=designs(sim2, 24), repair=RoverRepair(sim2, smooth=True))
    res = minimize(problem, alg, ("n_gen", 6), seed=0)
    assert res.X is not None and len(res.X)
    kept = problem.robust_values(np.atleast_2d(res.X))["kept"]
    assert (kept >= 0.75).all()


@pytest.mark.parametrize(
    ("values", "key"),
    [
        ({"trials": 0}, "trials"),
        ({"quantile": 0.0}, "quantile"),
        ({"quantile": 1.5}, "quantile"),
        ({"min_share": 1.1}, "min_share"),
        ({"target_tol": 0}, "target_tol"),
        ({"heading_noise": -1}, "heading_noise"),
        ({"wind": 2}, "wind"),
    ],
)
def test_bad_settings_are_refused_naming_the_key(values, key):
    with pytest.raises(PerturbationError) as e:
        RobustSettings.from_mapping(values)
    assert e.value.key == key
