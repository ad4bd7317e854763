"""The chosen solution's weight matrix as an annotated heatmap."""

from __future__ import annotations

from typing import NamedTuple

import numpy as np

from ..model.design import DesignLayout
from ..model.scenario import Scenario
from .style import COLUMN_WIDTH, new_figure, styled

__all__ = ["WeightsData", "weights_data", "plot_weights"]


class WeightsData(NamedTuple):
    """Follower weight matrix ``(m-1, m)``; ``mask`` marks the edges that exist."""

    scenario: str
    W: np.ndarray
    mask: np.ndarray
    leader: int


def weights_data(scenario: Scenario, x: np.ndarray) -> WeightsData:
    """The weight matrix of design ``x`` and which entries are variables."""
    W = DesignLayout(scenario).weights(x)[0]
    mask = np.asarray(scenario.neighbours[: scenario.n_followers], dtype=bool)
    return WeightsData(scenario.name, W, mask, scenario.leader)


@styled
def plot_weights(d: WeightsData, ax=None):
    """Heatmap with every weight printed; missing edges blank.

    Returns
    -------
    matplotlib.figure.Figure
    """
    f, m = d.W.shape
    if ax is None:
        fig, ax = new_figure(width=COLUMN_WIDTH, height=0.55 * f + 1.3)
    else:
        fig = ax.figure
    shown = np.where(d.mask, d.W, np.nan)
    im = ax.imshow(shown, cmap="cividis", vmin=0.0, vmax=1.0, aspect="auto")
    for i in range(f):
        for j in range(m):
            if d.mask[i, j]:
                v = d.W[i, j]
                ax.text(
                    j,
                    i,
                    f"{v:.4f}",
                    ha="center",
                    va="center",
                    color="white" if v < 0.55 else "black",
                    fontsize=7,
                )
    ax.set_xticks(range(m), [f"{j}" + (" (L)" if j == d.leader else "") for j in range(m)])
    ax.set_yticks(range(f), [str(i) for i in range(f)])
    ax.set_xlabel("heard agent j")
    ax.set_ylabel("follower i")
    ax.grid(False)
    ax.set_title(f"{d.scenario}: weights w_ij")
    fig.colorbar(im, ax=ax, shrink=0.9)
    return fig
