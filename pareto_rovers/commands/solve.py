"""``pareto-rovers solve SCENARIO``: one weighted-sum SLSQP solve, the paper's method."""

from __future__ import annotations

import argparse
from pathlib import Path
from typing import TYPE_CHECKING

from ..solvers.constants import SCALARIZATIONS
from ..solvers.options import SOLVE_DEFAULTS
from .args import add_out_argument, budget_arg, positive_int, seed, unit_interval

if TYPE_CHECKING:
    import numpy as np
    import pandas as pd

    from ..model.scenario import Scenario

NAME = "solve"
HELP = "solve one weighted sum with multistart SLSQP (the paper's method) and save it"


def add_arguments(p: argparse.ArgumentParser) -> None:
    """Add the command's arguments."""
    p.add_argument("scenario", metavar="SCENARIO.toml", help="scenario file")
    p.add_argument("--a1", type=unit_interval, help="weight of explored area (default: file's)")
    p.add_argument(
        "--starts",
        type=positive_int,
        default=SOLVE_DEFAULTS.starts,
        help=f"SLSQP starts (default {SOLVE_DEFAULTS.starts})",
    )
    p.add_argument("--seed", type=seed, default=0, help="seed (default 0)")
    p.add_argument(
        "--budget",
        type=budget_arg,
        metavar="B",
        help='seconds ("30s", "2min") or evaluations (an integer) the solve may spend, '
        "payoff table included (default: no limit)",
    )
    p.add_argument(
        "--scalarization",
        choices=SCALARIZATIONS,
        default=SOLVE_DEFAULTS.scalarization,
        help=f"{' or '.join(SCALARIZATIONS)} (default {SOLVE_DEFAULTS.scalarization})",
    )
    add_out_argument(p, "results/solve/<scenario name>")


def run(args: argparse.Namespace) -> int:
    """Validate, solve, print the report, write solution.json, solution.parquet, the plan."""
    from ..errors import InputError
    from ..export.plan import build_plan
    from ..model import kernel
    from ..model.design import DesignLayout
    from ..model.scenario import load_scenario
    from ..solvers import payoff_table, solve_weighted_sum
    from ..solvers.budget import Clock
    from ..solvers.scalarize import make_scalar
    from ..storage import check_writable_dir, prepare_output_dir, save_plan, save_solution

    scenario = load_scenario(args.scenario)
    if scenario.robust is not None:
        why = "solve runs SLSQP on the nominal mission; sweep a [robust] scenario (nsga2, hybrid)"
        raise InputError(str(args.scenario), "robust", why)
    out = args.out if args.out is not None else Path("results") / "solve" / scenario.name
    check_writable_dir(out)
    kernel.warm()  # the compiled model loaded before the budget's clock starts
    clock = Clock(args.budget, DesignLayout(scenario).n_var)
    payoff = payoff_table(scenario, starts=args.starts, seed=args.seed, clock=clock)
    try:  # the scalarization's own checks, before the solve
        make_scalar(args.scalarization, 0.5, payoff.ideal, payoff.nadir, payoff.senses)
    except ValueError as e:
        raise InputError(
            "--scalarization", None, f"{e} for {scenario.name} (use normalized)"
        ) from None
    res = solve_weighted_sum(
        scenario,
        args.a1,
        payoff=payoff,
        starts=args.starts,
        seed=args.seed,
        scalarization=args.scalarization,
        clock=clock,
    )
    print(report(scenario, res, payoff))
    row, record = solution_records(scenario, res, args)
    record["payoff"] = payoff.to_dict()
    folder = prepare_output_dir(out)
    json_file, parquet_file = save_solution(folder, row, record)
    a1 = res.a1
    plan = build_plan(
        scenario,
        res.x,
        method="weighted-sum",
        seed=args.seed,
        rule=f"a1={a1:g}",
        how=f"solve: one weighted sum at a1 = {a1:g}, {args.starts} starts",
    )
    files = save_plan(folder, plan)
    print(f"wrote {json_file}, {parquet_file}, {files[0].name} and {len(files) - 1} rover CSVs")
    return 0


def solution_records(scenario: Scenario, res, args) -> tuple[pd.DataFrame, dict]:
    """The one-row table and the JSON record of a solve."""
    import numpy as np
    import pandas as pd

    from ..model.design import DesignLayout

    names = DesignLayout(scenario).names
    head = {
        "scenario": scenario.name,
        "method": "weighted-sum",
        "seed": int(args.seed),
        "a1": float(res.a1),
        "f1": float(res.f1),
        "f2": float(res.f2),
        "feasible": bool(res.feasible),
    }
    row = pd.DataFrame([{**head, **dict(zip(names, map(float, res.x), strict=True))}])
    record = {
        **head,
        "scenario_toml": scenario.to_toml(),
        "options": {
            "starts": args.starts,
            "scalarization": args.scalarization,
            "a1": float(res.a1),
            "budget": None if args.budget is None else args.budget.canonical(),
        },
        "fun": res.fun,
        "success": res.success,
        "status": res.status,
        "message": res.message,
        "nit": res.nit,
        "nfev": res.nfev,
        "seconds": res.seconds,
        "ideal": res.ideal,
        "nadir": res.nadir,
        "target_error": res.target_error,
        "spacing_slack": res.spacing_slack,
        "n_cells": res.n_cells,
        "area": res.area,
        "weights": np.asarray(res.weights),
        "headings": np.asarray(res.headings),
        "design": dict(zip(names, map(float, res.x), strict=True)),
    }
    return row, record


def weight_table(W: np.ndarray) -> str:
    """A follower weight matrix laid out like the paper's (rows: followers; cols: agents)."""
    f, m = W.shape
    head = "          " + "".join(f"{'agent ' + str(j):>9}" for j in range(m))
    rows = [f"  agent {i}:" + "".join(f"{w:9.4f}" for w in W[i]) for i in range(f)]
    return "\n".join([head, *rows])


def report(scenario: Scenario, res, payoff) -> str:
    """The short text report of a solve."""
    import numpy as np

    from ..model.paper import PAPER_RUNS

    verdict = "feasible" if res.feasible else "NOT feasible"
    lines = [
        f"{scenario.name}: weighted sum, a1 = {res.a1:g}, {res.scalarization} scalarization",
        f"  f1 (explored area)   {res.f1:.6g}   (area {res.area:.6g} x {res.n_cells} cells)",
        f"  f2 (consensus error) {res.f2:.6g}",
        f"  {verdict}: target error {res.target_error:.2e}, smallest spacing slack "
        f"{res.spacing_slack:.4g}",
        f"  payoff: ideal (f1, f2) = ({payoff.ideal[0]:.6g}, {payoff.ideal[1]:.6g}), "
        f"nadir = ({payoff.nadir[0]:.6g}, {payoff.nadir[1]:.6g})",
        f"  weights (leader = agent {scenario.leader}; the paper numbers agents from 1):",
        weight_table(np.asarray(res.weights)),
        f"  best start {res.best_start} of {len(res.runs)}: nit {res.nit}, rounds "
        f"{res.rounds}; all starts: nit {res.nit_total}, nfev {res.nfev}, {res.seconds:.2f} s "
        f"(the paper: {PAPER_RUNS})",
        f"  SLSQP on the best start: {res.message} (success {res.success})",
    ]
    return "\n".join(lines)
