"""Re-make every figure of README's headline table on this machine, in one run.

Runs, in turn (nothing else should run on the machine meanwhile):

- the calibration: NSGA-II 200 x 300 on Simulation I, seed 0, two such runs at once (each
  run's own seconds, their mean), at the start and again at the end: a machine's speed in
  one number, to scale a figure from another machine;
- the README's first command on a fresh clone of this repository (clone, venv, install, the
  main job, compare), then the main job once installed (the same sweep into a new folder);
- every benchmark behind a row of the table, each with ``--json`` (``figures_json.py``), the
  stress and explorer rows on the main job's folder;

and writes the table with the version, the machine and the calibration to ``--out`` (default
``benchmarks/headline.md``), each row as soon as it is measured. With ``--keep DIR`` the work
stays in DIR and a row whose figures are already there is not measured again (a killed run
resumes; with every row's figures there the run only rewrites the table); ``--only`` makes
some rows. About 70 minutes on the 2-core machine.

    python benchmarks/headline.py [--out benchmarks/headline.md] [--keep DIR] [--only ROWS]
"""

from __future__ import annotations

import argparse
import json
import os
import platform
import shlex
import subprocess
import sys
import tempfile
import time
from collections.abc import Callable
from dataclasses import dataclass
from datetime import date
from importlib import metadata
from pathlib import Path

import numpy as np

ROOT = Path(__file__).resolve().parents[1]
BENCH = ROOT / "benchmarks"
sys.path.insert(0, str(ROOT))

from pareto_rovers.storage.files import atomic_write_text  # noqa: E402

#: The calibration's seconds on the machine the issues' absolute goals were set on.
REFERENCE_CALIBRATION = 14.4
CALIBRATION = (
    "import sys, time; from pareto_rovers import load_scenario;"
    "from pareto_rovers.solvers import evolve_front;"
    "s = load_scenario(sys.argv[1]); t = time.perf_counter();"
    "evolve_front(s, algorithm='nsga2', pop_size=200, n_gen=300, seed=0);"
    "print(time.perf_counter() - t)"
)
SCENARIOS = {"sim1": "Simulation I", "sim2": "Simulation II", "sim3": "Simulation III"}
NAMES = {
    "weighted-sum": "weighted sum",
    "epsilon-constraint": "epsilon-constraint",
    "nsga2": "NSGA-II",
    "hybrid": "hybrid",
}


@dataclass(frozen=True)
class Row:
    """One row of the table: its key, what it measures, how to re-make it, how to measure it."""

    key: str
    what: str
    command: str
    measure: Callable[[Path], str]


def run(cmd: list[str], cwd: Path = ROOT) -> float:
    """Run ``cmd`` (output to this process's), fail on a non-zero exit; its wall seconds."""
    print("+", shlex.join(cmd), flush=True)
    t0 = time.perf_counter()
    subprocess.run(cmd, cwd=cwd, check=True)
    return time.perf_counter() - t0


def bench(work: Path, script: str, *flags: str, name: str | None = None) -> dict:
    """Run ``benchmarks/<script>`` with ``--json`` into ``work``; the figures it wrote."""
    out = work / f"{name or Path(script).stem}.json"
    if not out.exists():
        cmd = [sys.executable, str(BENCH / script), *flags, "--json", str(out)]
        print("+", shlex.join(cmd), flush=True)
        # a benchmark exits 1 when one of its own goals is not met: its figures still count
        if subprocess.run(cmd, cwd=ROOT).returncode not in (0, 1) or not out.exists():
            raise RuntimeError(f"{script} wrote no figures")
    return json.loads(out.read_text())


def once(work: Path, name: str, measure: Callable[[], dict]) -> dict:
    """``measure()`` stored as ``work/<name>.json``, or what an earlier run stored there."""
    out = work / f"{name}.json"
    if not out.exists():
        atomic_write_text(out, json.dumps(measure(), indent=1))
    return json.loads(out.read_text())


def calibrate() -> dict:
    """The calibration: two runs at once, each one's seconds."""
    cmd = [sys.executable, "-c", CALIBRATION, str(ROOT / "configs" / "sim1.toml")]
    procs = [subprocess.Popen(cmd, cwd=ROOT, stdout=subprocess.PIPE, text=True) for _ in "ab"]
    seconds = [float(p.communicate()[0].split()[-1]) for p in procs]
    if any(p.returncode for p in procs):
        raise RuntimeError("the calibration run failed")
    return {"seconds": seconds, "mean": float(np.mean(seconds))}


def readme_commands() -> list[str]:
    """The two commands README.md opens with."""
    lines = (ROOT / "README.md").read_text().splitlines()
    start = lines.index("```bash") + 1
    return lines[start : start + 2]


def clone(work: Path) -> Path:
    """A fresh clone of this repository's committed state in ``work/clone``."""
    where = work / "clone"
    if not where.exists():
        run(["git", "clone", "--quiet", str(ROOT), str(where)])
    return where


def main_job(work: Path) -> str:
    def measure() -> dict:
        where = clone(work)
        fresh = run(["bash", "-c", readme_commands()[0]], cwd=where)
        bin_ = where / ".venv" / "bin"
        t0 = time.perf_counter()
        run([str(bin_ / "pareto-rovers"), "sweep", "configs/paper.toml", "--workers", "2",
             "--out", "results/installed", "--quiet"], cwd=where)  # fmt: skip
        run([str(bin_ / "pareto-rovers"), "compare", "results/installed"], cwd=where)
        return {"fresh_clone": fresh, "installed": time.perf_counter() - t0}

    got = once(work, "main_job", measure)
    return (
        f"{got['installed']:.0f} s once installed, {got['fresh_clone']:.0f} s on a fresh clone "
        "(clone, venv, install, sweep, compare)"
    )


def paper_folder(work: Path) -> str:
    """The main job's folder (the fresh clone's ``results/paper``)."""
    main_job(work)
    return str(work / "clone" / "results" / "paper")


def evaluate(work: Path) -> str:
    got = bench(work, "bench_evaluate.py", "--sizes", "4x20,64x480")
    rows = {r["size"]: r for r in got["rows"]}
    big, small = rows["64x480"], rows["4x20"]
    return (
        f"64 x 480: {big['rate_kernel_all']:,.0f} designs/s on {big['cores']} cores, "
        f"{big['ratio_all']:.1f}x the numpy formulation ({big['ratio_1']:.1f}x on one core); "
        f"4 x 20: {small['ratio_1']:.1f}x on one core"
    )


def slsqp(work: Path) -> str:
    got = bench(work, "bench_slsqp.py")
    n = got["starts"]
    return (
        f"median {got['median_seconds']:.2f} s, {got['per_iteration_ratio']:.1f}x faster per "
        f"iteration than plain SLSQP, feasible {got['feasible']}/{n} against "
        f"{got['baseline_feasible']}/{n}"
    )


def sweep_workers(work: Path) -> str:
    got = bench(work, "bench_sweep.py")
    same = "the same bytes" if got["identical"] else "DIFFERENT bytes"
    return f"{got['speedup_vs_serial']:.2f}x, {same} in `fronts.parquet`"


def per_method(hv: dict, methods: list[str]) -> str:
    """``hybrid 0.966 / 0.971, ...``: the mean over seeds, Simulation I / Simulation II."""
    cells = []
    for m in methods:
        means = [f"{np.mean(hv[s][m]):.3f}" if hv.get(s, {}).get(m) else "n/a"
                 for s in ("sim1", "sim2")]  # fmt: skip
        cells.append(f"{NAMES[m]} {' / '.join(means)}")
    return ", ".join(cells)


def fronts(work: Path) -> str:
    got = bench(work, "bench_fronts.py")
    order = ["hybrid", "nsga2", "epsilon-constraint", "weighted-sum"]
    return per_method(got["hv"], order) + f" ({got['wall_seconds'] / 60:.0f} min on 2 workers)"


def budgets(work: Path) -> str:
    slsqp_ = bench(work, "bench_budget.py", "--budgets", "30", "--methods",
                   "weighted-sum,epsilon-constraint", name="budget_slsqp")  # fmt: skip
    others = bench(work, "bench_budget.py", "--budgets", "30,120", "--methods", "nsga2,hybrid",
                   "--read-at", name="budget_evolutionary")  # fmt: skip

    def by_scenario(b: str) -> dict:
        merged = {**slsqp_["hv"].get(b, {}), **others["hv"].get(b, {})}
        return {s: {m: v[s] for m, v in merged.items() if s in v} for s in ("sim1", "sim2")}

    return (
        "30 s: " + per_method(by_scenario("30"), ["hybrid", "nsga2", "epsilon-constraint",
                                                  "weighted-sum"])
        + "; 120 s: " + per_method(by_scenario("120"), ["hybrid", "nsga2"])
    )  # fmt: skip


def stress(work: Path) -> str:
    got = bench(work, "bench_stress.py", "--sweep", paper_folder(work))
    s = got["seconds"]
    return (
        f"Simulation II {s['sim2']:.2f} s, 16 rovers x 120 steps {s['swarm16']:.2f} s; "
        f"{got['memory_trials']:,} trials of 16 rovers in {got['memory_gb']:.2f} GB; "
        f"`stress --all` of the main job {got['stress_all_seconds']:.1f} s; robust NSGA-II "
        f"(64 trials a design) {got['robust_ratio']:.1f}x the nominal run"
    )


def peers(work: Path) -> str:
    got = bench(work, "bench_peers.py", "--seconds", "120", "--seeds", "0")
    runs = {(r["run"], r["scenario"]): r for r in got["runs"]}
    cells = []
    for runner, label in (("pymoo NSGA-II defaults", "pymoo"), ("optuna NSGAIISampler", "optuna")):
        rs = [runs[runner, s] for s in ("sim1", "sim2")]
        evals = " / ".join(f"{r['evaluations']:,}" for r in rs)
        feasible = sum(r["feasible"] for r in rs)
        cells.append(f"{label}: {feasible} feasible plans in {evals} designs")
    hybrid = " / ".join(f"{runs['hybrid', s]['score']:.3f}" for s in ("sim1", "sim2"))
    return "; ".join(cells) + f"; the hybrid at 120 s, seed 0: {hybrid}"


def scale(work: Path) -> str:
    got = bench(work, "bench_scale.py", "--scenarios", "swarm16", "--no-figure")
    start = got["starts"][0]
    d = start["default"]["seconds"]
    plain = start["plain"]
    vs = f"{plain['seconds'] / d:.1f}x the plain form" if plain else "the plain form timed out"
    return f"{d:.1f} s ({vs}) / {got['nsga2_swarm16_seconds']:.1f} s"


def swarm16(work: Path) -> str:
    def measure() -> dict:
        from pareto_rovers.storage.sweep_results import load_sweep

        out = work / "swarm16"
        wall = run([str(Path(sys.executable).parent / "pareto-rovers"), "sweep",
                    "configs/swarm16.toml", "--methods", "nsga2", "--seeds", "0,1,2,3,4",
                    "--workers", "2", "--out", str(out), "--quiet"])  # fmt: skip
        fr = load_sweep(out).fronts
        points = [int((fr["seed"] == k).sum()) for k in range(5)]
        return {"wall": wall, "points": points}

    got = once(work, "swarm16", measure)
    return (
        f"{min(got['points'])}-{max(got['points'])} points on the front "
        f"({got['wall']:.0f} s for the five runs)"
    )


def explore(work: Path) -> str:
    got = bench(work, "bench_explore.py", "--sweep", paper_folder(work))
    return (
        f"{got['megabytes']:.1f} MB, interactive in {got['interactive_seconds']:.2f} s in "
        "headless Chromium"
    )


ROWS = (
    Row(
        "evaluate",
        "evaluation (objectives and every constraint), the compiled kernel",
        "`python benchmarks/bench_evaluate.py`",
        evaluate,
    ),
    Row(
        "slsqp",
        "one weighted-sum SLSQP start, Simulation II",
        "`python benchmarks/bench_slsqp.py`",
        slsqp,
    ),
    Row(
        "main_job",
        "the main job (`configs/paper.toml`, 12 tasks, then compare)",
        "the README's first command",
        main_job,
    ),
    Row(
        "sweep", "sweep on 2 workers against 1", "`python benchmarks/bench_sweep.py`", sweep_workers
    ),
    Row(
        "fronts",
        "fronts over seeds 0-4 against the best-known fronts (HV ratio, mean, Sim I / Sim II)",
        "`python benchmarks/bench_fronts.py`",
        fronts,
    ),
    Row(
        "budget",
        "fronts at a 30 s and a 120 s budget per run, seeds 0-4 (HV ratio, mean, Sim I / Sim II)",
        "`python benchmarks/bench_budget.py --budgets 30,120 --read-at`",
        budgets,
    ),
    Row(
        "stress",
        "one plan in 1,000 perturbed trials (noise, link loss and a lost rover at once)",
        "`python benchmarks/bench_stress.py --sweep results/paper`",
        stress,
    ),
    Row(
        "peers",
        "pymoo's NSGA-II (defaults) and optuna's NSGAIISampler, 120 s on the same problem "
        "(Sim I / Sim II)",
        "`python benchmarks/bench_peers.py --seeds 0`",
        peers,
    ),
    Row(
        "scale",
        "16 rovers x 120 steps: one SLSQP start / NSGA-II 100 x 200",
        "`python benchmarks/bench_scale.py`",
        scale,
    ),
    Row(
        "swarm16",
        "NSGA-II at 16 rovers with its defaults (100 x 200, starting leader-ward), seeds 0-4",
        "`pareto-rovers sweep configs/swarm16.toml --methods nsga2 --seeds 0,1,2,3,4 --workers 2`",
        swarm16,
    ),
    Row(
        "explore",
        "the explorer page of the main job",
        "`python benchmarks/bench_explore.py`",
        explore,
    ),
)
#: The order rows are measured in: the long runs last, so a short check sees the quick ones.
MEASURE_ORDER = ("main_job", "evaluate", "slsqp", "sweep", "scale", "swarm16", "stress",
                 "explore", "peers", "fronts", "budget")  # fmt: skip


def machine() -> str:
    """``<CPU model>, <n> cores``."""
    model = platform.processor() or platform.machine()
    try:
        for line in Path("/proc/cpuinfo").read_text().splitlines():
            if line.startswith("model name"):
                model = line.split(":", 1)[1].strip()
                break
    except OSError:
        pass
    return f"{model}, {os.cpu_count()} cores"


def table(figures: dict[str, str], started: dict, ended: dict | None) -> str:
    """The headline table as Markdown, with the version, the machine and the calibration."""
    versions = ", ".join(
        f"{p} {metadata.version(p)}" for p in ("numpy", "scipy", "pymoo", "pandas")
    )
    cal = f"{started['mean']:.1f} s at the start"
    if ended is not None:
        cal += f", {ended['mean']:.1f} s at the end"
    lines = [
        f"pareto_rovers {metadata.version('pareto_rovers')}, measured {date.today()} by "
        "`python benchmarks/headline.py` on "
        f"{machine()}; Python {platform.python_version()}, {versions}.",
        "",
        f"Calibration (NSGA-II 200 x 300 on Simulation I, seed 0, two such runs at once): {cal}"
        f" ({REFERENCE_CALIBRATION:g} s on the machine the issues' absolute goals were set on).",
        "",
        "| what | figure | command |",
        "| --- | --- | --- |",
    ]
    lines += [f"| {r.what} | {figures[r.key]} | {r.command} |" for r in ROWS if r.key in figures]
    return "\n".join(lines) + "\n"


def main(argv: list[str] | None = None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--out", type=Path, default=BENCH / "headline.md")
    ap.add_argument("--keep", type=Path, help="keep the work here; reuse the rows measured there")
    ap.add_argument("--only", help=f"comma-separated rows of {','.join(MEASURE_ORDER)}")
    args = ap.parse_args(argv)
    keys = args.only.split(",") if args.only else list(MEASURE_ORDER)
    unknown = sorted(set(keys) - set(MEASURE_ORDER))
    if unknown:
        ap.error(f"--only: unknown rows {', '.join(unknown)}")
    work = args.keep or Path(tempfile.mkdtemp(prefix="headline_"))
    work.mkdir(parents=True, exist_ok=True)
    t0 = time.perf_counter()
    started = once(work, "calibration_start", calibrate)
    stored = set(work.glob("*.json"))
    by_key = {r.key: r for r in ROWS}
    figures: dict[str, str] = {}
    for key in (k for k in MEASURE_ORDER if k in keys):
        figures[key] = by_key[key].measure(work)
        atomic_write_text(args.out, table(figures, started, None))
        print(f"{key}: {figures[key]}", flush=True)
    if set(work.glob("*.json")) - stored:  # a row measured now: the end is now
        (work / "calibration_end.json").unlink(missing_ok=True)
    ended = once(work, "calibration_end", calibrate)
    text = table(figures, started, ended)
    atomic_write_text(args.out, text)
    minutes = (time.perf_counter() - t0) / 60
    print(f"\n{text}\nwrote {args.out} in {minutes:.0f} min; work in {work}")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
