"""How sweep wall time scales from 1 to 2 workers (goal: >= 1.7x on 6+ tasks).

Eight tasks on Simulation I (NSGA-II and weighted-sum SLSQP, four seeds each) run three ways
in one process: serially in this process (``--workers 1``), on one spawned worker process,
and on two. Also checks that all three wrote byte-identical ``fronts.parquet``.

Run from the repository root: ``python benchmarks/bench_sweep.py``.
"""

from __future__ import annotations

import argparse
import sys
import tempfile
import time
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parents[1]))  # run without installing

from figures_json import add_json_flag, write_figures  # noqa: E402

from pareto_rovers.sweep.executors import ProcessExecutor, SerialExecutor
from pareto_rovers.sweep.runner import run_sweep
from pareto_rovers.sweep.spec import load_spec

ROOT = Path(__file__).resolve().parents[1]
SPEC = f"""
[sweep]
scenarios = ["{ROOT / "configs" / "sim1.toml"}"]
methods = ["nsga2", "weighted-sum"]
seeds = [0, 1, 2, 3]

[methods.nsga2]
pop_size = 100
n_gen = 200

[methods.weighted-sum]
n_weights = 6
starts = 2
"""


def main() -> None:
    """Time the three executors and print the ratios."""
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    add_json_flag(ap)
    args = ap.parse_args()
    with tempfile.TemporaryDirectory() as tmp:
        path = Path(tmp) / "bench.toml"
        path.write_text(SPEC)
        spec = load_spec(path)
        times, files = {}, {}
        for label, executor in (
            ("serial", SerialExecutor()),
            ("1 process", ProcessExecutor(1)),
            ("2 processes", ProcessExecutor(2)),
        ):
            out = Path(tmp) / label.replace(" ", "_")
            t0 = time.perf_counter()
            run_sweep(spec, out, executor)
            times[label] = time.perf_counter() - t0
            files[label] = (out / "fronts.parquet").read_bytes()
            print(f"{label:>12}: {times[label]:6.1f} s for {len(spec.tasks)} tasks")
    same = len(set(files.values())) == 1
    s1 = times["serial"] / times["2 processes"]
    s2 = times["1 process"] / times["2 processes"]
    print(f"speed-up 1 -> 2 workers: {s1:.2f}x against serial, {s2:.2f}x against one process "
          f"(goal >= 1.7x: {'met' if s1 >= 1.7 else 'NOT met'})")  # fmt: skip
    print(f"identical fronts.parquet from all three: {'yes' if same else 'NO'}")
    write_figures(
        args.json,
        {"tasks": len(spec.tasks), "seconds": times, "speedup_vs_serial": s1,
         "speedup_vs_one_process": s2, "identical": same},
    )  # fmt: skip


if __name__ == "__main__":
    main()
