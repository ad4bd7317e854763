"""The explorer page's panels of the clicked point.

A rover's paths, headings and weights; a generic problem's design; a stressed point's trial
histograms. Each returns its Bokeh models and the arguments the page's JavaScript draws them
with.
"""

from __future__ import annotations

from .explorer_data import HIST_BINS, HIST_MEASURES, ScenarioView
from .style import agent_color

__all__ = ["rover_panels", "generic_panels", "histogram_panels"]


def rover_panels(v: ScenarioView):
    """A rover point's panels: paths (with a time slider), headings, weights; and their args."""
    from bokeh.models import ColumnDataSource, LinearColorMapper, Slider, Span
    from bokeh.plotting import figure
    from bokeh.transform import transform

    r, lb = v.rover, v.label
    m = r.positions.shape[1]
    T = r.positions.shape[2] - 1
    colors = [agent_color(a, r.leader) for a in range(m)]
    empty = {"xs": [], "ys": [], "color": []}
    path = ColumnDataSource(dict(empty), name=f"{lb}:path")
    trails = ColumnDataSource(dict(empty), name=f"{lb}:trails")
    rovers = ColumnDataSource({"x": [], "y": [], "color": []}, name=f"{lb}:rovers")
    cells = ColumnDataSource({"x": [], "y": []}, name=f"{lb}:cells")
    box = ColumnDataSource({"left": [], "right": [], "bottom": [], "top": []}, name=f"{lb}:bbox")
    paths = figure(width=430, height=400, title="paths (visited cells shaded)", match_aspect=True,
                   tools="pan,wheel_zoom,reset,save", name=f"{lb}:paths")  # fmt: skip
    c = r.cell_size
    paths.rect("x", "y", width=c, height=c, source=cells, fill_color="#cccccc", fill_alpha=0.5,
               line_color=None)  # fmt: skip
    paths.quad(left="left", right="right", bottom="bottom", top="top", source=box,
               fill_alpha=0.0, line_color="black", line_dash="dashed")  # fmt: skip
    paths.multi_line("xs", "ys", source=path, color="color", line_alpha=0.25)
    paths.multi_line("xs", "ys", source=trails, color="color", line_width=2)
    paths.scatter("x", "y", source=rovers, color="color", size=10, name=f"{lb}:rover-glyphs")
    paths.scatter(r.start[:, 0], r.start[:, 1], marker="circle", size=7, fill_color="white",
                  line_color="black", legend_label="start")  # fmt: skip
    paths.scatter([r.target[0]], [r.target[1]], marker="star", size=14, color="black",
                  legend_label="target")  # fmt: skip
    paths.legend.label_text_font_size = "8pt"
    paths.xaxis.axis_label, paths.yaxis.axis_label = "x", "y"
    slider = Slider(start=0, end=T, value=T, step=1, title="step t", width=330, name=f"{lb}:slider")
    heads = ColumnDataSource(dict(empty), name=f"{lb}:headings")
    hfig = figure(width=430, height=220, title="headings", x_axis_label="t",
                  y_axis_label="heading (rad)", tools="pan,wheel_zoom,reset,save")  # fmt: skip
    hfig.multi_line("xs", "ys", source=heads, color="color")
    span = Span(location=T, dimension="height", line_color="grey", line_dash="dotted")
    hfig.add_layout(span)
    weights = ColumnDataSource({"x": [], "y": [], "value": [], "text": []}, name=f"{lb}:weights")
    wfig = figure(width=430, height=60 + 45 * (m - 1), title="weights (rows: followers)",
                  x_range=(-0.5, m - 0.5), y_range=(m - 1.5, -0.5), tools="save",
                  x_axis_label="agent (last: leader)", y_axis_label="follower")  # fmt: skip
    cmap = LinearColorMapper(palette="Blues256", low=1.0, high=0.0)
    wfig.rect(
        "x", "y", 1, 1, source=weights, fill_color=transform("value", cmap), line_color="white"
    )
    wfig.xaxis.ticker = list(range(m))
    wfig.yaxis.ticker = list(range(m - 1))
    wfig.text("x", "y", text="text", source=weights, text_align="center",
              text_baseline="middle", text_font_size="8pt")  # fmt: skip
    extra = {"path": path, "trails": trails, "rovers": rovers, "cells": cells, "box": box,
             "heads": heads, "weights": weights, "span": span, "slider": slider,
             "colors": colors, "nagents": m, "nsteps": T, "cellsize": c, "bars": None,
             "ndesign": len(v.design_names)}  # fmt: skip
    return [paths, hfig, wfig], extra


def histogram_panels(v: ScenarioView):
    """A stressed scenario's histograms of the clicked point's trials (none otherwise)."""
    from bokeh.models import ColumnDataSource, Div, Span
    from bokeh.plotting import figure

    if v.robust is None:
        return [], {"hists": None, "marks": [], "histinfo": None, "nbins": 0}
    lb = v.label
    histinfo = Div(text="", width=420, name=f"{lb}:histinfo")
    titles = {"f1": "f1 over the trials", "f2": "f2 over the trials",
              "target_miss": "leader's target miss over the trials"}  # fmt: skip
    figs, sources, marks = [], [], []
    for k, m in enumerate(HIST_MEASURES):
        src = ColumnDataSource({"left": [], "right": [], "top": [], "bottom": []},
                               name=f"{lb}:hist{k}")  # fmt: skip
        fig = figure(width=430, height=150, title=titles[m], tools="save",
                     name=f"{lb}:histogram:{m}")  # fmt: skip
        fig.quad(left="left", right="right", top="top", bottom="bottom", source=src,
                 fill_color="#56B4E9", line_color="white")  # fmt: skip
        if m in ("f1", "f2"):  # the nominal value, moved to the clicked point's
            span = Span(location=0, dimension="height", line_color="black", line_dash="dashed")
            fig.add_layout(span)
            marks.append(span)
        figs.append(fig)
        sources.append(src)
    args = {"hists": sources, "marks": marks, "histinfo": histinfo, "nbins": HIST_BINS}
    return [histinfo, *figs], args


def generic_panels(v: ScenarioView):
    """A generic problem's point: its design variables as bars; and their args."""
    from bokeh.models import ColumnDataSource
    from bokeh.plotting import figure

    bars = ColumnDataSource({"x": [], "top": []}, name=f"{v.label}:bars")
    fig = figure(width=430, height=300, title="design variables", x_axis_label="variable",
                 tools="save", name=f"{v.label}:design")  # fmt: skip
    fig.vbar(x="x", top="top", width=0.8, source=bars)
    extra = {"bars": bars, "path": None, "slider": None, "nagents": 0, "nsteps": 0,
             "cellsize": 0.0, "colors": [], "ndesign": len(v.design_names)}  # fmt: skip
    return [fig], extra
