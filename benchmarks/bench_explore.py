"""The explorer page of the main job: its size, the time to write it and to open it.

Writes the page of a finished sweep (default ``results/paper``, the README's main job) with
``pareto-rovers explore``, then opens it from ``file://`` in headless Chromium (Debian's, via
Playwright) five times and reports the time until it is interactive: Bokeh has rendered the
first scenario's front and drawn its first design (the paths panel holds data). Saves a
screenshot to ``docs/explore.png``.

    python benchmarks/bench_explore.py [--sweep results/paper] [--runs 5]
"""

from __future__ import annotations

import argparse
import shutil
import statistics
import subprocess
import sys
import time
from pathlib import Path

from figures_json import add_json_flag, write_figures

ROOT = Path(__file__).resolve().parents[1]
FLAGS = [
    "--no-sandbox",
    "--disable-gpu",
    "--disable-dev-shm-usage",
    "--disable-background-networking",
    "--disable-component-update",
    "--disable-sync",
    "--no-first-run",
]
READY = """() => { if (!(window.Bokeh && Bokeh.documents.length)) return false;
  const doc = Bokeh.documents[0], name = doc.roots()[0].tabs[0].title;
  const fig = doc.get_model_by_name(name + ':front');
  const path = doc.get_model_by_name(name + ':path') || doc.get_model_by_name(name + ':bars');
  return !!(fig && Bokeh.index.find_one(fig) && path &&
            (path.data.xs || path.data.top).length > 0); }"""


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--sweep", default=str(ROOT / "results" / "paper"))
    ap.add_argument("--runs", type=int, default=5)
    add_json_flag(ap)
    args = ap.parse_args()
    from playwright.sync_api import sync_playwright

    exe = Path(sys.executable).parent / "pareto-rovers"
    page_file = Path(args.sweep) / "explore.html"  # where explore writes it
    t0 = time.perf_counter()
    subprocess.run([str(exe), "explore", args.sweep, "--out", args.sweep], check=True)
    written = time.perf_counter() - t0
    size = page_file.stat().st_size / 1e6
    chromium = shutil.which("chromium") or shutil.which("chromium-browser")
    times = []
    with sync_playwright() as p:
        browser = p.chromium.launch(executable_path=chromium, args=FLAGS, headless=True)
        for _ in range(args.runs):
            page = browser.new_page(viewport={"width": 1250, "height": 1150})
            t = time.perf_counter()
            page.goto(page_file.as_uri())
            page.wait_for_function(READY, polling=20)
            times.append(time.perf_counter() - t)
            page.close()
        page = browser.new_page(viewport={"width": 1250, "height": 1150})
        page.goto(page_file.as_uri())
        page.wait_for_function(READY, polling=20)
        page.wait_for_timeout(500)
        page.screenshot(path=str(ROOT / "docs" / "explore.png"), full_page=True)
        browser.close()
    print(f"page {page_file}: {size:.1f} MB (budget 15 MB), written in {written:.1f} s")
    print(f"interactive after {statistics.median(times):.2f} s median of {len(times)} "
          f"(min {min(times):.2f}, max {max(times):.2f}; budget 3 s)")  # fmt: skip
    print(f"screenshot: {ROOT / 'docs' / 'explore.png'}")
    write_figures(
        args.json,
        {"megabytes": size, "written_seconds": written,
         "interactive_seconds": statistics.median(times)},
    )  # fmt: skip


if __name__ == "__main__":
    main()
