"""Front overlays: every method's front of one scenario, f1 against f2."""

from __future__ import annotations

from typing import NamedTuple

import numpy as np

from ..front import nondominated_mask
from ..indicators import bounds_of
from ..sweep.results import SweepData
from .style import COLUMN_WIDTH, legend, method_style, new_figure, styled

__all__ = ["FrontSeries", "FrontOverlayData", "front_overlay_data", "plot_front_overlay"]


class FrontSeries(NamedTuple):
    """One method's points over all seeds, and its pooled non-dominated front."""

    method: str
    f1: np.ndarray
    f2: np.ndarray
    nd_f1: np.ndarray
    nd_f2: np.ndarray
    seeds: int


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


def front_overlay_data(
    data: SweepData,
    scenario: str,
    *,
    chosen: tuple[float, float] | None = None,
    chosen_label: str = "",
) -> FrontOverlayData:
    """Gather every method's points of a scenario and the union's ideal and nadir.

    The ideal and nadir are those the indicators normalize by (see :mod:`..compare`).
    """
    rover = data.is_rover(scenario)
    series = []
    methods = list(dict.fromkeys(data.tasks[t]["task"]["method"] for t in data.task_ids(scenario)))
    for method in methods:
        ids = [t for t in data.task_ids(scenario) if data.tasks[t]["task"]["method"] == method]
        rows = [data.front(t).data for t in ids]
        f1 = np.concatenate([r["f1"].to_numpy(float) for r in rows])
        f2 = np.concatenate([r["f2"].to_numpy(float) for r in rows])
        F = np.column_stack([-f1 if rover else f1, f2])
        nd = nondominated_mask(F) if len(F) else np.zeros(0, bool)
        order = np.argsort(f1[nd])
        series.append(FrontSeries(method, f1, f2, f1[nd][order], f2[nd][order], len(ids)))
    pts = [np.column_stack([-s.f1 if rover else s.f1, s.f2]) for s in series]
    ideal = nadir = None
    if sum(len(p) for p in pts):
        lo, hi = bounds_of(*pts)
        sign = np.array([-1.0 if rover else 1.0, 1.0])
        ideal, nadir = tuple(lo * sign), tuple(hi * sign)
    return FrontOverlayData(
        scenario=scenario,
        xlabel="f1: explored area (maximize)" if rover else "f1 (minimize)",
        ylabel="f2: consensus error (minimize)" if rover else "f2 (minimize)",
        series=series,
        ideal=ideal,
        nadir=nadir,
        chosen=chosen,
        chosen_label=chosen_label,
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
        ax.scatter(s.f1, s.f2, s=9, marker=st["marker"], color=st["color"], alpha=0.35,
                   linewidths=0, zorder=2)  # fmt: skip
        label = f"{st['label']} ({s.seeds} seed{'s' if s.seeds != 1 else ''})"
        ax.plot(s.nd_f1, s.nd_f2, color=st["color"], marker=st["marker"], markersize=3.5,
                label=label, zorder=3)  # fmt: skip
    if d.ideal is not None:
        ax.scatter(*d.ideal, marker="*", s=90, color="black", zorder=5, label="ideal (union)")
        ax.scatter(*d.nadir, marker="x", s=40, color="black", zorder=5, label="nadir (union)")
    if d.chosen is not None:
        ax.scatter(*d.chosen, s=110, facecolors="none", edgecolors="black", linewidths=1.4,
                   zorder=6, label=d.chosen_label or "chosen")  # fmt: skip
    if not any(len(s.f1) for s in d.series):
        ax.text(0.5, 0.5, "no feasible point stored", ha="center", transform=ax.transAxes)
    ax.set_xlabel(d.xlabel)
    ax.set_ylabel(d.ylabel)
    ax.set_title(f"{d.scenario}: trade-off fronts")
    legend(fig, ax, own, ncol=2)
    return fig
