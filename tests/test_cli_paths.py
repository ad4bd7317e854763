"""Public command-line paths as a user runs them: overrides, choice flags, default folders."""

from __future__ import annotations

import json
import shutil

import numpy as np
import pandas as pd
import pytest
from conftest import CONFIGS_DIR, copy_sweep, write_half

from pareto_rovers import load_scenario
from pareto_rovers.cli import main
from pareto_rovers.solvers import payoff_table
from pareto_rovers.solvers.scalarize import make_scalar
from pareto_rovers.storage.sweep_results import load_sweep


@pytest.fixture(scope="module")
def sweep_dir(tiny_built, tmp_path_factory):
    return copy_sweep(tiny_built, tmp_path_factory.mktemp("paths"))


@pytest.fixture
def in_tmp(tmp_path, monkeypatch):
    """A fresh working folder holding Simulation I's file (and conftest's ``half.toml``,
    Simulation I on half its horizon, for the solves), as a user's project would."""
    shutil.copy(CONFIGS_DIR / "sim1.toml", tmp_path / "sim1.toml")
    write_half(tmp_path)
    monkeypatch.chdir(tmp_path)
    return tmp_path


def _record(folder):
    return json.loads((folder / "solution.json").read_text())


@pytest.mark.slow
def test_solve_a1_overrides_the_file_and_is_stored(in_tmp, capsys):
    # default folder: results/solve/<scenario>
    assert main(["solve", "half.toml", "--starts", "1"]) == 0
    default = _record(in_tmp / "results" / "solve" / "half")
    assert default["a1"] == 0.5 == load_scenario(in_tmp / "half.toml").a1
    assert main(["solve", "half.toml", "--starts", "1", "--a1", "0.25", "--out", "a25"]) == 0
    rec = _record(in_tmp / "a25")
    assert rec["a1"] == 0.25 and rec["options"]["a1"] == 0.25
    row = pd.read_parquet(in_tmp / "a25" / "solution.parquet")
    assert row["a1"].tolist() == [0.25]
    plan = json.loads((in_tmp / "a25" / "plan.json").read_text())
    assert plan["rule"] == "a1=0.25"
    assert (rec["f1"], rec["f2"]) != (default["f1"], default["f2"])  # another trade-off


@pytest.mark.slow
def test_solve_with_the_papers_scalarization(in_tmp, capsys):
    assert main(["solve", "half.toml", "--starts", "1", "--scalarization", "paper"]) == 0
    rec = _record(in_tmp / "results" / "solve" / "half")
    assert rec["options"]["scalarization"] == "paper" and rec["feasible"]
    # its value is the paper's scalarization of its own objectives
    s = load_scenario(in_tmp / "half.toml")
    payoff = payoff_table(s, starts=1, seed=0)
    scalar = make_scalar("paper", 0.5, payoff.ideal, payoff.nadir, payoff.senses)
    F = payoff.senses.minimized_columns([rec["f1"]], [rec["f2"]])
    assert rec["fun"] == pytest.approx(float(scalar(F)[0]), rel=1e-12)


@pytest.mark.slow
def test_sweep_methods_and_seeds_flags_end_to_end(in_tmp, capsys):
    # a scenario file is a one-scenario sweep; default folder results/<scenario name>
    flags = ["--methods", "nsga2", "--seeds", "3,5", "--budget", "2000"]  # 2,000 evaluations
    assert main(["sweep", "sim1.toml", *flags, "--quiet"]) == 0
    data = load_sweep(in_tmp / "results" / "sim1")
    assert list(data.tasks) == ["sim1__nsga2__seed3", "sim1__nsga2__seed5"]
    assert sorted(data.fronts["seed"].unique()) == [3, 5]
    a, b = (data.front(t) for t in data.tasks)
    assert not np.array_equal(a.X, b.X)  # two seeds, two fronts


@pytest.mark.slow
def test_explore_flags(sweep_dir, tmp_path, capsys):
    page = tmp_path / "one" / "explore.html"  # --out is the folder of the page
    argv = ["explore", str(sweep_dir), "--out", str(page.parent), "--scenario", "sim1"]
    assert main([*argv, "--ref", "9000,5", "--by", "knee"]) == 0
    html = page.read_text()
    assert "sim1:pick:ref" in html and "sim1:pick:by" in html
    assert "zdt1:front" not in html  # one scenario only
    assert main([*argv, "--point", "0"]) == 0
    assert "sim1:pick:by" in page.read_text()
    # default: DIR/explore.html, every scenario
    assert main(["explore", str(sweep_dir)]) == 0
    html = (sweep_dir / "explore.html").read_text()
    assert "sim1:front" in html and "zdt1:front" in html
    # a point beyond the pooled front is one line naming the flag, nothing written
    capsys.readouterr()
    bad = tmp_path / "bad"
    assert main(["explore", str(sweep_dir), "--out", str(bad), "--point", "100000"]) == 2
    assert capsys.readouterr().err.startswith("error: --point: ") and not bad.exists()


@pytest.mark.slow
def test_point_flag_of_plot_animate_and_export(sweep_dir, tmp_path, capsys):
    data = load_sweep(sweep_dir)
    from pareto_rovers.analysis.selection import pooled_front

    first = pooled_front(data, "sim1").iloc[0]
    out = tmp_path / "plan"
    assert main(["export", str(sweep_dir), "--scenario", "sim1", "--point", "0",
                 "--out", str(out)]) == 0  # fmt: skip
    plan = json.loads((out / "plan.json").read_text())
    assert plan["rule"] == "point=0"
    assert (plan["f1"], plan["f2"]) == (first["f1"], first["f2"])
    assert main(["plot", str(sweep_dir), "--scenario", "sim1", "--point", "0"]) == 0
    assert (sweep_dir / "figures" / "paths_sim1.png").exists()
    gif = tmp_path / "anim" / "swarm_sim1.gif"  # --out is the folder of the GIF
    assert main(["animate", str(sweep_dir), "--scenario", "sim1", "--point", "0",
                 "--out", str(gif.parent)]) == 0  # fmt: skip
    assert gif.read_bytes()[:6] in (b"GIF87a", b"GIF89a")
    # default export folder: DIR/plans/<scenario>
    assert main(["export", str(sweep_dir), "--scenario", "sim1", "--point", "0"]) == 0
    assert (sweep_dir / "plans" / "sim1" / "plan.json").exists()
