"""Stressing a plan: seconds for 1,000 perturbed trials, and the memory of 10,000.

Run from the repository root::

    python benchmarks/bench_stress.py [--trials 1000] [--memory-trials 10000] [--sweep DIR]
        [--robust-generations 50]

For one Simulation II plan (m = 4, T = 30) and one 16-rover, 120-step plan
(``configs/swarm16.toml``): the seconds of ``stress_design`` with heading noise 0.02 rad,
link loss 0.1 and one lost rover (all three at once, the dearest case), against the plain
baseline measured in the same run: the nominal ``simulate`` plus objectives and constraints of
the same number of trajectories (``RoverProblem.evaluate`` on that many copies). Then the peak
resident memory of a 16-rover stress of ``--memory-trials`` trials, in a fresh process
(``resource.getrusage``). Goals: at most 0.5 s and 5 s for the 1,000 trials, under 2 GB for
the 10,000. Median of ``--repeats`` runs. With ``--sweep DIR`` (the main job's folder,
``results/paper``): the wall time of ``pareto-rovers stress DIR --all`` (every stored point
of every pooled front, 200 trials each, the same perturbation; goal at most 2 minutes), into a
temporary folder. Last, NSGA-II (population 200, ``--robust-generations``, the toolkit's
repair and crossover, the same initial population) on Simulation II's ``RoverProblem`` and on
its ``RobustRoverProblem`` (64 trials per design, heading noise 0.02, link loss 0.1, target
within 0.5): the robust run's seconds over the nominal run's (goal at most 5); and the same
through the toolkit, ``evolve_front`` on ``configs/sim2_robust.toml`` (its ``[robust]`` table,
the same perturbation) over ``configs/sim2.toml`` (the archive's exact evaluation of every
generation included: the robust one is remembered, not simulated again).
"""

from __future__ import annotations

import argparse
import statistics
import subprocess
import sys
import time
from pathlib import Path

import numpy as np

REPO = Path(__file__).resolve().parent.parent
sys.path.insert(0, str(REPO))

from figures_json import add_json_flag, write_figures  # noqa: E402

from pareto_rovers import RoverProblem, load_scenario  # noqa: E402
from pareto_rovers.analysis.stress import stress_design  # noqa: E402
from pareto_rovers.model.perturbation import Perturbation  # noqa: E402
from pareto_rovers.solvers.search_models import search_model  # noqa: E402

PERTURBATION = Perturbation(heading_noise=0.02, link_loss=0.1, rover_loss=1)
GOALS = {"sim2": 0.5, "swarm16": 5.0}
ALL_GOAL_S = 120.0
ROBUST_GOAL = 5.0
MEMORY_GOAL_GB = 2.0


def plan(scenario):
    """A repaired random start: the timing does not depend on which plan."""
    return search_model(scenario).random_starts(1, np.random.default_rng(0))[0]


def median_seconds(fn, repeats: int) -> float:
    times = []
    for _ in range(repeats):
        t0 = time.perf_counter()
        fn()
        times.append(time.perf_counter() - t0)
    return statistics.median(times)


def peak_memory_gb(trials: int) -> float:
    """Peak RSS of a fresh process that stresses the 16-rover plan ``trials`` times."""
    code = (
        "import resource, sys; sys.path[:0] = [sys.argv[1], sys.argv[1] + '/benchmarks'];"
        "from bench_stress import plan, PERTURBATION;"
        "from pareto_rovers import load_scenario;"
        "from pareto_rovers.analysis.stress import stress_design;"
        "s = load_scenario(sys.argv[1] + '/configs/swarm16.toml');"
        "stress_design(s, plan(s), PERTURBATION, trials=int(sys.argv[2]));"
        "print(resource.getrusage(resource.RUSAGE_SELF).ru_maxrss)"
    )
    out = subprocess.run([sys.executable, "-c", code, str(REPO), str(trials)], check=True,
                         capture_output=True, text=True, cwd=REPO)  # fmt: skip
    return int(out.stdout.split()[-1]) / 2**20  # kB -> GB


def main(argv: list[str] | None = None) -> int:
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument("--trials", type=int, default=1000)
    p.add_argument("--memory-trials", type=int, default=10_000)
    p.add_argument("--repeats", type=int, default=5)
    p.add_argument("--sweep", type=Path, help="also time `stress --all` of this sweep folder")
    p.add_argument("--robust-generations", type=int, default=50)
    add_json_flag(p)
    args = p.parse_args(argv)
    figures: dict = {"trials": args.trials, "seconds": {}}
    print(f"{args.trials} trials, {PERTURBATION}")
    print(f"{'scenario':10s} {'stress s':>9s} {'baseline s':>11s} {'ratio':>6s} {'goal':>6s}")
    ok = True
    for name, goal in GOALS.items():
        s = load_scenario(REPO / "configs" / f"{name}.toml")
        x = plan(s)
        problem = RoverProblem(s)
        copies = np.repeat(x[None], args.trials, axis=0)
        stress_design(s, x, PERTURBATION, trials=10)  # warm up
        t = median_seconds(
            lambda s=s, x=x: stress_design(s, x, PERTURBATION, trials=args.trials), args.repeats
        )
        base = median_seconds(
            lambda p=problem, c=copies: p.evaluate(c, return_as_dictionary=True), args.repeats
        )
        ok &= t <= goal
        figures["seconds"][name] = t
        print(f"{name:10s} {t:9.3f} {base:11.3f} {t / base:6.1f} {goal:6.1f}"
              f"  {'met' if t <= goal else 'NOT met'}")  # fmt: skip
    gb = peak_memory_gb(args.memory_trials)
    ok &= gb < MEMORY_GOAL_GB
    figures |= {"memory_trials": args.memory_trials, "memory_gb": gb}
    print(f"swarm16, {args.memory_trials} trials: peak memory {gb:.2f} GB (goal < "
          f"{MEMORY_GOAL_GB:g} GB)  {'met' if gb < MEMORY_GOAL_GB else 'NOT met'}")  # fmt: skip
    if args.sweep is not None:
        import tempfile

        with tempfile.TemporaryDirectory() as tmp:
            flags = ["--heading-noise", "0.02", "--link-loss", "0.1", "--rover-loss", "1"]
            cmd = [sys.executable, "-m", "pareto_rovers", "stress", str(args.sweep), "--all",
                   *flags, "--out", tmp]  # fmt: skip
            t0 = time.perf_counter()
            subprocess.run(cmd, check=True, cwd=REPO, stdout=subprocess.DEVNULL)
            wall = time.perf_counter() - t0
        ok &= wall <= ALL_GOAL_S
        figures["stress_all_seconds"] = wall
        print(f"stress --all of {args.sweep}: {wall:.1f} s (goal <= {ALL_GOAL_S:g} s)  "
              f"{'met' if wall <= ALL_GOAL_S else 'NOT met'}")  # fmt: skip
    ratio = robust_ratio(args.robust_generations)
    ok &= ratio <= ROBUST_GOAL
    figures["robust_ratio"] = ratio
    verdict = "met" if ratio <= ROBUST_GOAL else "NOT met"
    print(f"robust NSGA-II / nominal, Simulation II, {args.robust_generations} generations: "
          f"{ratio:.2f} (goal <= {ROBUST_GOAL:g})  {verdict}")  # fmt: skip
    ratio = toolkit_ratio(args.robust_generations)
    ok &= ratio <= ROBUST_GOAL
    figures["toolkit_robust_ratio"] = ratio
    write_figures(args.json, figures)
    verdict = "met" if ratio <= ROBUST_GOAL else "NOT met"
    print(f"the same through evolve_front, sim2_robust.toml / sim2.toml: {ratio:.2f} "
          f"(goal <= {ROBUST_GOAL:g})  {verdict}")  # fmt: skip
    return 0 if ok else 1


def toolkit_ratio(generations: int) -> float:
    """Seconds of ``evolve_front`` on ``sim2_robust.toml`` over ``sim2.toml`` (archive too)."""
    from pareto_rovers.solvers.evolutionary import evolve_front

    seconds = {}
    for name in ("sim2", "sim2_robust"):
        s = load_scenario(REPO / "configs" / f"{name}.toml")
        t0 = time.perf_counter()
        evolve_front(s, seed=0, pop_size=200, n_gen=generations)
        seconds[name] = time.perf_counter() - t0
    print(f"  evolve_front 200 x {generations}: nominal {seconds['sim2']:.1f} s, robust "
          f"{seconds['sim2_robust']:.1f} s")  # fmt: skip
    return seconds["sim2_robust"] / seconds["sim2"]


def robust_ratio(generations: int) -> float:
    """Seconds of a robust NSGA-II run over a nominal one (same algorithm, same start)."""
    from pymoo.algorithms.moo.nsga2 import NSGA2
    from pymoo.optimize import minimize

    from pareto_rovers import DesignLayout
    from pareto_rovers.model.repair import RoverRepair
    from pareto_rovers.model.robust import RobustRoverProblem, RobustSettings
    from pareto_rovers.solvers.evolutionary import PathBlend

    s = load_scenario(REPO / "configs" / "sim2.toml")
    X0 = plan_population(s, 200)
    settings = RobustSettings(trials=64, heading_noise=0.02, link_loss=0.1, target_tol=0.5)
    seconds = {}
    for name, problem in (
        ("nominal", RoverProblem(s)),
        ("robust", RobustRoverProblem(s, settings)),
    ):
        alg = NSGA2(
            pop_size=200,
            sampling=X0,
            repair=RoverRepair(s, smooth=True),
            crossover=PathBlend(DesignLayout(s).n_weights),
            eliminate_duplicates=True,
        )
        t0 = time.perf_counter()
        minimize(problem, alg, ("n_gen", generations), seed=0)
        seconds[name] = time.perf_counter() - t0
    print(f"  NSGA-II 200 x {generations}: nominal {seconds['nominal']:.1f} s, robust "
          f"{seconds['robust']:.1f} s")  # fmt: skip
    return seconds["robust"] / seconds["nominal"]


def plan_population(scenario, n: int) -> np.ndarray:
    """``n`` repaired random starts (NSGA-II's initial population in both runs)."""
    return search_model(scenario).random_starts(n, np.random.default_rng(0))


if __name__ == "__main__":
    raise SystemExit(main())
