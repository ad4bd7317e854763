"""``pareto-rovers compare DIR``: indicators of every method and seed, tables and overlays."""

from __future__ import annotations

import argparse

from .args import add_dir_argument, add_out_argument, budget_arg, refuse_flag

NAME = "compare"
HELP = "hypervolume, IGD+, coverage, points and spacing of a stored sweep; front overlays"


def add_arguments(p: argparse.ArgumentParser) -> None:
    """Add the command's arguments."""
    add_dir_argument(p)
    add_out_argument(p, "DIR/compare for the tables, DIR/figures for the front figures")
    p.add_argument(
        "--at",
        type=budget_arg,
        metavar="B",
        help='score every run by the front it held at B: seconds ("30s", "2min") or '
        "evaluations (an integer), read off its stored progress",
    )
    refuse_flag(
        p,
        "--budget",
        "compare reads a run as it stood at a budget with --at B (--budget limits a run, in "
        "sweep and solve)",
    )


def run(args: argparse.Namespace) -> int:
    """Read, compute, write compare.csv, coverage.csv, compare.md and the front figures."""
    from ..analysis.compare import compare_sweep, summary_markdown
    from ..plots.figures import render_figures
    from ..storage import atomic_write_text, csv_text, prepare_output_dir
    from ..storage.sweep_results import load_sweep
    from .common import chosen_points

    data = load_sweep(args.dir)
    chosen = chosen_points(data, data.scenarios, None)
    out = prepare_output_dir(args.out if args.out is not None else args.dir / "compare")
    figures = out if args.out is not None else prepare_output_dir(args.dir / "figures")
    cmp = compare_sweep(data, args.at)
    atomic_write_text(out / "compare.csv", csv_text(cmp.runs))
    atomic_write_text(out / "coverage.csv", csv_text(cmp.coverage))
    md = summary_markdown(cmp, data.path.name)
    atomic_write_text(out / "compare.md", md)
    written = render_figures(data, figures, chosen, kinds=("fronts",))
    print(md)
    n = sum(len(f) for f in written.values())
    print(f"wrote {out}/compare.csv, coverage.csv, compare.md and {n} front figure(s) in {figures}")
    failed = cmp.runs[cmp.runs["status"] == "failed"]
    if len(failed):
        print(f"note: {len(failed)} failed task(s) have no front; compare.md lists them")
    return 0
