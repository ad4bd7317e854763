"""The explorer page: one self-contained Bokeh HTML file for a stored sweep.

Per scenario (one tab each): the front (every stored point, coloured and marked per method as
in the matplotlib figures, the pooled front, ideal, nadir and the decision-making picks), and
for a clicked point its rovers' paths (start, target, bounding box, visited cells, a time
slider and a play button), its headings against t and its weight matrix; a table of the
selected points with a CSV download. Everything the page draws is embedded (float32) when the
page is written; the page needs no server and no network (Bokeh's INLINE resources).
"""

from __future__ import annotations

import numpy as np

from .explorer_data import HIST_MEASURES, ScenarioView
from .explorer_panels import generic_panels, histogram_panels, rover_panels
from .style import bokeh_marker, method_style

__all__ = ["explorer_page", "PICK_STYLE"]

#: How the decision-making picks are drawn: marker, legend label.
PICK_STYLE = {
    "by": ("hex", "chosen (--by)"),
    "knee": ("square_pin", "knee"),
    "a1": ("circle_cross", "weighted-sum choice (a1)"),
    "ref": ("square_x", "reference-point choice"),
}

# the JavaScript that draws point i at step t (shared by every callback of a scenario)
_JS_DRAW = """
function draw(i, t) {
  const d = store.data, f = flat.data, m = nagents, T1 = nsteps + 1;
  if (i === null || i === undefined || i < 0) return;
  // elements a..b of a flat buffer, as a plain typed-array view (BokehJS's own array
  // classes do not take the offset of subarray/slice)
  const view = (A, a, b) => {
    const C = A instanceof Int32Array ? Int32Array : Float32Array;  // the two kinds sent
    return new C(A.buffer, A.byteOffset + a * C.BYTES_PER_ELEMENT, b - a);
  };
  const part = (k, n) => view(f[k][0], i * n, (i + 1) * n);  // point i's slice
  if (path) {
    const px = part("px", m * T1), py = part("py", m * T1), ph = part("ph", m * T1);
    const xs = [], ys = [], tx = [], ty = [], rx = [], ry = [], hs = [], ts = [];
    for (let a = 0; a < m; a++) {
      xs.push(Array.from(px.slice(a * T1, (a + 1) * T1)));
      ys.push(Array.from(py.slice(a * T1, (a + 1) * T1)));
      tx.push(xs[a].slice(0, t + 1)); ty.push(ys[a].slice(0, t + 1));
      rx.push(xs[a][t]); ry.push(ys[a][t]);
      hs.push(Array.from(ph.slice(a * T1, (a + 1) * T1)));
      ts.push(Array.from({length: T1}, (_, k) => k));
    }
    path.data = {xs: xs, ys: ys, color: colors};
    trails.data = {xs: tx, ys: ty, color: colors};
    rovers.data = {x: rx, y: ry, color: colors};
    heads.data = {xs: ts, ys: hs, color: colors};
    const c0 = f.coff[0][i], c1 = f.coff[0][i + 1], cs = cellsize;
    const cx = view(f.cx[0], c0, c1), cy = view(f.cy[0], c0, c1);
    cells.data = {x: Array.from(cx, v => (v + 0.5) * cs), y: Array.from(cy, v => (v + 0.5) * cs)};
    box.data = {left: [d.bx0[i]], right: [d.bx1[i]], bottom: [d.by0[i]], top: [d.by1[i]]};
    const w = part("w", (m - 1) * m), wx = [], wy = [], wv = [], wt = [];
    for (let r = 0; r < m - 1; r++) for (let c = 0; c < m; c++) {
      wx.push(c); wy.push(r); wv.push(w[r * m + c]); wt.push(w[r * m + c].toFixed(3));
    }
    weights.data = {x: wx, y: wy, value: wv, text: wt};
    span.location = t;
  } else {
    const v = part("design", ndesign);
    bars.data = {x: Array.from({length: v.length}, (_, k) => k), top: Array.from(v)};
  }
  if (hists) {  // a stressed sweep: the point's trial histograms (none off the pooled front)
    const stressed = d.kept_pct[i] === d.kept_pct[i];  // not NaN
    for (let k = 0; k < hists.length; k++) {
      const cnt = part("hc" + k, nbins), edg = part("he" + k, nbins + 1);
      const L = [], R = [], H = [];
      if (stressed) for (let b = 0; b < nbins; b++) {
        L.push(edg[b]); R.push(edg[b + 1]); H.push(cnt[b]);
      }
      hists[k].data = {left: L, right: R, top: H, bottom: L.map(() => 0)};
    }
    for (let k = 0; k < marks.length; k++) marks[k].location = [d.f1[i], d.f2[i]][k];
    histinfo.text = stressed
      ? "keeps every constraint in <b>" + d.kept_pct[i].toFixed(1) + "%</b> of its trials"
        + "; robust f1 " + d.f1_robust[i].toPrecision(6) + ", f2 " + d.f2_robust[i].toPrecision(6)
      : "not stressed (off the pooled front)";
  }
  info.text = "<b>point " + i + "</b>: " + d.method[i] + ", seed " + d.seed[i]
    + "<br>f1 = " + d.f1[i].toPrecision(6) + ", f2 = " + d.f2[i].toPrecision(6)
    + (path ? "<br>cells " + d.n_cells[i] + ", area " + d.area[i].toPrecision(6) : "");
  current.tags = [i];
}
"""

_JS_SELECT = (
    _JS_DRAW
    + """
const ids = [];
for (const s of sources) for (const k of s.selected.indices) ids.push(s.data.point[k]);
const t = {};
for (const c of columns) t[c] = ids.map(i => store.data[c][i]);
table.data = t;
if (ids.length) draw(ids[ids.length - 1], slider ? slider.value : 0);
"""
)

_JS_SLIDER = _JS_DRAW + "draw(current.tags.length ? current.tags[0] : -1, slider.value);"

_JS_PLAY = """
if (button.tags.length) {
  clearInterval(button.tags[0]); button.tags = []; button.label = "play"; return;
}
const id = setInterval(() => {
  slider.value = slider.value >= slider.end ? 0 : slider.value + 1;
}, 150);
button.tags = [id]; button.label = "pause";
"""

_JS_DOWNLOAD = """
const d = table.data, cols = columns;
const n = cols.length ? d[cols[0]].length : 0;
const lines = [cols.join(",")];
for (let r = 0; r < n; r++) lines.push(cols.map(c => String(d[c][r])).join(","));
const blob = new Blob([lines.join("\\n") + "\\n"], {type: "text/csv"});
const a = document.createElement("a");
a.href = URL.createObjectURL(blob); a.download = filename;
document.body.appendChild(a); a.click(); a.remove();
"""


def explorer_page(views: list[ScenarioView], title: str) -> str:
    """The whole page as HTML text (INLINE resources: no network needed to open it).

    Parameters
    ----------
    views : list of ScenarioView
        From :func:`~pareto_rovers.plots.explorer_data.explorer_data`.
    title : str
        The page title.
    """
    from bokeh.document import Document
    from bokeh.embed import file_html
    from bokeh.models import TabPanel, Tabs
    from bokeh.resources import INLINE

    doc = Document()
    panels = []
    for v in views:
        layout, on_ready = _scenario_layout(v)
        panels.append(TabPanel(child=layout, title=v.label))
        if on_ready is not None:
            doc.js_on_event("document_ready", on_ready)
    doc.add_root(Tabs(tabs=panels, name="scenarios"))
    return file_html(doc, INLINE, title)


def _store(v: ScenarioView):
    """What the page shows of each point: ``(store, flat)`` column data sources.

    ``store`` has one row per point (its scalars and design columns); ``flat`` one row
    holding every point's arrays end to end, one float32 (cells: int32) buffer per kind,
    point ``i``'s slice at ``i * size`` (cells: between ``coff[i]`` and ``coff[i + 1]``).
    One buffer per kind instead of one per point keeps a page of thousands of points quick
    to open (the browser decodes a handful of arrays, not tens of thousands).
    """
    from bokeh.models import ColumnDataSource

    d = {c: v.points[c].to_numpy() for c in v.points.columns}
    for k, name in enumerate(v.design_names):
        d[name] = v.designs[:, k]
    if v.rover is not None:
        r = v.rover
        for k, key in enumerate(("bx0", "bx1", "by0", "by1")):
            d[key] = r.bbox[:, k]
        cells = np.concatenate([np.zeros((0, 2)), *(c.reshape(-1, 2) for c in r.cells)])
        f32 = {
            "px": r.positions[..., 0],  # (n, m, T+1): agent-major per point
            "py": r.positions[..., 1],
            "ph": r.headings,
            "w": r.weights,
        }
        i32 = {
            "cx": cells[:, 0],
            "cy": cells[:, 1],
            "coff": np.cumsum([0] + [len(c) for c in r.cells]),
        }
    else:
        f32, i32 = {"design": v.designs}, {}
    if v.robust is not None:
        for k, m in enumerate(HIST_MEASURES):
            f32[f"hc{k}"] = v.robust.counts[m]
            f32[f"he{k}"] = v.robust.edges[m]
    # the page reads these as Float32Array / Int32Array views (the draw function's view())
    flat = {k: [np.ascontiguousarray(a, dtype=np.float32).reshape(-1)] for k, a in f32.items()}
    flat.update({k: [np.ascontiguousarray(a, dtype=np.int32).reshape(-1)] for k, a in i32.items()})
    return (
        ColumnDataSource(d, name=f"{v.label}:store"),
        ColumnDataSource(flat, name=f"{v.label}:flat"),
    )


def _scenario_layout(v: ScenarioView):
    """One scenario's tab: the front and the selection table, beside the chosen point's panels."""
    from bokeh.layouts import column, row
    from bokeh.models import Button, ColumnDataSource, CustomJS, Div

    lb = v.label
    store, flat = _store(v)
    front, sources = _front_figure(v)
    table, columns, grid, download = _selection_table(v)
    info = Div(text="click a point", width=420, name=f"{lb}:info")
    shown = v.picks.get("by", v.picks.get("a1", v.picks.get("knee", (0, ""))))
    first = shown[0] if len(v.points) else -1
    current = ColumnDataSource({"i": []}, name=f"{lb}:current", tags=[first])
    args = {"store": store, "flat": flat, "info": info, "current": current,
            "sources": sources, "table": table, "columns": columns}  # fmt: skip
    panels, extra = rover_panels(v) if v.rover is not None else generic_panels(v)
    args.update(extra)
    hist_panels, hist_args = histogram_panels(v)
    args.update(hist_args)
    select = CustomJS(args=args, code=_JS_SELECT)
    for src in sources:
        src.selected.js_on_change("indices", select)
    left = column(front, grid, download)
    if v.rover is not None and first >= 0:
        slider = args["slider"]
        slider.js_on_change("value", CustomJS(args=args, code=_JS_SLIDER))
        play = Button(label="play", width=80, name=f"{lb}:play")
        play.js_on_click(CustomJS(args={"button": play, "slider": slider}, code=_JS_PLAY))
        right = column(info, panels[0], row(slider, play), panels[1], panels[2], *hist_panels)
    else:
        right = column(info, *panels, *hist_panels)
    on_ready = None
    if len(v.points) and first >= 0:  # draw the first point once the page is loaded
        t = "slider.value" if v.rover is not None else "0"
        on_ready = CustomJS(args=args, code=_JS_DRAW + f"draw({first}, {t});")
    return row(left, right), on_ready


def _front_figure(v: ScenarioView):
    """The front: every point per method (hover, click, select), pooled front, picks."""
    from bokeh.models import ColumnDataSource, HoverTool
    from bokeh.plotting import figure

    lb = v.label
    front = figure(
        width=680,
        height=430,
        title=f"{lb}: front (click a point; box or lasso to select)",
        tools="tap,box_select,lasso_select,pan,wheel_zoom,reset,save",
        active_drag="box_select",
        x_axis_label=f"f1 ({v.objective_names[0]})" if v.objective_names[0] else "f1",
        y_axis_label=f"f2 ({v.objective_names[1]})" if v.objective_names[1] else "f2",
        name=f"{lb}:front",
    )
    sources, renderers = [], []
    for method in dict.fromkeys(v.points["method"]):
        rows = v.points[v.points["method"] == method]
        st = method_style(method)
        src = ColumnDataSource(
            {c: rows[c].to_numpy() for c in rows.columns}, name=f"{lb}:front:{method}"
        )
        r = front.scatter(
            "f1", "f2", source=src, marker=bokeh_marker(method), size=8, color=st["color"],
            fill_alpha=0.7, legend_label=st["label"], name=f"{lb}:points:{method}",
        )  # fmt: skip
        sources.append(src)
        renderers.append(r)
    tips = [("f1", "@f1{0.000}"), ("f2", "@f2{0.000}"), ("method", "@method"), ("seed", "@seed")]
    if v.rover is not None:
        tips.append(("cells", "@n_cells"))
    front.add_tools(HoverTool(renderers=renderers, tooltips=tips))
    if len(v.pooled):
        front.line(v.pooled[:, 0], v.pooled[:, 1], color="black", line_width=1,
                   legend_label="pooled front", name=f"{lb}:pooled")  # fmt: skip
        front.scatter([v.ideal[0]], [v.ideal[1]], marker="star", size=13, color="black",
                      fill_alpha=0.0, legend_label="ideal")  # fmt: skip
        front.scatter([v.nadir[0]], [v.nadir[1]], marker="x", size=13, color="black",
                      legend_label="nadir")  # fmt: skip
    if v.robust is not None and len(v.robust.front):
        rf = v.robust.front
        r = front.line(rf[:, 0], rf[:, 1], color="black", line_dash="dashed", line_width=1.5,
                       legend_label=v.robust.label, name=f"{lb}:robust")  # fmt: skip
        r.visible = False  # a toggle: click its legend entry
    for name, (i, _how) in v.picks.items():
        marker, label = PICK_STYLE[name]
        p = v.points.iloc[i]
        front.scatter([p["f1"]], [p["f2"]], marker=marker, size=18, line_color="black",
                      fill_alpha=0.0, line_width=2, legend_label=label,
                      name=f"{lb}:pick:{name}")  # fmt: skip
    if front.legend:  # a scenario without stored points has no legend
        front.legend.click_policy = "hide"
        front.legend.label_text_font_size = "8pt"
        front.add_layout(front.legend[0], "right")
    return front, sources


def _selection_table(v: ScenarioView):
    """The table a box or lasso selection fills, and its CSV download button."""
    from bokeh.models import Button, ColumnDataSource, CustomJS, DataTable, TableColumn

    lb = v.label
    columns = ["point", "method", "seed", "f1", "f2"]
    if v.robust is not None:
        columns += ["kept_pct"]
    if v.rover is not None:
        columns += ["n_cells", "area"]
    if v.robust is not None:
        columns += ["f1_robust", "f2_robust"]
    columns += [c for c in ("f1_nominal", "f2_nominal") if c in v.points]
    columns += list(v.design_names)
    table = ColumnDataSource({c: [] for c in columns}, name=f"{lb}:selection")
    titles = {"kept_pct": "keeps every constraint (% of trials)"}
    grid = DataTable(
        source=table,
        columns=[TableColumn(field=c, title=titles.get(c, c)) for c in columns[:7]],
        width=680, height=180, reorderable=False, name=f"{lb}:table",
    )  # fmt: skip
    download = Button(label="download CSV of the selection", name=f"{lb}:download")
    download.js_on_click(
        CustomJS(
            args={"table": table, "columns": columns, "filename": f"selection_{lb}.csv"},
            code=_JS_DOWNLOAD,
        )
    )
    return table, columns, grid, download
