"""``pareto-rovers plot DIR``: the paper's figures and front pictures from stored results."""

from __future__ import annotations

import argparse

from ..plots.formats import FORMATS
from .args import (
    add_choice_arguments,
    add_dir_argument,
    add_out_argument,
    add_scenario_argument,
    name_list,
)

NAME = "plot"
HELP = "draw paths, headings, fronts, convergence and weights from a stored sweep"


def add_arguments(p: argparse.ArgumentParser) -> None:
    """Add the command's arguments."""
    add_dir_argument(p)
    add_out_argument(p, "DIR/figures")
    p.add_argument(
        "--format",
        type=name_list(FORMATS),
        default=["png"],
        help=f"comma-separated: {', '.join(FORMATS)} (default png)",
    )
    add_scenario_argument(p)
    add_choice_arguments(p)


def run(args: argparse.Namespace) -> int:
    """Validate, render, list the files."""
    from ..plots.figures import render_figures
    from ..storage import prepare_output_dir
    from ..storage.sweep_results import load_sweep
    from .common import chosen_points, resolve_scenarios

    data = load_sweep(args.dir)
    chosen = chosen_points(data, resolve_scenarios(data, args.scenario), args.point, args.by)
    out = prepare_output_dir(args.out if args.out is not None else args.dir / "figures")
    written = render_figures(data, out, chosen, formats=args.format)
    for scenario, files in written.items():
        print(f"{scenario}: " + ", ".join(f.name for f in files))
    print(f"wrote {sum(len(f) for f in written.values())} files to {out}")
    return 0
