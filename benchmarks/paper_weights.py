"""Are the paper's interior weights a worse local optimum under our reading?

For Simulations II and III: the best weighted-sum value a leader path reaches with the
paper's reported weights held fixed, against ours with the weights optimized, on the same
normalization (the free problem's payoff table) and the same solver settings as
``pareto-rovers solve`` (8 starts, seed 0), for both scalarizations. Prints a table.

    python benchmarks/paper_weights.py [--starts 8] [--seed 0]
"""

from __future__ import annotations

import argparse
import sys
from pathlib import Path

import numpy as np

ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT))

from pareto_rovers import DesignLayout, load_scenario  # noqa: E402
from pareto_rovers.solvers import payoff_table, solve_weighted_sum  # noqa: E402
from pareto_rovers.solvers.fixed_weights import fixed_scenario  # noqa: E402


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--starts", type=int, default=8)
    ap.add_argument("--seed", type=int, default=0)
    args = ap.parse_args()
    print("| scenario | scalarization | ours, weights optimized | paper's weights held fixed |")
    print("| --- | --- | --- | --- |")
    for name in ("sim2", "sim3"):
        s = load_scenario(ROOT / "configs" / f"{name}.toml")
        payoff = payoff_table(s, starts=args.starts, seed=args.seed)
        fixed = fixed_scenario(s, "paper")
        for scal in ("normalized", "paper"):
            cells = []
            for target in (s, fixed):
                r = solve_weighted_sum(
                    target, s.a1, ideal=payoff.ideal, nadir=payoff.nadir, starts=args.starts,
                    seed=args.seed, scalarization=scal,
                )  # fmt: skip
                W = DesignLayout(target).weights(r.x)[0]
                rows = ", ".join("(" + ", ".join(f"{w:.4g}" for w in row) + ")" for row in W)
                ok = "feasible" if r.feasible else "NOT feasible"
                cells.append(f"{r.fun:.4f} (f1 = {r.f1:.0f}, f2 = {r.f2:.3g}, {ok}; {rows})")
            print(f"| {name} (a1 = {s.a1:g}) | {scal} | {cells[0]} | {cells[1]} |", flush=True)
    print("Lower is better; both columns are normalized by the free problem's payoff table.")
    _ = np  # numpy is what the solvers run on


if __name__ == "__main__":
    main()
