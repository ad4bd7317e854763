"""The paper's heading figure: every agent's heading against the time step."""

from __future__ import annotations

from typing import NamedTuple

import numpy as np

from ..model.scenario import Scenario
from ..model.swarm import simulate
from .style import COLUMN_WIDTH, agent_color, legend, new_figure, styled

__all__ = ["HeadingData", "heading_data", "plot_headings"]


class HeadingData(NamedTuple):
    """Headings of one design, in degrees, ``(T+1, m)``."""

    scenario: str
    t: np.ndarray
    degrees: np.ndarray
    leader: int


def heading_data(scenario: Scenario, x: np.ndarray) -> HeadingData:
    """Simulate design ``x`` and gather every agent's heading (degrees) at t = 0..T."""
    h = simulate(scenario, x).headings[0]
    return HeadingData(scenario.name, np.arange(h.shape[0]), np.degrees(h), scenario.leader)


@styled
def plot_headings(d: HeadingData, ax=None):
    """Draw headings against time; the leader thick and vermillion.

    Returns
    -------
    matplotlib.figure.Figure
    """
    own = ax is None
    if own:
        fig, ax = new_figure(width=COLUMN_WIDTH, height=2.8)
    else:
        fig = ax.figure
    for i in range(d.degrees.shape[1]):
        lead = i == d.leader
        ax.plot(
            d.t,
            d.degrees[:, i],
            color=agent_color(i, d.leader),
            marker="o",
            markersize=2.5 if lead else 1.8,
            linewidth=2.0 if lead else 1.1,
            drawstyle="default",
            zorder=3 if lead else 2,
            label=f"agent {i} (leader)" if lead else f"agent {i}",
        )
    ax.set_xlabel("time step t")
    ax.set_ylabel("heading (degrees)")
    ax.set_title(f"{d.scenario}: headings")
    legend(fig, ax, own, ncol=2)
    return fig
