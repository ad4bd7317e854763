"""The paper's path figure: every rover's track, visited cells, bounding box, target."""

from __future__ import annotations

from typing import TYPE_CHECKING, NamedTuple

import numpy as np
from matplotlib.patches import Rectangle

from ..model.objectives import cell_indices
from ..model.problem import evaluate_designs
from ..model.scenario import Scenario
from .style import COLUMN_WIDTH, agent_color, legend, new_figure, styled

if TYPE_CHECKING:
    from matplotlib.axes import Axes

__all__ = ["PathData", "draw_value_map", "path_data", "plot_paths"]


class PathData(NamedTuple):
    """What the path figure draws, for one design."""

    scenario: str
    positions: np.ndarray  # (T+1, m, 2)
    leader: int
    target: np.ndarray  # (2,)
    target_tol: float
    cells: np.ndarray  # (n_cells, 2) visited cell indices
    cell_size: float
    bbox: tuple[float, float, float, float]  # xmin, xmax, ymin, ymax
    f1: float
    f2: float
    caption: str
    value_map: np.ndarray | None = None  # (rows, cols) cell values, north first
    value_extent: tuple[float, float, float, float] | None = None  # x0, x1, y0, y1


def path_data(scenario: Scenario, x: np.ndarray, caption: str = "") -> PathData:
    """Simulate design ``x`` and gather its tracks and visited cells."""
    ev = evaluate_designs(scenario, x)
    P = ev.trajectory.positions[0]
    cells = np.unique(cell_indices(P.reshape(-1, 2), scenario.cell_size), axis=0)
    flat = P.reshape(-1, 2)
    lo, hi = flat.min(axis=0), flat.max(axis=0)
    vm = scenario.value_map
    extent = None
    if vm is not None:
        rows, cols = len(vm.values), len(vm.values[0])
        ox, oy, c = vm.origin[0], vm.origin[1], vm.cell_size
        extent = (ox, ox + cols * c, oy, oy + rows * c)
    return PathData(
        scenario=scenario.name,
        positions=P,
        leader=scenario.leader,
        target=scenario.target_array,
        target_tol=scenario.target_tol,
        cells=cells,
        cell_size=scenario.cell_size,
        bbox=(lo[0], hi[0], lo[1], hi[1]),
        f1=float(ev.f1[0]),
        f2=float(ev.f2[0]),
        caption=caption,
        value_map=None if vm is None else np.array(vm.values, dtype=float),
        value_extent=extent,
    )


def draw_value_map(d: PathData, ax: Axes) -> None:
    """Draw the value map (when the scenario has one) under everything else, with a colorbar.

    The path figure and the animation draw it the same way.

    Parameters
    ----------
    d : PathData
        Its ``value_map`` (``None``: nothing is drawn) and ``value_extent``.
    ax : matplotlib.axes.Axes
        The axes to draw on; the colorbar goes beside them.
    """
    if d.value_map is None:
        return
    im = ax.imshow(d.value_map, extent=d.value_extent, origin="upper", cmap="YlOrBr",
                   vmin=0.0, alpha=0.55, zorder=-1, interpolation="nearest")  # fmt: skip
    ax.figure.colorbar(im, ax=ax, shrink=0.7, label="cell value")


@styled
def plot_paths(d: PathData, ax=None):
    """Draw tracks (leader thick, vermillion), start formation, target, cells and box.

    Returns
    -------
    matplotlib.figure.Figure
    """
    xmin, xmax, ymin, ymax = d.bbox
    width = xmax - xmin + 2 * d.cell_size
    height = ymax - ymin + 2 * d.cell_size
    own = ax is None
    if own:  # one column wide at most; tall missions get a narrower figure
        h = 4.6
        fig, ax = new_figure(
            width=max(2.6, min(COLUMN_WIDTH, 0.75 * h * width / height + 1.0)), height=h
        )
    else:
        fig = ax.figure
    c = d.cell_size
    draw_value_map(d, ax)
    _draw_cells_and_box(d, ax)
    _draw_tracks(d, ax)
    ax.set_aspect("equal")
    ax.set_xlim(xmin - c, xmax + c)
    ax.set_ylim(ymin - c, ymax + c)
    ax.set_xlabel("X")
    ax.set_ylabel("Y")
    ax.set_title(f"{d.scenario}: paths\nf1 = {d.f1:.0f}, f2 = {d.f2:.3g}, {len(d.cells)} cells")
    legend(fig, ax, own, ncol=2)
    return fig


def _draw_cells_and_box(d: PathData, ax) -> None:
    """The visited cells, shaded, and the bounding box, dashed."""
    c = d.cell_size
    for cx, cy in d.cells:
        ax.add_patch(Rectangle((cx * c, cy * c), c, c, facecolor="#56B4E9", alpha=0.18,
                               edgecolor="#56B4E9", linewidth=0.3, zorder=0))  # fmt: skip
    xmin, xmax, ymin, ymax = d.bbox
    ax.add_patch(Rectangle((xmin, ymin), xmax - xmin, ymax - ymin, fill=False, linestyle="--",
                           edgecolor="0.35", linewidth=0.8, zorder=1,
                           label="bounding box"))  # fmt: skip


def _draw_tracks(d: PathData, ax) -> None:
    """Every rover's track (the leader thick), the start formation and the target."""
    for i in range(d.positions.shape[1]):
        track = d.positions[:, i]
        lead = i == d.leader
        ax.plot(track[:, 0], track[:, 1], color=agent_color(i, d.leader),
                linewidth=2.0 if lead else 1.1, marker="o", markersize=2.2 if lead else 1.6,
                zorder=4 if lead else 3,
                label=f"agent {i} (leader)" if lead else f"agent {i}")  # fmt: skip
    start = d.positions[0]
    ax.scatter(start[:, 0], start[:, 1], s=28, facecolors="white", edgecolors="black",
               linewidths=0.9, zorder=5, label="start")  # fmt: skip
    ax.scatter(*d.target, marker="*", s=140, color="black", zorder=6, label="target")
