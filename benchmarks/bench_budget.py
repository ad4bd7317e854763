"""Fronts at a budget: every method at 10, 30, 120 and 300 s a run, against the best known.

For each budget, runs ``pareto-rovers sweep configs/seeds.toml --workers 2 --budget B`` (two
runs at once on 2 cores: a run's seconds are its own, stages included) into a temporary folder
and scores every run by

    HV(front) / HV(best-known front),

both on the best-known front's normalization (``benchmarks/best_known.py``; reference point
1.1). Prints one table per budget (mean and min-max over the seeds, per scenario and method)
and the goals of docs/budgets.md, and draws mean HV with its min-max band against the budget
(``--figure``).

``--read-at`` runs only the largest budget and reads the smaller ones off the runs' stored
progress: a budget only stops every method, so a run read at 30 s is what a 30 s run returns
(up to where a time budget happens to stop).

``--calibrate`` first times the goals' reference run, NSGA-II 200 x 300 on Simulation I, seed
0, two such runs at once (14.4 s on the machine the goals were set on: :data:`REFERENCE`),
and scales every budget by this machine's time over it, so a slower machine checks the same
goals at proportionally longer budgets; the tables name both budgets.

``--keep DIR`` keeps the sweep folders (``DIR/budget<B>``) and reuses finished ones: a
budget's runs may also sit in more folders named ``DIR/budget<B>-<anything>`` (seeds or
methods swept later), and every one of them is scored.

    python benchmarks/bench_budget.py [--budgets 10,30,120,300] [--seeds 0,1,2,3,4]
        [--read-at] [--calibrate] [--keep DIR] [--figure budget.png]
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
#: Seconds of the calibration run (NSGA-II 200 x 300 on Simulation I, seed 0, two at once)
#: on the machine the goals were set on.
REFERENCE = 14.4


def calibrate() -> float:
    """This machine's time for the calibration run over :data:`REFERENCE` (two at once)."""
    code = (
        "import sys, time; sys.path.insert(0, sys.argv[1])\n"
        "from pareto_rovers import load_scenario\n"
        "from pareto_rovers.solvers import evolve_front\n"
        "s = load_scenario(sys.argv[1] + '/configs/sim1.toml'); t = time.perf_counter()\n"
        "evolve_front(s, pop_size=200, n_gen=300, seed=0)\n"
        "print(time.perf_counter() - t)\n"
    )
    runs = [subprocess.Popen([sys.executable, "-c", code, str(ROOT)], stdout=subprocess.PIPE,
                             text=True) for _ in range(2)]  # fmt: skip
    seconds = [float(r.communicate()[0]) for r in runs]
    return max(seconds) / REFERENCE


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
    p.add_argument("--calibrate", action="store_true", help="see the module docstring")
    p.add_argument("--keep", type=Path, help="keep the sweep folders here")
    p.add_argument("--figure", type=Path, help="write the HV-against-budget figure here")
    add_json_flag(p)
    args = p.parse_args()
    budgets = sorted(int(b) for b in args.budgets.split(","))  # the goals' seconds
    scale = calibrate() if args.calibrate else 1.0
    if args.calibrate:
        here_s = scale * REFERENCE
        print(f"calibration: {here_s:.1f} s against {REFERENCE} s: budgets x {scale:.2f}")
    here = {b: max(1, round(b * scale)) for b in budgets}  # this machine's seconds
    methods = args.methods.split(",")
    work = args.keep or Path(tempfile.mkdtemp(prefix="bench_budget_"))
    # results[budget][method][scenario] = list of scores, keyed by the goals' budget
    results: dict[int, dict[str, dict[str, list[float]]]] = {b: {} for b in budgets}
    for b in budgets:
        if args.read_at and b != budgets[-1]:
            continue
        if not folders(work, here[b]):
            wall = sweep(args.config, work / f"budget{here[b]}", here[b], methods, args.seeds)
            print(f"budget {here[b]} s: {', '.join(methods)} in {wall:.0f} s", flush=True)
        for data in map(load_sweep, folders(work, here[b])):
            for m in methods:
                add(results[b], m, scores(data, m, None))
    if args.read_at:
        for data in map(load_sweep, folders(work, here[budgets[-1]])):
            for b in budgets[:-1]:
                for m in methods:
                    add(results[b], m, scores(data, m, Budget(seconds=float(here[b]))))
    if args.calibrate:
        print("budgets here: " + ", ".join(f"{b} s -> {here[b]} s" for b in budgets))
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
    for b, mean_floor, each_floor in ((30, 0.95, 0.93), (120, 0.975, 0.96), (300, None, 0.985)):
        for s in ("sim1", "sim2"):
            v = get(b, "hybrid", s)
            if not v:
                continue
            mean, lo = float(np.mean(v)), min(v)
            line = f"  hybrid at {b} s, {s}:"
            if mean_floor is not None:
                line += f" mean {mean:.3f} (>= {mean_floor}) {verdict(mean >= mean_floor)};"
            print(line + f" every seed {lo:.3f} (>= {each_floor}) {verdict(lo >= each_floor)}")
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
