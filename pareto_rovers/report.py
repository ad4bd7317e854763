"""``report.html``: one static page about a stored sweep, for sending to a colleague.

It needs no server and no network: figures are referenced by paths relative to the sweep
folder, tables are inline HTML. Built only from stored results.
"""

from __future__ import annotations

import html
from pathlib import Path

import numpy as np
import pandas as pd

from .compare import Comparison
from .design import DesignLayout
from .paper import PAPER_RUNS, PAPER_WEIGHTS
from .selection import choose_point, pooled_front
from .sweep.results import SweepData

__all__ = ["build_report"]

_CSS = """
body { font-family: system-ui, -apple-system, "Segoe UI", sans-serif; margin: 2rem auto;
       max-width: 1100px; color: #222; line-height: 1.45; padding: 0 1rem; }
h1 { font-size: 1.6rem; } h2 { margin-top: 2.2rem; border-bottom: 1px solid #ccc; }
h3 { margin-top: 1.4rem; }
table { border-collapse: collapse; margin: 0.6rem 0; font-size: 0.85rem; }
th, td { border: 1px solid #ccc; padding: 0.25rem 0.5rem; text-align: right; }
th { background: #f2f2f2; text-align: center; } td:first-child { text-align: left; }
figure { display: inline-block; margin: 0.5rem 1rem 0.5rem 0; vertical-align: top; }
figure img { max-width: 100%; border: 1px solid #eee; }
figcaption { font-size: 0.8rem; color: #555; max-width: 640px; }
pre { background: #f7f7f7; padding: 0.6rem; font-size: 0.8rem; overflow-x: auto; }
.pair { display: flex; gap: 2rem; flex-wrap: wrap; } .note { color: #555; font-size: 0.85rem; }
"""


def build_report(
    data: SweepData, cmp: Comparison, figures: dict[str, list[Path]], versions: dict
) -> str:
    """The HTML text of the report.

    Parameters
    ----------
    data : SweepData
        The stored sweep.
    cmp : Comparison
        Its indicators (``compare_sweep``).
    figures : dict
        Per scenario, the figure files (inside ``data.path``) to show.
    versions : dict
        Package versions to print.
    """
    e = html.escape
    parts = [
        "<!DOCTYPE html><html lang='en'><head><meta charset='utf-8'>",
        f"<title>pareto_rovers report: {e(data.path.name)}</title><style>{_CSS}</style>",
        "</head><body>",
        f"<h1>pareto_rovers report: {e(data.path.name)}</h1>",
        f"<p class='note'>{len(data.runs)} tasks over {len(data.scenarios)} problem(s). "
        "Versions: " + ", ".join(f"{e(k)} {e(v)}" for k, v in versions.items()) + ".</p>",
        "<h2>Runs</h2>",
        _table(
            data.runs[
                [
                    "scenario",
                    "method",
                    "seed",
                    "status",
                    "n_points",
                    "evaluations",
                    "seconds",
                    "message",
                ]
            ],
            floats="{:.1f}",
        ),  # fmt: skip
        "<h2>Comparison</h2>",
        "<p class='note'>Hypervolume on objectives normalized by each scenario's union ideal and "
        "nadir, reference point 1.1 per axis (pymoo HV); HV ratio: over the union's "
        "non-dominated set; IGD+ against that set; Schott's spacing. Means and spread over "
        "seeds.</p>",
    ]
    for scenario in data.scenarios:
        parts.append(f"<h3>{e(scenario)}</h3>")
        b = cmp.bounds.get(scenario)
        if b:
            parts.append(
                f"<p class='note'>Union ideal (f1, f2) = ({b['ideal'][0]:.6g}, "
                f"{b['ideal'][1]:.6g}), nadir = ({b['nadir'][0]:.6g}, {b['nadir'][1]:.6g}); "
                f"reference front {b['reference_points']} points, HV {b['reference_hv']:.4f}.</p>"
            )
        summary = cmp.summary[cmp.summary["scenario"] == scenario].drop(columns="scenario")
        parts.append(_table(summary, floats="{:.4f}"))
        cov = cmp.coverage[cmp.coverage["scenario"] == scenario]
        if len(cov):
            matrix = cov.pivot(index="a", columns="b", values="coverage")
            order = list(dict.fromkeys(cov["a"]))
            matrix = matrix.reindex(index=order, columns=order)
            matrix.index.name = "C(row, column)"
            matrix.columns.name = None
            parts.append("<p class='note'>Coverage: fraction of the column method's pooled "
                         "front weakly dominated by the row method's.</p>")  # fmt: skip
            parts.append(_table(matrix.reset_index(), floats="{:.2f}"))
    parts.append("<h2>Payoff tables</h2>")
    rows = []
    for scenario in data.scenarios:
        p = data.payoff(scenario)
        if p:
            rows.append({"scenario": scenario, "f1* (ideal)": p["ideal"][0],
                         "f2* (ideal)": p["ideal"][1], "f1 at f2*": p["nadir"][0],
                         "f2 at f1*": p["nadir"][1]})  # fmt: skip
    parts.append(_table(pd.DataFrame(rows), floats="{:.6g}") if rows else
                 "<p>No SLSQP-based method stored a payoff table.</p>")  # fmt: skip
    parts.append(_weights_section(data))
    parts.append("<h2>Figures</h2>")
    for scenario, files in figures.items():
        parts.append(f"<h3>{e(scenario)}</h3>")
        for f in files:
            rel = f.relative_to(data.path).as_posix()
            parts.append(f"<figure><img src='{e(rel)}' alt='{e(f.stem)}'>"
                         f"<figcaption>{e(f.stem)}</figcaption></figure>")  # fmt: skip
    parts.append("<h2>Settings</h2>")
    for scenario in data.scenarios:
        task = data.tasks[data.task_ids(scenario)[0]]["task"]
        parts.append(f"<h3>{e(scenario)} ({e(task['kind'])})</h3><pre>{e(task['ref'])}</pre>")
    methods: dict[str, dict] = {}
    for meta in data.tasks.values():
        t = meta["task"]
        methods.setdefault(t["method"], {**t["options"], **t.get("stage_options", {})})
    parts.append("<h3>Methods</h3>")
    parts.append(_table(pd.DataFrame(
        [{"method": m, "options": ", ".join(f"{k} = {v}" for k, v in o.items()) or "defaults"}
         for m, o in methods.items()]
    )))  # fmt: skip
    parts.append("</body></html>")
    return "\n".join(parts) + "\n"


def _weights_section(data: SweepData) -> str:
    e = html.escape
    out = ["<h2>Simulations I-III: weight matrices beside the paper's</h2>",
           f"<p class='note'>Ours: the chosen solution of each scenario (see its caption). "
           f"The paper reports {e(PAPER_RUNS)} per run; its agents are numbered from 1, "
           f"ours from 0 (agent 3 is the leader).</p>"]  # fmt: skip
    shown = 0
    for scenario in data.scenarios:
        if scenario not in PAPER_WEIGHTS or not data.is_rover(scenario):
            continue
        if not len(pooled_front(data, scenario)):
            out.append(f"<h3>{e(scenario)}</h3><p>No feasible point stored.</p>")
            continue
        chosen = choose_point(data, scenario)
        W = DesignLayout(data.scenario(scenario)).weights(chosen.x)[0]
        if W.shape != PAPER_WEIGHTS[scenario].shape:
            out.append(f"<h3>{e(scenario)}</h3><p>Not the paper's 4-agent layout; "
                       "nothing to compare.</p>")  # fmt: skip
            continue
        cols = [f"agent {j}" for j in range(W.shape[1])]
        ours = pd.DataFrame(W, columns=cols).rename_axis("follower").reset_index()
        paper = pd.DataFrame(PAPER_WEIGHTS[scenario], columns=cols)
        paper = paper.rename_axis("follower").reset_index()
        out.append(f"<h3>{e(scenario)}</h3><p class='note'>{e(chosen.method)} seed "
                   f"{chosen.seed}: {e(chosen.how)}; f1 = {chosen.f1:.6g}, "
                   f"f2 = {chosen.f2:.4g}.</p>")  # fmt: skip
        out.append(f"<div class='pair'><div><b>ours</b>{_table(ours, floats='{:.4f}')}</div>"
                   f"<div><b>paper</b>{_table(paper, floats='{:.4f}')}</div></div>")  # fmt: skip
        shown += 1
    if not shown:
        out.append("<p>No scenario named sim1, sim2 or sim3 in this sweep.</p>")
    return "\n".join(out)


def _table(df: pd.DataFrame, floats: str = "{:.4g}") -> str:
    def fmt(v):
        if isinstance(v, float | np.floating):
            return "n/a" if np.isnan(v) else floats.format(v)
        return v

    shown = df.copy()
    for c in shown.columns:
        shown[c] = shown[c].map(fmt)
    return shown.to_html(index=False, escape=True, border=0)
