"""``pareto-rovers stress DIR [--scenario NAME] [--by RULE]``: how a chosen plan fares perturbed.

``--all`` stresses every point of the pooled fronts instead (every rover scenario, or the one
``--scenario`` names) and writes each scenario's robust front.
"""

from __future__ import annotations

import argparse

from .args import (
    add_choice_arguments,
    add_dir_argument,
    add_out_argument,
    add_scenario_argument,
    nonnegative_float,
    nonnegative_int,
    open_unit_interval,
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
    add_dir_argument(p)
    add_scenario_argument(p)
    add_choice_arguments(p)
    p.add_argument(
        "--all",
        action="store_true",
        help="every point of the pooled front, 200 trials each unless --trials: a robust front",
    )
    p.add_argument(
        "--quantile",
        type=open_unit_interval,
        metavar="Q",
        help="with --all: each point's f1 at quantile Q and f2 at 1 - Q (default 0.1)",
    )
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
    add_out_argument(p, "DIR/stress/<scenario>; with --all, DIR/stress, a folder per scenario")


def settings_of(args: argparse.Namespace, table: dict, source: str):
    """The stress settings: the sweep's ``[stress]`` table, then the flags given over it.

    Raises
    ------
    InputError
        A bad value, naming the flag (or the stored table's key) and why.
    """
    from ..errors import InputError
    from ..model.perturbation import PerturbationError
    from ..model.trial_settings import StressSettings

    given = {key: getattr(args, flag[2:].replace("-", "_")) for flag, key in FLAGS.items()}
    given = {k: v for k, v in given.items() if v is not None}
    try:
        return StressSettings.from_mapping({**table, **given})
    except PerturbationError as e:
        flag = next((f for f, k in FLAGS.items() if k == e.key and k in given), None)
        raise InputError(flag or source, None if flag else f"stress.{e.key}", e.why) from None


def _check_flags(args: argparse.Namespace) -> None:
    from ..errors import InputError

    if args.all and (args.by is not None or args.point is not None):
        flag = "--by" if args.by is not None else "--point"
        raise InputError(flag, None, "--all stresses every point of the pooled front; drop it")
    if not args.all and args.quantile is not None:
        raise InputError("--quantile", None, "only with --all (a robust front)")


def _settings(args: argparse.Namespace):
    """The stress settings of a sweep folder and the flags."""
    from ..storage import SweepFolder

    folder = SweepFolder(args.dir)
    table = dict((folder.read_spec() or {}).get("stress") or {})
    if args.all:  # the table's trials are one plan's; a robust front takes fewer by default
        from ..analysis.robust import ROBUST_TRIALS

        table["trials"] = ROBUST_TRIALS
    return settings_of(args, table, str(folder.spec_file))


def _check_perturbation(args: argparse.Namespace, settings, scenario) -> None:
    from ..errors import InputError
    from ..model.perturbation import PerturbationError
    from ..storage import SweepFolder

    try:
        settings.perturbation.check(scenario)
    except PerturbationError as e:
        flag = "--rover-loss" if args.rover_loss is not None else None
        why = f"{e.why} ({scenario.name})"
        source = flag or str(SweepFolder(args.dir).spec_file)  # else the stored [stress] table
        raise InputError(source, None if flag else f"stress.{e.key}", why) from None


def run(args: argparse.Namespace) -> int:
    """Choose (or take every point), stress, print, write the files atomically."""
    _check_flags(args)
    if args.all:
        return _run_all(args)
    return _run_one(args)


def _run_all(args: argparse.Namespace) -> int:
    """Every point of each rover scenario's pooled front: its robust front."""
    import time

    from ..analysis.robust import ROBUST_QUANTILE, robust_front
    from ..analysis.selection import pooled_front
    from ..errors import InputError
    from ..storage import check_writable_dir, prepare_output_dir, save_robust
    from ..storage.sweep_results import load_sweep
    from .common import one_scenario

    data = load_sweep(args.dir)
    if args.scenario is not None:
        names = [one_scenario(data, args.scenario, rover=True)]
    else:
        names = [n for n in data.scenarios if data.is_rover(n)]
    if not names:
        raise InputError(str(args.dir), None, "holds no rover scenario to stress")
    settings = _settings(args)
    for name in names:
        _check_perturbation(args, settings, data.scenario(name))
    root = args.out if args.out is not None else args.dir / "stress"
    for name in names:
        check_writable_dir(root / name)
    q = ROBUST_QUANTILE if args.quantile is None else args.quantile
    for name in names:
        t0 = time.perf_counter()
        pooled = pooled_front(data, name)
        X = pooled[data.design_columns(name)].to_numpy(float)
        rf = robust_front(
            data.scenario(name),
            X,
            settings.perturbation,
            trials=settings.trials,
            seed=settings.seed,
            target_tol=settings.target_tol,
            quantile=q,
        )
        provenance = pooled[["method", "seed"]].rename(columns={"seed": "run_seed"})
        files = save_robust(prepare_output_dir(root / name), rf, provenance)
        pts = rf.points
        print(f"{name}: {len(pts)} points x {rf.trials} trials in {time.perf_counter() - t0:.1f} s;"
              f" robust front {int(pts['robust_front'].sum())} points (f1 at q{q:g}, f2 at "
              f"q{1 - q:g}); every constraint kept in {100 * pts['feasible_share'].median():.1f}%"
              f" of trials (median point) -> {files[0]}")  # fmt: skip
    return 0


def _run_one(args: argparse.Namespace) -> int:
    """Choose, stress, print the quantiles, write the files atomically."""
    from ..analysis.stress import fan_positions, stress_design
    from ..plots.paths import path_data
    from ..plots.stress import plot_stress
    from ..storage import check_writable_dir, prepare_output_dir, save_stress
    from ..storage.sweep_results import load_sweep
    from .common import chosen_points, one_rule, one_scenario

    data = load_sweep(args.dir)
    scenario = one_scenario(data, args.scenario, rover=True, other="--all")
    settings = _settings(args)
    s = data.scenario(scenario)
    _check_perturbation(args, settings, s)
    out = args.out if args.out is not None else args.dir / "stress" / scenario
    check_writable_dir(out)
    rule = one_rule(args, data, scenario)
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
