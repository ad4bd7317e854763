"""The run archive against moarchiving's bi-objective archive, fed the same batches.

``pip install -e ".[bench]"`` first (moarchiving is not a dependency of the toolkit).
Prints both times, both sizes and their ratio; docs/budgets.md says why the archive stays on
pymoo's non-dominated sorting.

    python benchmarks/bench_archive.py [--generations 300] [--batch 400]
"""

from __future__ import annotations

import argparse
import sys
import time

import numpy as np

from pareto_rovers.solvers.budget import Archive


def batches(generations: int, batch: int, seed: int = 0) -> list[np.ndarray]:
    """Minimized objective batches that close in on the front ``f2 = 1 - sqrt(f1)``."""
    rng = np.random.default_rng(seed)
    out = []
    for g in range(generations):
        x = rng.uniform(size=batch)
        noise = rng.exponential(0.5 * (1 - g / generations) + 0.002, size=batch)
        out.append(np.c_[x, 1 - np.sqrt(x) + noise])
    return out


def main(argv: list[str] | None = None) -> int:
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument("--generations", type=int, default=300)
    p.add_argument("--batch", type=int, default=400)
    args = p.parse_args(argv)
    try:
        from moarchiving import BiobjectiveNondominatedSortedList
    except ImportError:
        print("needs moarchiving: pip install moarchiving", file=sys.stderr)
        return 1
    F = batches(args.generations, args.batch)
    X = np.zeros((args.batch, 1))
    t = time.perf_counter()
    ours = Archive(1)
    for g, f in enumerate(F):
        ours.add(X, f, np.ones(len(f), bool), 0.0, g)
    t_ours = time.perf_counter() - t
    t = time.perf_counter()
    moa = BiobjectiveNondominatedSortedList(reference_point=[2.0, 10.0])
    for f in F:
        moa.add_list(f.tolist())
    t_moa = time.perf_counter() - t
    n = args.generations * args.batch
    print(f"{n} points in {args.generations} batches of {args.batch}")
    print(f"pymoo non-dominated sorting (the run archive): {t_ours:.3f} s, {len(ours)} points")
    print(f"moarchiving BiobjectiveNondominatedSortedList:  {t_moa:.3f} s, {len(moa)} points")
    print(f"moarchiving / ours: {t_moa / t_ours:.2f}")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
