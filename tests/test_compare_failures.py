"""Failed tasks stay visible: compare, compare.md, the figures and the report name them.

A sweep where one seed of a method fails (by hand, so the means are known), and a sweep, run
the way a user runs it, on a problem whose every task raises.
"""

from __future__ import annotations

import os
import subprocess
import sys

import numpy as np
import pandas as pd
import pytest
from conftest import REPO_ROOT

from pareto_rovers.analysis.compare import compare_sweep, summary_markdown
from pareto_rovers.cli import main
from pareto_rovers.front import Front
from pareto_rovers.plots.fronts import front_overlay_data
from pareto_rovers.senses import MIN_SENSES
from pareto_rovers.storage.sweep_results import load_sweep
from pareto_rovers.sweep.runner import run_sweep
from pareto_rovers.sweep.spec import load_spec
from pareto_rovers.sweep.tasks import TaskOutcome

SPEC = """\
[sweep]
scenarios = ["pymoo:zdt1", "pymoo:zdt2"]
methods = ["weighted-sum", "nsga2"]
seeds = [0, 1, 2]
"""
#: zdt1's nsga2 seed 1 fails; every zdt2 task fails. The others get these (u, v) points.
POINTS = {
    ("weighted-sum", 0): [(0.0, 1.0), (1.0, 0.0)],
    ("weighted-sum", 1): [(0.0, 1.0), (0.5, 0.5), (1.0, 0.0)],
    ("weighted-sum", 2): [(0.0, 1.0), (1.0, 0.0)],
    ("nsga2", 0): [(0.25, 0.6)],
    ("nsga2", 2): [(0.5, 0.4)],
}


class SomeFail:
    """An executor whose tasks 'compute' the fronts above, or fail."""

    description = "some fail"

    def run(self, jobs):
        for task, _ in jobs:
            key = (task.method, task.seed)
            if task.scenario == "zdt2" or key not in POINTS:
                yield TaskOutcome.failure(task, f"RuntimeError: {task.task_id} broke")
                continue
            uv = np.array(POINTS[key], float).reshape(-1, 2)
            front = Front.from_points(
                np.full((len(uv), 30), 0.25), uv[:, 0], uv[:, 1], np.ones(len(uv), bool),
                names=[f"x_{k}" for k in range(30)], scenario=task.scenario,
                method=task.method, seed=task.seed, senses=MIN_SENSES,
                meta={"evaluations": 10},
            )  # fmt: skip
            yield TaskOutcome(task, "ok", front, 0.5, 10, front.message)


@pytest.fixture(scope="module")
def folder(tmp_path_factory):
    root = tmp_path_factory.mktemp("failures")
    (root / "spec.toml").write_text(SPEC, encoding="utf-8")
    result = run_sweep(load_spec(root / "spec.toml"), root / "out", SomeFail())
    assert result.failed == 7  # zdt1's nsga2 seed 1, and all 6 of zdt2
    return root / "out"


def test_every_task_is_in_the_sweep_data_with_its_status(folder):
    data = load_sweep(folder)
    assert data.scenarios == ["zdt1", "zdt2"]
    assert len(data.tasks) == 12
    assert data.status("zdt1__nsga2__seed1") == "failed"
    assert data.message("zdt1__nsga2__seed1") == "RuntimeError: zdt1__nsga2__seed1 broke"
    assert len(data.front("zdt1__nsga2__seed1")) == 0
    assert data.senses("zdt2") == MIN_SENSES  # known from the task even when all failed
    assert list(data.runs["status"]).count("failed") == 7


def test_compare_lists_failed_tasks_and_averages_over_the_seeds_that_ran(folder):
    cmp = compare_sweep(load_sweep(folder))
    assert len(cmp.runs) == 12 and cmp.scenarios == ["zdt1", "zdt2"]
    failed = cmp.runs[cmp.runs["status"] == "failed"]
    assert len(failed) == 7 and failed["hv"].isna().all()
    assert set(failed["message"]) >= {"RuntimeError: zdt1__nsga2__seed1 broke"}
    s = cmp.summary.set_index(["scenario", "method"])
    nsga2 = s.loc[("zdt1", "nsga2")]
    assert (nsga2["tasks"], nsga2["seeds"], nsga2["failed"]) == (3, 2, 1)
    # hand values (see test_compare): hv 0.425 and 0.42 on the union normalization
    assert nsga2["hv_mean"] == pytest.approx(0.4225, abs=1e-12)
    zdt2 = s.loc[("zdt2", "weighted-sum")]
    assert (zdt2["tasks"], zdt2["seeds"], zdt2["failed"]) == (3, 0, 3)
    assert np.isnan(zdt2["hv_mean"])
    assert "zdt2" not in cmp.bounds
    # a method none of whose tasks ran covers nothing and is covered by nothing: left out
    assert cmp.coverage[cmp.coverage["scenario"] == "zdt2"].empty
    zdt1 = cmp.coverage[cmp.coverage["scenario"] == "zdt1"]
    assert set(zdt1["a"]) == {"weighted-sum", "nsga2"}


def test_compare_md_names_the_failures(folder):
    md = summary_markdown(compare_sweep(load_sweep(folder)), "out")
    zdt1 = md.split("## zdt1\n", 1)[1].split("\n## ", 1)[0]
    assert "| nsga2 | 2 of 3 | 0.4225 ± 0.0035 (0.4200-0.4250) |" in zdt1
    assert "| weighted-sum | 3 |" in zdt1
    assert "Failed tasks (1), left out of the means:" in zdt1
    assert "- nsga2, seed 1: RuntimeError: zdt1__nsga2__seed1 broke" in zdt1
    zdt2 = md.split("## zdt2\n", 1)[1]
    assert "No stored feasible point" in zdt2
    assert "| weighted-sum | 0 of 3 | failed |" in zdt2
    assert "Failed tasks (6), left out of the means:" in zdt2
    assert zdt2.count("\n- ") == 6  # every failed task of zdt2 named


def test_front_figure_legend_counts_failed_seeds(folder):
    d = front_overlay_data(load_sweep(folder), "zdt1")
    series = {s.method: s for s in d.series}
    assert (series["nsga2"].seeds, series["nsga2"].failed) == (3, 1)
    assert (series["weighted-sum"].seeds, series["weighted-sum"].failed) == (3, 0)


@pytest.mark.slow
def test_compare_and_report_commands_show_the_failures(folder, capsys):
    assert main(["compare", str(folder)]) == 0
    out = capsys.readouterr().out
    assert "note: 7 failed task(s) have no front; compare.md lists them" in out
    csv = pd.read_csv(folder / "compare" / "compare.csv")
    assert len(csv) == 12 and (csv["status"] == "failed").sum() == 7
    assert main(["compare", str(folder), "--out", str(folder / "elsewhere")]) == 0
    names = {p.name for p in (folder / "elsewhere").iterdir()}
    assert {"compare.md", "compare.csv", "fronts_zdt1.png", "fronts_zdt2.png"} <= names
    assert main(["report", str(folder)]) == 0
    page = (folder / "report.html").read_text(encoding="utf-8")
    assert "7 failed" in page
    assert "RuntimeError: zdt2__nsga2__seed2 broke" in page
    assert "No stored feasible point for this scenario." in page


BROKEN = """\
from pymoo.core.problem import Problem


class Broken(Problem):
    def __init__(self):
        super().__init__(n_var=2, n_obj=2, xl=0.0, xu=1.0)

    def _evaluate(self, x, out, *args, **kwargs):
        raise RuntimeError("the user's model is broken")
"""
USER_SPEC = """\
[sweep]
scenarios = ["pymoo:zdt1", "broken_problem:Broken"]
methods = ["weighted-sum", "nsga2"]
seeds = [0, 1]

[payoff]
starts = 1

[methods.weighted-sum]
n_weights = 3
starts = 1

[methods.nsga2]
pop_size = 8
n_gen = 3
"""


@pytest.mark.slow
@pytest.mark.timeout(120)
def test_a_user_problem_that_raises_is_reported_everywhere(tmp_path):
    """As tried by a user: sweep exits 1 naming the tasks; compare and report still say so."""
    (tmp_path / "broken_problem.py").write_text(BROKEN, encoding="utf-8")
    (tmp_path / "spec.toml").write_text(USER_SPEC, encoding="utf-8")
    env = dict(
        os.environ,
        PYTHONPATH=os.pathsep.join([str(REPO_ROOT), str(tmp_path)]),
        MPLCONFIGDIR=str(tmp_path / ".mpl"),
    )

    def cli(*args):
        return subprocess.run(
            [sys.executable, "-m", "pareto_rovers.cli", *args], capture_output=True, text=True,
            env=env, cwd=tmp_path, timeout=600,
        )  # fmt: skip

    sweep = cli("sweep", "spec.toml", "--out", "out", "--quiet")
    assert sweep.returncode == 1
    errors = [line for line in sweep.stderr.splitlines() if line.startswith("error: ")]
    assert len(errors) == 4 and all("the user's model is broken" in e for e in errors)
    compare = cli("compare", "out")
    assert compare.returncode == 0, compare.stderr
    md = (tmp_path / "out" / "compare" / "compare.md").read_text(encoding="utf-8")
    section = md.split("## broken\n", 1)[1]
    assert "No stored feasible point" in section
    assert section.count("the user's model is broken") == 4
    assert "| nsga2 | 0 of 2 | failed |" in section
    report = cli("report", "out")
    assert report.returncode == 0, report.stderr
    page = (tmp_path / "out" / "report.html").read_text(encoding="utf-8")
    assert page.count("model is broken") >= 8  # the runs table and the failure list
