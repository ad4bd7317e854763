"""A larger budget never loses what a smaller one found: fronts at B and 2B evaluations.

Runs ``pareto-rovers sweep configs/seeds.toml --workers 2 --budget B`` and the same with
``--budget 2B`` (evaluation budgets: the same bits on every machine) and prints, per method
and scenario, the share of the B run's front that the 2B run's front weakly dominates
(Zitzler's coverage C(2B, B), ``analysis.indicators.coverage``; 1.00: nothing the smaller
run found is lost), and whether the B run's front is, bit for bit, the 2B run's progress at
B (its checkpoint 32 of 64): a budget that only stops the run.

    python benchmarks/bench_nested.py [--budget 40000] [--seeds 0] [--methods ...] [--keep DIR]
"""

from __future__ import annotations

import argparse
import subprocess
import sys
import tempfile
from pathlib import Path

import numpy as np

ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT))
sys.path.insert(0, str(ROOT / "benchmarks"))

from figures_json import add_json_flag, write_figures  # noqa: E402

from pareto_rovers.analysis.indicators import coverage  # noqa: E402
from pareto_rovers.solvers.budget import CHECKPOINTS  # noqa: E402
from pareto_rovers.storage.sweep_results import load_sweep  # noqa: E402

METHODS = ("weighted-sum", "epsilon-constraint", "nsga2", "hybrid")


def sweep(config: Path, out: Path, budget: int, methods: str, seeds: str) -> None:
    """One sweep at an evaluation budget (kept when already finished)."""
    if (out / "fronts.parquet").exists():
        return
    cmd = [sys.executable, "-m", "pareto_rovers", "sweep", str(config), "--out", str(out),
           "--workers", "2", "--budget", str(budget), "--methods", methods, "--seeds", seeds,
           "--quiet"]  # fmt: skip
    subprocess.run(cmd, check=True, stdout=subprocess.DEVNULL, cwd=ROOT)


def rows_equal(a: np.ndarray, b: np.ndarray) -> bool:
    """Whether two sets of (f1, f2) rows are the same, bit for bit, in any order."""
    a, b = (x[np.lexsort((x[:, 1], x[:, 0]))] for x in (a, b))
    return a.shape == b.shape and np.array_equal(a, b)


def main() -> None:
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument("--budget", type=int, default=40000, help="B: evaluations of the smaller run")
    p.add_argument("--seeds", default="0")
    p.add_argument("--config", type=Path, default=ROOT / "configs" / "seeds.toml")
    p.add_argument("--methods", default=",".join(METHODS))
    p.add_argument("--keep", type=Path, help="keep (and reuse) the two sweep folders here")
    add_json_flag(p)
    args = p.parse_args()
    work = args.keep or Path(tempfile.mkdtemp(prefix="bench_nested_"))
    small_dir, large_dir = work / f"evals{args.budget}", work / f"evals{2 * args.budget}"
    sweep(args.config, small_dir, args.budget, args.methods, args.seeds)
    sweep(args.config, large_dir, 2 * args.budget, args.methods, args.seeds)
    small, large = load_sweep(small_dir), load_sweep(large_dir)
    print(f"budget B = {args.budget:,} evaluations against 2B; seeds {args.seeds}\n")
    print("| method | scenario | seed | share of B's front 2B dominates | B's front is 2B's at B |")
    print("| --- | --- | ---: | ---: | --- |")
    rows = []
    for task in small.tasks:
        scenario, method, seed = task.split("__")
        a, b = small.front(task), large.front(task)
        share = coverage(b.F, a.F) if len(a) else 1.0  # C(2B, B)
        prog = large.progress[large.progress["task_id"] == task]
        at = prog[prog["checkpoint"] == CHECKPOINTS // 2][["f1", "f2"]].dropna()
        same = rows_equal(at.to_numpy(), a.data[["f1", "f2"]].to_numpy())
        rows.append({"method": method, "scenario": scenario, "seed": int(seed[4:]),
                     "dominated_share": share, "prefix": bool(same)})  # fmt: skip
        print(f"| {method} | {scenario} | {seed[4:]} | {share:.2f} | {'yes' if same else 'no'} |")
    write_figures(args.json, {"budget": args.budget, "rows": rows})


if __name__ == "__main__":
    main()
