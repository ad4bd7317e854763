"""The stress figure: a plan's nominal paths in a fan of perturbed ones, and its histograms."""

from __future__ import annotations

import numpy as np

from ..analysis.stress import StressResult
from .paths import PathData
from .style import agent_color, styled

__all__ = ["plot_stress"]

#: What each histogram shows: measure, axis label.
_HISTOGRAMS = (
    ("f1", "f1, explored area"),
    ("f2", "f2, consensus error"),
    ("target_miss", "leader's target miss"),
)


@styled
def plot_stress(result: StressResult, nominal: PathData, fan: np.ndarray):
    """Paths (the nominal ones thick, ``fan`` thin) and histograms of f1, f2 and the miss.

    Parameters
    ----------
    result : StressResult
        The stressed plan (its trials' measures and nominal values).
    nominal : PathData
        The plan's nominal paths (:func:`~pareto_rovers.plots.paths.path_data`).
    fan : numpy.ndarray
        ``(k, T+1, m, 2)`` trial positions (:func:`~pareto_rovers.analysis.stress.fan_positions`).

    Returns
    -------
    matplotlib.figure.Figure
    """
    from matplotlib.figure import Figure

    fig = Figure(figsize=(7.0, 4.4), layout="constrained")
    grid = fig.add_gridspec(3, 2, width_ratios=(1.25, 1.0))
    ax = fig.add_subplot(grid[:, 0])
    m = fan.shape[2]
    for i in range(m):
        color = agent_color(i, nominal.leader)
        for k in range(len(fan)):
            ax.plot(fan[k, :, i, 0], fan[k, :, i, 1], color=color, linewidth=0.3, alpha=0.15,
                    zorder=1)  # fmt: skip
    for i in range(m):
        lead = i == nominal.leader
        track = nominal.positions[:, i]
        ax.plot(track[:, 0], track[:, 1], color=agent_color(i, nominal.leader),
                linewidth=1.8 if lead else 1.1, zorder=3,
                label=f"agent {i} (leader)" if lead else f"agent {i}")  # fmt: skip
    ax.scatter(*nominal.target, marker="*", s=120, color="black", zorder=4, label="target")
    ax.set_aspect("equal")
    ax.set_xlabel("X")
    ax.set_ylabel("Y")
    p = result.perturbation
    ax.set_title(
        f"{result.scenario}: nominal paths, {len(fan)} of {result.trials} trials\n"
        f"noise {p.heading_noise:g} rad, link loss {p.link_loss:g}, rovers lost {p.rover_loss}",
        fontsize="small",
    )
    # under the paths, never over them
    ax.legend(loc="upper center", bbox_to_anchor=(0.5, -0.12), fontsize="x-small", ncol=3,
              frameon=False)  # fmt: skip
    for row, (key, label) in enumerate(_HISTOGRAMS):
        h = fig.add_subplot(grid[row, 1])
        values = result.data[key].to_numpy(float)
        h.hist(values[np.isfinite(values)], bins=40, color="#56B4E9", edgecolor="white",
               linewidth=0.3)  # fmt: skip
        h.axvline(result.nominal[key], color="black", linewidth=1.2, linestyle="--",
                  label="nominal")  # fmt: skip
        h.set_xlabel(label, fontsize="small")
        h.set_ylabel("trials", fontsize="small")
        if row == 0:
            h.legend(loc="best", fontsize="x-small")
    share = result.feasible_share
    fig.suptitle(f"keeps every constraint in {100 * share:.1f}% of trials", fontsize="small")
    return fig
