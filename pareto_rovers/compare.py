"""Comparing stored fronts: per run and per method, on a common normalization per scenario.

For each scenario the union of every method's and seed's front gives the ideal and nadir
(minimized units) that normalize all indicators, and its non-dominated set is the reference
front for IGD+. Pure computation: it reads a :class:`SweepData` and returns tables.
"""

from __future__ import annotations

import dataclasses
import itertools

import numpy as np
import pandas as pd

from .front import nondominated_mask
from .indicators import REFERENCE, bounds_of, coverage, hypervolume, igd_plus, spacing
from .sweep.results import SweepData

__all__ = ["Comparison", "compare_sweep", "summary_markdown"]

RUN_COLUMNS = [
    "scenario", "method", "seed", "n_points", "hv", "hv_ratio", "igd_plus", "spacing", "status",
]  # fmt: skip


@dataclasses.dataclass(frozen=True, eq=False)
class Comparison:
    """Indicators of a sweep.

    Attributes
    ----------
    runs : pandas.DataFrame
        One row per task: ``scenario, method, seed, n_points, hv, hv_ratio`` (hypervolume over
        the reference front's), ``igd_plus, spacing, status``.
    summary : pandas.DataFrame
        Per scenario and method: mean, standard deviation, min and max over seeds.
    coverage : pandas.DataFrame
        ``scenario, a, b, coverage``: Zitzler's C(A, B) of the methods' pooled fronts.
    bounds : dict
        Per scenario: ``ideal``, ``nadir`` (natural units), ``reference_hv``,
        ``reference_points``.
    """

    runs: pd.DataFrame
    summary: pd.DataFrame
    coverage: pd.DataFrame
    bounds: dict[str, dict]


def compare_sweep(data: SweepData) -> Comparison:
    """Hypervolume, IGD+, coverage, points and spacing for every scenario, method and seed.

    Hypervolume uses pymoo's HV on objectives normalized by the union's ideal and nadir, with
    reference point 1.1 on each normalized axis; IGD+ is against the union's non-dominated set.
    """
    runs, cover, bounds = [], [], {}
    status = dict(zip(data.runs["task_id"], data.runs["status"], strict=True))
    for scenario in data.scenarios:
        ids = data.task_ids(scenario)
        F = {t: data.minimized(scenario, data.front(t).data) for t in ids}
        union = np.vstack(list(F.values()))
        if len(union) == 0:
            continue
        ideal, nadir = bounds_of(union)
        ref = union[nondominated_mask(union)]
        ref_hv = hypervolume(ref, ideal, nadir)
        sign = np.array([-1.0 if k == "max" else 1.0 for k in data.senses(scenario)])
        bounds[scenario] = {
            "ideal": (ideal * sign).tolist(),
            "nadir": (nadir * sign).tolist(),
            "reference_hv": ref_hv,
            "reference_points": int(len(ref)),
            "reference": REFERENCE,
        }
        pooled: dict[str, list[np.ndarray]] = {}
        for t in ids:
            task = data.tasks[t]["task"]
            hv = hypervolume(F[t], ideal, nadir)
            runs.append({
                "scenario": scenario, "method": task["method"], "seed": task["seed"],
                "n_points": int(len(F[t])), "hv": hv,
                "hv_ratio": hv / ref_hv if ref_hv > 0 else float("nan"),
                "igd_plus": igd_plus(F[t], ref, ideal, nadir),
                "spacing": spacing(F[t], ideal, nadir), "status": status.get(t, "?"),
            })  # fmt: skip
            pooled.setdefault(task["method"], []).append(F[t])
        pooled_nd = {m: _nd(np.vstack(v)) for m, v in pooled.items()}
        for a, b in itertools.permutations(pooled_nd, 2):
            cover.append(
                {"scenario": scenario, "a": a, "b": b,
                 "coverage": coverage(pooled_nd[a], pooled_nd[b])}
            )  # fmt: skip
    runs_df = pd.DataFrame(runs, columns=RUN_COLUMNS)
    return Comparison(
        runs=runs_df,
        summary=_summary(runs_df),
        coverage=pd.DataFrame(cover, columns=["scenario", "a", "b", "coverage"]),
        bounds=bounds,
    )


def _nd(F: np.ndarray) -> np.ndarray:
    return F[nondominated_mask(F)] if len(F) else F


def _summary(runs: pd.DataFrame) -> pd.DataFrame:
    if runs.empty:
        return pd.DataFrame()
    g = runs.groupby(["scenario", "method"], sort=False)
    out = g.agg(
        seeds=("seed", "count"),
        hv_mean=("hv", "mean"),
        hv_std=("hv", "std"),
        hv_min=("hv", "min"),
        hv_max=("hv", "max"),
        hv_ratio_mean=("hv_ratio", "mean"),
        igd_plus_mean=("igd_plus", "mean"),
        igd_plus_std=("igd_plus", "std"),
        n_points_mean=("n_points", "mean"),
        spacing_mean=("spacing", "mean"),
    )
    return out.reset_index()


def summary_markdown(cmp: Comparison, title: str) -> str:
    """The readable ``compare.md``: per scenario, means and spread over seeds, coverage."""

    def f(v: float, fmt: str = ".4f") -> str:
        return "n/a" if v is None or (isinstance(v, float) and np.isnan(v)) else format(v, fmt)

    lines = [f"# Comparison: {title}", ""]
    lines.append(
        "Hypervolume (HV) on objectives normalized by each scenario's union ideal and nadir, "
        "reference point 1.1 per axis (pymoo HV); HV ratio = HV / HV of the union's "
        "non-dominated set; IGD+ against that set (lower is better); spacing: Schott's, "
        "normalized (lower is more even). Spread is over seeds: mean ± std (min-max)."
    )
    for scenario, b in cmp.bounds.items():
        lines += ["", f"## {scenario}", ""]
        lines.append(
            f"Ideal (f1, f2) = ({b['ideal'][0]:.6g}, {b['ideal'][1]:.6g}), nadir = "
            f"({b['nadir'][0]:.6g}, {b['nadir'][1]:.6g}); reference front: "
            f"{b['reference_points']} points, HV {b['reference_hv']:.4f}."
        )
        lines += [
            "",
            "| method | seeds | HV | HV ratio | IGD+ | points | spacing |",
            "| --- | ---: | --- | ---: | --- | ---: | ---: |",
        ]
        for r in cmp.summary[cmp.summary["scenario"] == scenario].itertuples():
            spread = "" if r.seeds < 2 else f" ± {f(r.hv_std)} ({f(r.hv_min)}-{f(r.hv_max)})"
            igd = f(r.igd_plus_mean) + ("" if r.seeds < 2 else f" ± {f(r.igd_plus_std)}")
            lines.append(
                f"| {r.method} | {r.seeds} | {f(r.hv_mean)}{spread} | {f(r.hv_ratio_mean, '.3f')}"
                f" | {igd} | {r.n_points_mean:.1f} | {f(r.spacing_mean)} |"
            )
        cov = cmp.coverage[cmp.coverage["scenario"] == scenario]
        methods = list(dict.fromkeys(cov["a"]))
        if methods:
            lines += ["", "Coverage C(row, column): fraction of the column method's pooled front "
                      "weakly dominated by the row method's.", ""]  # fmt: skip
            lines.append("| C(A, B) | " + " | ".join(methods) + " |")
            lines.append("| --- |" + " ---: |" * len(methods))
            for a in methods:
                cells = []
                for b_ in methods:
                    hit = cov[(cov["a"] == a) & (cov["b"] == b_)]["coverage"]
                    cells.append("-" if a == b_ else f(float(hit.iloc[0]), ".2f"))
                lines.append(f"| {a} | " + " | ".join(cells) + " |")
    return "\n".join(lines) + "\n"
