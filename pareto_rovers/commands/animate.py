"""``pareto-rovers animate DIR --scenario NAME``: a GIF of the swarm exploring."""

from __future__ import annotations

import argparse
import os
import tempfile
from pathlib import Path

from .args import nonnegative_int
from .plot import check_point, resolve_scenarios

NAME = "animate"
HELP = "animate the chosen solution of a scenario step by step (GIF)"


def add_arguments(p: argparse.ArgumentParser) -> None:
    """Add the command's arguments."""
    p.add_argument("dir", type=Path, metavar="DIR", help="a sweep's output folder")
    p.add_argument("--scenario", required=True, help="a rover scenario of DIR")
    p.add_argument("--point", type=nonnegative_int, help="point N of the pooled front")
    p.add_argument("--out", type=Path, help="GIF file (default DIR/figures/swarm_<name>.gif)")


def run(args: argparse.Namespace) -> int:
    """Validate, render to a temporary file, rename into place."""
    from ..errors import InputError
    from ..plots.animation import animation_data, write_animation
    from ..plots.paths import path_data
    from ..selection import choose_point, pooled_front
    from ..sweep.results import load_sweep

    data = load_sweep(args.dir)
    [scenario] = resolve_scenarios(data, args.scenario)
    if not data.is_rover(scenario):
        raise InputError("--scenario", None, f"{scenario!r} is not a rover scenario")
    check_point(data, [scenario], args.point)
    if not len(pooled_front(data, scenario)):
        raise InputError("--scenario", None, f"{scenario!r} has no feasible point to animate")
    out = args.out or args.dir / "figures" / f"swarm_{scenario}.gif"
    if out.suffix.lower() != ".gif":
        raise InputError("--out", None, f"must end in .gif, got {out.name!r}")
    chosen = choose_point(data, scenario, args.point)
    d = animation_data(path_data(data.scenario(scenario), chosen.x))
    out.parent.mkdir(parents=True, exist_ok=True)
    fd, tmp = tempfile.mkstemp(prefix=f".{out.name}.", suffix=".gif", dir=out.parent)
    os.close(fd)
    try:
        frames = write_animation(d, tmp)
        os.replace(tmp, out)
    finally:
        Path(tmp).unlink(missing_ok=True)
    print(f"wrote {out}: {frames} frames ({chosen.method} seed {chosen.seed}, {chosen.how})")
    return 0
