"""``pareto-rovers compare DIR``: indicators of every method and seed, tables and overlays."""

from __future__ import annotations

import argparse
from pathlib import Path

NAME = "compare"
HELP = "hypervolume, IGD+, coverage, points and spacing of a stored sweep; front overlays"


def add_arguments(p: argparse.ArgumentParser) -> None:
    """Add the command's arguments."""
    p.add_argument("dir", type=Path, metavar="DIR", help="a sweep's output folder")
    p.add_argument("--out", type=Path, help="output folder (default DIR/compare)")


def run(args: argparse.Namespace) -> int:
    """Read, compute, write compare.csv, coverage.csv, compare.md and fronts_<scenario>.png."""
    from ..compare import compare_sweep, summary_markdown
    from ..plots.fronts import front_overlay_data, plot_front_overlay
    from ..plots.style import DPI
    from ..storage import atomic_write_text, save_figure
    from ..sweep.results import load_sweep

    data = load_sweep(args.dir)
    out = args.out if args.out is not None else args.dir / "compare"
    cmp = compare_sweep(data)
    atomic_write_text(out / "compare.csv", cmp.runs.to_csv(index=False, lineterminator="\n"))
    atomic_write_text(out / "coverage.csv", cmp.coverage.to_csv(index=False, lineterminator="\n"))
    md = summary_markdown(cmp, data.path.name)
    atomic_write_text(out / "compare.md", md)
    for scenario in data.scenarios:
        fig = plot_front_overlay(front_overlay_data(data, scenario))
        save_figure(fig, out / f"fronts_{scenario}.png", dpi=DPI)
    print(md)
    print(f"wrote {out}/compare.csv, coverage.csv, compare.md and {len(data.scenarios)} figure(s)")
    return 0
