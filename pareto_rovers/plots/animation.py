"""The swarm moving step by step: trails, current positions, cells filling in. GIF output."""

from __future__ import annotations

from typing import NamedTuple

import numpy as np
from matplotlib.animation import FuncAnimation, PillowWriter
from matplotlib.backends.backend_agg import FigureCanvasAgg
from matplotlib.patches import Rectangle

from .paths import PathData
from .style import agent_color, new_figure, styled

__all__ = ["AnimationData", "animation_data", "write_animation"]


class AnimationData(NamedTuple):
    """Per frame ``t = 0 .. T``: positions so far and the cells first entered at ``t``."""

    path: PathData
    new_cells: list[np.ndarray]  # frame t: (k, 2) cells entered for the first time at t

    @property
    def n_frames(self) -> int:
        """``T + 1``."""
        return self.path.positions.shape[0]


def animation_data(path: PathData) -> AnimationData:
    """Split a path's visited cells by the frame in which each is first entered."""
    seen: set[tuple[int, int]] = set()
    frames = []
    for t in range(path.positions.shape[0]):
        fresh = []
        for cell in map(tuple, cell_indices_at(path, t)):
            if cell not in seen:  # two rovers may enter the same new cell at once
                seen.add(cell)
                fresh.append(cell)
        frames.append(np.array(fresh, dtype=np.int64).reshape(-1, 2))
    return AnimationData(path, frames)


def cell_indices_at(path: PathData, t: int) -> np.ndarray:
    """Cells of every agent's position at time ``t`` (the objectives' rule)."""
    return np.floor(path.positions[t] / path.cell_size).astype(np.int64)


@styled
def write_animation(d: AnimationData, path: str, fps: int = 4) -> int:
    """Render the frames and write a GIF with matplotlib's Pillow writer; returns frames.

    The file is written where asked (callers pass a temporary name and rename it).
    """
    P = d.path.positions
    xmin, xmax, ymin, ymax = d.path.bbox
    c = d.path.cell_size
    width, height = xmax - xmin + 2 * c, ymax - ymin + 2 * c
    fig, ax = new_figure(width=max(2.8, min(6.0, 4.0 * width / height + 1.2)), height=4.0)
    FigureCanvasAgg(fig)
    ax.set_aspect("equal")
    ax.set_xlim(xmin - c, xmax + c)
    ax.set_ylim(ymin - c, ymax + c)
    ax.set_xlabel("X")
    ax.set_ylabel("Y")
    ax.scatter(*d.path.target, marker="*", s=120, color="black", zorder=6)
    m, L = P.shape[1], d.path.leader
    trails = [
        ax.plot([], [], color=agent_color(i, L), linewidth=2.0 if i == L else 1.0, zorder=3)[0]
        for i in range(m)
    ]
    heads = ax.scatter(P[0, :, 0], P[0, :, 1], s=30, zorder=5, edgecolors="black",
                       c=[agent_color(i, L) for i in range(m)], linewidths=0.6)  # fmt: skip
    title = ax.set_title("")

    def frame(t: int):
        for cx, cy in d.new_cells[t]:
            ax.add_patch(Rectangle((cx * c, cy * c), c, c, facecolor="#56B4E9", alpha=0.22,
                                   linewidth=0, zorder=0))  # fmt: skip
        for i, line in enumerate(trails):
            line.set_data(P[: t + 1, i, 0], P[: t + 1, i, 1])
        heads.set_offsets(P[t])
        n = sum(len(k) for k in d.new_cells[: t + 1])
        title.set_text(f"{d.path.scenario}: t = {t} / {d.n_frames - 1}, {n} cells")
        return [*trails, heads, title]

    anim = FuncAnimation(fig, frame, frames=d.n_frames, blit=False, repeat=False)
    anim.save(path, writer=PillowWriter(fps=fps))
    return d.n_frames
