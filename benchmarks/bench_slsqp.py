"""One weighted-sum SLSQP start on Simulation II: the toolkit's solver against plain SLSQP.

Baseline: scipy's SLSQP as one would first write it - one simulation per function call,
objective and every constraint function separate, scipy's default finite differences. Toolkit:
``slsqp_run`` (shared batched evaluations, cell-count continuation, polish). Both start from
the same points (the dithered paper guess and seeded random starts) and are scored on the exact
scalarized objective of the design they return. Prints medians and the ratio.

Run from the repository root: ``python benchmarks/bench_slsqp.py [--starts N]``.
"""

from __future__ import annotations

import argparse
import statistics
import sys
import time
from pathlib import Path

import numpy as np
from scipy.optimize import minimize
from threadpoolctl import threadpool_limits

sys.path.insert(0, str(Path(__file__).resolve().parents[1]))  # run without installing

from figures_json import add_json_flag, write_figures

from pareto_rovers import evaluate_designs, load_scenario
from pareto_rovers.solvers import payoff_table
from pareto_rovers.solvers._slsqp import slsqp_run
from pareto_rovers.solvers.rover_search import RoverSearchModel
from pareto_rovers.solvers.scalarize import make_scalar
from pareto_rovers.solvers.starts import make_starts
from pareto_rovers.solvers.streams import Stream

ROOT = Path(__file__).resolve().parents[1]


def baseline(scenario, x0, scalar):
    """Plain SLSQP: every callback simulates its own design; default finite differences."""
    model = RoverSearchModel(scenario)
    target = scenario.target_array
    calls = {"n": 0}

    def ev(x):
        calls["n"] += 1
        return evaluate_designs(scenario, x)

    def fun(x):
        e = ev(x)
        return float(scalar(e.F)[0])

    def eq(x):
        e = ev(x)
        end = e.trajectory.end(scenario.leader)[0]
        return np.concatenate([e.constraints.H[0], end - target])

    def ineq(x):
        return -ev(x).constraints.G[0, 2:]

    t0 = time.perf_counter()
    with threadpool_limits(limits=1, user_api="blas"):  # same BLAS setting as the toolkit
        res = _minimize(fun, x0, model, eq, ineq)
    seconds = time.perf_counter() - t0
    return _score(res, seconds, model, scalar, calls)


def _minimize(fun, x0, model, eq, ineq):
    return minimize(
        fun,
        x0,
        method="SLSQP",
        bounds=list(zip(model.lower, model.upper, strict=True)),
        constraints=[{"type": "eq", "fun": eq}, {"type": "ineq", "fun": ineq}],
        options={"maxiter": 300, "ftol": 1e-9},
    )


def _score(res, seconds, model, scalar, calls):
    f1, f2, ok = model.exact(res.x[None])
    F = model.senses.minimized_columns(f1, f2)
    return {
        "seconds": seconds,
        "fun": float(scalar(F)[0]),
        "feasible": bool(ok[0]),
        "nit": int(res.nit),
        "nfev": calls["n"],
        "message": res.message,
    }


def main() -> None:
    """Run the comparison and print the figures."""
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--starts", type=int, default=6)
    ap.add_argument("--seed", type=int, default=0)
    add_json_flag(ap)
    args = ap.parse_args()
    scenario = load_scenario(ROOT / "configs" / "sim2.toml")
    model = RoverSearchModel(scenario)
    payoff = payoff_table(scenario, starts=2, seed=args.seed)
    scalar = make_scalar("normalized", scenario.a1, payoff.ideal, payoff.nadir, model.senses)
    starts = make_starts(model, args.starts, args.seed, Stream.SOLVE)
    ours, base = [], []
    for k, x0 in enumerate(starts):
        slsqp_run(model, x0, scalar)  # warm caches/imports once per start shape
        r = slsqp_run(model, x0, scalar)
        ours.append(
            {"seconds": r.seconds, "fun": r.fun, "feasible": r.feasible, "nit": r.nit,
             "nfev": r.nfev, "message": r.message}
        )  # fmt: skip
        base.append(baseline(scenario, x0, scalar))
        print(
            f"start {k}: toolkit {ours[-1]['seconds']:.3f} s s={ours[-1]['fun']:.4f} "
            f"feasible={ours[-1]['feasible']} nit={ours[-1]['nit']} nfev={ours[-1]['nfev']} | "
            f"baseline {base[-1]['seconds']:.3f} s s={base[-1]['fun']:.4f} "
            f"feasible={base[-1]['feasible']} nit={base[-1]['nit']} nfev={base[-1]['nfev']} "
            f"({base[-1]['message']})"
        )

    def med(rows, key):
        return statistics.median(r[key] for r in rows)

    def med_fun(rows):
        vals = [r["fun"] if r["feasible"] else float("inf") for r in rows]
        return statistics.median(vals)

    t_ours, t_base = med(ours, "seconds"), med(base, "seconds")
    it_ours = statistics.median(r["seconds"] / max(r["nit"], 1) for r in ours)
    it_base = statistics.median(r["seconds"] / max(r["nit"], 1) for r in base)
    ran = [k for k, r in enumerate(base) if r["nit"] > 10]
    print()
    print(f"Simulation II, one weighted-sum start (a1 = {scenario.a1}), {len(starts)} starts")
    for name, rows, it in (("toolkit ", ours, it_ours), ("baseline", base, it_base)):
        print(f"  {name}: median {med(rows, 'seconds'):.3f} s, median objective "
              f"{med_fun(rows):.4f}, feasible {sum(r['feasible'] for r in rows)}/{len(rows)}, "
              f"median nit {med(rows, 'nit'):.0f}, median nfev {med(rows, 'nfev'):.0f}, "
              f"{1e3 * it:.2f} ms per iteration")  # fmt: skip
    print("  paper   : > 50 iterations, > 3000 function evaluations, < 1 s per run")
    print(
        f"  median wall time: toolkit {t_ours:.3f} s (goal <= 0.2 s: "
        f"{'met' if t_ours <= 0.2 else 'NOT met'}); ratio of medians {t_base / t_ours:.1f}x"
    )
    print(f"  per SLSQP iteration: {it_base / it_ours:.1f}x faster (goal >= 10x: "
          f"{'met' if it_base / it_ours >= 10 else 'NOT met'})")  # fmt: skip
    if ran:
        r = statistics.median(base[k]["seconds"] / ours[k]["seconds"] for k in ran)
        print(f"  starts where the baseline ran its course (> 10 iterations): {len(ran)}, "
              f"median {r:.0f}x slower than the toolkit on the same start")  # fmt: skip
    quit_early = len(base) - len(ran)
    if quit_early:
        print(f"  the baseline stopped within 10 iterations on {quit_early} start(s): spurious "
              "finite-difference derivatives across cell boundaries")  # fmt: skip
    print(
        f"  objective no worse: {'yes' if med_fun(ours) <= med_fun(base) else 'NO'} "
        f"(median {med_fun(ours):.4f} vs {med_fun(base):.4f})"
    )
    write_figures(
        args.json,
        {"starts": len(starts), "median_seconds": t_ours, "per_iteration_ratio": it_base / it_ours,
         "feasible": sum(r["feasible"] for r in ours),
         "baseline_feasible": sum(r["feasible"] for r in base)},
    )  # fmt: skip


if __name__ == "__main__":
    main()
