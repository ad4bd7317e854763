"""Front overlays: every method's front of one scenario, f1 against f2 (and its robust front)."""

from __future__ import annotations

from typing import NamedTuple

import numpy as np
import pandas as pd

from ..analysis.indicators import bounds_of
from ..analysis.selection import Chosen
from ..front import nondominated_mask
from ..storage.sweep_results import SweepData
from .style import COLUMN_WIDTH, legend, method_style, new_figure, styled

__all__ = ["FrontSeries", "FrontOverlayData", "front_overlay_data", "plot_front_overlay"]


class FrontSeries(NamedTuple):
    """One method's points over all seeds, and its pooled non-dominated front.

    ``seeds`` counts the method's tasks, ``failed`` those that raised (no points).
    """

    method: str
    f1: np.ndarray
    f2: np.ndarray
    nd_f1: np.ndarray
    nd_f2: np.ndarray
    seeds: int
    failed: int


class FrontOverlayData(NamedTuple):
    """What the front-overlay figure draws."""

    scenario: str
    xlabel: str
    ylabel: str
    series: list[FrontSeries]
    ideal: tuple[float, float] | None
    nadir: tuple[float, float] | None
    chosen: tuple[float, float] | None
    chosen_label: str
    #: The robust front (``stress --all``): its points' quantile f1 and f2, by f1, and a label.
    robust: tuple[np.ndarray, np.ndarray, str] | None = None


def front_overlay_data(
    data: SweepData, scenario: str, *, chosen: Chosen | None = None
) -> FrontOverlayData:
    """Gather every method's points of a scenario and the union's ideal and nadir.

    The ideal and nadir are those the indicators normalize by (see :mod:`..compare`).
    """
    senses = data.senses(scenario)
    series = []
    for method in data.methods(scenario):
        ids = data.task_ids(scenario, method)
        rows = pd.concat([data.front(t).data for t in ids], ignore_index=True)
        f1, f2 = rows["f1"].to_numpy(float), rows["f2"].to_numpy(float)
        nd = nondominated_mask(senses.minimized_columns(f1, f2))
        order = np.argsort(f1[nd])
        failed = sum(data.status(t) == "failed" for t in ids)
        series.append(FrontSeries(method, f1, f2, f1[nd][order], f2[nd][order], len(ids), failed))
    pts = [senses.minimized_columns(s.f1, s.f2) for s in series]
    ideal = nadir = None
    if sum(len(p) for p in pts):
        lo, hi = bounds_of(*pts)
        ideal, nadir = tuple(senses.natural(lo)), tuple(senses.natural(hi))
    names = data.objective_names(scenario)
    xlabel, ylabel = (
        f"f{k + 1}: {names[k]} ({senses.label(k)})" if names[k] else f"f{k + 1} ({senses.label(k)})"
        for k in (0, 1)
    )
    robust = None
    if scenario in data.robust:
        points, _, summary = data.robust[scenario]
        on = points[points["robust_front"]].sort_values("f1_robust", kind="stable")
        q = summary["quantiles"]
        label = f"robust (q{q['f1']:g}/q{q['f2']:g}, {summary['trials']} trials)"
        robust = (on["f1_robust"].to_numpy(float), on["f2_robust"].to_numpy(float), label)
    return FrontOverlayData(
        robust=robust,
        scenario=scenario,
        xlabel=xlabel,
        ylabel=ylabel,
        series=series,
        ideal=ideal,
        nadir=nadir,
        chosen=None if chosen is None else (chosen.f1, chosen.f2),
        chosen_label="" if chosen is None else f"chosen ({chosen.method})",
    )


@styled
def plot_front_overlay(d: FrontOverlayData, ax=None):
    """Draw every method's points (light) and pooled front (line), ideal and nadir marked.

    Returns
    -------
    matplotlib.figure.Figure
    """
    own = ax is None
    if own:
        fig, ax = new_figure(width=COLUMN_WIDTH, height=3.9)
    else:
        fig = ax.figure
    for s in d.series:
        st = method_style(s.method)
        ax.scatter(
            s.f1,
            s.f2,
            s=9,
            marker=st["marker"],
            color=st["color"],
            alpha=0.35,
            linewidths=0,
            zorder=2,
        )
        label = f"{st['label']} ({s.seeds} seed{'s' if s.seeds != 1 else ''}"
        label += f", {s.failed} failed)" if s.failed else ")"
        ax.plot(
            s.nd_f1,
            s.nd_f2,
            color=st["color"],
            marker=st["marker"],
            markersize=3.5,
            label=label,
            zorder=3,
        )
    if d.robust is not None:
        f1, f2, label = d.robust
        ax.plot(f1, f2, color="black", linestyle="--", linewidth=1.0, marker="o", markersize=3,
                markerfacecolor="white", label=label, zorder=4)  # fmt: skip
    if d.ideal is not None:
        ax.scatter(*d.ideal, marker="*", s=90, color="black", zorder=5, label="ideal (union)")
        ax.scatter(*d.nadir, marker="x", s=40, color="black", zorder=5, label="nadir (union)")
    if d.chosen is not None:
        ax.scatter(
            *d.chosen,
            s=110,
            facecolors="none",
            edgecolors="black",
            linewidths=1.4,
            zorder=6,
            label=d.chosen_label or "chosen",
        )
    if not any(len(s.f1) for s in d.series):
        ax.text(0.5, 0.5, "no feasible point stored", ha="center", transform=ax.transAxes)
    ax.set_xlabel(d.xlabel)
    ax.set_ylabel(d.ylabel)
    ax.set_title(f"{d.scenario}: trade-off fronts")
    legend(fig, ax, own, ncol=2)
    return fig
