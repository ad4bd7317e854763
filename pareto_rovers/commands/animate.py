"""``pareto-rovers animate DIR [--scenario NAME]``: a GIF of the swarm exploring."""

from __future__ import annotations

import argparse

from .args import add_choice_arguments, add_dir_argument, add_out_argument, add_scenario_argument

NAME = "animate"
HELP = "animate the chosen solution of a scenario step by step (GIF)"


def add_arguments(p: argparse.ArgumentParser) -> None:
    """Add the command's arguments."""
    add_dir_argument(p)
    add_scenario_argument(p)
    add_choice_arguments(p)
    add_out_argument(p, "DIR/figures", "swarm_<scenario>.gif")


def run(args: argparse.Namespace) -> int:
    """Validate, render, write the GIF atomically."""
    from ..errors import InputError
    from ..plots.animation import animation_data, render_animation
    from ..plots.paths import path_data
    from ..storage import atomic_write_bytes, check_writable_dir, prepare_output_dir
    from ..storage.sweep_results import load_sweep
    from .common import chosen_points, one_scenario

    data = load_sweep(args.dir)
    scenario = one_scenario(data, args.scenario, rover=True)
    folder = args.out if args.out is not None else args.dir / "figures"
    check_writable_dir(folder)
    out = folder / f"swarm_{scenario}.gif"
    chosen = chosen_points(data, [scenario], args.point, args.by)[scenario]
    if chosen is None:
        raise InputError("--scenario", None, f"{scenario!r} has no feasible point to animate")
    prepare_output_dir(folder)
    d = animation_data(path_data(data.scenario(scenario), chosen.x))
    atomic_write_bytes(out, render_animation(d))
    print(f"wrote {out}: {d.n_frames} frames ({chosen.method} seed {chosen.seed}, {chosen.how})")
    return 0
