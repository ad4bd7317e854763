"""How the cost grows with the swarm and the horizon, against the scale goals, in one run.

Prints, on this machine:

1. one weighted-sum SLSQP start, the payoff table given, for m x T from the paper's 4 x 30 to
   32 x 240, in the toolkit's default form (the scaled form from 1000 spacing constraints on:
   a working set and exact derivatives) and in the plain form (every constraint, finite
   differences), the baseline, run in a subprocess with a time limit;
2. a whole ``pareto-rovers solve --starts 2`` for 16 x 120, as a user runs it;
3. NSGA-II, population 100 x 200 generations, for 16 x 120;
4. evaluation throughput (designs and rover-steps a second, and the share of the limit of
   one sine and one cosine per rover-step) at 4 x 30 and 32 x 240;

and draws ``docs/scale.png``: time of one start against m x T (log-log).

The scenarios: the paper's Simulation II (4 x 30), ``configs/swarm8.toml`` (8 x 60),
``configs/swarm16.toml`` (16 x 120) and a 32-rover ring with 240 steps built like them.

    python benchmarks/bench_scale.py [--plain-limit SECONDS] [--no-figure]
"""

from __future__ import annotations

import argparse
import json
import math
import subprocess
import sys
import time
from pathlib import Path

import numba
import numpy as np

ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT))

from figures_json import add_json_flag, write_figures  # noqa: E402

from pareto_rovers import RoverProblem, load_scenario, parse_scenario  # noqa: E402
from pareto_rovers.model import kernel  # noqa: E402
from pareto_rovers.solvers import evolve_front  # noqa: E402
from pareto_rovers.solvers._slsqp import slsqp_run  # noqa: E402
from pareto_rovers.solvers.rover_search import RoverSearchModel  # noqa: E402
from pareto_rovers.solvers.scalarize import make_scalar  # noqa: E402
from pareto_rovers.solvers.starts import make_starts  # noqa: E402
from pareto_rovers.solvers.streams import Stream  # noqa: E402

CONFIGS = ROOT / "configs"


def swarm32():
    """A 32-rover ring, 240 steps, built like configs/swarm16.toml (maxTol grown with m)."""
    m, T, r = 32, 240, 3.0
    start = [
        [round(r * math.sin(2 * math.pi * i / (m - 1)), 4),
         round(-r * math.cos(2 * math.pi * i / (m - 1)), 4)]
        for i in range(m - 1)
    ] + [[0.0, 0.0]]  # fmt: skip
    d = 0.8 * T
    return parse_scenario(
        {
            "name": "swarm32", "n_agents": m, "steps": T, "start": start,
            "target": [round(d * math.sin(0.4), 3), round(d * math.cos(0.4), 3)],
            "min_spacing": 0.1, "max_spacing": 24.0, "weight_min": 0.05, "topology": "ring",
        }
    )  # fmt: skip


def scenarios():
    return [
        load_scenario(CONFIGS / "sim2.toml"),
        load_scenario(CONFIGS / "swarm8.toml"),
        load_scenario(CONFIGS / "swarm16.toml"),
        swarm32(),
    ]


def one_start(scenario, scaled: bool | None) -> dict:
    """One weighted-sum start from the dithered initial guess, a fixed normalization.

    "Payoff table given": ideal and nadir are fixed from the start design (f1 x 3.6 and 0;
    f1 and 50), so the time is that of the start alone.
    """
    model = RoverSearchModel(scenario, scaled=scaled)
    x0 = make_starts(model, 1, 0, Stream.SOLVE)[0]
    f1 = float(model.exact(x0[None])[0][0])
    scalar = make_scalar("normalized", 0.5, (3.6 * f1, 0.0), (f1, 50.0), model.senses)
    t0 = time.perf_counter()
    r = slsqp_run(model, x0, scalar)
    return {
        "seconds": time.perf_counter() - t0, "nit": int(r.nit), "fun": float(r.fun),
        "feasible": bool(r.feasible), "scaled": bool(model.scaled),
    }  # fmt: skip


def plain_in_subprocess(index: int, limit: float) -> dict | None:
    """The plain form of scenario ``index`` in a subprocess; ``None`` past ``limit`` s."""
    code = (
        f"import json, sys; sys.path.insert(0, {str(ROOT)!r}); "
        f"sys.path.insert(0, {str(Path(__file__).parent)!r}); "
        "import bench_scale as b; "
        f"print(json.dumps(b.one_start(b.scenarios()[{index}], scaled=False)))"
    )
    try:
        out = subprocess.run(
            [sys.executable, "-c", code], capture_output=True, text=True, timeout=limit,
            check=True,
        )  # fmt: skip
    except subprocess.TimeoutExpired:
        return None
    return json.loads(out.stdout.strip().splitlines()[-1])


def solve_cli(path: Path) -> float:
    out = ROOT / "results" / "bench_scale_solve"
    t0 = time.perf_counter()
    subprocess.run(
        [sys.executable, "-m", "pareto_rovers.cli", "solve", str(path), "--starts", "2",
         "--out", str(out)],
        check=True, capture_output=True, cwd=ROOT,
    )  # fmt: skip
    return time.perf_counter() - t0


def throughput(scenarios, n: int = 1000, repeats: int = 7) -> list[dict]:
    """Designs and rover-steps a second of ``RoverProblem.evaluate`` at each size, and the limit.

    The scenarios' repeats are interleaved (a, b, a, b, ...) and the best of each kept, so a
    drift of the machine's speed during the run does not favour one of them. The limit is one
    sine and one cosine per rover-step (the model's own, compiled, one core), timed here on as
    many headings as a batch has rover-steps.
    """
    # every constraint its own column at every size (the same work per rover-step)
    problems = [RoverProblem(s, aggregate=False) for s in scenarios]
    designs = [RoverSearchModel(s).random_starts(n, np.random.default_rng(0)) for s in scenarios]
    best = [math.inf] * len(scenarios)
    for _ in range(repeats):
        for k, (problem, X) in enumerate(zip(problems, designs, strict=True)):
            t0 = time.perf_counter()
            problem.evaluate(X)
            best[k] = min(best[k], time.perf_counter() - t0)
    out = []
    for s, b in zip(scenarios, best, strict=True):
        steps = n * s.n_agents * s.steps
        h = np.random.default_rng(1).uniform(-np.pi, np.pi, steps)
        sin_h, cos_h = np.empty_like(h), np.empty_like(h)
        kernel.sincos_array(h, sin_h, cos_h)
        t_trig = math.inf
        for _ in range(repeats):
            t0 = time.perf_counter()
            kernel.sincos_array(h, sin_h, cos_h)
            t_trig = min(t_trig, time.perf_counter() - t0)
        out.append({
            "name": s.name, "m": s.n_agents, "T": s.steps, "designs_per_s": n / b,
            "rover_steps_per_s": steps / b, "limit_rover_steps_per_s": steps / t_trig,
            "share_of_limit": t_trig / b / numba.get_num_threads(),  # per core
        })  # fmt: skip
    return out


def figure(rows: list[dict], path: Path) -> None:
    from pareto_rovers.plots.style import COLUMN_WIDTH, DPI, legend, new_figure, styled
    from pareto_rovers.storage import save_figure

    @styled
    def draw():
        fig, ax = new_figure(width=COLUMN_WIDTH, height=2.9)
        mt = np.array([r["m"] * r["T"] for r in rows], float)
        ax.plot(mt, [r["default"]["seconds"] for r in rows], marker="o", color="#D55E00",
                label="default form (scaled from 1000 spacing constraints)")  # fmt: skip
        plain = [(x, r["plain"]["seconds"]) for x, r in zip(mt, rows, strict=True) if r["plain"]]
        if plain:
            ax.plot(*zip(*plain, strict=True), marker="s", color="#0072B2",
                    label="plain form (every constraint, finite differences)")  # fmt: skip
        for x, r in zip(mt, rows, strict=True):
            if r["plain"] is None:
                ax.annotate(f"plain > {r['limit']:.0f} s", (x, r["default"]["seconds"]),
                            textcoords="offset points", xytext=(-60, 10), fontsize=7)  # fmt: skip
        ax.set_xscale("log")
        ax.set_yscale("log")
        ax.set_xlabel("m x T (agents x steps)")
        ax.set_ylabel("seconds, one weighted-sum SLSQP start")
        ax.set_title("One SLSQP start against m x T")
        legend(fig, ax, True, ncol=1)
        return fig

    save_figure(draw(), path, DPI)


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--plain-limit", type=float, default=300.0, help="seconds (default 300)")
    ap.add_argument("--no-figure", action="store_true")
    ap.add_argument(
        "--scenarios", default="sim2,swarm8,swarm16,swarm32", help="which of the four to start"
    )
    add_json_flag(ap)
    args = ap.parse_args()
    wanted = args.scenarios.split(",")
    rows = []
    print("1. one weighted-sum SLSQP start (payoff given), default form vs plain form")
    print(f"   {'scenario':<10} {'m x T':>8} {'form':>7} {'seconds':>8} {'nit':>5} "
          f"{'fun':>8} feasible | plain: seconds nit fun feasible")  # fmt: skip
    for k, s in enumerate(scenarios()):
        if s.name not in wanted:
            continue
        d = one_start(s, None)
        p = plain_in_subprocess(k, args.plain_limit)
        rows.append({"name": s.name, "m": s.n_agents, "T": s.steps, "default": d, "plain": p,
                     "limit": args.plain_limit})  # fmt: skip
        plain = (f"{p['seconds']:8.2f} {p['nit']:4d} {p['fun']:8.4f} {p['feasible']}"
                 if p else f"not finished in {args.plain_limit:.0f} s")  # fmt: skip
        form = "scaled" if d["scaled"] else "plain"
        line = (
            f"   {s.name:<10} {s.n_agents * s.steps:>8} {form:>7} {d['seconds']:8.2f} "
            f"{d['nit']:5d} {d['fun']:8.4f} {d['feasible']!s:>8} | {plain}"
        )
        print(line, flush=True)
    by_name = {r["name"]: r for r in rows}
    for name, shape, goal in (("swarm16", "16 x 120", 10), ("swarm32", "32 x 240", 60)):
        if name in by_name:
            t = by_name[name]["default"]["seconds"]
            print(f"   goal: {shape} {t:.1f} s (<= {goal} s): {'met' if t <= goal else 'NOT met'}")
    for r in rows:
        if r["plain"]:
            ratio = r["plain"]["seconds"] / r["default"]["seconds"]
            print(f"   {r['name']}: default form {ratio:.1f}x faster than the plain form")
    t_solve = solve_cli(CONFIGS / "swarm16.toml")
    print(f"2. pareto-rovers solve configs/swarm16.toml --starts 2: {t_solve:.1f} s (goal < 60 s)")
    s16 = load_scenario(CONFIGS / "swarm16.toml")
    t0 = time.perf_counter()
    front = evolve_front(s16, pop_size=100, n_gen=200, seed=0)
    t_nsga = time.perf_counter() - t0
    print(f"3. NSGA-II 100 x 200 on swarm16: {t_nsga:.1f} s (goal <= 30 s), "
          f"{front.meta['evaluations']} evaluations, {len(front)} feasible points")  # fmt: skip
    rates = throughput([load_scenario(CONFIGS / "sim2.toml"), swarm32()])
    print("4. evaluation throughput, 1,000 designs (RoverProblem.evaluate, every core):")
    for r in rates:
        print(
            f"   {r['name']:<8} {r['m']} x {r['T']}: {r['designs_per_s']:,.0f} designs/s, "
            f"{r['rover_steps_per_s']:.3g} rover-steps/s; limit (one sine and one cosine per "
            f"rover-step, one core) {r['limit_rover_steps_per_s']:.3g}: "
            f"{r['share_of_limit']:.2f} of it per core"
        )
    small, large = (r["rover_steps_per_s"] for r in rates)
    print(f"   ratio 32 x 240 / 4 x 30 {large / small:.2f} (goal >= 0.5)")
    write_figures(
        args.json,
        {"starts": rows, "solve_swarm16_seconds": t_solve, "nsga2_swarm16_seconds": t_nsga,
         "nsga2_swarm16_points": len(front), "throughput_ratio": large / small,
         "throughput": rates},
    )  # fmt: skip
    if not args.no_figure:
        figure(rows, ROOT / "docs" / "scale.png")
        print("figure: docs/scale.png")


if __name__ == "__main__":
    main()
