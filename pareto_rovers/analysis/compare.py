"""Comparing stored fronts: per run and per method, on a common normalization per scenario.

For each scenario the union of every method's and seed's front gives the ideal and nadir
(minimized units) that normalize all indicators, and its non-dominated set is the reference
front for IGD+. At a budget (``compare --budget 30s``) each run is scored by the front it
held when it had spent that much (its stored progress), on the same normalization, so scores
at several budgets share one scale. Every task appears with its status: a failed task has
no indicators (NaN), means are over the tasks that ran and say over how many, and a scenario
whose every task failed is still listed. Pure computation: it reads a :class:`SweepData`
and returns tables.
"""

from __future__ import annotations

import dataclasses
import itertools

import numpy as np
import pandas as pd

from ..front import nondominated_mask
from ..solvers.budget import Budget, progress_front
from ..storage.sweep_results import SweepData
from .indicators import REFERENCE, bounds_of, coverage, hypervolume, igd_plus, spacing

__all__ = ["Comparison", "compare_sweep", "summary_markdown"]

COMPARE_COLUMNS = [
    "scenario",
    "method",
    "seed",
    "status",
    "n_points",
    "hv",
    "hv_ratio",
    "igd_plus",
    "spacing",
    "seconds",
    "message",
]
_NAN = float("nan")


@dataclasses.dataclass(frozen=True, eq=False)
class Comparison:
    """Indicators of a sweep.

    Attributes
    ----------
    runs : pandas.DataFrame
        One row per task, every task: ``scenario, method, seed, status, n_points, hv,
        hv_ratio`` (hypervolume over the reference front's), ``igd_plus, spacing``,
        ``seconds`` (the run's wall time, its stages included:
        :meth:`~pareto_rovers.storage.sweep_results.SweepData.seconds`), ``message``;
        indicators are NaN for a failed task.
    summary : pandas.DataFrame
        Per scenario and method: ``tasks``, ``seeds`` (tasks that ran), ``failed``,
        ``empty``, then mean, standard deviation, min and max over the seeds that ran.
    coverage : pandas.DataFrame
        ``scenario, a, b, coverage``: Zitzler's C(A, B) of the methods' pooled fronts.
    bounds : dict
        Per scenario with stored points: ``ideal``, ``nadir`` (natural units),
        ``reference_hv``, ``reference_points``, ``reference``.
    scenarios : list of str
        Every scenario of the sweep, in sweep order (with or without points).
    budget : Budget or None
        The budget the runs were scored at (``None``: their whole run).
    """

    runs: pd.DataFrame
    summary: pd.DataFrame
    coverage: pd.DataFrame
    bounds: dict[str, dict]
    scenarios: list[str]
    budget: Budget | None = None

    def failures(self, scenario: str) -> pd.DataFrame:
        """The failed tasks of a scenario: ``method, seed, message``."""
        r = self.runs
        return r[(r["scenario"] == scenario) & (r["status"] == "failed")][
            ["method", "seed", "message"]
        ]


def compare_sweep(data: SweepData, budget: Budget | None = None) -> Comparison:
    """Hypervolume, IGD+, coverage, points and spacing for every scenario, method and seed.

    Hypervolume uses pymoo's HV on objectives normalized by the union's ideal and nadir, with
    reference point 1.1 on each normalized axis; IGD+ is against the union's non-dominated set.

    Parameters
    ----------
    data : SweepData
        A stored sweep.
    budget : Budget, optional
        Score each run by its front at this budget (the last checkpoint of its progress
        within it, :func:`~pareto_rovers.solvers.budget.progress_front`); the normalization
        and the reference front stay those of the whole runs.
    """
    runs, cover, bounds = [], [], {}
    for scenario in data.scenarios:
        ids = data.task_ids(scenario)
        senses = data.senses(scenario)
        whole = {t: data.minimized(scenario, data.front(t).data) for t in ids}
        F = whole if budget is None else {t: _at(data, scenario, t, budget) for t in ids}
        union = np.vstack(list(whole.values()))
        if len(union):
            ideal, nadir = bounds_of(union)
            ref = union[nondominated_mask(union)]
            ref_hv = hypervolume(ref, ideal, nadir)
            bounds[scenario] = {
                "ideal": senses.natural(ideal).tolist(),
                "nadir": senses.natural(nadir).tolist(),
                "reference_hv": ref_hv,
                "reference_points": int(len(ref)),
                "reference": REFERENCE,
            }
        for t in ids:
            row = {
                "scenario": scenario,
                "method": data.method(t),
                "seed": data.seed(t),
                "status": data.status(t),
                "n_points": int(len(F[t])),
                "hv": _NAN,
                "hv_ratio": _NAN,
                "igd_plus": _NAN,
                "spacing": _NAN,
                "seconds": data.seconds(t),
                "message": data.message(t),
            }
            if row["status"] != "failed" and len(union):
                hv = hypervolume(F[t], ideal, nadir)
                row.update(
                    hv=hv,
                    hv_ratio=hv / ref_hv if ref_hv > 0 else _NAN,
                    igd_plus=igd_plus(F[t], ref, ideal, nadir),
                    spacing=spacing(F[t], ideal, nadir),
                )
            elif row["status"] != "failed":  # ran, and no task of the scenario found a point
                row.update(hv=0.0, igd_plus=float("inf"))
            runs.append(row)
        ran = [t for t in ids if data.status(t) != "failed"]
        cover += _coverage_rows(data, scenario, {t: F[t] for t in ran})
    runs_df = pd.DataFrame(runs, columns=COMPARE_COLUMNS)
    return Comparison(
        runs=runs_df,
        summary=_summary(runs_df),
        coverage=pd.DataFrame(cover, columns=["scenario", "a", "b", "coverage"]),
        bounds=bounds,
        scenarios=data.scenarios,
        budget=budget,
    )


def _at(data: SweepData, scenario: str, task_id: str, budget: Budget) -> np.ndarray:
    """A task's front (minimized) as it stood at ``budget``."""
    p = data.progress
    rows = progress_front(p[p["task_id"] == task_id], budget)
    return data.minimized(scenario, rows)


def _coverage_rows(data: SweepData, scenario: str, F: dict[str, np.ndarray]) -> list[dict]:
    """Zitzler's coverage for every ordered pair of methods (pooled over seeds).

    ``F`` holds the tasks that ran: a method whose every task failed has no front to cover
    or be covered, and is left out.
    """
    pooled: dict[str, list[np.ndarray]] = {}
    for t, f in F.items():
        pooled.setdefault(data.method(t), []).append(f)
    nd = {m: _nd(np.vstack(v)) for m, v in pooled.items()}
    return [
        {"scenario": scenario, "a": a, "b": b, "coverage": coverage(nd[a], nd[b])}
        for a, b in itertools.permutations(nd, 2)
    ]


def _nd(F: np.ndarray) -> np.ndarray:
    return F[nondominated_mask(F)] if len(F) else F


def _summary(runs: pd.DataFrame) -> pd.DataFrame:
    """Per scenario and method: task counts, then statistics over the tasks that ran."""
    if runs.empty:
        return pd.DataFrame()
    g = runs.groupby(["scenario", "method"], sort=False)
    counts = g.agg(
        tasks=("status", "size"),
        failed=("status", lambda s: int((s == "failed").sum())),
        empty=("status", lambda s: int((s == "empty").sum())),
    )
    ran = runs[runs["status"] != "failed"].groupby(["scenario", "method"], sort=False)
    stats = ran.agg(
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
    out = counts.join(stats, how="left")
    out.insert(1, "seeds", out["tasks"] - out["failed"])
    return out.reset_index()


def summary_markdown(cmp: Comparison, title: str) -> str:
    """The readable ``compare.md``: per scenario, means and spread over seeds, coverage.

    Every scenario gets a section; the seeds column says over how many tasks the means are
    (``2 of 3`` when one failed; ``3 (1 empty)`` when one ran and found no feasible point,
    which counts with HV 0), and failed tasks are listed with their messages.
    """
    lines = [f"# Comparison: {title}", ""]
    if cmp.budget is not None:
        lines += [
            f"Every run scored by the front it held at {cmp.budget} (the last checkpoint of "
            "its progress within it), on the normalization of the whole runs.",
            "",
        ]
    lines.append(
        "Hypervolume (HV) on objectives normalized by each scenario's union ideal and nadir, "
        "reference point 1.1 per axis (pymoo HV); HV ratio = HV / HV of the union's "
        "non-dominated set; IGD+ against that set (lower is better); spacing: Schott's, "
        "normalized (lower is more even). Spread is over seeds: mean ± std (min-max), over "
        "the seeds whose task ran (a failed task has no front)."
    )
    for scenario in cmp.scenarios:
        lines += ["", f"## {scenario}", ""]
        b = cmp.bounds.get(scenario)
        if b:
            lines.append(
                f"Ideal (f1, f2) = ({b['ideal'][0]:.6g}, {b['ideal'][1]:.6g}), nadir = "
                f"({b['nadir'][0]:.6g}, {b['nadir'][1]:.6g}); reference front: "
                f"{b['reference_points']} points, HV {b['reference_hv']:.4f}."
            )
        else:
            lines.append("No stored feasible point: no task of this scenario found one.")
        lines += ["", *_method_table(cmp.summary[cmp.summary["scenario"] == scenario])]
        lines += _failure_lines(cmp.failures(scenario))
        lines += _coverage_table(cmp.coverage[cmp.coverage["scenario"] == scenario])
    return "\n".join(lines) + "\n"


def _fmt(v: float, fmt: str = ".4f") -> str:
    return "n/a" if v is None or (isinstance(v, float) and np.isnan(v)) else format(v, fmt)


def _method_table(summary: pd.DataFrame) -> list[str]:
    lines = [
        "| method | seeds | HV | HV ratio | IGD+ | points | spacing |",
        "| --- | ---: | --- | ---: | --- | ---: | ---: |",
    ]
    for r in summary.itertuples():
        seeds = f"{r.seeds}" if r.seeds == r.tasks else f"{r.seeds} of {r.tasks}"
        if r.empty:  # ran and found no feasible point: HV 0 and IGD+ inf are in the means
            seeds += f" ({r.empty} empty)"
        if r.seeds == 0:
            lines.append(f"| {r.method} | {seeds} | failed | n/a | n/a | n/a | n/a |")
            continue
        spread = "" if r.seeds < 2 else f" ± {_fmt(r.hv_std)} ({_fmt(r.hv_min)}-{_fmt(r.hv_max)})"
        igd = _fmt(r.igd_plus_mean) + ("" if r.seeds < 2 else f" ± {_fmt(r.igd_plus_std)}")
        lines.append(
            f"| {r.method} | {seeds} | {_fmt(r.hv_mean)}{spread} | {_fmt(r.hv_ratio_mean, '.3f')}"
            f" | {igd} | {r.n_points_mean:.1f} | {_fmt(r.spacing_mean)} |"
        )
    return lines


def _failure_lines(failed: pd.DataFrame) -> list[str]:
    if failed.empty:
        return []
    lines = ["", f"Failed tasks ({len(failed)}), left out of the means:", ""]
    lines += [f"- {r.method}, seed {r.seed}: {r.message}" for r in failed.itertuples()]
    return lines


def _coverage_table(cov: pd.DataFrame) -> list[str]:
    methods = list(dict.fromkeys(cov["a"]))
    if not methods:
        return []
    lines = [
        "",
        "Coverage C(row, column): fraction of the column method's pooled front weakly "
        "dominated by the row method's.",
        "",
        "| C(A, B) | " + " | ".join(methods) + " |",
        "| --- |" + " ---: |" * len(methods),
    ]
    for a in methods:
        cells = []
        for b in methods:
            hit = cov[(cov["a"] == a) & (cov["b"] == b)]["coverage"]
            cells.append("-" if a == b else _fmt(float(hit.iloc[0]), ".2f"))
        lines.append(f"| {a} | " + " | ".join(cells) + " |")
    return lines
