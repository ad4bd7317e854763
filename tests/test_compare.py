"""compare on a sweep folder whose fronts are known: indicators by hand, then the CLI.

The folder is written by the real runner (``run_sweep``) from an executor that returns
hand-made fronts, so every indicator has a value computed by hand below. The rover scenario
gets the same normalized staircase as the generic one, mirrored onto f1 (an area, maximized):
its indicators must come out the same.
"""

from __future__ import annotations

import math
import shutil

import numpy as np
import pandas as pd
import pytest
from conftest import CONFIGS_DIR

from pareto_rovers import DesignLayout, load_scenario
from pareto_rovers.analysis.compare import compare_sweep
from pareto_rovers.cli import main
from pareto_rovers.front import MIN_SENSES, ROVER_SENSES, Front
from pareto_rovers.storage.sweep_results import load_sweep
from pareto_rovers.sweep.runner import run_sweep
from pareto_rovers.sweep.spec import load_spec
from pareto_rovers.sweep.tasks import TaskOutcome

SPEC = """\
[sweep]
scenarios = ["pymoo:zdt1", "sim1.toml"]
methods = ["weighted-sum", "epsilon-constraint", "nsga2"]
seeds = [0, 1]
"""
#: Normalized (u, v) points of every task; the union's ideal is (0, 0) and nadir (1, 1).
POINTS = {
    ("weighted-sum", 0): [(0.0, 1.0), (1.0, 0.0)],
    ("weighted-sum", 1): [(0.0, 1.0), (0.5, 0.5), (1.0, 0.0)],
    ("epsilon-constraint", 0): [],
    ("epsilon-constraint", 1): [],
    ("nsga2", 0): [(0.25, 0.6)],
    ("nsga2", 1): [(0.5, 0.4)],
}
# Reference front = non-dominated union: (0,1), (0.25,0.6), (0.5,0.4), (1,0); (0.5,0.5) is
# dominated by (0.5,0.4). Its hypervolume (reference 1.1), sweeping u:
#   [0, 0.25] x (1.1-1.0) = 0.025;  [0.25, 0.5] x (1.1-0.6) = 0.125;
#   [0.5, 1] x (1.1-0.4) = 0.35;    [1, 1.1] x (1.1-0) = 0.11;        total 0.61
REF_HV = 0.61
# hv: ws0 = 0.1 + 0.11 = 0.21 (box of (0,1) to u = 1, then (1,0)); ws1 = 0.46 (see
# test_indicators); nsga2_0 = 0.85 x 0.5 = 0.425; nsga2_1 = 0.6 x 0.7 = 0.42.
# igd_plus (mean over the 4 reference points of the nearest d+):
#   ws0: 0, 0.4 (from (0,1) to (0.25,0.6)), 0.5 (from (1,0) to (0.5,0.4)), 0  -> 0.9 / 4
#   ws1: 0, 0.25, 0.1, 0                                                     -> 0.35 / 4
#   nsga2_0 (0.25,0.6): 0.25, 0, 0.2, 0.6                                     -> 1.05 / 4
#   nsga2_1 (0.5,0.4):  0.5, 0.25, 0, 0.4                                     -> 1.15 / 4
EXPECTED = {
    ("weighted-sum", 0): dict(n_points=2, hv=0.21, igd_plus=0.9 / 4, spacing=0.0),
    ("weighted-sum", 1): dict(n_points=3, hv=0.46, igd_plus=0.35 / 4, spacing=0.0),
    ("epsilon-constraint", 0): dict(n_points=0, hv=0.0, igd_plus=math.inf, spacing=math.nan),
    ("epsilon-constraint", 1): dict(n_points=0, hv=0.0, igd_plus=math.inf, spacing=math.nan),
    ("nsga2", 0): dict(n_points=1, hv=0.425, igd_plus=1.05 / 4, spacing=math.nan),
    ("nsga2", 1): dict(n_points=1, hv=0.42, igd_plus=1.15 / 4, spacing=math.nan),
}
# Coverage of pooled fronts: ws = {(0,1),(0.5,0.5),(1,0)}, nsga2 = {(0.25,0.6),(0.5,0.4)}.
#   C(ws, nsga2) = 0 (no ws point is <= either); C(nsga2, ws) = 1/3 ((0.5,0.4) <= (0.5,0.5));
#   an empty A covers nothing (0); an empty B gives nan.
COVERAGE = {
    ("weighted-sum", "epsilon-constraint"): math.nan,
    ("weighted-sum", "nsga2"): 0.0,
    ("epsilon-constraint", "weighted-sum"): 0.0,
    ("epsilon-constraint", "nsga2"): 0.0,
    ("nsga2", "weighted-sum"): 1 / 3,
    ("nsga2", "epsilon-constraint"): math.nan,
}


class KnownFronts:
    """An executor that 'computes' the hand-made fronts above."""

    description = "known fronts"

    def __init__(self, sim1):
        self.rover_names = DesignLayout(sim1).names

    def run(self, jobs):
        for task, _ in jobs:
            uv = np.array(POINTS[(task.method, task.seed)], float).reshape(-1, 2)
            if task.kind == "rover":  # area 300 at u = 0 down to 100 at u = 1; error 10 v
                f1, f2 = 300 - 200 * uv[:, 0], 10 * uv[:, 1]
                names, senses = self.rover_names, ROVER_SENSES
            else:
                f1, f2 = uv[:, 0], uv[:, 1]
                names, senses = [f"x_{k}" for k in range(30)], MIN_SENSES
            X = np.full((len(uv), len(names)), 0.25)
            front = Front.from_points(
                X, f1, f2, np.ones(len(uv), bool), names=names, scenario=task.scenario,
                method=task.method, seed=task.seed, senses=senses,
                meta={"evaluations": 10 * len(uv), "message": f"{len(uv)} points"},
            )  # fmt: skip
            assert len(front) == len(uv)
            yield TaskOutcome(task, "ok" if len(front) else "empty", front, 0.5, 10 * len(uv),
                              front.message)  # fmt: skip


@pytest.fixture(scope="module")
def sweep_dir(tmp_path_factory):
    folder = tmp_path_factory.mktemp("compare")
    shutil.copy(CONFIGS_DIR / "sim1.toml", folder / "sim1.toml")
    (folder / "spec.toml").write_text(SPEC, encoding="utf-8")
    plan = load_spec(folder / "spec.toml")
    out = folder / "known"
    result = run_sweep(plan, out, KnownFronts(load_scenario(CONFIGS_DIR / "sim1.toml")))
    assert result.ran == 12 and result.failed == 0
    return out


@pytest.fixture(scope="module")
def comparison(sweep_dir):
    return compare_sweep(load_sweep(sweep_dir))


def close(a, b) -> bool:
    if math.isnan(b):
        return math.isnan(a)
    if math.isinf(b):
        return a == b
    return math.isclose(a, b, rel_tol=1e-12, abs_tol=1e-12)


def test_bounds_per_scenario(comparison):
    b = comparison.bounds
    assert list(b) == ["zdt1", "sim1"]
    np.testing.assert_allclose(b["zdt1"]["ideal"], [0.0, 0.0], atol=1e-15)
    np.testing.assert_allclose(b["zdt1"]["nadir"], [1.0, 1.0], atol=1e-15)
    # natural units for rovers: the ideal has the largest area and the smallest error
    np.testing.assert_allclose(b["sim1"]["ideal"], [300.0, 0.0], atol=1e-12)
    np.testing.assert_allclose(b["sim1"]["nadir"], [100.0, 10.0], atol=1e-12)
    for s in ("zdt1", "sim1"):
        assert b[s]["reference_points"] == 4
        assert b[s]["reference_hv"] == pytest.approx(REF_HV, abs=1e-12)
        assert b[s]["reference"] == 1.1


@pytest.mark.parametrize("scenario", ["zdt1", "sim1"])
def test_run_rows_match_hand_values(comparison, scenario):
    runs = comparison.runs[comparison.runs["scenario"] == scenario]
    assert len(runs) == 6
    for row in runs.itertuples():
        want = EXPECTED[(row.method, row.seed)]
        assert row.n_points == want["n_points"]
        for key in ("hv", "igd_plus", "spacing"):
            assert close(getattr(row, key), want[key]), (row.method, row.seed, key)
        assert close(row.hv_ratio, want["hv"] / REF_HV)
        assert row.status == ("ok" if want["n_points"] else "empty")


@pytest.mark.parametrize("scenario", ["zdt1", "sim1"])
def test_coverage_rows_match_hand_values(comparison, scenario):
    cov = comparison.coverage[comparison.coverage["scenario"] == scenario]
    got = {(r.a, r.b): r.coverage for r in cov.itertuples()}
    assert set(got) == set(COVERAGE)
    for pair, want in COVERAGE.items():
        assert close(got[pair], want), pair


def test_summary_means_and_spread_over_seeds(comparison):
    s = comparison.summary.set_index(["scenario", "method"])
    ws = s.loc[("zdt1", "weighted-sum")]
    assert ws["seeds"] == 2
    assert ws["hv_mean"] == pytest.approx(0.335, abs=1e-12)
    assert ws["hv_std"] == pytest.approx(0.25 / math.sqrt(2), abs=1e-12)  # sample std
    assert (ws["hv_min"], ws["hv_max"]) == pytest.approx((0.21, 0.46), abs=1e-12)
    assert ws["igd_plus_mean"] == pytest.approx((0.9 + 0.35) / 8, abs=1e-12)
    assert ws["n_points_mean"] == 2.5
    nsga2 = s.loc[("sim1", "nsga2")]
    assert nsga2["hv_mean"] == pytest.approx(0.4225, abs=1e-12)
    assert nsga2["hv_ratio_mean"] == pytest.approx(0.4225 / REF_HV, abs=1e-12)
    assert nsga2["hv_std"] == pytest.approx(0.005 / math.sqrt(2), abs=1e-12)


def test_compare_cli_writes_tables_markdown_and_figures(sweep_dir, comparison, capsys):
    code = main(["compare", str(sweep_dir)])
    captured = capsys.readouterr()
    assert code == 0, captured.err
    out = sweep_dir / "compare"
    assert sorted(p.name for p in out.iterdir()) == ["compare.csv", "compare.md", "coverage.csv"]
    # the front overlays are drawn once, by the figure renderer, into DIR/figures
    figures = sweep_dir / "figures"
    assert {"fronts_sim1.png", "fronts_zdt1.png"} <= {p.name for p in figures.iterdir()}
    runs = pd.read_csv(out / "compare.csv")
    assert list(runs.columns) == list(comparison.runs.columns)
    assert len(runs) == 12
    np.testing.assert_allclose(runs["hv"], comparison.runs["hv"], rtol=0, atol=1e-15)
    cov = pd.read_csv(out / "coverage.csv")
    assert list(cov.columns) == ["scenario", "a", "b", "coverage"] and len(cov) == 12

    md = (out / "compare.md").read_text(encoding="utf-8")
    assert md in captured.out  # the summary is printed too
    for scenario in ("zdt1", "sim1"):
        section = md.split(f"## {scenario}\n", 1)[1].split("\n## ", 1)[0]
        assert "| method | seeds | HV | HV ratio | IGD+ | points | spacing |" in section
        rows = {line.split(" | ")[0][2:]: line for line in section.splitlines()
                if line.startswith("| ") and (" | 2 | " in line or " | 2 (" in line)}  # fmt: skip
        assert set(rows) == {"weighted-sum", "epsilon-constraint", "nsga2"}
        # both epsilon-constraint tasks ran and found nothing: said, not hidden
        assert rows["epsilon-constraint"].startswith("| epsilon-constraint | 2 (2 empty) | 0.0000")
        assert rows["weighted-sum"].startswith(
            "| weighted-sum | 2 | 0.3350 ± 0.1768 (0.2100-0.4600) | 0.549 |"
        )
        assert rows["nsga2"].startswith("| nsga2 | 2 | 0.4225 ± 0.0035 (0.4200-0.4250) | 0.693 |")
        assert "Coverage C(row, column)" in section
    assert "Ideal (f1, f2) = (300, 0), nadir = (100, 10)" in md

    for scenario in ("zdt1", "sim1"):
        png = (figures / f"fronts_{scenario}.png").read_bytes()
        assert png.startswith(b"\x89PNG\r\n\x1a\n")
        assert len(png) > 20_000, len(png)  # a drawn figure, not an empty canvas
        import matplotlib.image

        img = matplotlib.image.imread(figures / f"fronts_{scenario}.png")
        assert img.shape[0] > 300 and img.shape[1] > 400
        assert img[..., :3].std() > 0.05  # not a blank image


def test_compare_cli_refuses_a_folder_that_is_not_a_sweep(tmp_path, capsys):
    for target in (tmp_path / "absent", tmp_path):
        code = main(["compare", str(target)])
        captured = capsys.readouterr()
        assert code == 2
        lines = captured.err.strip().splitlines()
        assert len(lines) == 1 and lines[0].startswith(f"error: {target}"), captured.err
    assert list(tmp_path.iterdir()) == []


def test_compare_cli_refuses_a_foreign_fronts_table(sweep_dir, tmp_path, capsys):
    bad = tmp_path / "bad"
    shutil.copytree(sweep_dir, bad, ignore=shutil.ignore_patterns("compare"))
    pd.DataFrame({"a": [1.0]}).to_parquet(bad / "fronts.parquet")
    code = main(["compare", str(bad)])
    captured = capsys.readouterr()
    assert code == 2
    lines = captured.err.strip().splitlines()
    assert len(lines) == 1 and "fronts.parquet" in lines[0], captured.err
    assert not (bad / "compare").exists()


def test_runner_kept_the_known_fronts_exactly(sweep_dir):
    data = load_sweep(sweep_dir)
    f = data.front("sim1__weighted-sum__seed1")
    np.testing.assert_array_equal(f.f1, [100.0, 200.0, 300.0])
    np.testing.assert_array_equal(f.f2, [0.0, 5.0, 10.0])
    assert f.senses == ROVER_SENSES and data.is_rover("sim1") and not data.is_rover("zdt1")
    assert len(data.front("zdt1__epsilon-constraint__seed0")) == 0
    assert set(data.runs["status"]) == {"ok", "empty"}
