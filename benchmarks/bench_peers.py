"""What users run instead, at the same wall time on the same RoverProblem: pymoo and optuna.

For each scenario and seed, three runs of ``--seconds`` each (two at once on 2 cores):

- **pymoo NSGA-II with its defaults**: ``NSGA2(pop_size=100)`` on ``RoverProblem`` (no
  repair, pymoo's own sampling, crossover, mutation and constraint handling), stopped by
  pymoo's time termination;
- **optuna's NSGAIISampler** with its constraint handling (``Trial.set_constraint``: every
  inequality, the target's included, and ``|h| - ROW_SUM_TOL`` of every row sum, feasible at
  ``<= 0``), one trial per design,
  stopped by ``study.optimize(timeout=...)``;
- **the hybrid** with ``budget = "<seconds>s"``.

Each counts the designs it evaluated and how many of them are feasible by the model's rule
(every constraint, the target within ``target_tol``), and scores its feasible non-dominated
set by HV over the best-known front's (``benchmarks/best_known.py``'s normalization).

    pip install optuna   # or: pip install -e ".[bench]"
    python benchmarks/bench_peers.py [--seconds 120] [--seeds 0,1] [--workers 2]
"""

from __future__ import annotations

import argparse
import sys
import time
from concurrent.futures import ProcessPoolExecutor
from pathlib import Path

import numpy as np

ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT))
sys.path.insert(0, str(ROOT / "benchmarks"))

from best_known import load_best_known  # noqa: E402
from figures_json import add_json_flag, write_figures  # noqa: E402

from pareto_rovers import RoverProblem, evaluate_designs, load_scenario  # noqa: E402
from pareto_rovers.analysis.indicators import bounds_of, hypervolume  # noqa: E402
from pareto_rovers.front import nondominated_mask  # noqa: E402
from pareto_rovers.model.constraints import ROW_SUM_TOL  # noqa: E402

RUNNERS = ("pymoo NSGA-II defaults", "optuna NSGAIISampler", "hybrid")


def score(scenario: str, f1: np.ndarray, f2: np.ndarray) -> float:
    """HV of the feasible points over the best-known front's, on its normalization."""
    BK = load_best_known(scenario)
    ref = np.c_[-BK["f1"], BK["f2"]]
    ideal, nadir = bounds_of(ref)
    F = np.c_[-np.asarray(f1), np.asarray(f2)]
    if not len(F):
        return 0.0
    return hypervolume(F[nondominated_mask(F)], ideal, nadir) / hypervolume(ref, ideal, nadir)


def run_pymoo(scenario, seed: int, seconds: float) -> dict:
    from pymoo.algorithms.moo.nsga2 import NSGA2
    from pymoo.core.callback import Callback
    from pymoo.optimize import minimize
    from pymoo.termination import get_termination

    problem = RoverProblem(scenario)
    seen: list[np.ndarray] = []

    class Keep(Callback):
        def notify(self, algorithm):
            seen.append(
                algorithm.off.get("X") if algorithm.off is not None else algorithm.pop.get("X")
            )

    res = minimize(
        problem, NSGA2(pop_size=100), get_termination("time", seconds), seed=seed,
        callback=Keep(), verbose=False,
    )  # fmt: skip
    X = np.vstack(seen)
    return _tally(scenario, X, int(res.algorithm.evaluator.n_eval))


def run_optuna(scenario, seed: int, seconds: float) -> dict:
    import optuna

    optuna.logging.set_verbosity(optuna.logging.WARNING)
    problem = RoverProblem(scenario)
    xs: list[np.ndarray] = []

    def objective(trial):
        x = np.array([trial.suggest_float(f"x{k}", lo, hi) for k, (lo, hi) in
                      enumerate(zip(problem.xl, problem.xu, strict=True))])  # fmt: skip
        out = problem.evaluate(x[None], return_as_dictionary=True)
        cons = list(out["G"][0]) + list(np.abs(out["H"][0]) - ROW_SUM_TOL)
        for k, c in enumerate(cons):
            trial.set_constraint(f"c{k}", float(c))
        xs.append(x)
        return float(-out["F"][0, 0]), float(out["F"][0, 1])

    sampler = optuna.samplers.NSGAIISampler(seed=seed)  # reads the trials' constraints
    study = optuna.create_study(directions=["maximize", "minimize"], sampler=sampler)
    study.optimize(objective, timeout=seconds)
    return _tally(scenario, np.array(xs), len(xs))


def run_hybrid(scenario, seed: int, seconds: float) -> dict:
    from pareto_rovers.solvers.hybrid import hybrid_front

    front = hybrid_front(scenario, seed=seed, budget=f"{seconds:g}s")
    return {
        "evaluations": int(front.meta["evaluations"]),
        "feasible": None,  # not counted: the hybrid keeps only its archive
        "points": len(front),
        "score": score(scenario.name, front.f1, front.f2),
    }


def _tally(scenario, X: np.ndarray, n_eval: int) -> dict:
    ev = evaluate_designs(scenario, X)
    ok = np.asarray(ev.feasible, bool)
    f1, f2 = np.asarray(ev.f1)[ok], np.asarray(ev.f2)[ok]
    nd = nondominated_mask(np.c_[-f1, f2]) if ok.any() else np.zeros(0, bool)
    return {
        "evaluations": n_eval,
        "feasible": int(ok.sum()),
        "points": int(nd.sum()),
        "score": score(scenario.name, f1, f2),
    }


def job(args: tuple[str, str, int, float]) -> tuple[str, str, int, float, dict]:
    runner, name, seed, seconds = args
    scenario = load_scenario(ROOT / "configs" / f"{name}.toml")
    t0 = time.perf_counter()
    fn = {RUNNERS[0]: run_pymoo, RUNNERS[1]: run_optuna, RUNNERS[2]: run_hybrid}[runner]
    out = fn(scenario, seed, seconds)
    return runner, name, seed, time.perf_counter() - t0, out


def main() -> None:
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument("--seconds", type=float, default=120.0)
    p.add_argument("--seeds", default="0,1")
    p.add_argument("--scenarios", default="sim1,sim2")
    p.add_argument("--workers", type=int, default=2)
    add_json_flag(p)
    args = p.parse_args()
    jobs = [(r, s, int(k), args.seconds) for s in args.scenarios.split(",")
            for k in args.seeds.split(",") for r in RUNNERS]  # fmt: skip
    with ProcessPoolExecutor(args.workers) as pool:
        rows = list(pool.map(job, jobs))
    print(f"\n{args.seconds:g} s per run, {args.workers} runs at once on this machine\n")
    cols = ["scenario", "seed", "run", "seconds", "evaluations", "feasible plans", "points", "HV"]
    print("| " + " | ".join(cols) + " |  (HV over the best-known front's)")
    print("| --- | ---: | --- | ---: | ---: | ---: | ---: | ---: |")
    for runner, name, seed, secs, out in rows:
        feas = "-" if out["feasible"] is None else f"{out['feasible']:,}"
        print(f"| {name} | {seed} | {runner} | {secs:.0f} | {out['evaluations']:,} | {feas} | "
              f"{out['points']} | {out['score']:.3f} |")  # fmt: skip
    write_figures(
        args.json,
        {"seconds": args.seconds,
         "runs": [{"run": r, "scenario": n, "seed": k, "wall": w, **o} for r, n, k, w, o in rows]},
    )  # fmt: skip


if __name__ == "__main__":
    main()
