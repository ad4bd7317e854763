"""``pareto-rovers export DIR --scenario NAME [--by RULE]``: the chosen plan, for robots."""

from __future__ import annotations

import argparse
from pathlib import Path

from .args import add_choice_arguments

NAME = "export"
HELP = "write the chosen solution's plan: plan.json and one waypoint CSV per rover"


def add_arguments(p: argparse.ArgumentParser) -> None:
    """Add the command's arguments."""
    p.add_argument("dir", type=Path, metavar="DIR", help="a sweep's output folder")
    p.add_argument("--scenario", required=True, help="a rover scenario of DIR")
    add_choice_arguments(p)
    p.add_argument("--out", type=Path, help="output folder (default DIR/plans/<scenario>)")


def run(args: argparse.Namespace) -> int:
    """Choose, simulate, write the plan atomically."""
    from ..analysis.selection import Rule
    from ..errors import InputError
    from ..export.plan import build_plan
    from ..storage import check_writable_dir, prepare_output_dir, save_plan
    from ..sweep.results import load_sweep
    from .common import choice_rule, chosen_points, resolve_scenarios

    data = load_sweep(args.dir)
    [scenario] = resolve_scenarios(data, args.scenario)
    if not data.is_rover(scenario):
        raise InputError("--scenario", None, f"{scenario!r} is not a rover scenario")
    out = args.out if args.out is not None else args.dir / "plans" / scenario
    check_writable_dir(out)
    rule = choice_rule(args) or Rule(a1=data.scenario(scenario).a1)
    chosen = chosen_points(data, [scenario], args.point, rule)[scenario]
    plan = build_plan(
        data.scenario(scenario),
        chosen.x,
        method=chosen.method,
        seed=chosen.seed,
        rule=str(rule),
        how=chosen.how,
    )
    files = save_plan(prepare_output_dir(out), plan)
    print(f"{scenario}: f1 = {plan.f1:.6g}, f2 = {plan.f2:.6g} ({chosen.method}, seed "
          f"{chosen.seed}; {chosen.how})")  # fmt: skip
    if plan.robust is not None:
        r = plan.robust
        print(f"  robust (its front's values): f1 = {r['f1']:.6g}, f2 = {r['f2']:.6g}, every "
              f"constraint kept in {100 * r['kept']:.1f}% of trials")  # fmt: skip
    print(f"wrote {files[0]} and {len(files) - 1} rover CSVs (t, x, y, z, yaw)")
    return 0
