"""``pareto-rovers report DIR``: report.html, one static page with everything."""

from __future__ import annotations

import argparse

from .args import add_choice_arguments, add_dir_argument, add_out_argument

NAME = "report"
HELP = "write report.html (in DIR, or --out): figures, comparison, payoff tables, settings"


def add_arguments(p: argparse.ArgumentParser) -> None:
    """Add the command's arguments."""
    add_dir_argument(p)
    add_choice_arguments(p)
    add_out_argument(p, "DIR; the figures go to its figures/", "report.html")


def run(args: argparse.Namespace) -> int:
    """Render the PNG figures into the output folder's figures/, then write the page.

    A swarm GIF that ``animate`` wrote to the output folder's ``figures/`` (or to
    ``DIR/figures``) is shown too.
    """
    from ..analysis.compare import compare_sweep
    from ..plots.figures import render_figures
    from ..plots.report import build_report
    from ..storage import atomic_write_text, check_writable_dir, prepare_output_dir, versions
    from ..storage.sweep_results import load_sweep
    from .common import chosen_points

    data = load_sweep(args.dir)
    out = args.out if args.out is not None else args.dir
    check_writable_dir(out / "figures")
    chosen = chosen_points(data, data.scenarios, args.point, args.by)
    prepare_output_dir(out)
    figures = render_figures(data, prepare_output_dir(out / "figures"), chosen)
    for scenario in data.scenarios:
        gifs = [f / f"swarm_{scenario}.gif" for f in (out / "figures", args.dir / "figures")]
        found = [g for g in gifs if g.exists()]
        if found:
            figures[scenario].append(found[0])
    page = build_report(data, compare_sweep(data), chosen, figures, versions(), folder=out)
    written = atomic_write_text(out / "report.html", page)
    print(f"wrote {written} ({sum(len(f) for f in figures.values())} figures)")
    return 0
