"""``report.html``: one static page about a stored sweep, for sending to a colleague.

It needs no server and no network: figures are referenced by paths relative to the page's
folder (the sweep folder unless ``report --out`` says otherwise), tables are inline HTML.
Built only from stored results; every task is listed with its status, and failed tasks with
their messages.
"""

from __future__ import annotations

import html
import os
from collections.abc import Mapping
from pathlib import Path

import numpy as np
import pandas as pd

from ..analysis.compare import Comparison
from ..analysis.selection import Chosen
from ..model.design import DesignLayout
from ..model.paper import PAPER_RUNS, PAPER_WEIGHTS
from ..storage.sweep_results import SweepData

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
.failed { color: #a00; }
"""
_RUNS_SHOWN = [
    "scenario",
    "method",
    "seed",
    "status",
    "n_points",
    "evaluations",
    "seconds",
    "message",
]
_e = html.escape


def _runs_shown(data: SweepData) -> pd.DataFrame:
    """The runs table, each run's seconds with its stages included (as compare counts them)."""
    shown = data.runs[_RUNS_SHOWN].copy()
    shown["seconds"] = [data.seconds(t) for t in data.runs["task_id"]]
    return shown


def build_report(
    data: SweepData,
    cmp: Comparison,
    chosen: Mapping[str, Chosen | None],
    figures: Mapping[str, list[Path]],
    versions: Mapping[str, str],
    folder: Path | None = None,
) -> str:
    """The HTML text of the report.

    Parameters
    ----------
    data : SweepData
        The stored sweep.
    cmp : Comparison
        Its indicators (``compare_sweep``).
    chosen : mapping
        Per scenario, the chosen solution (``selection.choose_points``) or ``None``.
    figures : mapping
        Per scenario, the figure files to show.
    versions : mapping
        Package versions to print.
    folder : Path, optional
        The folder the page is written to, which the figures' paths are relative to
        (default: the sweep's folder).
    """
    failed = int((data.runs["status"] == "failed").sum())
    parts = [
        "<!DOCTYPE html><html lang='en'><head><meta charset='utf-8'>",
        f"<title>pareto_rovers report: {_e(data.path.name)}</title><style>{_CSS}</style>",
        "</head><body>",
        f"<h1>pareto_rovers report: {_e(data.path.name)}</h1>",
        f"<p class='note'>{len(data.runs)} tasks over {len(data.scenarios)} problem(s)"
        + (f", <span class='failed'>{failed} failed</span>" if failed else "")
        + ". Versions: "
        + ", ".join(f"{_e(k)} {_e(v)}" for k, v in versions.items())
        + ".</p>",
        "<h2>Runs</h2>",
        _table(_runs_shown(data), floats="{:.1f}"),
        _comparison_section(data, cmp),
        _payoff_section(data),
        _weights_section(data, chosen),
        _figures_section(figures, data.path if folder is None else folder),
        _settings_section(data),
        "</body></html>",
    ]
    return "\n".join(parts) + "\n"


def _comparison_section(data: SweepData, cmp: Comparison) -> str:
    out = [
        "<h2>Comparison</h2>",
        "<p class='note'>Hypervolume on objectives normalized by each scenario's union ideal "
        "and nadir, reference point 1.1 per axis (pymoo HV); HV ratio: over the union's "
        "non-dominated set; IGD+ against that set; Schott's spacing. Means and spread over "
        "the seeds whose task ran (<code>seeds</code> of <code>tasks</code>).</p>",
    ]
    for scenario in data.scenarios:
        out.append(f"<h3>{_e(scenario)}</h3>")
        b = cmp.bounds.get(scenario)
        if b:
            out.append(
                f"<p class='note'>Union ideal (f1, f2) = ({b['ideal'][0]:.6g}, "
                f"{b['ideal'][1]:.6g}), nadir = ({b['nadir'][0]:.6g}, {b['nadir'][1]:.6g}); "
                f"reference front {b['reference_points']} points, HV {b['reference_hv']:.4f}.</p>"
            )
        else:
            out.append("<p class='failed'>No stored feasible point for this scenario.</p>")
        summary = cmp.summary[cmp.summary["scenario"] == scenario].drop(columns="scenario")
        out.append(_table(summary, floats="{:.4f}"))
        failures = cmp.failures(scenario)
        if len(failures):
            items = "".join(
                f"<li>{_e(r.method)}, seed {r.seed}: {_e(str(r.message))}</li>"
                for r in failures.itertuples()
            )
            out.append(
                f"<p class='failed'>Failed tasks, left out of the means:</p><ul>{items}</ul>"
            )
        cov = cmp.coverage[cmp.coverage["scenario"] == scenario]
        if len(cov):
            order = list(dict.fromkeys(cov["a"]))
            matrix = cov.pivot(index="a", columns="b", values="coverage")
            matrix = matrix.reindex(index=order, columns=order)
            matrix.index.name = "C(row, column)"
            matrix.columns.name = None
            out.append(
                "<p class='note'>Coverage: fraction of the column method's pooled front "
                "weakly dominated by the row method's.</p>"
            )
            out.append(_table(matrix.reset_index(), floats="{:.2f}"))
    return "\n".join(out)


def _payoff_section(data: SweepData) -> str:
    rows = []
    for scenario in data.scenarios:
        p = data.scenario_payoff(scenario)
        if p:
            rows.append(
                {
                    "scenario": scenario,
                    "f1* (ideal)": p["ideal"][0],
                    "f2* (ideal)": p["ideal"][1],
                    "f1 at f2*": p["nadir"][0],
                    "f2 at f1*": p["nadir"][1],
                }
            )
    if not rows:
        return "<h2>Payoff tables</h2>\n<p>No SLSQP-based method stored a payoff table.</p>"
    return "<h2>Payoff tables</h2>\n" + _table(pd.DataFrame(rows), floats="{:.6g}")


def _weights_section(data: SweepData, chosen: Mapping[str, Chosen | None]) -> str:
    out = [
        "<h2>Simulations I-III: weight matrices beside the paper's</h2>",
        f"<p class='note'>Ours: the chosen solution of each scenario (see its caption). "
        f"The paper reports {_e(PAPER_RUNS)} per run; its agents are numbered from 1, "
        f"ours from 0 (agent 3 is the leader).</p>",
    ]
    shown = 0
    for scenario in data.scenarios:
        if scenario not in PAPER_WEIGHTS or not data.is_rover(scenario):
            continue
        pick = chosen.get(scenario)
        if pick is None:
            out.append(f"<h3>{_e(scenario)}</h3><p>No feasible point stored.</p>")
            continue
        W = DesignLayout(data.scenario(scenario)).weights(pick.x)[0]
        if W.shape != PAPER_WEIGHTS[scenario].shape:
            out.append(
                f"<h3>{_e(scenario)}</h3><p>Not the paper's 4-agent layout; nothing to compare.</p>"
            )
            continue
        cols = [f"agent {j}" for j in range(W.shape[1])]
        ours = pd.DataFrame(W, columns=cols).rename_axis("follower").reset_index()
        paper = pd.DataFrame(PAPER_WEIGHTS[scenario], columns=cols)
        paper = paper.rename_axis("follower").reset_index()
        out.append(
            f"<h3>{_e(scenario)}</h3><p class='note'>{_e(pick.method)} seed {pick.seed}: "
            f"{_e(pick.how)}; f1 = {pick.f1:.6g}, f2 = {pick.f2:.4g}.</p>"
        )
        out.append(
            f"<div class='pair'><div><b>ours</b>{_table(ours, floats='{:.4f}')}</div>"
            f"<div><b>paper</b>{_table(paper, floats='{:.4f}')}</div></div>"
        )
        shown += 1
    if not shown:
        out.append("<p>No scenario named sim1, sim2 or sim3 in this sweep.</p>")
    return "\n".join(out)


def _figures_section(figures: Mapping[str, list[Path]], folder: Path) -> str:
    out = ["<h2>Figures</h2>"]
    for scenario, files in figures.items():
        out.append(f"<h3>{_e(scenario)}</h3>")
        for f in files:
            rel = Path(os.path.relpath(f, folder)).as_posix()
            out.append(
                f"<figure><img src='{_e(rel)}' alt='{_e(f.stem)}'>"
                f"<figcaption>{_e(f.stem)}</figcaption></figure>"
            )
    return "\n".join(out)


def _settings_section(data: SweepData) -> str:
    out = ["<h2>Settings</h2>"]
    for scenario in data.scenarios:
        task = data.tasks[data.task_ids(scenario)[0]]["task"]
        out.append(f"<h3>{_e(scenario)} ({_e(task['kind'])})</h3><pre>{_e(task['ref'])}</pre>")
    by_method: dict[str, dict] = {}
    for meta in data.tasks.values():
        t = meta["task"]
        # what ran: the options the method resolved (defaults filled in), as its front
        # records them; a failed task has none, and shows its options as written
        written = {**t["options"], **t.get("stage_options", {})}
        resolved = meta.get("options")
        options = resolved if isinstance(resolved, dict) else written
        payoff = meta.get("payoff") if isinstance(meta.get("payoff"), dict) else {}
        starts = payoff.get("starts")
        by_method.setdefault(t["method"], {
            "method": t["method"],
            "options": _options_text(options) or "defaults",
            "payoff table": "" if starts is None else f"starts = {starts}",
        })  # fmt: skip
    out += ["<h3>Methods</h3>", _table(pd.DataFrame(list(by_method.values())))]
    return "\n".join(out)


def _options_text(options: dict) -> str:
    """``k = v, ...``; a stage's own options (the hybrid's) in parentheses."""
    return ", ".join(
        f"{k} = ({_options_text(v) or 'defaults'})" if isinstance(v, dict) else f"{k} = {v}"
        for k, v in options.items()
    )


def _table(df: pd.DataFrame, floats: str = "{:.4g}") -> str:
    def fmt(v):
        if isinstance(v, float | np.floating):
            return "n/a" if np.isnan(v) else floats.format(v)
        return v

    shown = df.copy()
    for c in shown.columns:
        shown[c] = shown[c].map(fmt)
    return shown.to_html(index=False, escape=True, border=0)
