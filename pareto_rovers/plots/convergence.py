"""Anytime convergence: hypervolume against evaluations and against seconds, every method.

Evolutionary runs (and the hybrid's NSGA-II stage) give a curve: their archive's
hypervolume after each generation. SLSQP fronts (weighted sum, epsilon-constraint) are
finished only at the end, so each gives one point, at its total evaluations and seconds.
Seconds along an evolutionary curve are the run's seconds spread in proportion to its
evaluations (generations cost about the same), the one approximation on this figure; a
hybrid that started from its sweep's stored SLSQP fronts starts after their seconds.
"""

from __future__ import annotations

from typing import NamedTuple

import numpy as np

from ..analysis.indicators import bounds_of, hypervolume
from ..sweep.results import SweepData
from .style import COLUMN_WIDTH, legend, method_style, new_figure, styled

__all__ = ["ConvergenceSeries", "ConvergenceData", "convergence_data", "plot_convergence"]


class ConvergenceSeries(NamedTuple):
    """One run's hypervolume against its cost (one point for an SLSQP front)."""

    method: str
    seed: int
    evaluations: np.ndarray
    hv: np.ndarray
    seconds: np.ndarray


class ConvergenceData(NamedTuple):
    """Every run of a scenario, on the scenario's union normalization.

    ``series`` holds the evolutionary curves, ``finals`` one point per other run.
    """

    scenario: str
    series: list[ConvergenceSeries]
    finals: list[ConvergenceSeries] = []


def convergence_data(data: SweepData, scenario: str) -> ConvergenceData:
    """Hypervolume per generation, normalized like ``compare`` (the union of all fronts).

    A hybrid's curve is shifted by the evaluations of its SLSQP stages, so that methods are
    compared at equal cost.
    """
    ids = data.task_ids(scenario)
    stored = {t: data.minimized(scenario, data.front(t).data) for t in ids}
    series: list[ConvergenceSeries] = []
    finals: list[ConvergenceSeries] = []
    if not sum(len(s) for s in stored.values()):
        return ConvergenceData(scenario, series, finals)
    ideal, nadir = bounds_of(*stored.values())
    pts = data.trace_points
    runs = data.runs.set_index("task_id")
    for t in ids:
        # a copied task (same problem as another of the sweep) reports 0 s: take its source's
        timed = data.tasks[t].get("reused_from", t)
        timed = timed if timed in runs.index else t
        total_s = float(runs.loc[timed, "seconds"]) if timed in runs.index else float("nan")
        total_e = float(runs.loc[t, "evaluations"]) if t in runs.index else float("nan")
        rows = pts[pts["task_id"] == t]
        if rows.empty:
            if len(stored[t]):
                hv = hypervolume(stored[t], ideal, nadir)
                finals.append(
                    ConvergenceSeries(
                        data.method(t),
                        data.seed(t),
                        np.array([total_e]),
                        np.array([hv]),
                        np.array([total_s]),
                    )
                )
            continue
        # a hybrid's NSGA-II starts after its SLSQP stages: count those evaluations too
        offset = data.tasks[t].get("stages", {}).get("slsqp_evaluations", 0)
        evals, hv = [], []
        for (_, e), g in rows.groupby(["generation", "evaluations"], sort=True):
            evals.append(int(e) + int(offset))
            hv.append(hypervolume(data.minimized(scenario, g), ideal, nadir))
        if total_e > evals[-1] and len(stored[t]):  # the run went on (focused run, push)
            evals.append(int(total_e))
            hv.append(hypervolume(stored[t], ideal, nadir))
        evals = np.array(evals)
        series.append(
            ConvergenceSeries(
                data.method(t),
                data.seed(t),
                evals,
                np.array(hv),
                _seconds(data, runs, t, evals, offset, total_e, total_s),
            )
        )
    return ConvergenceData(scenario, series, finals)


def _seconds(data, runs, t, evals, offset, total_e, total_s) -> np.ndarray:
    """Seconds at each point of an evolutionary curve (see the module docstring).

    A hybrid that started from its sweep's stored SLSQP fronts (the tasks its front names
    under ``stages_from``) starts after their seconds, and its own seconds are spread over its
    own evaluations; one that computed its stages itself has them in its own seconds.
    """
    stages = [s for s in data.stages_from(t) if s in runs.index]
    if not (offset and stages):
        return total_s * evals / max(total_e, 1.0)
    start = float(sum(data.seconds(s) for s in stages))
    return start + total_s * (evals - offset) / max(total_e - offset, 1.0)


@styled
def plot_convergence(d: ConvergenceData, ax=None):
    """Hypervolume against evaluations (top) and seconds (bottom), every method.

    One line per evolutionary run (method colour, seed-wise linestyles), one marker per SLSQP
    front. With ``ax`` (one Axes) only the evaluations panel is drawn into it.

    Returns
    -------
    matplotlib.figure.Figure
    """
    own = ax is None
    if own:
        fig, axes = new_figure(width=COLUMN_WIDTH, height=4.6, nrows=2)
    else:
        fig, axes = ax.figure, [ax]
    styles = ["-", "--", ":", "-."]
    for k, (a, key, label) in enumerate(
        zip(axes, ("evaluations", "seconds"), ("evaluations", "seconds"), strict=False)
    ):
        seen: set[str] = set()
        for s in d.series:
            st = method_style(s.method)
            x = getattr(s, key)
            a.plot(x, s.hv, color=st["color"], linestyle=styles[s.seed % len(styles)],
                   label=f"{st['label']}, seed {s.seed}" if k == 0 else None)  # fmt: skip
            a.plot(x[:1], s.hv[:1], color=st["color"], marker=st["marker"])  # start
        for s in d.finals:
            st = method_style(s.method)
            first = k == 0 and s.method not in seen
            seen.add(s.method)
            a.plot(getattr(s, key), s.hv, linestyle="none", color=st["color"],
                   marker=st["marker"], markeredgecolor="black", markeredgewidth=0.4,
                   label=f"{st['label']} (end of run)" if first else None)  # fmt: skip
        a.set_xscale("log")
        a.set_xlabel(f"{label} (log scale)")
        a.set_ylabel("hypervolume")
    axes[0].set_title(f"{d.scenario}: hypervolume by cost (union-normalized)")
    if d.series or d.finals:
        legend(fig, axes[0], own, ncol=2)
    else:
        axes[0].text(0.5, 0.5, "no runs stored", ha="center", transform=axes[0].transAxes)
    return fig
