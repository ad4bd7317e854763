"""What robust planning buys: Simulation II planned nominally and robustly, both stressed.

Run from the repository root::

    python benchmarks/bench_robust.py [--sweep DIR] [--figure docs/robust.png]

Runs ``pareto-rovers sweep configs/robust.toml`` (the hybrid on ``sim2.toml`` and on
``sim2_robust.toml``: heading noise 0.02 rad, link loss 0.1, f1 at its 10% and f2 at its 90%
quantile over 64 trials of seed 0, every constraint kept in 90% of them, the target within
0.5) and ``pareto-rovers stress DIR --all`` (the sweep's ``[stress]`` table: the same
perturbation, 200 trials of seed 1, which the robust optimization never saw) into ``DIR``
(default a temporary folder; an existing stressed folder is only read), and prints, for each
plan's pooled front stressed on the unseen trials: its points, how many keep every constraint
in at least 90% of the trials, the hypervolume of the stressed quantiles (both fronts on one
normalization, reference 1.1, over the points that keep 90%), the largest stressed area, the
smallest stressed consensus error, and the largest stressed area at a stressed consensus
error of at most a few levels; the median share of trials a point keeps every constraint in;
and each run's seconds. ``--figure``: both stressed fronts on one axes.
"""

from __future__ import annotations

import argparse
import subprocess
import sys
import tempfile
import time
from pathlib import Path

import numpy as np

REPO = Path(__file__).resolve().parent.parent
sys.path.insert(0, str(REPO))

from pareto_rovers.analysis.indicators import bounds_of, hypervolume  # noqa: E402
from pareto_rovers.front import nondominated_mask  # noqa: E402
from pareto_rovers.storage.sweep_results import load_sweep  # noqa: E402

PLANS = {"sim2": "nominal plan (sim2)", "sim2_robust": "robust plan (sim2_robust)"}
MIN_SHARE = 0.9
F2_LEVELS = (8.0, 12.0, 20.0)


def cli(*args: str) -> float:
    """Run ``pareto-rovers ARGS`` from the repository root; its seconds."""
    t0 = time.perf_counter()
    subprocess.run([sys.executable, "-m", "pareto_rovers", *args], cwd=REPO, check=True)
    return time.perf_counter() - t0


def stressed(folder: Path) -> dict:
    """Per plan: its stressed points (minimized quantiles) and the columns read."""
    data = load_sweep(folder)
    out = {}
    for name in PLANS:
        points = data.robust[name][0]
        kept = points["feasible_share"].to_numpy() >= MIN_SHARE
        F = np.column_stack([-points["f1_robust"], points["f2_robust"]])
        out[name] = {"points": points, "kept": kept, "F": F}
    seconds = {name: data.seconds(data.task_ids(name)[0]) for name in PLANS}
    return out, seconds


def best_area(F: np.ndarray, level: float) -> float:
    """The largest stressed area among points of stressed f2 at most ``level`` (nan: none)."""
    ok = F[:, 1] <= level
    return float(-F[ok, 0].min()) if ok.any() else float("nan")


def report(folder: Path) -> str:
    plans, seconds = stressed(folder)
    kept_F = [p["F"][p["kept"]] for p in plans.values()]
    ideal, nadir = bounds_of(*kept_F)
    levels = " | ".join(f"f1 at f2 <= {v:g}" for v in F2_LEVELS)
    rows = [
        f"| plan | points | keep 90% | median kept | HV | largest f1 | smallest f2 | {levels} "
        "| run s |",
        "| --- | ---: | ---: | ---: | ---: | ---: | ---: | "
        + "---: | " * len(F2_LEVELS)
        + "---: |",
    ]
    for name, p in plans.items():
        F = p["F"][p["kept"]]
        nd = F[nondominated_mask(F)] if len(F) else F
        at = " | ".join(f"{best_area(nd, v):,.0f}" for v in F2_LEVELS)
        share = float(np.median(p["points"]["feasible_share"]))
        rows.append(
            f"| {PLANS[name]} | {len(p['F'])} | {int(p['kept'].sum())} | {100 * share:.0f}% | "
            f"{hypervolume(nd, ideal, nadir):.3f} | {-nd[:, 0].min():,.0f} | "
            f"{nd[:, 1].min():.2f} | {at} | {seconds.get(name, float('nan')):.0f} |"
        )
    return "\n".join(rows)


def draw(folder: Path, path: Path) -> None:
    """Both plans' stressed points that keep 90% of trials, and their non-dominated fronts."""
    from pareto_rovers.palette import OKABE_ITO
    from pareto_rovers.plots.style import COLUMN_WIDTH, DPI, new_figure, styled
    from pareto_rovers.storage import save_figure

    plans, _ = stressed(folder)
    colors = {"sim2": OKABE_ITO["blue"], "sim2_robust": OKABE_ITO["vermillion"]}

    def figure():
        fig, ax = new_figure(width=COLUMN_WIDTH * 1.4, height=COLUMN_WIDTH)
        for name, p in plans.items():
            F = p["F"][p["kept"]]
            nd = F[nondominated_mask(F)]
            nd = nd[np.argsort(nd[:, 0])]
            c = colors[name]
            ax.scatter(-F[:, 0], F[:, 1], s=4, color=c, alpha=0.25, linewidths=0)
            ax.step(-nd[:, 0], nd[:, 1], where="post", color=c, label=PLANS[name])
        ax.set_xlabel("f1 stressed: explored area, 10% quantile")
        ax.set_ylabel("f2 stressed: consensus error, 90% quantile")
        ax.set_title("Simulation II, 200 unseen trials", fontsize="medium")
        ax.legend(fontsize="small")
        return fig

    save_figure(styled(figure)(), path, DPI)


def main() -> None:
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument("--sweep", type=Path, help="the sweep folder (default: a temporary one)")
    p.add_argument("--figure", type=Path, help="write both stressed fronts here")
    args = p.parse_args()
    with tempfile.TemporaryDirectory() as tmp:
        folder = args.sweep or Path(tmp) / "robust"
        if not (folder / "stress").is_dir():
            s = cli("sweep", "configs/robust.toml", "--out", str(folder), "--workers", "2",
                    "--resume", "--quiet")  # fmt: skip
            t = cli("stress", str(folder), "--all")
            print(f"sweep {s:.0f} s, stress --all {t:.0f} s")
        print(report(folder))
        if args.figure:
            draw(folder, args.figure)
            print(f"wrote {args.figure}")


if __name__ == "__main__":
    main()
