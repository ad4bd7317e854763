"""Anytime convergence: hypervolume against evaluations and against seconds, every method.

Every run stores its front as it stood at fixed fractions of its run (its progress,
:mod:`pareto_rovers.solvers.budget`), with the seconds and evaluations spent by then; each
gives one curve, its hypervolume on the scenario's union normalization (as ``compare``
scores). A hybrid that started from its sweep's stored SLSQP fronts counts their
evaluations from the start and starts after their seconds.
"""

from __future__ import annotations

from typing import NamedTuple

import numpy as np

from ..analysis.indicators import bounds_of, hypervolume
from ..storage.sweep_results import SweepData
from .style import COLUMN_WIDTH, legend, method_style, new_figure, styled

__all__ = ["ConvergenceSeries", "ConvergenceData", "convergence_data", "plot_convergence"]


class ConvergenceSeries(NamedTuple):
    """One run's hypervolume against its cost, at each checkpoint of its progress."""

    method: str
    seed: int
    evaluations: np.ndarray
    hv: np.ndarray
    seconds: np.ndarray


class ConvergenceData(NamedTuple):
    """Every run of a scenario, on the scenario's union normalization."""

    scenario: str
    series: list[ConvergenceSeries]


def convergence_data(data: SweepData, scenario: str) -> ConvergenceData:
    """Hypervolume at every checkpoint of every run, normalized like ``compare``."""
    ids = data.task_ids(scenario)
    stored = {t: data.minimized(scenario, data.front(t).data) for t in ids}
    series: list[ConvergenceSeries] = []
    if not sum(len(s) for s in stored.values()):
        return ConvergenceData(scenario, series)
    ideal, nadir = bounds_of(*stored.values())
    progress = data.progress
    for t in ids:
        rows = progress[progress["task_id"] == t]
        if rows.empty:
            continue
        start = sum(data.seconds(s) for s in data.stages_from(t))
        evals, secs, hv = [], [], []
        for _, g in rows.groupby("checkpoint", sort=True):
            pts = g.dropna(subset=["f1", "f2"])
            evals.append(int(g["evaluations"].iloc[0]))
            secs.append(float(g["seconds"].iloc[0]) + start)
            hv.append(hypervolume(data.minimized(scenario, pts), ideal, nadir) if len(pts) else 0.0)
        series.append(
            ConvergenceSeries(
                data.method(t), data.seed(t), np.array(evals), np.array(hv), np.array(secs)
            )
        )
    return ConvergenceData(scenario, series)


@styled
def plot_convergence(d: ConvergenceData, ax=None):
    """Hypervolume against evaluations (top) and seconds (bottom), every method.

    One line per run (method colour and marker, seed-wise linestyles), its marker at the
    end of the run. With ``ax`` (one Axes) only the evaluations panel is drawn into it.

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
        for s in d.series:
            st = method_style(s.method)
            x = getattr(s, key)
            a.plot(x, s.hv, color=st["color"], linestyle=styles[s.seed % len(styles)],
                   label=f"{st['label']}, seed {s.seed}" if k == 0 else None)  # fmt: skip
            a.plot(x[-1:], s.hv[-1:], color=st["color"], marker=st["marker"],
                   markeredgecolor="black", markeredgewidth=0.4)  # fmt: skip
        a.set_xscale("log")
        a.set_xlabel(f"{label} (log scale)")
        a.set_ylabel("hypervolume")
    axes[0].set_title(f"{d.scenario}: hypervolume by cost (union-normalized)")
    if d.series:
        legend(fig, axes[0], own, ncol=2)
    else:
        axes[0].text(0.5, 0.5, "no runs stored", ha="center", transform=axes[0].transAxes)
    return fig
