"""One place for sizes, fonts and agent colours of every figure.

Colours are the Okabe-Ito palette (safe for the common colour-vision deficiencies). How
every figure draws a method, its label, colour and marker, is :data:`METHOD_STYLES`, keyed by
the names of the registry (:data:`~pareto_rovers.solvers.registry.METHODS`) without loading
it.
"""

from __future__ import annotations

import functools
from collections.abc import Callable
from typing import Any

import matplotlib as mpl
from matplotlib.figure import Figure

from ..palette import OKABE_ITO

__all__ = [
    "METHOD_STYLES",
    "method_style",
    "bokeh_marker",
    "BOKEH_MARKERS",
    "agent_color",
    "styled",
    "legend",
    "new_figure",
    "DPI",
    "COLUMN_WIDTH",
]

#: Print resolution of PNG output.
DPI = 200
#: Width of one column of a two-column paper, inches.
COLUMN_WIDTH = 3.5

AGENT_COLORS = [OKABE_ITO[k] for k in ("blue", "orange", "green", "purple", "sky", "grey")]
LEADER_COLOR = OKABE_ITO["vermillion"]
RC = {
    "font.size": 8,
    "axes.titlesize": 9,
    "axes.labelsize": 8,
    "legend.fontsize": 7,
    "xtick.labelsize": 7,
    "ytick.labelsize": 7,
    "axes.grid": True,
    "grid.alpha": 0.3,
    "grid.linewidth": 0.5,
    "lines.linewidth": 1.2,
    "savefig.dpi": DPI,
}


#: Every method's legend label, colour and matplotlib marker, by method name: one entry per
#: method of the registry. Each method has its own marker too, so figures survive grey-scale
#: printing.
METHOD_STYLES: dict[str, dict[str, str]] = {
    "weighted-sum": {"color": OKABE_ITO["blue"], "marker": "o", "label": "weighted sum"},
    "epsilon-constraint": {"color": OKABE_ITO["orange"], "marker": "s", "label": "ε-constraint"},
    "nsga2": {"color": OKABE_ITO["green"], "marker": "^", "label": "NSGA-II"},
    "hybrid": {"color": OKABE_ITO["vermillion"], "marker": "D", "label": "hybrid"},
    "nsga3": {"color": OKABE_ITO["purple"], "marker": "v", "label": "NSGA-III"},
    "moead": {"color": OKABE_ITO["sky"], "marker": "P", "label": "MOEA/D"},
    "smsemoa": {"color": OKABE_ITO["grey"], "marker": "X", "label": "SMS-EMOA"},
    "agemoea2": {"color": OKABE_ITO["black"], "marker": "*", "label": "AGE-MOEA2"},
    "fixed-weights": {"color": OKABE_ITO["yellow"], "marker": "p", "label": "fixed weights"},
}

#: Bokeh's names for the methods' matplotlib markers (the explorer page's glyphs).
BOKEH_MARKERS = {
    "o": "circle",
    "s": "square",
    "^": "triangle",
    "D": "diamond",
    "v": "inverted_triangle",
    "P": "plus",
    "X": "x",
    "*": "star",
    "p": "hex",
}


def bokeh_marker(method: str) -> str:
    """The Bokeh marker of a method: the same shape as its matplotlib marker."""
    return BOKEH_MARKERS.get(method_style(method)["marker"], "circle")


def method_style(method: str) -> dict[str, Any]:
    """Colour, marker and legend label of a method (grey circle for unknown names)."""
    entry = METHOD_STYLES.get(method)
    if entry is None:
        return {"color": OKABE_ITO["grey"], "marker": "o", "label": method}
    return dict(entry)


def agent_color(i: int, leader: int) -> str:
    """Colour of agent ``i``; the leader always gets vermillion."""
    return LEADER_COLOR if i == leader else AGENT_COLORS[i % len(AGENT_COLORS)]


def styled(draw: Callable) -> Callable:
    """Run a draw function under the toolkit's rc settings (fonts, grid, line widths)."""

    @functools.wraps(draw)
    def wrapper(*args: Any, **kwargs: Any):
        with mpl.rc_context(RC):
            return draw(*args, **kwargs)

    return wrapper


def legend(fig, ax, own: bool, ncol: int = 2) -> None:
    """A legend under the axes when this module made the figure (``own``), else inside.

    Under the axes it never hides data and keeps the figure one column wide.
    """
    if own:
        fig.legend(
            *ax.get_legend_handles_labels(),
            loc="outside lower center",
            ncol=ncol,
            frameon=False,
            handlelength=1.8,
            columnspacing=1.0,
        )
    else:
        ax.legend(loc="best")


def new_figure(width: float = COLUMN_WIDTH, height: float = 2.6, **subplots: Any):
    """A constrained-layout Figure (no pyplot) and its axes; call inside :func:`styled`.

    Returns
    -------
    (matplotlib.figure.Figure, Axes or array of Axes)
    """
    fig = Figure(figsize=(width, height), layout="constrained")
    return fig, fig.subplots(**subplots)
