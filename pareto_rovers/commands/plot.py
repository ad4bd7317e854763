"""``pareto-rovers plot DIR``: the paper's figures and front pictures from stored results."""

from __future__ import annotations

import argparse
from pathlib import Path

from ..figures import FORMATS
from .args import name_list, nonnegative_int

NAME = "plot"
HELP = "draw paths, headings, fronts, convergence and weights from a stored sweep"


def add_arguments(p: argparse.ArgumentParser) -> None:
    """Add the command's arguments."""
    p.add_argument("dir", type=Path, metavar="DIR", help="a sweep's output folder")
    p.add_argument("--out", type=Path, help="figure folder (default DIR/figures)")
    p.add_argument("--format", type=name_list(FORMATS), default=["png"],
                   help="comma-separated: png (default), pdf, svg")  # fmt: skip
    p.add_argument("--scenario", help="only this scenario")
    p.add_argument(
        "--point",
        type=nonnegative_int,
        help="show point N of the pooled front (by f1) instead of the a1 choice",
    )


def run(args: argparse.Namespace) -> int:
    """Validate, render, list the files."""
    from ..figures import render_figures
    from ..sweep.results import load_sweep

    data = load_sweep(args.dir)
    scenarios = resolve_scenarios(data, args.scenario)
    check_point(data, scenarios, args.point)
    out = args.out if args.out is not None else args.dir / "figures"
    written = render_figures(data, out, formats=args.format, scenarios=scenarios, point=args.point)
    for scenario, files in written.items():
        print(f"{scenario}: " + ", ".join(f.name for f in files))
    print(f"wrote {sum(len(f) for f in written.values())} files to {out}")
    return 0


def resolve_scenarios(data, name: str | None) -> list[str]:
    """All scenarios, or the one ``--scenario`` names (refused if unknown)."""
    from ..errors import InputError

    if name is None:
        return data.scenarios
    if name not in data.scenarios:
        raise InputError("--scenario", None, f"{name!r} is not in {data.path} "
                         f"(has {', '.join(data.scenarios)})")  # fmt: skip
    return [name]


def check_point(data, scenarios: list[str], point: int | None) -> None:
    """Refuse a ``--point`` beyond a scenario's pooled front before drawing anything."""
    from ..errors import InputError
    from ..selection import pooled_front

    if point is None:
        return
    for s in scenarios:
        n = len(pooled_front(data, s))
        if n == 0:
            raise InputError("--point", None, f"{s} has no feasible point to pick from")
        if point >= n:
            raise InputError("--point", None, f"{point} is out of range for {s} (0..{n - 1})")
