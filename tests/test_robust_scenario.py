"""A scenario's ``[robust]`` table: read and checked, optimized by NSGA-II and the hybrid."""

from __future__ import annotations

import tomllib

import numpy as np
import pytest
from conftest import CONFIGS_DIR

from pareto_rovers import load_scenario
from pareto_rovers.cli import main
from pareto_rovers.errors import InputError
from pareto_rovers.model.robust import RobustRoverProblem
from pareto_rovers.model.scenario import parse_scenario
from pareto_rovers.model.trial_settings import RobustSettings
from pareto_rovers.solvers.evolutionary import evolve_front
from pareto_rovers.solvers.hybrid import hybrid_front
from pareto_rovers.solvers.robust_search import RobustSearchModel
from pareto_rovers.solvers.rover_search import RoverSearchModel
from pareto_rovers.solvers.search_models import search_model
from pareto_rovers.solvers.weighted_sum import weighted_sum_front
from pareto_rovers.sweep.spec import load_spec

ROBUST = {"trials": 12, "heading_noise": 0.02, "link_loss": 0.1, "target_tol": 0.5, "seed": 3}


@pytest.fixture(scope="module")
def robust1(sim1):
    return sim1.replace(robust=ROBUST)


def test_a_robust_table_is_read_from_the_scenario_file(tmp_path, sim1):
    text = (CONFIGS_DIR / "sim1.toml").read_text()
    path = tmp_path / "sim1_robust.toml"
    path.write_text(text + "\n[robust]\ntrials = 12\nheading_noise = 0.02\ntarget_tol = 0.5\n")
    s = load_scenario(path)
    assert s.robust == RobustSettings(trials=12, heading_noise=0.02, target_tol=0.5)
    assert s.robust.quantile == 0.1 and s.robust.min_share == 0.9  # the defaults
    assert parse_scenario(tomllib.loads(s.to_toml())) == s
    assert s != sim1 and s.replace(robust=None) == sim1


@pytest.mark.parametrize(
    ("table", "key", "why"),
    [
        ({"trials": 0}, "robust.trials", "integer >= 1"),
        ({"heading_noise": -0.1, "target_tol": 1.0}, "robust.heading_noise", ">= 0"),
        ({"link_loss": 1.5}, "robust.link_loss", "[0, 1]"),
        ({"rover_loss": 4}, "robust.rover_loss", "below the scenario's 4 rovers"),
        ({"quantile": 1.0}, "robust.quantile", "(0, 1)"),
        ({"min_share": 2}, "robust.min_share", "[0, 1]"),
        ({"trails": 5}, "robust.trails", "unknown key"),
        ({"heading_noise": 0.02}, "robust.target_tol", "required with heading noise"),
        ({"rover_loss": 1, "leader_can_fail": True}, "robust.target_tol", "required"),
        (3, "robust", "must be a table"),
    ],
)
def test_a_bad_robust_table_names_its_key(sim1, table, key, why):
    data = sim1.to_dict()
    data["robust"] = table
    with pytest.raises(InputError) as e:
        parse_scenario(data, source="x.toml")
    assert e.value.key == key and why in e.value.reason


def test_a_robust_scenario_is_searched_at_its_robust_values(robust1):
    model = search_model(robust1)
    assert isinstance(model, RobustSearchModel) and model.robust
    assert isinstance(model.gradient_model, RoverSearchModel) and not model.gradient_model.robust
    X = model.random_starts(20, np.random.default_rng(0))
    f1, f2, ok = model.exact(X)
    fresh = RobustRoverProblem(robust1).robust_values(X)
    np.testing.assert_array_equal(f1, fresh["f1"])
    np.testing.assert_array_equal(f2, fresh["f2"])
    nominal_ok = model.gradient_model.exact(X)[2]
    np.testing.assert_array_equal(ok, nominal_ok & (fresh["kept"] >= 0.9))


def test_remembered_values_are_the_simulated_ones(robust1):
    problem = RobustRoverProblem(robust1)
    X = search_model(robust1).random_starts(8, np.random.default_rng(1))
    first = problem.robust_values(X[:5])
    again = problem.robust_values(X[::-1])  # three new, five remembered, in another order
    for key in ("f1", "f2", "kept", "feasible"):
        np.testing.assert_array_equal(again[key][::-1][:5], first[key])
        np.testing.assert_array_equal(
            again[key][::-1], RobustRoverProblem(robust1).robust_values(X)[key]
        )


@pytest.fixture(scope="module")
def evolved(robust1):
    return evolve_front(robust1, seed=0, pop_size=16, n_gen=8)


def test_nsga2_on_a_robust_scenario_holds_robust_values(robust1, evolved):
    assert len(evolved) > 0
    assert evolved.meta["robust"] == robust1.robust.to_dict()
    r = RobustRoverProblem(robust1).robust_values(evolved.X)
    np.testing.assert_array_equal(evolved.f1, r["f1"])
    np.testing.assert_array_equal(evolved.f2, r["f2"])
    assert r["feasible"].all()
    last = evolved.progress[evolved.progress["checkpoint"] == evolved.progress["checkpoint"].max()]
    assert sorted(last["f1"]) == sorted(evolved.f1)  # the progress holds robust values too


def test_a_robust_nsga2_run_is_reproduced_bit_for_bit(robust1, evolved):
    again = evolve_front(robust1, seed=0, pop_size=16, n_gen=8)
    np.testing.assert_array_equal(again.X, evolved.X)
    np.testing.assert_array_equal(again.F, evolved.F)


def test_its_front_differs_from_the_nominal_one(sim1, robust1, evolved):
    nominal = evolve_front(sim1, seed=0, pop_size=16, n_gen=8)
    assert not np.array_equal(nominal.F, evolved.F)


@pytest.mark.slow
def test_the_hybrid_solves_nominal_stages_and_keeps_robust_values(half):
    robust1 = half.replace(robust=ROBUST)  # Simulation I on half the horizon: cheaper SLSQP
    front = hybrid_front(robust1, seed=0, payoff_starts=1, weighted_sum={"n_weights": 3,
                         "starts": 1}, epsilon={"n_points": 3, "starts": 1}, pop_size=16,
                         evaluations=100)  # fmt: skip
    assert len(front) > 0 and front.meta["robust"] == robust1.robust.to_dict()
    r = RobustRoverProblem(robust1).robust_values(front.X)
    np.testing.assert_array_equal(front.f1, r["f1"])
    assert r["feasible"].all()
    last = front.progress[front.progress["checkpoint"] == front.progress["checkpoint"].max()]
    assert sorted(last["f1"]) == sorted(front.f1)


def test_slsqp_methods_refuse_a_robust_scenario(robust1):
    with pytest.raises(ValueError, match=r"\[robust\] table"):
        weighted_sum_front(robust1, n_weights=3, starts=1)


SWEEP = """
[sweep]
scenarios = ["scenario.toml"]
methods = {methods}
"""


def robust_files(tmp_path, methods):
    text = (CONFIGS_DIR / "sim1.toml").read_text()
    (tmp_path / "scenario.toml").write_text(
        text + "\n[robust]\ntrials = 8\nlink_loss = 0.1\n", encoding="utf-8"
    )
    (tmp_path / "sweep.toml").write_text(SWEEP.format(methods=methods), encoding="utf-8")
    return tmp_path / "sweep.toml"


def test_a_sweep_refuses_a_nominal_method_on_a_robust_scenario(tmp_path):
    path = robust_files(tmp_path, '["nsga2", "epsilon-constraint"]')
    with pytest.raises(InputError) as e:
        load_spec(path)
    assert e.value.key == "sweep.methods" and "epsilon-constraint" in e.value.reason
    assert load_spec(robust_files(tmp_path, '["nsga2", "hybrid"]')).tasks


def test_the_cli_refuses_it_in_one_line(tmp_path, capsys):
    path = robust_files(tmp_path, '["weighted-sum"]')
    out = tmp_path / "out"
    assert main(["sweep", str(path), "--out", str(out)]) == 2
    err = capsys.readouterr().err.strip().splitlines()
    assert len(err) == 1 and "sweep.methods" in err[0] and "[robust]" in err[0]
    assert main(["solve", str(tmp_path / "scenario.toml"), "--out", str(out)]) == 2
    err = capsys.readouterr().err.strip().splitlines()
    assert len(err) == 1 and "robust" in err[0]
    assert not out.exists()


def test_check_prints_what_the_robust_table_resolved_to(capsys):
    assert main(["check", str(CONFIGS_DIR / "sim2_robust.toml")]) == 0
    line = [x for x in capsys.readouterr().out.splitlines() if x.startswith("  robust:")]
    assert line == [
        "  robust:       f1 at its 10% quantile, f2 at its 90%, over 64 trials of seed 0: "
        "heading noise 0.02 rad, link loss 0.1, 0 lost rover(s); feasible: nominal "
        "constraints and every constraint in >= 90% of trials, target within 0.5"
    ]


def test_the_shipped_robust_scenario_is_simulation_ii_with_a_table():
    robust = load_scenario(CONFIGS_DIR / "sim2_robust.toml")
    nominal = load_scenario(CONFIGS_DIR / "sim2.toml")
    assert robust.replace(robust=None, name="sim2") == nominal


TINY = """
[sweep]
scenarios = ["scenario.toml"]
methods = ["nsga2"]

[methods.nsga2]
pop_size = 12
n_gen = 4
"""


@pytest.mark.slow
def test_a_robust_sweep_is_stored_stressed_and_drawn_as_robust(tmp_path):
    robust_files(tmp_path, "[]")
    (tmp_path / "sweep.toml").write_text(TINY, encoding="utf-8")
    out = tmp_path / "out"
    assert main(["sweep", str(tmp_path / "sweep.toml"), "--out", str(out), "--quiet"]) == 0
    from pareto_rovers.storage.sweep_results import load_sweep

    data = load_sweep(out)
    tid = data.task_ids("sim1")[0]
    assert data.front(tid).meta["robust"]["link_loss"] == 0.1
    assert data.objective_names("sim1") == (
        "explored area, 10% quantile",
        "consensus error, 90% quantile",
    )
    front = data.front(tid)
    r = RobustRoverProblem(data.scenario("sim1")).robust_values(front.X)
    np.testing.assert_array_equal(front.f1, r["f1"])
    assert main(["stress", str(out), "--all", "--trials", "6", "--link-loss", "0.1"]) == 0
    assert main(["plot", str(out), "--format", "png"]) == 0
    assert main(["explore", str(out)]) == 0  # the robust front matched through nominal f1
    from pareto_rovers.model.problem import evaluate_designs
    from pareto_rovers.plots.explorer_data import explorer_data

    (view,) = explorer_data(load_sweep(out), ["sim1"])
    nominal = evaluate_designs(data.scenario("sim1"), view.designs, margin=False)
    np.testing.assert_array_equal(view.points["f1_nominal"], nominal.f1)
    np.testing.assert_array_equal(view.points["f2_nominal"], nominal.f2)
    assert view.robust is not None


def test_an_exported_robust_plan_carries_its_robust_values(robust1):
    from pareto_rovers.export.plan import build_plan

    x = search_model(robust1).random_starts(1, np.random.default_rng(2))[0]
    plan = build_plan(robust1, x, method="nsga2", seed=0, rule="point=0", how="point 0")
    r = RobustRoverProblem(robust1).robust_values(x)
    assert plan.to_dict()["robust"] == {
        "f1": float(r["f1"][0]),
        "f2": float(r["f2"][0]),
        "kept": float(r["kept"][0]),
    }
    nominal = build_plan(robust1.replace(robust=None), x, method="nsga2", seed=0, rule="", how="")
    assert "robust" not in nominal.to_dict() and nominal.f1 == plan.f1


def test_fixed_weights_on_a_robust_scenario_holds_robust_values(sim1):
    from pareto_rovers.solvers.fixed_weights import fixed_weights_front

    robust1 = sim1.replace(robust={"trials": 8, "link_loss": 0.1, "min_share": 0.5})
    front = fixed_weights_front(
        robust1, seed=0, weights="uniform", payoff_starts=1,
        hybrid={"pop_size": 12, "evaluations": 60, "weighted_sum": {"n_weights": 2, "starts": 1},
                "epsilon": {"n_points": 2, "starts": 1}},
    )  # fmt: skip
    assert len(front) > 0 and front.meta["robust"] == robust1.robust.to_dict()
    r = RobustRoverProblem(robust1).robust_values(front.X)
    np.testing.assert_array_equal(front.f1, r["f1"])
    assert r["feasible"].all()
