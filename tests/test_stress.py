"""`pareto-rovers stress`: a chosen plan in perturbed trials, its files, its bad input."""

from __future__ import annotations

import json

import numpy as np
import pandas as pd
import pytest
from conftest import TINY_SPEC, copy_sweep

from pareto_rovers.analysis.selection import Rule, choose_point
from pareto_rovers.analysis.stress import STRESS_COLUMNS, stress_design
from pareto_rovers.cli import main
from pareto_rovers.model.perturbation import Perturbation, PerturbationError
from pareto_rovers.model.problem import evaluate_designs
from pareto_rovers.model.trial_settings import StressSettings
from pareto_rovers.storage.sweep_results import load_sweep


@pytest.fixture(scope="module")
def sweep_dir(tiny_built, tmp_path_factory):
    return copy_sweep(tiny_built, tmp_path_factory.mktemp("stress"))


@pytest.fixture(scope="module")
def chosen(sweep_dir):
    return choose_point(load_sweep(sweep_dir), "sim1", rule=Rule.parse("knee"))


def test_a_nominal_stress_gives_the_plans_own_values_in_every_trial(sim1, chosen):
    r = stress_design(sim1, chosen.x, Perturbation(), trials=5)
    ev = evaluate_designs(sim1, chosen.x)
    assert (r.data["f1"] == ev.f1[0]).all() and (r.data["f2"] == ev.f2[0]).all()
    assert r.nominal["f1"] == ev.f1[0] and r.nominal["feasible"]
    assert r.feasible_share == 1.0
    assert list(r.data.columns) == list(STRESS_COLUMNS)
    # the leader's miss is within the target box; spacing slacks are >= 0 for a feasible plan
    assert r.nominal["target_miss"] <= np.sqrt(2) * sim1.target_tol
    assert r.nominal["min_spacing_slack"] >= 0 and r.nominal["max_spacing_slack"] >= 0


def test_feasible_is_the_toolkits_rule_when_nothing_is_perturbed(sim1, chosen):
    from pareto_rovers.model.perturbed import simulate_trials
    from pareto_rovers.model.trial_measures import measure
    from pareto_rovers.solvers.search_models import search_model

    X = np.vstack([chosen.x, search_model(sim1).random_starts(300, np.random.default_rng(0))])
    got = measure(sim1, simulate_trials(sim1, X, Perturbation(), trials=1))
    want = evaluate_designs(sim1, X).constraints.feasible
    np.testing.assert_array_equal(got["feasible"].to_numpy(), want)
    assert got["feasible"].iloc[0]


def test_a_lost_rovers_maximum_spacing_counts_until_it_stops(sim1, chosen):
    from pareto_rovers.model.perturbed import simulate_trials
    from pareto_rovers.model.trial_measures import measure

    trials = simulate_trials(sim1, chosen.x, Perturbation(rover_loss=1), trials=50, seed=0)
    got = measure(sim1, trials)
    tr, L, T = trials.trajectory, sim1.leader, sim1.steps
    for k in range(50):
        r = int(np.argmin(trials.stop[k]))
        s = int(trials.stop[k, r])
        d = np.maximum(np.abs(tr.x[1:, :L, k] - tr.x[1:, L, None, k]),
                       np.abs(tr.y[1:, :L, k] - tr.y[1:, L, None, k]))  # fmt: skip
        d[s:, r] = -np.inf  # positions 1..T: index s is position s + 1, after its last move
        assert got["max_spacing_slack"].iloc[k] == sim1.max_spacing - d.max()
    assert (got["target_miss"] == got["target_miss"].iloc[0]).all()  # the leader is never lost
    assert (trials.stop < T).sum() == 50
    both = stress_design(sim1, chosen.x, Perturbation(rover_loss=3, leader_can_fail=True),
                         trials=100, seed=0)  # fmt: skip
    assert (both.data["target_miss"] > 1).mean() > 0.5  # most trials lose the leader


def test_noise_spreads_the_measures_and_a_looser_target_keeps_more_trials(sim1, chosen):
    p = Perturbation(heading_noise=0.02)
    strict = stress_design(sim1, chosen.x, p, trials=200, seed=1)
    assert strict.data["target_miss"].std() > 0 and strict.data["f2"].std() > 0
    assert strict.feasible_share == 0.0  # an open-loop leader never lands within 1e-3
    loose = stress_design(sim1, chosen.x, p, trials=200, seed=1, target_tol=5.0)
    # the knee's plan keeps its spacing in about a third of these trials (0.315 with
    # scipy >= 1.16's SLSQP): past a tolerance of 2 the spacing, not the target, decides
    assert loose.feasible_share > 0.25 and loose.feasible_share > strict.feasible_share
    np.testing.assert_array_equal(loose.data["f1"], strict.data["f1"])  # the same trials
    Q = loose.quantiles()
    assert list(Q.columns) == ["q05", "q50", "q95"]
    assert (Q["q05"] <= Q["q50"]).all() and (Q["q50"] <= Q["q95"]).all()


@pytest.mark.slow
def test_the_stress_command_writes_its_files_and_prints_quantiles(sweep_dir, capsys):
    out = sweep_dir / "st"
    argv = ["stress", str(sweep_dir), "--scenario", "sim1", "--by", "knee", "--trials", "300",
            "--heading-noise", "0.01", "--link-loss", "0.1", "--rover-loss", "1",
            "--target-tol", "2", "--seed", "3", "--out", str(out)]  # fmt: skip
    assert main(argv) == 0
    text = capsys.readouterr().out
    assert "keeps every constraint in" in text and "target_miss" in text and "95%" in text
    summary = json.loads((out / "stress.json").read_text())
    assert summary["trials"] == 300 and summary["seed"] == 3
    assert summary["perturbation"] == {"heading_noise": 0.01, "link_loss": 0.1,
                                       "rover_loss": 1, "leader_can_fail": False}  # fmt: skip
    table = pd.read_parquet(out / "stress.parquet")
    assert list(table.columns) == list(STRESS_COLUMNS) and len(table) == 300
    assert table["trial"].tolist() == list(range(300))
    assert summary["feasible_share"] == table["feasible"].mean()
    assert (out / "stress.png").stat().st_size > 10_000
    # the same command again: the same trials, bit for bit
    assert main(argv) == 0
    pd.testing.assert_frame_equal(pd.read_parquet(out / "stress.parquet"), table)


@pytest.mark.slow
def test_a_stress_table_in_the_sweep_file_sets_the_defaults(tmp_path, capsys):
    spec = tmp_path / "tiny.toml"
    rovers_only = TINY_SPEC.replace(', "pymoo:zdt1"', "")
    spec.write_text(rovers_only + "\n[stress]\nheading_noise = 0.03\ntrials = 40\n")
    out = tmp_path / "tiny"
    cheap = ["--methods", "nsga2", "--seeds", "0"]  # a front to choose from is enough
    assert main(["sweep", str(spec), "--out", str(out), "--quiet", *cheap]) == 0
    assert main(["stress", str(out), "--scenario", "sim1", "--seed", "2"]) == 0
    summary = json.loads((out / "stress" / "sim1" / "stress.json").read_text())
    assert summary["trials"] == 40 and summary["perturbation"]["heading_noise"] == 0.03
    assert summary["seed"] == 2


@pytest.mark.parametrize(
    ("flags", "named"),
    [
        (["--heading-noise", "-0.1"], "--heading-noise"),
        (["--link-loss", "1.5"], "--link-loss"),
        (["--rover-loss", "4"], "--rover-loss"),
        (["--rover-loss", "-1"], "--rover-loss"),
        (["--trials", "0"], "--trials"),
        (["--target-tol", "0"], "--target-tol"),
    ],
)
def test_bad_flags_are_one_line_exit_2_and_nothing_written(sweep_dir, capsys, flags, named):
    out = sweep_dir / "bad"
    code = main(["stress", str(sweep_dir), "--scenario", "sim1", "--out", str(out), *flags])
    err = capsys.readouterr().err.strip()
    assert code == 2 and named in err and len(err.splitlines()) == 1, err
    assert not out.exists()


def test_a_generic_problem_cannot_be_stressed(sweep_dir, capsys):
    assert main(["stress", str(sweep_dir), "--scenario", "zdt1"]) == 2
    assert "not a rover scenario" in capsys.readouterr().err


@pytest.mark.parametrize(
    ("table", "key"),
    [
        ("heading_noise = -1", "stress.heading_noise"),
        ("link_loss = 2", "stress.link_loss"),
        ("rover_loss = 9", "stress.rover_loss"),
        ("trials = 0", "stress.trials"),
        ("wind = 3", "stress.wind"),
    ],
)
def test_a_bad_stress_table_is_refused_naming_the_key(tmp_path, capsys, table, key):
    spec = tmp_path / "bad.toml"
    spec.write_text(TINY_SPEC.replace(', "pymoo:zdt1"', "") + f"\n[stress]\n{table}\n")
    out = tmp_path / "out"
    assert main(["sweep", str(spec), "--out", str(out), "--quiet"]) == 2
    err = capsys.readouterr().err.strip()
    assert key in err and str(spec) in err and len(err.splitlines()) == 1, err
    assert not out.exists()


def test_a_stress_table_beside_a_generic_problem_is_refused(tmp_path, capsys):
    spec = tmp_path / "bad.toml"
    spec.write_text(TINY_SPEC + "\n[stress]\nheading_noise = 0.1\n")
    assert main(["sweep", str(spec), "--out", str(tmp_path / "out"), "--quiet"]) == 2
    assert "stress" in capsys.readouterr().err


def test_settings_refuse_unknown_keys_and_bad_values():
    with pytest.raises(PerturbationError) as e:
        StressSettings.from_mapping({"gusts": 1})
    assert e.value.key == "gusts"
    for bad in ({"seed": -1}, {"target_tol": -1.0}, {"trials": 1.5}):
        with pytest.raises(PerturbationError):
            StressSettings.from_mapping(bad)


def test_stress_settings_live_in_the_model_and_keep_their_analysis_path():
    from pareto_rovers.analysis import stress

    assert stress.StressSettings is StressSettings and stress.STRESS_KEYS == StressSettings.KEYS
    assert StressSettings().trials == stress.DEFAULT_TRIALS


# -- robust fronts (stress --all) -------------------------------------------------------------


def test_a_robust_front_takes_each_point_at_its_quantiles(sim1, sweep_dir):
    from pareto_rovers.analysis.robust import robust_front
    from pareto_rovers.analysis.selection import pooled_front
    from pareto_rovers.front import nondominated_mask

    data = load_sweep(sweep_dir)
    X = pooled_front(data, "sim1")[data.design_columns("sim1")].to_numpy(float)
    p = Perturbation(heading_noise=0.02, link_loss=0.1)
    rf = robust_front(sim1, X, p, trials=40, seed=2, target_tol=1.0, quantile=0.2)
    pts, trials = rf.points, rf.trials_table
    assert len(pts) == len(X) and len(trials) == 40 * len(X)
    for k in (0, len(X) - 1):
        mine = trials[trials["point"] == k]
        assert pts.loc[k, "f1_robust"] == np.quantile(mine["f1"], 0.2)
        assert pts.loc[k, "f2_robust"] == np.quantile(mine["f2"], 0.8)
        assert pts.loc[k, "feasible_share"] == mine["feasible"].mean()
        # every design met the same trials: design k alone gives the same rows
        alone = stress_design(sim1, X[k], p, trials=40, seed=2, target_tol=1.0)
        np.testing.assert_array_equal(alone.data["f1"], mine["f1"])
    want = nondominated_mask(np.column_stack([-pts["f1_robust"], pts["f2_robust"]]))
    np.testing.assert_array_equal(pts["robust_front"], want)
    np.testing.assert_array_equal(pts["f1"], evaluate_designs(sim1, X).f1)


def test_stress_all_writes_every_rover_scenarios_robust_front(sweep_dir, capsys):
    from pareto_rovers.plots.fronts import front_overlay_data

    out = sweep_dir / "stress"
    argv = ["stress", str(sweep_dir), "--all", "--trials", "25", "--link-loss", "0.2",
            "--quantile", "0.25"]  # fmt: skip
    assert main(argv) == 0
    text = capsys.readouterr().out
    assert "sim1:" in text and "zdt1" not in text
    summary = json.loads((out / "sim1" / "robust.json").read_text())
    assert summary["trials"] == 25 and summary["quantiles"] == {"f1": 0.25, "f2": 0.75}
    assert not (out / "zdt1").exists()
    data = load_sweep(sweep_dir)
    points, trials, _ = data.robust["sim1"]
    assert {"method", "run_seed", "f1_robust", "f2_robust", "feasible_share"} <= set(points)
    assert len(trials) == 25 * len(points)
    overlay = front_overlay_data(data, "sim1")
    assert overlay.robust is not None and len(overlay.robust[0]) == points["robust_front"].sum()
    assert "q0.25/q0.75, 25 trials" in overlay.robust[2]


@pytest.mark.parametrize(
    ("flags", "named"),
    [
        (["--all", "--by", "knee"], "--by"),
        (["--all", "--point", "0"], "--point"),
        (["--quantile", "0.2", "--scenario", "sim1"], "--quantile"),
        (["--all", "--quantile", "1"], "--quantile"),
        (["--all", "--scenario", "zdt1"], "not a rover scenario"),
        ([], "--scenario"),
    ],
)
def test_bad_robust_flags_are_refused(sweep_dir, capsys, flags, named):
    out = sweep_dir / "robust-bad"
    assert main(["stress", str(sweep_dir), "--out", str(out), *flags]) == 2
    err = capsys.readouterr().err.strip()
    assert named in err and len(err.splitlines()) == 1, err
    assert not out.exists()
