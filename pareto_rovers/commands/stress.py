"""``pareto-rovers stress DIR --scenario NAME --by RULE``: how a chosen plan fares perturbed."""

from __future__ import annotations

import argparse
from pathlib import Path

from .args import (
    add_choice_arguments,
    nonnegative_float,
    nonnegative_int,
    positive_float,
    positive_int,
    seed,
    unit_interval,
)

NAME = "stress"
HELP = "run a chosen plan in perturbed trials (heading noise, lost links, lost rovers)"

#: Each flag and the ``[stress]`` key it sets.
FLAGS = {
    "--trials": "trials",
    "--seed": "seed",
    "--heading-noise": "heading_noise",
    "--link-loss": "link_loss",
    "--rover-loss": "rover_loss",
    "--leader-can-fail": "leader_can_fail",
    "--target-tol": "target_tol",
}


def add_arguments(p: argparse.ArgumentParser) -> None:
    """Add the command's arguments."""
    p.add_argument("dir", type=Path, metavar="DIR", help="a sweep's output folder")
    p.add_argument("--scenario", required=True, help="a rover scenario of DIR")
    add_choice_arguments(p)
    p.add_argument(
        "--trials",
        type=positive_int,
        help="trials (default: the sweep's [stress] table, else 1000)",
    )
    p.add_argument(
        "--heading-noise",
        type=nonnegative_float,
        metavar="SIGMA",
        help="standard deviation of every executed heading's noise, radians",
    )
    p.add_argument(
        "--link-loss",
        type=unit_interval,
        metavar="P",
        help="probability that a follower's edge is down at a step",
    )
    p.add_argument(
        "--rover-loss",
        type=nonnegative_int,
        metavar="K",
        help="rovers that stop at a random step (followers only)",
    )
    p.add_argument(
        "--leader-can-fail",
        action="store_true",
        default=None,
        help="the leader may be among the lost rovers",
    )
    p.add_argument(
        "--target-tol",
        type=positive_float,
        metavar="TOL",
        help="target tolerance a trial is judged by (default: the scenario's)",
    )
    p.add_argument("--seed", type=seed, help="seed of the trials (default 0)")
    p.add_argument("--out", type=Path, help="output folder (default DIR/stress/<scenario>)")


def settings_of(args: argparse.Namespace, table: dict, source: str):
    """The stress settings: the sweep's ``[stress]`` table, then the flags given over it.

    Raises
    ------
    InputError
        A bad value, naming the flag (or the stored table's key) and why.
    """
    from ..analysis.stress import StressSettings
    from ..errors import InputError
    from ..model.perturbed import PerturbationError

    given = {key: getattr(args, flag[2:].replace("-", "_")) for flag, key in FLAGS.items()}
    given = {k: v for k, v in given.items() if v is not None}
    try:
        return StressSettings.from_mapping({**table, **given})
    except PerturbationError as e:
        flag = next((f for f, k in FLAGS.items() if k == e.key and k in given), None)
        raise InputError(flag or source, None if flag else f"stress.{e.key}", e.why) from None


def run(args: argparse.Namespace) -> int:
    """Choose, stress, print the quantiles, write the files atomically."""
    from ..analysis.selection import Rule
    from ..analysis.stress import fan_positions, stress_design
    from ..errors import InputError
    from ..model.perturbed import PerturbationError
    from ..plots.paths import path_data
    from ..plots.stress import plot_stress
    from ..storage import SweepFolder, check_writable_dir, prepare_output_dir, save_stress
    from ..sweep.results import load_sweep
    from .common import choice_rule, chosen_points, resolve_scenarios

    data = load_sweep(args.dir)
    [scenario] = resolve_scenarios(data, args.scenario)
    if not data.is_rover(scenario):
        raise InputError("--scenario", None, f"{scenario!r} is not a rover scenario")
    spec = SweepFolder(args.dir).read_spec() or {}
    settings = settings_of(args, spec.get("stress") or {}, str(SweepFolder(args.dir).spec_file))
    s = data.scenario(scenario)
    try:
        settings.perturbation.check(s)
    except PerturbationError as e:
        flag = "--rover-loss" if args.rover_loss is not None else None
        raise InputError(flag or "stress", None if flag else e.key, e.why) from None
    out = args.out if args.out is not None else args.dir / "stress" / scenario
    check_writable_dir(out)
    rule = choice_rule(args) or Rule(a1=s.a1)
    chosen = chosen_points(data, [scenario], args.point, rule)[scenario]
    result = stress_design(s, chosen.x, settings.perturbation, trials=settings.trials,
                           seed=settings.seed, target_tol=settings.target_tol)  # fmt: skip
    fan = fan_positions(s, chosen.x, settings.perturbation, seed=settings.seed,
                        trials=min(settings.trials, 200))  # fmt: skip
    fig = plot_stress(result, path_data(s, chosen.x), fan)
    provenance = {"method": chosen.method, "point_seed": chosen.seed, "rule": str(rule),
                  "how": chosen.how}  # fmt: skip
    files = save_stress(prepare_output_dir(out), result, fig, {"chosen": provenance})
    print(describe(result, chosen))
    print(f"wrote {files[0]}, {files[1].name} ({result.trials} trials) and {files[2].name}")
    return 0


def describe(result, chosen) -> str:
    """The stressed plan as text: the nominal values and the trials' quantiles."""
    p = result.perturbation
    lines = [
        f"{result.scenario}: f1 = {chosen.f1:.6g}, f2 = {chosen.f2:.6g} ({chosen.method}, seed "
        f"{chosen.seed}; {chosen.how})",
        f"  {result.trials} trials, seed {result.seed}: heading noise {p.heading_noise:g} rad, "
        f"link loss {p.link_loss:g}, rovers lost {p.rover_loss}"
        + (" (the leader may be one)" if p.leader_can_fail else ""),
        f"  keeps every constraint in {100 * result.feasible_share:.1f}% of trials "
        f"(target within {result.target_tol:g} per axis)",
    ]
    Q = result.quantiles()
    lines.append(f"  {'':20s} {'nominal':>12s} {'5%':>12s} {'50%':>12s} {'95%':>12s}")
    for measure, row in Q.iterrows():
        nominal = result.nominal[measure]
        cells = " ".join(f"{v:12.5g}" for v in (nominal, *row.to_numpy()))
        lines.append(f"  {measure:20s} {cells}")
    return "\n".join(lines)
