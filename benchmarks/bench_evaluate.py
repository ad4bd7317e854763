"""Evaluations per second: the compiled kernel against the numpy formulation, 4 x 20 to 64 x 480.

Run from the repository root::

    python benchmarks/bench_evaluate.py [--repeats 5] [--sizes 4x20,16x120,64x480]

For each size, random repaired designs of one scenario (``configs/sim2.toml`` cut to 20 steps,
``configs/swarm16.toml``, ``configs/swarm64.toml``) are evaluated, objectives and every
constraint (what ``RoverProblem`` hands pymoo, each spacing constraint its own column), by:

- the numpy formulation of the model (``tests/numpy_model.py``: array operations over the
  batch, in chunks that stay in cache, with numpy's ``sin`` and ``cos``: the toolkit's
  evaluation before the kernel), the baseline, one core (numpy's element-wise operations use
  one);
- the compiled kernel on one thread and on every core (``numba.set_num_threads``).

Printed: designs and rover-steps (``m * T`` per design) a second, the kernel's ratios to the
baseline, and its ratio to an estimate of the limit: one sine and one cosine per rover-step,
timed here in a compiled loop over as many headings (the platform's, and the model's own
:func:`~pareto_rovers.model.kernel.sincos`). The repeats are interleaved (baseline, kernel,
...) and the median kept; the same designs go to each. The kernel is checked first to give
the bits of the numpy formulation with the model's own sine and cosine. Goals: at 64 x 480
at least 10x the baseline on one core and 16x on two; at 4 x 20 no slower.
"""

from __future__ import annotations

import argparse
import math
import statistics
import sys
import time
from pathlib import Path

import numba
import numpy as np

REPO = Path(__file__).resolve().parent.parent
for _p in (REPO / "tests", REPO):
    if str(_p) not in sys.path:
        sys.path.insert(0, str(_p))

import numpy_model  # noqa: E402
from figures_json import add_json_flag, write_figures  # noqa: E402

from pareto_rovers import RoverProblem, load_scenario, repair_weights  # noqa: E402
from pareto_rovers.model import kernel  # noqa: E402
from pareto_rovers.model.batch_values import batch_values  # noqa: E402
from pareto_rovers.senses import ROVER_SENSES  # noqa: E402

CONFIGS = REPO / "configs"
#: designs per batch at each size (about a second of the baseline's work)
BATCH = {"4x20": 10_000, "16x120": 1_000, "64x480": 100}
GOALS = {("64x480", 1): 10.0, ("64x480", 0): 16.0, ("4x20", 1): 1.0}


def scenario(size: str):
    """The scenario of one size."""
    if size == "4x20":
        s = load_scenario(CONFIGS / "sim2.toml")
        return s.replace(name="sim2_20", steps=20, target=[round(0.6 * v, 3) for v in s.target])
    return load_scenario(CONFIGS / {"16x120": "swarm16.toml", "64x480": "swarm64.toml"}[size])


@numba.njit(cache=True)
def _libm_loop(h, s, c):  # pragma: no cover - compiled
    for i in range(h.shape[0]):
        s[i] = math.sin(h[i])
        c[i] = math.cos(h[i])


def sincos_seconds(headings: np.ndarray, repeats: int, own: bool) -> float:
    """Median seconds of one sine and one cosine of every heading (compiled, one thread)."""
    fn = kernel.sincos_array if own else _libm_loop
    s, c = np.empty_like(headings), np.empty_like(headings)
    fn(headings[:8], s, c)
    out = []
    for _ in range(repeats):
        t0 = time.perf_counter()
        fn(headings, s, c)
        out.append(time.perf_counter() - t0)
    return statistics.median(out)


def _seconds(fn) -> float:
    t0 = time.perf_counter()
    fn()
    return time.perf_counter() - t0


def measure(size: str, repeats: int, seed: int) -> dict:
    s = scenario(size)
    problem = RoverProblem(s, aggregate=False)
    n = BATCH[size]
    rng = np.random.default_rng(seed)
    X = repair_weights(s, rng.uniform(problem.xl, problem.xu, (n, problem.n_var)))
    cores = numba.config.NUMBA_NUM_THREADS

    def kernel(threads: int):
        numba.set_num_threads(threads)
        v = batch_values(s, X)  # what RoverProblem hands pymoo
        return {"F": ROVER_SENSES.minimized_columns(v.f1, v.f2), "G": v.G, "H": v.H}

    want = numpy_model.problem_values(s, X[:50])
    got = kernel(cores)
    same = all(np.array_equal(got[k][:50], want[k]) for k in ("F", "G", "H"))
    libm = numpy_model.problem_values(s, X[:50], numpy_model.libm_sincos)
    # against the platform's sine and cosine: the same feasibility, constraints to 1e-12
    g_err = float(np.max(np.abs(libm["G"] - got["G"][:50]) / np.maximum(1.0, np.abs(libm["G"]))))
    feasible = (libm["G"] <= 0).all(axis=1) == (got["G"][:50] <= 0).all(axis=1)
    t_np, t_1, t_all = [], [], []
    for _ in range(repeats):
        t_np.append(_seconds(lambda: numpy_model.problem_values(s, X, numpy_model.libm_sincos)))
        t_1.append(_seconds(lambda: kernel(1)))
        t_all.append(_seconds(lambda: kernel(cores)))
    numba.set_num_threads(cores)
    steps = s.n_agents * s.steps
    headings = rng.uniform(-np.pi, np.pi, n * steps)
    limit = n / sincos_seconds(headings, repeats, own=True)  # designs a second, one core
    limit_libm = n / sincos_seconds(headings, repeats, own=False)
    med = {k: statistics.median(v) for k, v in (("numpy", t_np), ("1", t_1), ("all", t_all))}
    rate = {k: n / t for k, t in med.items()}
    return {
        "size": size, "scenario": s.name, "designs": n, "rover_steps": steps, "cores": cores,
        "same_bits": bool(same), "G_rel_err_vs_libm": g_err,
        "feasibility_as_libm": bool(feasible.all()), "limit_libm_1": limit_libm,
        "rate_numpy": rate["numpy"], "rate_kernel_1": rate["1"], "rate_kernel_all": rate["all"],
        "ratio_1": rate["1"] / rate["numpy"], "ratio_all": rate["all"] / rate["numpy"],
        "limit_1": limit, "share_of_limit_1": rate["1"] / limit,
    }  # fmt: skip


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--sizes", default="4x20,16x120,64x480")
    parser.add_argument("--repeats", type=int, default=5)
    parser.add_argument("--seed", type=int, default=0)
    add_json_flag(parser)
    args = parser.parse_args(argv)
    rows = [measure(size, args.repeats, args.seed) for size in args.sizes.split(",")]
    cores = rows[0]["cores"]
    print(f"kernel threads: 1 and {cores} (every core); baseline: the numpy formulation, one core")
    print(
        f"{'size':>7} {'designs':>7} | {'numpy /s':>9} {'kernel 1 /s':>11} "
        f"{f'kernel {cores} /s':>11} | {'x (1)':>6} {f'x ({cores})':>6} | "
        f"{'Mrover-steps/s: numpy, 1, ' + str(cores):>27} | {'limit (1) /s':>12} "
        f"{'share':>5} | {'limit libm':>10} | bits; vs libm: feasible, G"
    )
    for r in rows:
        st = r["rover_steps"] / 1e6
        print(
            f"{r['size']:>7} {r['designs']:>7} | {r['rate_numpy']:>9,.0f} "
            f"{r['rate_kernel_1']:>11,.0f} {r['rate_kernel_all']:>11,.0f} | "
            f"{r['ratio_1']:>5.1f}x {r['ratio_all']:>5.1f}x | "
            f"{r['rate_numpy'] * st:>7.1f} {r['rate_kernel_1'] * st:>8.1f} "
            f"{r['rate_kernel_all'] * st:>8.1f}  | {r['limit_1']:>12,.0f} "
            f"{r['share_of_limit_1']:>5.2f} | {r['limit_libm_1']:>10,.0f} | "
            f"{'same' if r['same_bits'] else 'DIFFER'}, "
            f"{'same' if r['feasibility_as_libm'] else 'DIFFER'}, {r['G_rel_err_vs_libm']:.0e}"
        )
    print(
        "limit: one sine and one cosine per rover-step, one core, the model's own (the "
        "kernel's) and the platform's (libm)"
    )
    by = {r["size"]: r for r in rows}
    for (size, one), goal in GOALS.items():
        if size in by:
            got = by[size]["ratio_1" if one else "ratio_all"]
            where = "one core" if one else f"{cores} cores"
            verdict = "met" if got >= goal else "NOT met"
            print(f"goal: {size} on {where} >= {goal:g}x the baseline: {got:.1f}x ({verdict})")
    write_figures(args.json, {"rows": rows})
    return 0


if __name__ == "__main__":
    sys.exit(main())
