"""``pareto-rovers animate DIR --scenario NAME``: a GIF of the swarm exploring."""

from __future__ import annotations

import argparse
from pathlib import Path

from .args import add_choice_arguments

NAME = "animate"
HELP = "animate the chosen solution of a scenario step by step (GIF)"


def add_arguments(p: argparse.ArgumentParser) -> None:
    """Add the command's arguments."""
    p.add_argument("dir", type=Path, metavar="DIR", help="a sweep's output folder")
    p.add_argument("--scenario", required=True, help="a rover scenario of DIR")
    add_choice_arguments(p)
    p.add_argument("--out", type=Path, help="GIF file (default DIR/figures/swarm_<name>.gif)")


def run(args: argparse.Namespace) -> int:
    """Validate, render, write the GIF atomically."""
    from ..errors import InputError
    from ..plots.animation import animation_data, render_animation
    from ..plots.paths import path_data
    from ..storage import atomic_write_bytes, prepare_output_dir
    from ..sweep.results import load_sweep
    from .common import chosen_points, resolve_scenarios

    data = load_sweep(args.dir)
    [scenario] = resolve_scenarios(data, args.scenario)
    if not data.is_rover(scenario):
        raise InputError("--scenario", None, f"{scenario!r} is not a rover scenario")
    out = args.out or args.dir / "figures" / f"swarm_{scenario}.gif"
    if out.suffix.lower() != ".gif":
        raise InputError("--out", None, f"must end in .gif, got {out.name!r}")
    chosen = chosen_points(data, [scenario], args.point, args.by)[scenario]
    if chosen is None:
        raise InputError("--scenario", None, f"{scenario!r} has no feasible point to animate")
    prepare_output_dir(out.parent)
    d = animation_data(path_data(data.scenario(scenario), chosen.x))
    atomic_write_bytes(out, render_animation(d))
    print(f"wrote {out}: {d.n_frames} frames ({chosen.method} seed {chosen.seed}, {chosen.how})")
    return 0
