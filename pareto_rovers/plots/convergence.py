"""Convergence: hypervolume of the evolutionary archive against evaluations."""

from __future__ import annotations

from typing import NamedTuple

import numpy as np

from ..indicators import bounds_of, hypervolume
from ..sweep.results import SweepData
from .style import COLUMN_WIDTH, legend, method_style, new_figure, styled

__all__ = ["ConvergenceSeries", "ConvergenceData", "convergence_data", "plot_convergence"]


class ConvergenceSeries(NamedTuple):
    """One run's archive hypervolume per generation."""

    method: str
    seed: int
    evaluations: np.ndarray
    hv: np.ndarray


class ConvergenceData(NamedTuple):
    """Every evolutionary run of a scenario, on the scenario's union normalization."""

    scenario: str
    series: list[ConvergenceSeries]


def convergence_data(data: SweepData, scenario: str) -> ConvergenceData:
    """Hypervolume per generation, normalized like ``compare`` (the union of all fronts).

    A hybrid's curve is shifted by the evaluations of its SLSQP stages, so that methods are
    compared at equal cost.
    """
    ids = data.task_ids(scenario)
    stored = [data.minimized(scenario, data.front(t).data) for t in ids]
    series: list[ConvergenceSeries] = []
    if not sum(len(s) for s in stored):
        return ConvergenceData(scenario, series)
    ideal, nadir = bounds_of(*stored)
    pts = data.trace_points
    for t in ids:
        rows = pts[pts["task_id"] == t]
        if rows.empty:
            continue
        # a hybrid's NSGA-II starts after its SLSQP stages: count those evaluations too
        offset = data.tasks[t].get("stages", {}).get("slsqp_evaluations", 0)
        evals, hv = [], []
        for (_, e), g in rows.groupby(["generation", "evaluations"], sort=True):
            evals.append(int(e) + int(offset))
            hv.append(hypervolume(data.minimized(scenario, g), ideal, nadir))
        series.append(
            ConvergenceSeries(data.method(t), data.seed(t), np.array(evals), np.array(hv))
        )
    return ConvergenceData(scenario, series)


@styled
def plot_convergence(d: ConvergenceData, ax=None):
    """Draw one line per evolutionary run (method colour, seed-wise linestyles).

    Returns
    -------
    matplotlib.figure.Figure
    """
    own = ax is None
    if own:
        fig, ax = new_figure(width=COLUMN_WIDTH, height=2.9)
    else:
        fig = ax.figure
    styles = ["-", "--", ":", "-."]
    for s in d.series:
        st = method_style(s.method)
        ax.plot(
            s.evaluations,
            s.hv,
            color=st["color"],
            linestyle=styles[s.seed % len(styles)],
            label=f"{st['label']}, seed {s.seed}",
        )
        ax.plot(s.evaluations[:1], s.hv[:1], color=st["color"], marker=st["marker"])  # start
    ax.set_xscale("log")
    ax.set_xlabel("evaluations (log scale)")
    ax.set_ylabel("hypervolume (union-normalized)")
    ax.set_title(f"{d.scenario}: convergence")
    if d.series:
        legend(fig, ax, own, ncol=2)
    else:
        ax.text(0.5, 0.5, "no evolutionary runs stored", ha="center", transform=ax.transAxes)
    return fig
