"""The explorer page in a real browser (Debian's Chromium, driven by Playwright).

The page is opened from ``file://``; clicks are real mouse clicks at the pixel positions
Bokeh's own views report for the points and legend entries.
"""

from __future__ import annotations

import shutil
from pathlib import Path

import numpy as np
import pandas as pd
import pytest
from conftest import copy_sweep

from pareto_rovers import DesignLayout, simulate
from pareto_rovers.cli import main
from pareto_rovers.model.objectives import cell_indices
from pareto_rovers.storage.sweep_results import load_sweep

CHROMIUM = shutil.which("chromium") or shutil.which("chromium-browser")
playwright = pytest.importorskip("playwright.sync_api")
pytestmark = [
    pytest.mark.slow,
    pytest.mark.timeout(120),
    pytest.mark.skipif(CHROMIUM is None, reason="Debian's chromium is not installed"),
]

FLAGS = [
    "--no-sandbox",
    "--disable-gpu",
    "--disable-dev-shm-usage",
    "--disable-background-networking",
    "--disable-component-update",
    "--disable-sync",
    "--no-first-run",
]


@pytest.fixture(scope="module")
def sweep_dir(tiny_built, tmp_path_factory):
    out = copy_sweep(tiny_built, tmp_path_factory.mktemp("explore"))
    assert main(["explore", str(out)]) == 0
    return out


@pytest.fixture(scope="module")
def browser(tmp_path_factory):
    profile = tmp_path_factory.mktemp("chromium-profile")
    with playwright.sync_playwright() as p:
        ctx = p.chromium.launch_persistent_context(
            str(profile),
            executable_path=CHROMIUM,
            args=FLAGS,
            headless=True,
            viewport={"width": 1300, "height": 1200},
            accept_downloads=True,
        )
        yield ctx
        ctx.close()


class Page:
    """One opened explorer page, with what it logged and requested."""

    def __init__(self, ctx, path: Path) -> None:
        self.page = ctx.new_page()
        self.console: list[tuple[str, str]] = []
        self.requests: list[str] = []
        self.page.on("console", lambda m: self.console.append((m.type, m.text)))
        self.page.on("pageerror", lambda e: self.console.append(("pageerror", str(e))))
        self.page.on("request", lambda r: self.requests.append(r.url))
        self.page.goto(path.as_uri())
        self.page.wait_for_function(
            "window.Bokeh && Bokeh.documents.length > 0 && "
            "Bokeh.index.find_one(Bokeh.documents[0].get_model_by_name('sim1:front'))"
        )

    def js(self, code: str, arg=None):
        return self.page.evaluate(code, arg)

    def model_data(self, name: str) -> dict:
        return self.js(
            """(name) => { const m = Bokeh.documents[0].get_model_by_name(name);
               const out = {}; for (const k of Object.keys(m.data)) out[k] = Array.from(m.data[k],
               v => (v && v.length !== undefined && typeof v !== 'string') ? Array.from(v) : v);
               return out; }""",
            name,
        )

    def point_pixel(self, renderer: str, k: int) -> tuple[float, float, int]:
        """Page coordinates of row ``k`` of a front renderer, and its point id."""
        return tuple(
            self.js(
                """([name, k]) => {
                  const doc = Bokeh.documents[0], r = doc.get_model_by_name(name);
                  const fig = doc.get_model_by_name(name.split(':')[0] + ':front');
                  const v = Bokeh.index.find_one(fig), d = r.data_source.data;
                  const rect = v.canvas_view.el.getBoundingClientRect();
                  return [rect.left + v.frame.x_scale.compute(d.f1[k]),
                          rect.top + v.frame.y_scale.compute(d.f2[k]), d.point[k]]; }""",
                [renderer, k],
            )
        )

    def wait_for(self, condition: str, timeout_ms: int = 15000) -> None:
        """Wait until a JavaScript condition holds (bounded: fails after ``timeout_ms``)."""
        self.page.wait_for_function(f"() => {condition}", timeout=timeout_ms)

    def close(self) -> None:
        self.page.close()


@pytest.fixture()
def page(browser, sweep_dir):
    p = Page(browser, sweep_dir / "explore.html")
    yield p
    p.close()


def test_opens_offline_without_errors(page):
    page.page.wait_for_load_state("load")
    page.page.wait_for_function("() => window.Bokeh && Bokeh.documents.length > 0", timeout=15000)
    assert page.requests and all(u.startswith("file:") for u in page.requests), page.requests
    errors = [m for m in page.console if m[0] in ("error", "pageerror")]
    assert not errors, errors


def test_front_renderers_hold_every_stored_point(page, sweep_dir):
    fronts = pd.read_parquet(sweep_dir / "fronts.parquet")
    for scenario in ("sim1", "zdt1"):
        want = fronts[fronts["scenario"] == scenario]
        for method in want["method"].unique():
            got = page.model_data(f"{scenario}:front:{method}")
            assert len(got["f1"]) == (want["method"] == method).sum()
            np.testing.assert_array_equal(
                sorted(got["f1"]), sorted(want.loc[want["method"] == method, "f1"])
            )


def test_click_shows_the_design_as_simulate_computes_it(page, sweep_dir):
    data = load_sweep(sweep_dir)
    x, y, point = page.point_pixel("sim1:points:nsga2", 0)
    page.page.mouse.click(x, y)
    page.wait_for("Bokeh.documents[0].get_model_by_name('sim1:selection').data.point.length > 0")
    table = page.model_data("sim1:selection")
    assert table["point"] == [point]
    path = page.model_data("sim1:path")
    # the stored design of that point, simulated here
    s = data.scenario("sim1")
    names = data.design_columns("sim1")
    row = {c: table[c][0] for c in names}
    tr = simulate(s, np.array([row[c] for c in names]))
    for a in range(s.n_agents):
        np.testing.assert_array_equal(
            np.float32(path["xs"][a]), tr.positions[0, :, a, 0].astype(np.float32)
        )
        np.testing.assert_array_equal(
            np.float32(path["ys"][a]), tr.positions[0, :, a, 1].astype(np.float32)
        )
    # its headings, weights and visited cells too (each point's slice of the page's buffers)
    heads = page.model_data("sim1:headings")
    for a in range(s.n_agents):
        np.testing.assert_array_equal(np.float32(heads["ys"][a]), tr.h[:, a, 0].astype(np.float32))
    W = DesignLayout(s).weights(np.array([row[c] for c in names])[None])[0]
    np.testing.assert_array_equal(np.float32(page.model_data("sim1:weights")["value"]),
                                  W.astype(np.float32).reshape(-1))  # fmt: skip
    cells = page.model_data("sim1:cells")
    want = {tuple(c) for c in cell_indices(tr.positions[0].reshape(-1, 2), s.cell_size)}
    got = {(round(x / s.cell_size - 0.5), round(y / s.cell_size - 0.5))
           for x, y in zip(cells["x"], cells["y"], strict=True)}  # fmt: skip
    assert got == want and len(cells["x"]) == len(want)
    assert "point " + str(point) in page.js(
        "() => Bokeh.documents[0].get_model_by_name('sim1:info').text"
    )


def test_slider_and_play_move_the_rovers(page):
    path = page.model_data("sim1:path")
    for t in (0, 7):
        page.js(f"() => {{ Bokeh.documents[0].get_model_by_name('sim1:slider').value = {t}; }}")
        rovers = page.model_data("sim1:rovers")
        np.testing.assert_array_equal(rovers["x"], [xs[t] for xs in path["xs"]])
        np.testing.assert_array_equal(rovers["y"], [ys[t] for ys in path["ys"]])
        trails = page.model_data("sim1:trails")
        assert all(len(xs) == t + 1 for xs in trails["xs"])
    button = page.js(
        """() => { const v = Bokeh.index.find_one(
             Bokeh.documents[0].get_model_by_name('sim1:play'));
           const r = v.el.getBoundingClientRect(); return [r.left + r.width / 2,
           r.top + r.height / 2]; }"""
    )
    page.page.mouse.click(*button)
    # playing moves the slider on by itself (bounded wait, no fixed sleep)
    page.wait_for("Bokeh.documents[0].get_model_by_name('sim1:slider').value > 7")
    page.page.mouse.click(*button)  # pause
    rovers = page.model_data("sim1:rovers")
    t = page.js("() => Bokeh.documents[0].get_model_by_name('sim1:slider').value")
    np.testing.assert_array_equal(rovers["x"], [xs[t] for xs in path["xs"]])


def test_legend_click_hides_a_method(page):
    where = page.js(
        """() => { const fig = Bokeh.documents[0].get_model_by_name('sim1:front');
           const lv = Bokeh.index.find_one(fig.right[0]);
           const e = lv.entries.find(e => e.label === 'NSGA-II' ||
             (e.label_el && e.label_el.textContent === 'NSGA-II'));
           const r = e.el.getBoundingClientRect();
           return [r.left + 10, r.top + r.height / 2]; }"""
    )
    visible = "() => Bokeh.documents[0].get_model_by_name('sim1:points:nsga2').visible"
    assert page.js(visible) is True
    page.page.mouse.click(*where)
    page.wait_for("!Bokeh.documents[0].get_model_by_name('sim1:points:nsga2').visible")
    assert page.js(visible) is False


def test_download_gives_the_selected_rows(page, tmp_path, sweep_dir):
    """A real box-select drag over the whole frame, then the download button."""
    box = page.js(
        """() => { const v = Bokeh.index.find_one(
             Bokeh.documents[0].get_model_by_name('sim1:front'));
           const r = v.canvas_view.el.getBoundingClientRect(), f = v.frame.bbox;
           return [r.left + f.left + 2, r.top + f.top + 2, r.left + f.right - 2,
                   r.top + f.bottom - 2]; }"""
    )
    page.page.mouse.move(box[0], box[1])
    page.page.mouse.down()
    page.page.mouse.move((box[0] + box[2]) / 2, (box[1] + box[3]) / 2, steps=5)
    page.page.mouse.move(box[2], box[3], steps=5)
    page.page.mouse.up()
    page.wait_for("Bokeh.documents[0].get_model_by_name('sim1:selection').data.point.length > 0")
    button = page.js(
        """() => { const v = Bokeh.index.find_one(
             Bokeh.documents[0].get_model_by_name('sim1:download'));
           const r = v.el.getBoundingClientRect(); return [r.left + r.width / 2,
           r.top + r.height / 2]; }"""
    )
    with page.page.expect_download() as info:
        page.page.mouse.click(*button)
    target = tmp_path / "selection.csv"
    info.value.save_as(target)
    got = pd.read_csv(target)
    fronts = pd.read_parquet(sweep_dir / "fronts.parquet")
    sim1 = fronts[fronts["scenario"] == "sim1"]
    assert len(got) == len(sim1) and sorted(got["point"]) == list(range(len(sim1)))
    data = load_sweep(sweep_dir)
    names = data.design_columns("sim1")
    assert set(names) <= set(got.columns)
    merged = got.merge(sim1, on=["f1", "f2"], suffixes=("", "_stored"))
    assert len(merged) == len(sim1)
    for c in names:
        np.testing.assert_allclose(merged[c], merged[c + "_stored"], rtol=1e-15)


def test_generic_problem_shows_design_bars(page):
    x, y, point = page.point_pixel("zdt1:points:nsga2", 0)
    page.js(
        """() => { const t = Bokeh.documents[0].get_model_by_name('scenarios'); t.active = 1; }"""
    )
    page.wait_for(
        "Bokeh.index.find_one(Bokeh.documents[0].get_model_by_name('zdt1:front'))"
        ".canvas_view.el.getBoundingClientRect().width > 0"
    )
    x, y, point = page.point_pixel("zdt1:points:nsga2", 0)
    page.page.mouse.click(x, y)
    page.wait_for("Bokeh.documents[0].get_model_by_name('zdt1:bars').data.top.length > 0")
    bars = page.model_data("zdt1:bars")
    assert len(bars["top"]) == 30 and min(bars["top"]) >= 0.0


def test_explore_refuses_bad_flags(sweep_dir, tmp_path, capsys):
    for flags, key in (
        (["--ref", "1"], "--ref"),
        (["--out", str(tmp_path / "page.txt")], "--out"),
        (["--scenario", "nope"], "--scenario"),
    ):
        assert main(["explore", str(sweep_dir), *flags]) == 2
        lines = capsys.readouterr().err.strip().splitlines()
        assert len(lines) == 1 and key in lines[0]
    assert not (tmp_path / "page.txt").exists()


@pytest.fixture(scope="module")
def stressed_dir(tiny_built, tmp_path_factory):
    """A tiny sweep whose pooled fronts were stressed (``stress --all``), then explored."""
    out = copy_sweep(tiny_built, tmp_path_factory.mktemp("explore-stressed"))
    argv = ["stress", str(out), "--all", "--trials", "30", "--heading-noise", "0.02",
            "--target-tol", "1"]  # fmt: skip
    assert main(argv) == 0
    assert main(["explore", str(out)]) == 0
    return out


def test_a_stressed_point_shows_its_histograms_and_the_robust_front_toggles(browser, stressed_dir):
    page = Page(browser, stressed_dir / "explore.html")
    try:
        errors = [m for m in page.console if m[0] in ("error", "pageerror")]
        assert not errors, errors
        # a point of the pooled front (stressed: its kept_pct is a number)
        renderer, k = page.js(
            """() => { const doc = Bokeh.documents[0];
               for (const m of ['weighted-sum', 'nsga2']) {
                 const d = doc.get_model_by_name('sim1:front:' + m).data;
                 for (let k = 0; k < d.kept_pct.length; k++)
                   if (d.kept_pct[k] === d.kept_pct[k]) return ['sim1:points:' + m, k]; } }"""
        )
        x, y, point = page.point_pixel(renderer, k)
        page.page.mouse.click(x, y)
        page.wait_for("Bokeh.documents[0].get_model_by_name('sim1:hist0').data.left.length > 0")
        trials = pd.read_parquet(stressed_dir / "stress" / "sim1" / "robust_trials.parquet")
        robust = pd.read_parquet(stressed_dir / "stress" / "sim1" / "robust.parquet")
        stored = load_sweep(stressed_dir)
        pooled_f1 = page.js(
            f"() => Bokeh.documents[0].get_model_by_name('sim1:store').data.f1[{point}]"
        )
        row = int(np.flatnonzero(robust["f1"].to_numpy() == pooled_f1)[0])
        for j, measure in enumerate(("f1", "f2", "target_miss")):
            want, _ = np.histogram(trials.loc[trials["point"] == row, measure], bins=20)
            got = page.model_data(f"sim1:hist{j}")["top"]
            np.testing.assert_array_equal(np.float32(got), np.float32(want))
        share = robust.loc[row, "feasible_share"]
        assert f"{100 * share:.1f}%" in page.js(
            "() => Bokeh.documents[0].get_model_by_name('sim1:histinfo').text"
        )
        table = page.model_data("sim1:selection")
        assert table["kept_pct"] == [pytest.approx(100 * share)]
        # the robust front is drawn hidden; its legend entry shows it
        visible = "() => Bokeh.documents[0].get_model_by_name('sim1:robust').visible"
        assert page.js(visible) is False
        where = page.js(
            """() => { const fig = Bokeh.documents[0].get_model_by_name('sim1:front');
               const lv = Bokeh.index.find_one(fig.right[0]);
               const e = lv.entries.find(e => (e.label || (e.label_el &&
                 e.label_el.textContent) || '').startsWith('robust front'));
               const r = e.el.getBoundingClientRect();
               return [r.left + 10, r.top + r.height / 2]; }"""
        )
        page.page.mouse.click(*where)
        page.wait_for("Bokeh.documents[0].get_model_by_name('sim1:robust').visible")
        assert stored.robust["sim1"][0]["robust_front"].any()
    finally:
        page.close()
