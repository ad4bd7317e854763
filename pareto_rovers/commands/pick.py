"""``pareto-rovers pick DIR [--scenario NAME] [--by RULE]``: print a chosen point and why."""

from __future__ import annotations

import argparse

from .args import add_choice_arguments, add_dir_argument, add_scenario_argument

NAME = "pick"
HELP = "choose a point of a stored front (knee, a1=A, ref=F1,F2, point=N) and print it"


def add_arguments(p: argparse.ArgumentParser) -> None:
    """Add the command's arguments."""
    add_dir_argument(p)
    add_scenario_argument(p)
    add_choice_arguments(p)


def run(args: argparse.Namespace) -> int:
    """Choose, print."""
    from ..storage.sweep_results import load_sweep
    from .common import chosen_points, one_rule, one_scenario

    data = load_sweep(args.dir)
    scenario = one_scenario(data, args.scenario)
    rule = one_rule(args, data, scenario)
    chosen = chosen_points(data, [scenario], args.point, rule)[scenario]
    print(describe_choice(data, scenario, chosen))
    return 0


def describe_choice(data, scenario: str, chosen) -> str:
    """The chosen point as text: objectives, provenance, rule, weights and headings."""
    import numpy as np

    from ..model.design import DesignLayout
    from .solve import weight_table

    lines = [
        f"{scenario}: f1 = {chosen.f1:.6g}, f2 = {chosen.f2:.6g} ({chosen.method}, seed "
        f"{chosen.seed})",
        f"  chosen: {chosen.how}",
    ]
    if data.is_rover(scenario):
        s = data.scenario(scenario)
        layout = DesignLayout(s)
        W = layout.weights(chosen.x[None])[0]
        H = layout.headings(chosen.x[None])[0]
        lines.append(f"  weights (leader = agent {s.leader}; the paper numbers agents from 1):")
        lines.append(weight_table(W))
        lines.append("  leader headings h_L(1..T), radians:")
        text = np.array2string(H, precision=4, max_line_width=96, separator=", ")
        lines.extend("    " + ln for ln in text.splitlines())
    else:
        names = data.design_columns(scenario)
        lines.append(
            "  design: " + ", ".join(f"{n} = {v:.6g}" for n, v in zip(names, chosen.x, strict=True))
        )
    return "\n".join(lines)
