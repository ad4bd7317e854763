"""Build (or grow) the best-known front of Simulations I and II from long runs.

A best-known front is what every method's front is scored against
(``benchmarks/bench_fronts.py``). It is the feasible non-dominated set of

- the stored best-known front (``benchmarks/best_known/<scenario>.csv``), when there is one;
- long runs with seeds the main job does not use: the hybrid with a large budget
  (``LONG_HYBRID``) and SMS-EMOA with a large population (``LONG_SMSEMOA``);
- every front of any sweep folder given with ``--merge`` (the scenario's label must match);

every point re-checked by the model (``RoverSearchModel.exact``: simulated again, every
constraint) before it is kept. The file holds f1, f2, where each point came from and its
design, so that anyone can check it again.

    python benchmarks/best_known.py [--seeds 10,11,12] [--merge results/seeds] [--no-runs]
"""

from __future__ import annotations

import argparse
import sys
import time
from concurrent.futures import ProcessPoolExecutor
from pathlib import Path

import numpy as np
import pandas as pd

ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT))

from pareto_rovers import DesignLayout, load_scenario  # noqa: E402
from pareto_rovers.front import nondominated_mask  # noqa: E402
from pareto_rovers.solvers import RoverSearchModel, evolve_front, hybrid_front  # noqa: E402
from pareto_rovers.storage import atomic_write_text  # noqa: E402
from pareto_rovers.storage.sweep_results import load_sweep  # noqa: E402
from pareto_rovers.storage.tables import csv_text  # noqa: E402

FOLDER = ROOT / "benchmarks" / "best_known"
SCENARIOS = {"sim1": ROOT / "configs" / "sim1.toml", "sim2": ROOT / "configs" / "sim2.toml"}

#: The long runs, several times the main job's budget each (the stored files also hold the
#: points of long runs made with earlier versions' hybrid; docs/experiments.md).
LONG_HYBRID = {
    "pop_size": 200,
    "evaluations": 150_000,
    "payoff_starts": 4,
    "weighted_sum": {"n_weights": 31, "starts": 4},
    "epsilon": {"n_points": 31, "starts": 4},
}
LONG_SMSEMOA = {"pop_size": 200, "n_gen": 2000}
RUNS = ("hybrid", "smsemoa")


def path_of(scenario: str) -> Path:
    """Where a scenario's best-known front is stored."""
    return FOLDER / f"{scenario}.csv"


def load_best_known(scenario: str) -> pd.DataFrame:
    """The stored best-known front of a scenario (``f1, f2, source`` and its design)."""
    return pd.read_csv(path_of(scenario))


def long_run(job: tuple[str, str, int]) -> tuple[str, str, int, np.ndarray, float]:
    """One long run: ``(scenario, method, seed)`` -> its designs and seconds."""
    name, method, seed = job
    scenario = load_scenario(SCENARIOS[name])
    t0 = time.perf_counter()
    if method == "hybrid":
        front = hybrid_front(scenario, seed=seed, **LONG_HYBRID)
    else:
        front = evolve_front(scenario, algorithm="smsemoa", seed=seed, **LONG_SMSEMOA)
    return name, method, seed, front.X, time.perf_counter() - t0


def merged(name: str, parts: list[tuple[str, np.ndarray]]) -> pd.DataFrame:
    """Re-check every design of ``parts`` (source, X) and keep the non-dominated feasible."""
    scenario = load_scenario(SCENARIOS[name])
    model = RoverSearchModel(scenario)
    names = list(DesignLayout(scenario).names)
    X = np.vstack([x for _, x in parts if len(x)])
    source = np.concatenate([[s] * len(x) for s, x in parts if len(x)])
    X, first = np.unique(X, axis=0, return_index=True)
    source = source[first]
    f1, f2, ok = model.exact(X)
    F = model.senses.minimized_columns(f1, f2)
    keep = np.flatnonzero(ok)[nondominated_mask(F[ok])]
    keep = keep[np.argsort(-f1[keep])]
    df = pd.DataFrame(X[keep], columns=names)
    df.insert(0, "source", source[keep])
    df.insert(0, "f2", f2[keep])
    df.insert(0, "f1", f1[keep])
    return df


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--seeds", default="10,11,12", help="seeds of the long runs")
    ap.add_argument("--scenarios", default="sim1,sim2")
    ap.add_argument("--merge", action="append", default=[], help="a sweep folder to merge")
    ap.add_argument("--no-runs", action="store_true", help="only merge, no long runs")
    ap.add_argument("--workers", type=int, default=2)
    args = ap.parse_args()
    names = args.scenarios.split(",")
    parts: dict[str, list[tuple[str, np.ndarray]]] = {n: [] for n in names}
    for n in names:
        if path_of(n).exists():
            old = load_best_known(n)
            cols = list(DesignLayout(load_scenario(SCENARIOS[n])).names)
            for src, rows in old.groupby("source", sort=False):
                parts[n].append((str(src), rows[cols].to_numpy(float)))
    for folder in args.merge:
        data = load_sweep(folder)
        for label in data.scenarios:
            if label not in parts:
                continue
            for t in data.task_ids(label):
                front = data.front(t)
                tag = f"{Path(folder).name}:{data.method(t)}:{data.seed(t)}"
                parts[label].append((tag, front.X))
    FOLDER.mkdir(exist_ok=True)
    for n in names:
        save(n, parts[n])
    if args.no_runs:
        return
    jobs = [(n, m, int(s)) for s in args.seeds.split(",") for n in names for m in RUNS]
    with ProcessPoolExecutor(args.workers) as pool:
        for name, method, seed, X, secs in pool.map(long_run, jobs):
            print(f"{name} {method} seed {seed}: {len(X)} points, {secs:.0f} s", flush=True)
            parts[name].append((f"long-{method}:{seed}", X))
            save(name, parts[name])  # after every run: a killed build loses nothing finished


def save(name: str, parts: list[tuple[str, np.ndarray]]) -> None:
    """Merge, store atomically and summarize one scenario's best-known front."""
    if not any(len(x) for _, x in parts):
        return
    df = merged(name, parts)
    atomic_write_text(path_of(name), csv_text(df))
    counts = df["source"].str.split(":").str[0].value_counts().to_dict()
    print(f"{name}: {len(df)} points, f1 {df.f1.min():.0f}..{df.f1.max():.0f}, "
          f"f2 {df.f2.min():.4g}..{df.f2.max():.4g}; from {counts}", flush=True)  # fmt: skip


if __name__ == "__main__":
    main()
