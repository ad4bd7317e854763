"""``pareto-rovers export DIR [--scenario NAME] [--by RULE]``: the chosen plan, for robots."""

from __future__ import annotations

import argparse

from .args import add_choice_arguments, add_dir_argument, add_out_argument, add_scenario_argument

NAME = "export"
HELP = "write the chosen solution's plan: plan.json and one waypoint CSV per rover"


def add_arguments(p: argparse.ArgumentParser) -> None:
    """Add the command's arguments."""
    add_dir_argument(p)
    add_scenario_argument(p)
    add_choice_arguments(p)
    add_out_argument(p, "DIR/plans/<scenario>", "plan.json")


def run(args: argparse.Namespace) -> int:
    """Choose, simulate, write the plan atomically."""
    from ..export.plan import build_plan
    from ..storage import check_writable_dir, prepare_output_dir, save_plan
    from ..storage.sweep_results import load_sweep
    from .common import chosen_points, one_rule, one_scenario

    data = load_sweep(args.dir)
    scenario = one_scenario(data, args.scenario, rover=True)
    out = args.out if args.out is not None else args.dir / "plans" / scenario
    check_writable_dir(out)
    rule = one_rule(args, data, scenario)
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
