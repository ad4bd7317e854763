"""Edge cases a user meets: each test names the case and what the toolkit does in it."""

import numpy as np
import pytest
from conftest import CONFIGS_DIR

from pareto_rovers import evaluate_designs, load_scenario
from pareto_rovers.analysis.indicators import bounds_of, hypervolume
from pareto_rovers.analysis.selection import choose_point
from pareto_rovers.cli import main
from pareto_rovers.model.repair import close_leader_path
from pareto_rovers.solvers import (
    evolve_front,
    hybrid_front,
)
from pareto_rovers.storage import load_front
from pareto_rovers.storage.sweep_results import load_sweep

SIM1 = (CONFIGS_DIR / "sim1.toml").as_posix()
TINY = """
[methods.nsga2]
pop_size = 12
n_gen = 4
"""


def run_sweep_cli(tmp_path, body, name="spec"):
    spec = tmp_path / f"{name}.toml"
    spec.write_text(body)
    out = tmp_path / f"{name}_out"
    assert main(["sweep", str(spec), "--out", str(out), "--quiet"]) == 0
    return spec, out


def test_mixed_layouts_replay_to_their_stored_objectives(tmp_path):
    # A ring variant has fewer weight columns than the complete one; fronts.parquet unions
    # them, and each scenario's designs must come back in its own variable order.
    body = f'[sweep]\nscenarios = ["{SIM1}"]\nmethods = ["nsga2"]\n[grid]\n'
    body += 'topology = ["ring", "complete"]\n' + TINY
    _, out = run_sweep_cli(tmp_path, body)
    data = load_sweep(out)
    assert len(data.scenarios) == 2
    for scenario in data.scenarios:
        sc = data.scenario(scenario)
        for t in data.task_ids(scenario):
            front = data.front(t)
            ev = evaluate_designs(sc, front.X)
            np.testing.assert_array_equal(ev.f1, front.f1)
            np.testing.assert_array_equal(ev.f2, front.f2)
        chosen = choose_point(data, scenario)
        ev = evaluate_designs(sc, chosen.x)
        assert ev.feasible[0] and ev.f1[0] == chosen.f1


@pytest.mark.slow
def test_figures_and_report_survive_a_scenario_without_feasible_points(tmp_path, capsys):
    # max spacing 0.5 per axis: the diamond's follower 1 starts 2 behind the leader
    bad = tmp_path / "tight.toml"
    bad.write_text(
        'name = "tight"\nsteps = 20\ntarget = [-3.0, 11.0]\nmin_spacing = 0.1\nmax_spacing = 0.5\n'
    )
    body = f'[sweep]\nscenarios = ["{bad.as_posix()}", "{SIM1}"]\nmethods = ["nsga2"]\n' + TINY
    _, out = run_sweep_cli(tmp_path, body)
    assert len(load_sweep(out).front("tight__nsga2__seed0")) == 0
    assert main(["plot", str(out)]) == 0
    names = {p.name for p in (out / "figures").iterdir()}
    assert "fronts_tight.png" in names and "paths_tight.png" not in names
    assert "paths_sim1.png" in names
    assert main(["report", str(out)]) == 0
    capsys.readouterr()
    assert main(["animate", str(out), "--scenario", "tight"]) == 2
    assert main(["plot", str(out), "--point", "0"]) == 2
    err = capsys.readouterr().err.strip().splitlines()
    assert len(err) == 2 and "no feasible point" in err[0]


@pytest.mark.slow
def test_hybrid_keeps_every_seed_even_with_a_small_population(half, four_methods_built):
    # the stored SLSQP fronts of the shared sweep: more seeds than a population of 4
    tasks = four_methods_built / "uninterrupted" / "tasks"
    ws = load_front(tasks / "half__weighted-sum__seed0.parquet")
    eps = load_front(tasks / "half__epsilon-constraint__seed0.parquet")
    assert len(ws) + len(eps) > 4
    hy = hybrid_front(half, pop_size=4, evaluations=8, stages=(ws, eps), payoff_starts=1,
                      weighted_sum={"n_weights": 3, "starts": 1},
                      epsilon={"n_points": 3, "starts": 1})  # fmt: skip
    ideal, nadir = bounds_of(ws.F, eps.F, hy.F)
    assert hypervolume(hy.F, ideal, nadir) >= hypervolume(ws.F, ideal, nadir)
    assert hypervolume(hy.F, ideal, nadir) >= hypervolume(eps.F, ideal, nadir)


def test_malformed_scheduler_address_is_one_line(tmp_path, capsys):
    spec = tmp_path / "s.toml"
    spec.write_text(f'[sweep]\nscenarios = ["{SIM1}"]\nmethods = ["nsga2"]\n' + TINY)
    out = tmp_path / "out"
    code = main(["sweep", str(spec), "--out", str(out), "--scheduler", "foo:bar:baz"])
    assert code == 2
    err = capsys.readouterr().err.strip().splitlines()
    assert len(err) == 1 and "--scheduler" in err[0] and "malformed" in err[0]
    assert not out.exists()


def test_resume_accepts_the_same_spec_spelled_differently(tmp_path, monkeypatch, capsys):
    body = f'[sweep]\nscenarios = ["{SIM1}"]\nmethods = ["nsga2"]\n' + TINY
    spec, out = run_sweep_cli(tmp_path, body)
    monkeypatch.chdir(tmp_path)
    capsys.readouterr()
    assert main(["sweep", f"./{spec.name}", "--out", str(out), "--quiet", "--resume"]) == 0
    # the same sweep: nothing is run again
    assert "(0 run now, 1 already finished, 0 failed)" in capsys.readouterr().out


@pytest.mark.slow
def test_paper_scalarization_with_zero_f2_star_is_a_flag_error(tmp_path, capsys, monkeypatch):
    # f2* = 0 happens when the target allows only the straight path; make it certain here
    import dataclasses

    import pareto_rovers.solvers as solvers

    real = solvers.payoff_table

    def zero_f2(*args, **kwargs):
        p = real(*args, **kwargs)
        return dataclasses.replace(p, ideal=(p.ideal[0], 0.0))

    monkeypatch.setattr(solvers, "payoff_table", zero_f2)
    out = tmp_path / "sol"
    code = main(["solve", SIM1, "--starts", "1", "--scalarization", "paper", "--out", str(out)])
    err = capsys.readouterr().err.strip().splitlines()
    assert code == 2 and len(err) == 1 and "--scalarization" in err[0]
    assert not out.exists()


def test_close_leader_path_leaves_paths_on_target_alone():
    s = load_scenario(CONFIGS_DIR / "sim2.toml")
    front = evolve_front(s, pop_size=12, n_gen=3, seed=1)
    assert len(front)
    np.testing.assert_array_equal(close_leader_path(s, front.X), front.X)


def test_a_rover_only_sweep_without_any_feasible_point_reads_back(tmp_path, capsys):
    """Empty fronts keep their design columns, and compare, plot and report handle them."""
    bad = tmp_path / "tight.toml"
    bad.write_text(
        'name = "tight"\nsteps = 20\ntarget = [-3.0, 11.0]\nmin_spacing = 0.1\nmax_spacing = 0.5\n'
    )
    body = f'[sweep]\nscenarios = ["{bad.as_posix()}"]\nmethods = ["nsga2"]\n' + TINY
    _, out = run_sweep_cli(tmp_path, body)
    data = load_sweep(out)
    assert len(data.front("tight__nsga2__seed0")) == 0
    assert data.front("tight__nsga2__seed0").design_columns[:2] == ["w_0_0", "w_0_1"]
    for argv in (["compare", str(out)], ["plot", str(out)], ["report", str(out)]):
        assert main(argv) == 0, argv
    capsys.readouterr()
    assert main(["animate", str(out), "--scenario", "tight"]) == 2
    assert "no feasible point" in capsys.readouterr().err


def test_a_pymoo_problem_named_otherwise_keeps_its_label(tmp_path):
    """pymoo:welded_beam's fronts are stored and found under that label (not its class's)."""
    body = '[sweep]\nscenarios = ["pymoo:welded_beam"]\nmethods = ["nsga2"]\n' + TINY
    _, out = run_sweep_cli(tmp_path, body)
    data = load_sweep(out)
    assert set(data.fronts["scenario"]) <= {"welded_beam"}
    front = data.front("welded_beam__nsga2__seed0")
    assert len(front) == int(data.runs["n_points"].iloc[0]) > 0


@pytest.mark.slow
def test_resume_accepts_an_option_spelled_out_at_its_default(tmp_path, capsys):
    """--resume compares resolved options: a default spelled out is the same sweep."""
    body = '[sweep]\nscenarios = ["pymoo:zdt1"]\nmethods = ["weighted-sum"]\n'
    body += "[payoff]\nstarts = 1\n[methods.weighted-sum]\nn_weights = 2\n"
    spec, out = run_sweep_cli(tmp_path, body)
    spec.write_text(body + "starts = 4\n")  # the default, now written
    capsys.readouterr()
    assert main(["sweep", str(spec), "--out", str(out), "--quiet", "--resume"]) == 0
    assert "(0 run now, 1 already finished, 0 failed)" in capsys.readouterr().out
