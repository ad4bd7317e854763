"""``pareto-rovers report DIR``: DIR/report.html, one static page with everything."""

from __future__ import annotations

import argparse
from pathlib import Path

from .args import add_choice_arguments

NAME = "report"
HELP = "write DIR/report.html: figures, comparison, payoff tables, settings"


def add_arguments(p: argparse.ArgumentParser) -> None:
    """Add the command's arguments."""
    p.add_argument("dir", type=Path, metavar="DIR", help="a sweep's output folder")
    add_choice_arguments(p)


def run(args: argparse.Namespace) -> int:
    """Render the PNG figures into DIR/figures, then write the page."""
    from ..analysis.compare import compare_sweep
    from ..plots.figures import render_figures
    from ..plots.report import build_report
    from ..storage import atomic_write_text, prepare_output_dir, versions
    from ..sweep.results import load_sweep
    from .common import chosen_points

    data = load_sweep(args.dir)
    chosen = chosen_points(data, data.scenarios, args.point, args.by)
    prepare_output_dir(args.dir)
    figures = render_figures(data, prepare_output_dir(args.dir / "figures"), chosen)
    for scenario in data.scenarios:
        gif = args.dir / "figures" / f"swarm_{scenario}.gif"
        if gif.exists():
            figures[scenario].append(gif)
    page = build_report(data, compare_sweep(data), chosen, figures, versions())
    out = atomic_write_text(args.dir / "report.html", page)
    print(f"wrote {out} ({sum(len(f) for f in figures.values())} figures)")
    return 0
