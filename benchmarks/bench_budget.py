"""Fronts at a budget: every method at 10, 30, 120 and 300 s a run, against the best known.

For each budget, runs ``pareto-rovers sweep configs/seeds.toml --workers 2 --budget B`` (two
runs at once on 2 cores: a run's seconds are its own, stages included) into a temporary folder
and scores every run by

    HV(front) / HV(best-known front),

both on the best-known front's normalization (``benchmarks/best_known.py``; reference point
1.1). Prints one table per budget (mean and min-max over the seeds, per scenario and method)
and the goals of docs/budgets.md, and draws mean HV with its min-max band against the budget
(``--figure``).

``--read-at`` runs only the largest budget for the methods a budget only stops (the SLSQP
fronts, NSGA-II: a run read at 30 s is what a 30 s run returns) and reads their smaller
budgets off their stored progress; the hybrid, which splits its budget over its stages, is
run at every budget.

``--keep DIR`` keeps the sweep folders (``DIR/budget<B>``) and reuses finished ones: a
budget's runs may also sit in more folders named ``DIR/budget<B>-<anything>`` (seeds or
methods swept later), and every one of them is scored.

    python benchmarks/bench_budget.py [--budgets 10,30,120,300] [--seeds 0,1,2,3,4]
        [--read-at] [--keep DIR] [--figure docs/budget.png]
"""

from __future__ import annotations

import argparse
import subprocess
import sys
import tempfile
import time
from pathlib import Path

import numpy as np

ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT))
sys.path.insert(0, str(ROOT / "benchmarks"))

from best_known import load_best_known  # noqa: E402
from figures_json import add_json_flag, write_figures  # noqa: E402

from pareto_rovers.analysis.indicators import bounds_of, hypervolume  # noqa: E402
from pareto_rovers.solvers.budget import Budget, progress_front  # noqa: E402
from pareto_rovers.storage.sweep_results import SweepData, load_sweep  # noqa: E402

METHODS = ("weighted-sum", "epsilon-constraint", "nsga2", "hybrid")
PLANNED = ("hybrid",)  # methods that plan by their budget


def sweep(config: Path, out: Path, budget: int, methods, seeds: str) -> float:
    """Run one budgeted sweep; its wall time."""
    cmd = [sys.executable, "-m", "pareto_rovers", "sweep", str(config), "--out", str(out),
           "--workers", "2", "--budget", f"{budget}s", "--methods", ",".join(methods),
           "--seeds", seeds, "--quiet"]  # fmt: skip
    t0 = time.perf_counter()
    subprocess.run(cmd, check=True, stdout=subprocess.DEVNULL, cwd=ROOT)  # this tree's package
    return time.perf_counter() - t0


def scores(data: SweepData, method: str, at: Budget | None) -> dict[str, list[float]]:
    """Per scenario: each run's HV over the best-known front's, at ``at`` (None: whole run)."""
    out: dict[str, list[float]] = {}
    for scenario in data.scenarios:
        BK = load_best_known(scenario)
        senses = data.senses(scenario)
        ref = senses.minimized_columns(BK["f1"], BK["f2"])
        ideal, nadir = bounds_of(ref)
        ref_hv = hypervolume(ref, ideal, nadir)
        for t in data.task_ids(scenario, method):
            if at is None:
                rows = data.front(t).data
            else:
                p = data.progress
                rows = progress_front(p[p["task_id"] == t], at)
            F = senses.minimized_columns(rows["f1"], rows["f2"])
            out.setdefault(scenario, []).append(hypervolume(F, ideal, nadir) / ref_hv)
    return out


def folders(work: Path, budget: int) -> list[Path]:
    """The finished sweep folders of one budget: ``budget<B>`` and any ``budget<B>-<name>``."""
    found = [work / f"budget{budget}", *sorted(work.glob(f"budget{budget}-*"))]
    return [f for f in found if (f / "fronts.parquet").exists()]


def add(into: dict[str, dict[str, list[float]]], method: str, got: dict[str, list[float]]):
    """Append one folder's scores of ``method`` (per scenario) to a budget's results."""
    for scenario, values in got.items():
        into.setdefault(method, {}).setdefault(scenario, []).extend(values)


def main() -> None:
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument("--budgets", default="10,30,120,300", help="seconds per run")
    p.add_argument("--seeds", default="0,1,2,3,4")
    p.add_argument("--config", type=Path, default=ROOT / "configs" / "seeds.toml")
    p.add_argument("--methods", default=",".join(METHODS))
    p.add_argument("--read-at", action="store_true", help="see the module docstring")
    p.add_argument("--keep", type=Path, help="keep the sweep folders here")
    p.add_argument("--figure", type=Path, help="write the HV-against-budget figure here")
    add_json_flag(p)
    args = p.parse_args()
    budgets = sorted(int(b) for b in args.budgets.split(","))
    methods = args.methods.split(",")
    work = args.keep or Path(tempfile.mkdtemp(prefix="bench_budget_"))
    # results[budget][method][scenario] = list of scores
    results: dict[int, dict[str, dict[str, list[float]]]] = {b: {} for b in budgets}
    for b in budgets:
        run = (
            methods
            if not args.read_at or b == budgets[-1]
            else [m for m in methods if m in PLANNED]
        )
        if not run:
            continue
        if not folders(work, b):
            wall = sweep(args.config, work / f"budget{b}", b, run, args.seeds)
            print(f"budget {b} s: {', '.join(run)} in {wall:.0f} s", flush=True)
        for data in map(load_sweep, folders(work, b)):
            for m in run:
                add(results[b], m, scores(data, m, None))
    if args.read_at:
        for data in map(load_sweep, folders(work, budgets[-1])):
            for b in budgets[:-1]:
                for m in methods:
                    if m not in PLANNED:
                        add(results[b], m, scores(data, m, Budget(seconds=float(b))))
    print_tables(results, budgets, methods)
    print_goals(results, budgets)
    write_figures(args.json, {"hv": {str(b): results[b] for b in budgets}})
    if args.figure:
        draw(results, budgets, methods, args.figure)
        print(f"wrote {args.figure}")
    print(f"sweeps in {work}")


def print_tables(results, budgets, methods) -> None:
    scenarios = sorted({s for b in budgets for m in results[b] for s in results[b][m]})
    print("\n| budget | method | " + " | ".join(f"{s} mean (min-max)" for s in scenarios) + " |")
    print("| ---: | --- |" + " --- |" * len(scenarios))
    for b in budgets:
        for m in methods:
            if m not in results[b]:
                continue
            cells = []
            for s in scenarios:
                v = results[b][m].get(s, [])
                cells.append(f"{np.mean(v):.3f} ({min(v):.3f}-{max(v):.3f})" if v else "n/a")
            print(f"| {b} s | {m} | " + " | ".join(cells) + " |")


def print_goals(results, budgets) -> None:
    def get(b, m, s):
        return results.get(b, {}).get(m, {}).get(s, [])

    def verdict(ok: bool) -> str:
        return "met" if ok else "NOT met"

    print("\nGoals:")
    for b, floor in ((120, 0.99), (30, 0.97)):
        for s in ("sim1", "sim2"):
            v = get(b, "hybrid", s)
            if v:
                lo = min(v)
                print(f"  hybrid at {b} s, {s}: min {lo:.3f} (>= {floor}) {verdict(lo >= floor)}")
    for s in ("sim1", "sim2"):
        v = get(30, "epsilon-constraint", s)
        if v:
            mean = float(np.mean(v))
            print(f"  epsilon at 30 s, {s}: mean {mean:.3f} (>= 0.90) {verdict(mean >= 0.9)}")
    for b in budgets:
        for s in ("sim1", "sim2"):
            means = {m: np.mean(v[s]) for m, v in results[b].items() if v.get(s)}
            line = f"  {b} s, {s}:"
            if "hybrid" in means:
                first = all(means["hybrid"] > v for m, v in means.items() if m != "hybrid")
                line += f" hybrid first: {verdict(first)};"
            if "nsga2" in means:
                slsqp = [means[m] for m in ("weighted-sum", "epsilon-constraint") if m in means]
                line += (
                    f" nsga2 above both SLSQP: {verdict(all(means['nsga2'] > v for v in slsqp))}"
                )
            print(line)


def draw(results, budgets, methods, path: Path) -> None:
    from pareto_rovers.plots.style import DPI, styled
    from pareto_rovers.storage import save_figure

    scenarios = sorted({s for b in budgets for m in results[b] for s in results[b][m]})
    save_figure(styled(lambda: _figure(results, budgets, methods, scenarios))(), path, DPI)


def _figure(results, budgets, methods, scenarios):
    from pareto_rovers.plots.style import method_style, new_figure

    fig, axes = new_figure(width=7.0, height=2.8, ncols=len(scenarios))
    axes = np.atleast_1d(axes)
    for ax, s in zip(axes, scenarios, strict=True):
        for m in methods:
            pts = [(b, results[b][m][s]) for b in budgets if s in results[b].get(m, {})]
            if not pts:
                continue
            x = np.array([b for b, _ in pts], float)
            mean = np.array([np.mean(v) for _, v in pts])
            lo = np.array([min(v) for _, v in pts])
            hi = np.array([max(v) for _, v in pts])
            st = method_style(m)
            ax.fill_between(x, lo, hi, color=st["color"], alpha=0.2, linewidth=0)
            ax.plot(x, mean, color=st["color"], marker=st["marker"], label=st["label"])
        ax.set_xscale("log")
        ax.set_xticks(budgets, [f"{b}" for b in budgets])
        ax.set_xticks([], minor=True)
        ax.set_xlabel("budget per run (s)")
        ax.set_title(s)
    axes[0].set_ylabel("HV / best-known HV")
    axes[0].legend(fontsize=7)
    return fig


if __name__ == "__main__":
    main()
