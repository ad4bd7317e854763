"""Periodic leader paths against free ones: front quality and time, T = 60, 120, 240.

The paper's four rovers (diamond start, complete graph, its bounds), a target 0.8 T away;
a free path has T heading variables, a periodic one a P-step pattern (``period = P``,
default 10) repeated T / P times. Each is solved by the hybrid with the same small budget
and seed; hypervolume is on each horizon's common normalization (the union of both
fronts, reference point 1.1).

    python benchmarks/bench_periodic.py [--period P] [--seeds 0,1]
"""

from __future__ import annotations

import argparse
import math
import sys
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT))

from pareto_rovers import DesignLayout, parse_scenario  # noqa: E402
from pareto_rovers.analysis.indicators import bounds_of, hypervolume  # noqa: E402
from pareto_rovers.solvers import hybrid_front  # noqa: E402

#: The same small hybrid on both path kinds, one start per payoff objective.
HYBRID = {
    "pop_size": 40,
    "evaluations": 3450,
    "payoff_starts": 1,
    "weighted_sum": {"n_weights": 5, "starts": 1},
    "epsilon": {"n_points": 5, "starts": 1},
}


def scenario(T: int, period: int | None):
    d = 0.8 * T
    keys = {
        "name": f"T{T}" + (f"-P{period}" if period else ""),
        "steps": T,
        "target": [round(d * math.sin(0.4), 3), round(d * math.cos(0.4), 3)],
        "min_spacing": 0.1,
        "max_spacing": 5.0,
    }
    if period:
        keys.update(path="periodic", period=period)
    return parse_scenario(keys)


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--period", type=int, default=10)
    ap.add_argument("--seeds", default="0", help="comma-separated (default 0)")
    ap.add_argument("--steps", default="60,120,240", help="comma-separated horizons")
    args = ap.parse_args()
    seeds = [int(s) for s in args.seeds.split(",")]
    print(f"hybrid {HYBRID}, seeds {seeds}, period {args.period}")
    print("| T | path | variables | HV (common normalization) | best f1 | best f2 | points "
          "| seconds |")  # fmt: skip
    print("| ---: | --- | ---: | --- | ---: | ---: | ---: | ---: |")
    for T in (int(t) for t in args.steps.split(",")):
        runs = {}
        for period in (None, args.period):
            s = scenario(T, period)
            for seed in seeds:
                t0 = time.perf_counter()
                front = hybrid_front(s, seed=seed, **HYBRID)
                runs[(period, seed)] = (s, front, time.perf_counter() - t0)
        nonempty = [f.F for _, f, _ in runs.values() if len(f)]
        ideal, nadir = bounds_of(*nonempty) if nonempty else (None, None)
        for period in (None, args.period):
            got = [runs[(period, seed)] for seed in seeds]
            hv = [hypervolume(f.F, ideal, nadir) if len(f) else 0.0 for _, f, _ in got]
            n_var = DesignLayout(got[0][0]).n_var
            hv_text = " / ".join(f"{v:.3f}" for v in hv)
            points = sum(len(f) for _, f, _ in got) / len(got)
            secs = sum(t for _, _, t in got) / len(got)
            kind = "free" if period is None else f"periodic, P = {period}"
            found = [f for _, f, _ in got if len(f)]
            f1 = f"{max(float(f.f1.max()) for f in found):.4g}" if found else "none feasible"
            f2 = f"{min(float(f.f2.min()) for f in found):.3g}" if found else "none feasible"
            print(f"| {T} | {kind} | {n_var} | {hv_text} | {f1} | {f2} | {points:.0f} "
                  f"| {secs:.1f} |", flush=True)  # fmt: skip


if __name__ == "__main__":
    main()
