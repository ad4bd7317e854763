"""The swarm moving step by step: trails, current positions, cells filling in. GIF bytes.

Drawn over the scenario's value map when it has one, as the path figure is.
"""

from __future__ import annotations

import io
from typing import NamedTuple

import numpy as np
from matplotlib.backends.backend_agg import FigureCanvasAgg
from matplotlib.patches import Rectangle
from PIL import Image

from ..model.objectives import cell_indices
from .paths import PathData, draw_value_map
from .style import DPI, agent_color, new_figure, styled

__all__ = ["AnimationData", "animation_data", "render_animation"]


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
        for cell in map(tuple, cell_indices(path.positions[t], path.cell_size)):
            if cell not in seen:  # two rovers may enter the same new cell at once
                seen.add(cell)
                fresh.append(cell)
        frames.append(np.array(fresh, dtype=np.int64).reshape(-1, 2))
    return AnimationData(path, frames)


@styled
def render_animation(d: AnimationData, fps: int = 4) -> bytes:
    """Render every frame and return the GIF (``T + 1`` frames, looping) as bytes.

    Storage writes them (:func:`~pareto_rovers.storage.atomic_write_bytes`).
    """
    P = d.path.positions
    xmin, xmax, ymin, ymax = d.path.bbox
    c = d.path.cell_size
    width, height = xmax - xmin + 2 * c, ymax - ymin + 2 * c
    fig, ax = new_figure(width=max(2.8, min(6.0, 4.0 * width / height + 1.2)), height=4.0)
    ax.set_aspect("equal")
    ax.set_xlim(xmin - c, xmax + c)
    ax.set_ylim(ymin - c, ymax + c)
    ax.set_xlabel("X")
    ax.set_ylabel("Y")
    draw_value_map(d.path, ax)
    ax.scatter(*d.path.target, marker="*", s=120, color="black", zorder=6)
    m, L = P.shape[1], d.path.leader
    trails = [
        ax.plot([], [], color=agent_color(i, L), linewidth=2.0 if i == L else 1.0, zorder=3)[0]
        for i in range(m)
    ]
    heads = ax.scatter(
        P[0, :, 0],
        P[0, :, 1],
        s=30,
        zorder=5,
        edgecolors="black",
        c=[agent_color(i, L) for i in range(m)],
        linewidths=0.6,
    )
    title = ax.set_title("")

    def frame(t: int):
        for cx, cy in d.new_cells[t]:
            ax.add_patch(
                Rectangle(
                    (cx * c, cy * c), c, c, facecolor="#56B4E9", alpha=0.22, linewidth=0, zorder=0
                )
            )
        for i, line in enumerate(trails):
            line.set_data(P[: t + 1, i, 0], P[: t + 1, i, 1])
        heads.set_offsets(P[t])
        n = sum(len(k) for k in d.new_cells[: t + 1])
        title.set_text(f"{d.path.scenario}: t = {t} / {d.n_frames - 1}, {n} cells")
        return [*trails, heads, title]

    canvas = FigureCanvasAgg(fig)
    fig.set_dpi(DPI)
    images = []
    for t in range(d.n_frames):
        frame(t)
        canvas.draw()
        size = canvas.get_width_height()
        images.append(
            Image.frombuffer("RGBA", size, canvas.buffer_rgba(), "raw", "RGBA", 0, 1).copy()
        )
    out = io.BytesIO()
    images[0].save(
        out, format="GIF", save_all=True, append_images=images[1:], duration=1000 // fps, loop=0
    )
    return out.getvalue()
