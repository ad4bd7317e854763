"""Figures, animation and report on a tiny stored sweep: the data steps and the files."""

import os
import re
import stat

import numpy as np
import pytest
from conftest import copy_sweep
from matplotlib.image import imread
from PIL import Image

from pareto_rovers import DesignLayout, evaluate_designs
from pareto_rovers.analysis.selection import choose_point, pooled_front
from pareto_rovers.cli import main
from pareto_rovers.plots.animation import animation_data
from pareto_rovers.plots.convergence import convergence_data
from pareto_rovers.plots.fronts import front_overlay_data
from pareto_rovers.plots.headings import heading_data
from pareto_rovers.plots.paths import path_data
from pareto_rovers.plots.weights import weights_data
from pareto_rovers.solvers.budget import CHECKPOINTS
from pareto_rovers.solvers.scalarize import normalized
from pareto_rovers.storage.sweep_results import load_sweep


@pytest.fixture(scope="module")
def sweep_dir(tiny_built, tmp_path_factory):
    out = copy_sweep(tiny_built, tmp_path_factory.mktemp("plots"))
    return out


@pytest.fixture(scope="module")
def data(sweep_dir):
    return load_sweep(sweep_dir)


def not_blank_png(path):
    img = imread(path)
    assert img.shape[0] > 200 and img.shape[1] > 200
    assert img.reshape(-1, img.shape[-1]).std(axis=0).max() > 0.05  # more than one colour
    assert path.stat().st_size > 10_000


def test_path_data_shades_exactly_the_visited_cells(data):
    s = data.scenario("sim1")
    chosen = choose_point(data, "sim1")
    d = path_data(s, chosen.x)
    ev = evaluate_designs(s, chosen.x)
    assert len(d.cells) == ev.objectives.n_cells[0]
    assert d.f1 == chosen.f1 == ev.f1[0]
    assert d.positions.shape == (s.steps + 1, s.n_agents, 2)
    np.testing.assert_array_equal(d.positions[0], s.start_array)
    (xmin, xmax, ymin, ymax) = d.bbox
    assert (xmax - xmin) * (ymax - ymin) == pytest.approx(ev.objectives.area[0])
    assert d.leader == 3


def test_heading_and_weight_data(data):
    s = data.scenario("sim1")
    chosen = choose_point(data, "sim1")
    h = heading_data(s, chosen.x)
    assert h.degrees.shape == (s.steps + 1, 4)
    assert np.all(h.degrees[0] == 0) and np.all(h.degrees[1, :3] == 0)  # followers start at 0
    np.testing.assert_allclose(np.radians(h.degrees[1:, 3]), DesignLayout(s).headings(chosen.x)[0])
    w = weights_data(s, chosen.x)
    np.testing.assert_allclose(w.W.sum(axis=1), 1.0, atol=1e-9)
    assert w.mask.all()  # complete topology: every edge exists


def test_default_choice_is_the_weighted_sum_point_at_a1(data):
    """Each weighted-sum point is scalarized on its own run's payoff table (seeds differ)."""
    chosen = choose_point(data, "sim1")
    assert chosen.method == "weighted-sum"
    best = []
    for t in data.task_ids("sim1", "weighted-sum"):
        payoff, r = data.payoff(t), data.front(t).data
        F = np.column_stack([-r["f1"], r["f2"]])
        s = normalized(
            F,
            0.5,
            [-payoff["ideal"][0], payoff["ideal"][1]],
            [-payoff["nadir"][0], payoff["nadir"][1]],
        )
        best.append((s.min(), -F[np.argmin(s), 0], data.seed(t)))
    assert len(best) == 2 and best[0][0] != best[1][0]
    value, f1, seed = min(best)
    assert (chosen.f1, chosen.seed) == (f1, seed)
    assert "its run's payoff normalization" in chosen.how


def test_point_n_indexes_the_pooled_front(data):
    front = pooled_front(data, "sim1")
    assert list(front["f1"]) == sorted(front["f1"])
    last = choose_point(data, "sim1", point=len(front) - 1)
    assert last.f1 == front["f1"].iloc[-1]
    with pytest.raises(ValueError, match="out of range"):
        choose_point(data, "sim1", point=len(front))


def test_front_and_convergence_data(data):
    d = front_overlay_data(data, "sim1")
    assert [s.method for s in d.series] == ["weighted-sum", "nsga2"]
    assert all(s.seeds == 2 for s in d.series)
    for s in d.series:
        assert set(s.nd_f1) <= set(s.f1)
    assert d.ideal[0] == max(np.concatenate([s.f1 for s in d.series]))  # area is maximized
    assert d.ideal[1] == min(np.concatenate([s.f2 for s in d.series]))
    c = convergence_data(data, "sim1")
    assert sorted((s.method, s.seed) for s in c.series) == [
        ("nsga2", 0),
        ("nsga2", 1),
        ("weighted-sum", 0),
        ("weighted-sum", 1),
    ]
    runs = data.runs.set_index("task_id")
    for s in c.series:
        # one point per checkpoint; the archive never loses HV; the last is the whole run
        assert len(s.hv) == CHECKPOINTS and np.all(np.diff(s.hv) >= -1e-12)
        assert np.all(np.diff(s.evaluations) >= 0) and np.all(np.diff(s.seconds) >= 0)
        row = runs.loc[f"sim1__{s.method}__seed{s.seed}"]
        assert s.evaluations[-1] == row["evaluations"]
        assert s.seconds[-1] <= row["seconds"]
        assert 0 < s.hv[-1] <= 1.1**2


@pytest.mark.slow
def test_plot_command_writes_every_figure(sweep_dir, capsys):
    out = sweep_dir / "figs"
    assert main(["plot", str(sweep_dir), "--out", str(out)]) == 0
    rover = {f"{k}_sim1.png" for k in ("paths", "headings", "fronts", "convergence", "weights")}
    generic = {"fronts_zdt1.png", "convergence_zdt1.png"}
    assert {p.name for p in out.iterdir()} == rover | generic
    for p in out.iterdir():
        not_blank_png(p)


def test_plot_formats_and_scenario(sweep_dir):
    out = sweep_dir / "figs_vec"
    assert main(["plot", str(sweep_dir), "--out", str(out), "--format", "pdf,svg",
                 "--scenario", "zdt1"]) == 0  # fmt: skip
    names = sorted(p.name for p in out.iterdir())
    assert names == sorted(
        f"{k}_zdt1.{f}" for k in ("fronts", "convergence") for f in ("pdf", "svg")
    )
    assert (out / "fronts_zdt1.pdf").read_bytes()[:4] == b"%PDF"
    assert b"<svg" in (out / "fronts_zdt1.svg").read_bytes()[:500]


@pytest.mark.parametrize(
    "argv, word",
    [
        (["--scenario", "nope"], "--scenario"),
        (["--point", "100000"], "--point"),
        (["--format", "jpg"], "--format"),
    ],
)
def test_plot_bad_flags(sweep_dir, capsys, argv, word):
    out = sweep_dir / "never"
    assert main(["plot", str(sweep_dir), "--out", str(out), *argv]) == 2
    err = capsys.readouterr().err.strip().splitlines()
    assert len(err) == 1 and word in err[0]
    assert not out.exists()


@pytest.mark.slow
def test_animate_writes_a_gif_with_t_plus_one_frames(sweep_dir, data):
    gif = sweep_dir / "anim" / "swarm_sim1.gif"
    assert main(["animate", str(sweep_dir), "--scenario", "sim1", "--out", str(gif.parent)]) == 0
    with Image.open(gif) as im:
        assert im.n_frames == data.scenario("sim1").steps + 1
    # written by the one atomic writer: the usual permissions, no temporary file left
    umask = os.umask(0o022)
    os.umask(umask)
    assert stat.S_IMODE(gif.stat().st_mode) == 0o666 & ~umask
    assert not list(gif.parent.glob(".swarm_sim1.gif.*"))
    d = animation_data(path_data(data.scenario("sim1"), choose_point(data, "sim1").x))
    assert sum(len(c) for c in d.new_cells) == len(d.path.cells)  # every cell enters once


def test_animate_refuses_generic_and_bad_names(sweep_dir, capsys):
    assert main(["animate", str(sweep_dir), "--scenario", "zdt1"]) == 2
    assert main(["animate", str(sweep_dir), "--scenario", "sim1", "--out", "x.png"]) == 2
    err = capsys.readouterr().err.strip().splitlines()
    assert len(err) == 2
    assert "not a rover scenario" in err[0] and "--out: is a folder" in err[1]


@pytest.mark.slow
def test_report_references_only_files_that_exist(sweep_dir):
    assert main(["report", str(sweep_dir)]) == 0
    page = (sweep_dir / "report.html").read_text()
    srcs = re.findall(r"<img src='([^']+)'", page)
    assert len(srcs) >= 7
    for src in srcs:
        assert not src.startswith(("http:", "https:", "/"))
        assert (sweep_dir / src).exists(), src
    assert "http://" not in page and "https://" not in page  # nothing from the network
    for section in ("Runs", "Comparison", "Payoff tables", "beside the paper", "Settings"):
        assert section in page
    assert "0.7000" in page  # the paper's Simulation I weights are shown
    # the settings are what ran, with the payoff table each SLSQP method started from
    settings = page[page.index("<h2>Settings</h2>") :]
    assert "n_weights = 3, starts = 1" in settings and "starts = 1</td>" in settings


def test_report_settings_show_a_stage_s_options_in_parentheses():
    from pareto_rovers.plots.report import _options_text

    hybrid = {"pop_size": 200, "weighted_sum": {"n_weights": 11, "starts": 3}, "epsilon": {}}
    assert _options_text(hybrid) == (
        "pop_size = 200, weighted_sum = (n_weights = 11, starts = 3), epsilon = (defaults)"
    )
