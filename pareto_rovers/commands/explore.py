"""``pareto-rovers explore DIR``: one self-contained HTML page to explore a stored sweep."""

from __future__ import annotations

import argparse

from ..analysis.rules import Rule
from .args import add_choice_arguments, add_dir_argument, add_out_argument, add_scenario_argument

NAME = "explore"
HELP = "write an interactive front explorer page (one HTML file, works offline)"


def add_arguments(p: argparse.ArgumentParser) -> None:
    """Add the command's arguments."""
    add_dir_argument(p)
    add_out_argument(p, "DIR", "explore.html")
    add_scenario_argument(p)
    p.add_argument(
        "--ref", type=_ref, metavar="F1,F2", help="also mark the point nearest this reference"
    )
    add_choice_arguments(p)


def _ref(text: str) -> tuple[float, float]:
    try:
        return Rule.parse(f"ref={text}").ref
    except ValueError:
        raise argparse.ArgumentTypeError(f"needs two finite numbers F1,F2, got {text!r}") from None


def run(args: argparse.Namespace) -> int:
    """Simulate every stored point, build the page, write it atomically."""
    from ..analysis.selection import NoSuchPoint
    from ..errors import InputError
    from ..plots.explorer import explorer_page
    from ..plots.explorer_data import explorer_data
    from ..storage import atomic_write_text, check_writable_dir, prepare_output_dir
    from ..storage.sweep_results import load_sweep
    from .common import choice_rule, resolve_scenarios

    data = load_sweep(args.dir)
    scenarios = resolve_scenarios(data, args.scenario)
    folder = args.out if args.out is not None else args.dir
    check_writable_dir(folder)
    out = folder / "explore.html"
    if out.is_dir():
        raise InputError(str(out), None, "is a folder where the page goes")
    try:
        views = explorer_data(data, scenarios, args.ref, choice_rule(args))
    except NoSuchPoint as e:
        raise InputError("--point" if args.point is not None else "--by", None, str(e)) from None
    page = explorer_page(views, f"pareto_rovers: {data.path.name}")
    prepare_output_dir(folder)
    atomic_write_text(out, page)
    n = sum(len(v.points) for v in views)
    print(f"wrote {out} ({len(page) / 1e6:.1f} MB, {len(views)} scenario(s), {n} points)")
    return 0
