"""Score every method's front against the best-known front, over seeds 0-4.

Runs ``pareto-rovers sweep configs/seeds.toml --workers 2`` (Simulations I and II, four
methods, five seeds: the main job's options) into a temporary folder, timed, unless
``--sweep DIR`` names a finished one; then, per scenario, scores each front by

    HV(front) / HV(best-known front),

both on the best-known front's normalization (its ideal and nadir, reference point 1.1), with
the best-known front from ``benchmarks/best_known.py``. The weighted sum is also scored
against what a weighted sum can reach at best: the best-known front's convex hull (its
supported points). A second table says where each method loses: its reach (the largest f1
it found) and its ceiling at that reach, the score of the best-known points up to that f1
alone, with their f1 held at the reach: a method far below its ceiling loses inside its
range, one near it loses at the end.
A front that scores above 1 has points the best-known front lacks: merge it
(``python benchmarks/best_known.py --no-runs --merge DIR``) and score again.

    python benchmarks/bench_fronts.py [--sweep DIR] [--config configs/seeds.toml]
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
from pareto_rovers.front import nondominated_mask  # noqa: E402
from pareto_rovers.storage.sweep_results import load_sweep  # noqa: E402


def supported(F: np.ndarray) -> np.ndarray:
    """The points of a minimized 2-D front on its lower-left convex hull (weighted-sum optima)."""
    F = F[nondominated_mask(F)]
    F = F[np.lexsort((F[:, 1], F[:, 0]))]
    hull: list[np.ndarray] = []
    for p in F:  # monotone chain, lower hull
        while len(hull) >= 2:
            a, b = hull[-2], hull[-1]
            if (b[0] - a[0]) * (p[1] - a[1]) - (b[1] - a[1]) * (p[0] - a[0]) <= 0:
                hull.pop()
            else:
                break
        hull.append(p)
    return np.array(hull)


def score(sweep: Path) -> dict:
    """Per scenario and method: HV ratios by seed, points, seconds, evaluations."""
    data = load_sweep(sweep)
    out = {}
    for label in data.scenarios:
        bk = load_best_known(label)
        BK = data.senses(label).minimized_columns(bk["f1"], bk["f2"])
        ideal, nadir = bounds_of(BK)
        hv_bk = hypervolume(BK, ideal, nadir)
        hv_hull = hypervolume(supported(BK), ideal, nadir)
        rows = {}
        for method in data.methods(label):
            for t in data.task_ids(label, method):
                front = data.front(t)
                F = data.minimized(label, front.data)
                keys = ("hv", "hull", "n", "s", "e", "reach", "ceiling")
                r = rows.setdefault(method, {k: [] for k in keys})
                hv = hypervolume(F, ideal, nadir)
                r["hv"].append(hv / hv_bk)
                f1 = front.data["f1"].to_numpy()
                r["reach"].append(float(f1[F[:, 0].argmin()]) if len(F) else float("nan"))
                r["ceiling"].append(ceiling(BK, F, ideal, nadir) / hv_bk)
                r["hull"].append(hv / hv_hull)
                r["n"].append(len(front))
                run = data.runs[data.runs["task_id"] == t].iloc[0]
                r["s"].append(float(run["seconds"]))
                r["e"].append(float(run["evaluations"]))
        out[label] = {"rows": rows, "best_known_points": len(bk), "hull_of_best": hv_hull / hv_bk}
    return out


def ceiling(BK: np.ndarray, F: np.ndarray, ideal, nadir) -> float:
    """The most a front whose best f1 is ``F``'s can score: the best-known points (minimized
    ``BK``) with f1 held at that reach, their hypervolume."""
    if not len(F):
        return 0.0
    held = np.column_stack([np.maximum(BK[:, 0], F[:, 0].min()), BK[:, 1]])
    return hypervolume(held, ideal, nadir)


def spread(v: list[float]) -> str:
    """``mean (min-max)``."""
    return f"{np.mean(v):.3f} ({min(v):.3f}-{max(v):.3f})"


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--sweep", help="a finished sweep folder to score (else run --config)")
    ap.add_argument("--config", default=str(ROOT / "configs" / "seeds.toml"))
    ap.add_argument("--workers", default="2")
    add_json_flag(ap)
    args = ap.parse_args()
    if args.sweep:
        folder, wall = Path(args.sweep), None
    else:
        folder = Path(tempfile.mkdtemp(prefix="bench_fronts_")) / "sweep"
        cmd = [
            str(Path(sys.executable).parent / "pareto-rovers"),
            "sweep",
            args.config,
            "--out",
            str(folder),
        ]
        t0 = time.perf_counter()
        subprocess.run([*cmd, "--workers", args.workers, "--quiet"], check=True)
        wall = time.perf_counter() - t0
    scores = score(folder)
    labels = list(scores)
    print(
        f"sweep {folder}"
        + (f": {wall / 60:.1f} min wall on {args.workers} workers" if wall else "")
    )
    for label in labels:
        s = scores[label]
        print(f"{label}: best-known front {s['best_known_points']} points; its convex hull "
              f"holds {s['hull_of_best']:.3f} of its hypervolume")  # fmt: skip
    print()
    head = " | ".join(f"{lb} HV / best known, mean (min-max)" for lb in labels)
    print(f"| method | {head} | points | seconds per run | evaluations per run |")
    print("| --- |" + " --- |" * len(labels) + " ---: | ---: | ---: |")
    methods = list(dict.fromkeys(m for lb in labels for m in scores[lb]["rows"]))
    for m in methods:
        cells = [spread(scores[lb]["rows"][m]["hv"]) if m in scores[lb]["rows"] else ""
                 for lb in labels]  # fmt: skip
        allr = [scores[lb]["rows"][m] for lb in labels if m in scores[lb]["rows"]]
        n = np.mean([x for r in allr for x in r["n"]])
        secs = np.mean([x for r in allr for x in r["s"]])
        ev = np.mean([x for r in allr for x in r["e"]])
        print(f"| {m} | {' | '.join(cells)} | {n:.0f} | {secs:.1f} | {ev:,.0f} |")
    print()
    head = " | ".join(f"{lb} reach (largest f1) | {lb} ceiling at it" for lb in labels)
    print(f"| method | {head} |")
    print("| --- |" + " ---: | ---: |" * len(labels))
    for m in methods:
        cells = []
        for lb in labels:
            r = scores[lb]["rows"].get(m)
            if r is None:
                cells += ["", ""]
            else:
                reach = [v for v in r["reach"] if np.isfinite(v)]  # an empty front has none
                cells += [f"{np.mean(reach):,.0f}" if reach else "n/a", spread(r["ceiling"])]
        print(f"| {m} | {' | '.join(cells)} |")
    write_figures(
        args.json,
        {"wall_seconds": wall, "hv": {lb: {m: r["hv"] for m, r in scores[lb]["rows"].items()}
                                      for lb in labels}},
    )  # fmt: skip
    for label in labels:
        ws = scores[label]["rows"].get("weighted-sum")
        if ws:
            print(f"\n{label}: weighted sum / best-known convex hull: {spread(ws['hull'])}")
        best = max(max(r["hv"]) for r in scores[label]["rows"].values())
        if best > 1.0:
            print(f"{label}: a front scores {best:.4f} > 1: merge it with "
                  f"`python benchmarks/best_known.py --no-runs --merge {folder}`")  # fmt: skip


if __name__ == "__main__":
    main()
