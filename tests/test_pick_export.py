"""Decision making on stored fronts (`pick`, `--by`) and the exported plan (`export`)."""

from __future__ import annotations

import dataclasses
import json

import numpy as np
import pandas as pd
import pytest
from conftest import copy_sweep

from pareto_rovers import simulate
from pareto_rovers.analysis.selection import Rule, choose_point
from pareto_rovers.cli import main
from pareto_rovers.export.plan import build_plan, yaw_from_heading
from pareto_rovers.storage.sweep_results import load_sweep


@pytest.fixture(scope="module")
def sweep_dir(tiny_built, tmp_path_factory):
    out = copy_sweep(tiny_built, tmp_path_factory.mktemp("pick"))
    return out


@pytest.fixture(scope="module")
def data(sweep_dir):
    return load_sweep(sweep_dir)


def hand_made(data, points):
    """The sweep with sim1's nsga2 front replaced by hand-made (f1, f2) points."""
    fr = data.fronts
    keep = fr[fr["method"] != "nsga2"]
    ws = keep[keep["method"] == "weighted-sum"]
    template = ws.iloc[[0] * len(points)].copy()
    template["method"] = "nsga2"
    template["f1"] = [p[0] for p in points]
    template["f2"] = [p[1] for p in points]
    # the weighted-sum front is far worse than every hand-made point: out of the pooled front
    worse = ws.assign(f1=-1.0, f2=1e9)
    return dataclasses.replace(data, fronts=pd.concat([worse, template], ignore_index=True))


# an obvious knee at (9, 1): cheap area up to f1 = 9, expensive beyond (f1 maximized)
KNEE = [(f, f / 9) for f in (0, 2, 4, 6, 8, 9)] + [
    (f, 1 + (f - 9) * 9) for f in (9.2, 9.4, 9.6, 9.8, 10)
]


def test_knee_of_a_hand_made_front(data):
    c = choose_point(hand_made(data, KNEE), "sim1", rule=Rule.parse("knee"))
    assert (c.f1, c.f2) == (9, 1)
    assert "knee" in c.how and "HighTradeoffPoints" in c.how


def test_knee_pins_the_sign_of_f1(data):
    """Read as if f1 were minimized, the same numbers have no knee at (9, 1)."""
    mirrored = [(10 - f1, f2) for f1, f2 in KNEE]  # the same shape with f1 maximized
    c = choose_point(hand_made(data, mirrored), "sim1", rule=Rule.parse("knee"))
    # the mirror image of (9, 1) is dominated: no knee stands out, and the point nearest the
    # ideal is taken
    assert (c.f1, c.f2) == (10, 0)


def test_reference_point_on_a_hand_made_front(data):
    # normalized: z1 = (10 - f1) / 10, z2 = f2 / 10; ref (6, 0.5) -> (0.4, 0.05);
    # ASF max(z - r): (6, 2/3) -> 0.0167, (8, 8/9) -> 0.0389, (4, 4/9) -> 0.2: (6, 2/3) wins
    c = choose_point(hand_made(data, KNEE), "sim1", rule=Rule.parse("ref=6,0.5"))
    assert (c.f1, c.f2) == (6, 6 / 9)


def test_a1_rule_at_the_scenario_a1_is_the_default(data):
    a1 = data.scenario("sim1").a1
    default = choose_point(data, "sim1")
    by = choose_point(data, "sim1", rule=Rule.parse(f"a1={a1}"))
    assert (default.f1, default.f2, default.method, default.seed) == (
        by.f1,
        by.f2,
        by.method,
        by.seed,
    )
    np.testing.assert_array_equal(default.x, by.x)


def test_point_rule_equals_point_flag(data):
    a = choose_point(data, "sim1", point=2)
    b = choose_point(data, "sim1", rule=Rule.parse("point=2"))
    np.testing.assert_array_equal(a.x, b.x)


@pytest.mark.parametrize(
    "text, reason",
    [("kne", "is not a rule"), ("a1=1.5", "a1 needs"), ("a1=x", "a1 needs"),
     ("ref=1", "ref needs"), ("ref=1,inf", "ref needs"), ("point=-1", "point needs"),
     ("knee=3", "is not a rule")],
)  # fmt: skip
def test_bad_rules_are_refused(text, reason):
    with pytest.raises(ValueError, match=reason):
        Rule.parse(text)


@pytest.mark.parametrize("cmd", ["pick", "export", "explore", "plot", "animate"])
def test_bad_by_exits_2_with_one_line(sweep_dir, cmd, capsys):
    assert main([cmd, str(sweep_dir), "--scenario", "sim1", "--by", "a1=7"]) == 2
    lines = capsys.readouterr().err.strip().splitlines()
    assert len(lines) == 1 and "--by" in lines[0] and "a1" in lines[0]


def test_pick_prints_the_point_and_the_rule(sweep_dir, capsys):
    assert main(["pick", str(sweep_dir), "--scenario", "sim1", "--by", "knee"]) == 0
    out = capsys.readouterr().out
    assert "f1 =" in out and "knee" in out and "agent 3" in out and "leader headings" in out


def test_yaw_convention():
    """Heading clockwise from +Y; ROS yaw counterclockwise from +X, in (-pi, pi]."""
    h = np.array([0.0, np.pi / 2, -np.pi / 2, np.pi, -np.pi, np.pi / 4])
    np.testing.assert_allclose(
        yaw_from_heading(h), [np.pi / 2, 0.0, np.pi, -np.pi / 2, -np.pi / 2, np.pi / 4]
    )
    yaw = yaw_from_heading(np.linspace(-10, 10, 1001))
    assert np.all(yaw > -np.pi) and np.all(yaw <= np.pi)


def test_a_straight_plus_y_path_has_yaw_pi_over_2(data):
    s = data.scenario("sim1")
    x = np.r_[np.full(12, 0.25), np.zeros(s.steps)]
    table = build_plan(s, x, method="m", seed=0, rule="r", how="h").rover_table(s.leader)
    np.testing.assert_allclose(table["yaw"], np.pi / 2)
    assert (np.diff(table["y"]) > 0).all() and (table["x"] == table["x"][0]).all()


def test_export_round_trip(sweep_dir, data, tmp_path):
    out = tmp_path / "plan"
    assert main(["export", str(sweep_dir), "--scenario", "sim1", "--by", "knee",
                 "--out", str(out)]) == 0  # fmt: skip
    plan = json.loads((out / "plan.json").read_text())
    chosen = choose_point(data, "sim1", rule=Rule.parse("knee"))
    np.testing.assert_array_equal(plan["design"], chosen.x)
    assert plan["rule"] == "knee" and plan["method"] == chosen.method
    assert set(plan["units"]) >= {"t", "x, y", "heading", "yaw"}
    tr = simulate(data.scenario("sim1"), chosen.x)
    for a, name in enumerate(plan["rover_files"]):
        csv = pd.read_csv(out / name)
        assert list(csv.columns) == ["t", "x", "y", "z", "yaw"]
        np.testing.assert_array_equal(csv["x"], tr.positions[0, :, a, 0])
        np.testing.assert_array_equal(csv["y"], tr.positions[0, :, a, 1])
        np.testing.assert_array_equal(csv["yaw"], yaw_from_heading(tr.headings[0, :, a]))
        poses = plan["rovers"][a]["poses"]
        np.testing.assert_array_equal([p["x"] for p in poses], tr.positions[0, :, a, 0])
        np.testing.assert_array_equal([p["heading"] for p in poses], tr.headings[0, :, a])
    assert plan["f1"] == chosen.f1 and plan["f2"] == chosen.f2


def test_explorer_marks_the_by_choice_and_every_pick(data):
    from pareto_rovers.plots.explorer_data import explorer_data

    [v] = explorer_data(data, ["sim1"], ref=(9000.0, 12.0), rule=Rule.parse("knee"))
    assert set(v.picks) == {"by", "knee", "a1", "ref"}
    assert v.picks["by"][0] == v.picks["knee"][0]
    knee = choose_point(data, "sim1", rule=Rule.parse("knee"))
    row = v.points.iloc[v.picks["knee"][0]]
    assert (row["f1"], row["f2"], row["method"]) == (knee.f1, knee.f2, knee.method)
    # every stored point, simulated: positions as simulate() computes them (float32)
    i = 3
    tr = simulate(data.scenario("sim1"), v.designs[i])
    np.testing.assert_array_equal(
        v.rover.positions[i], tr.positions[0].transpose(1, 0, 2).astype(np.float32)
    )
    assert len(v.points) == len(data.fronts[data.fronts["scenario"] == "sim1"])


def test_pick_and_export_default_rule_on_a_generic_problem(sweep_dir, capsys, tmp_path):
    assert main(["pick", str(sweep_dir), "--scenario", "zdt1"]) == 0
    out = capsys.readouterr().out
    assert "zdt1: f1 =" in out and "design: x_0" in out
    # export refuses a generic problem in one line, nothing written
    assert main(["export", str(sweep_dir), "--scenario", "zdt1", "--out", str(tmp_path / "p")]) == 2
    assert not (tmp_path / "p").exists()


def test_export_records_the_default_a1_and_removes_stale_rover_files(sweep_dir, data, tmp_path):
    out = tmp_path / "plan"
    out.mkdir()
    (out / "rover_9.csv").write_text("stale\n")
    assert main(["export", str(sweep_dir), "--scenario", "sim1", "--out", str(out)]) == 0
    plan = json.loads((out / "plan.json").read_text())
    assert plan["rule"] == f"a1={data.scenario('sim1').a1:g}"
    assert sorted(p.name for p in out.glob("rover_*.csv")) == plan["rover_files"]


def test_yaw_never_reaches_minus_pi():
    h = np.nextafter(-np.pi / 2, -np.inf)  # np.mod rounds this up to 2 pi
    assert yaw_from_heading(h) == np.pi


def test_explorer_page_of_a_scenario_without_points(data):
    from pareto_rovers.plots.explorer import explorer_page
    from pareto_rovers.plots.explorer_data import explorer_data

    empty = dataclasses.replace(data, fronts=data.fronts.iloc[0:0])
    views = explorer_data(empty, ["sim1", "zdt1"])
    assert all(len(v.points) == 0 and not v.picks for v in views)
    assert "<html" in explorer_page(views, "empty").lower()


def test_explore_out_is_a_folder_never_a_page(sweep_dir, tmp_path, capsys):
    folder = tmp_path / "page.html"
    folder.mkdir()
    assert main(["explore", str(sweep_dir), "--out", str(folder)]) == 2
    assert "is a folder" in capsys.readouterr().err
    assert not list(folder.iterdir())
    # a folder named so is where the page goes; a folder in the page's way is refused
    assert main(["explore", str(sweep_dir), "--out", str(tmp_path / "pages")]) == 0
    assert (tmp_path / "pages" / "explore.html").is_file()
    (tmp_path / "blocked" / "explore.html").mkdir(parents=True)
    capsys.readouterr()
    assert main(["explore", str(sweep_dir), "--out", str(tmp_path / "blocked")]) == 2
    assert "explore.html: is a folder" in capsys.readouterr().err
