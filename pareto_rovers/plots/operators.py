"""The hybrid's operators: which one built which part of the front, and what each spent.

From a stored hybrid run: its front, each point coloured by what brought it to the archive
(``meta["sources"]``: a loop operator or an SLSQP front it started from),
and its trace (one row per loop step, with the operator), the share of the loop's
evaluations each operator had spent by each moment of the run.
"""

from __future__ import annotations

from typing import NamedTuple

import numpy as np

from ..palette import OKABE_ITO
from ..storage.sweep_results import SweepData
from .style import COLUMN_WIDTH, legend, new_figure, styled

__all__ = ["OperatorData", "operator_data", "plot_operators", "SOURCE_STYLES"]

#: Colour and marker of each source of a hybrid front point.
SOURCE_STYLES: dict[str, tuple[str, str]] = {
    "weighted-sum": (OKABE_ITO["blue"], "o"),
    "epsilon-constraint": (OKABE_ITO["orange"], "s"),
    "reach": (OKABE_ITO["vermillion"], ">"),
    "settle": (OKABE_ITO["purple"], "<"),
    "gap": (OKABE_ITO["yellow"], "D"),
    "nsga2": (OKABE_ITO["green"], "^"),
    "focus": (OKABE_ITO["sky"], "v"),
    "push": (OKABE_ITO["grey"], "X"),
}


class OperatorData(NamedTuple):
    """One hybrid run: its front by source, and its steps."""

    scenario: str
    seed: int
    f1: np.ndarray
    f2: np.ndarray
    sources: np.ndarray
    operators: np.ndarray  # per step
    evaluations: np.ndarray  # per step, at its end
    labels: tuple[str, str]
    start: int  # evaluations spent when the loop began (its SLSQP stages')


def operator_data(data: SweepData, scenario: str) -> OperatorData | None:
    """The scenario's hybrid run of the smallest seed (``None`` without one with a loop)."""
    tasks = [t for t in data.task_ids(scenario, "hybrid") if "loop" in data.tasks[t]]
    if not tasks:
        return None
    t = min(tasks, key=data.seed)
    front = data.front(t)
    meta = data.tasks[t]
    steps = data.traces[data.traces["task_id"] == t]
    return OperatorData(
        scenario,
        data.seed(t),
        front.data["f1"].to_numpy(),
        front.data["f2"].to_numpy(),
        np.asarray(meta.get("sources", [""] * len(front)), object),
        steps["operator"].to_numpy(object),
        steps["evaluations"].to_numpy(),
        data.objective_names(scenario),
        int(meta.get("stages", {}).get("slsqp_evaluations", 0)),
    )


@styled
def plot_operators(d: OperatorData):
    """The front by source (top) and each operator's share of the evaluations (bottom).

    Returns
    -------
    matplotlib.figure.Figure
    """
    fig, (top, bottom) = new_figure(width=COLUMN_WIDTH, height=4.8, nrows=2)
    for source, (color, marker) in SOURCE_STYLES.items():
        on = d.sources == source
        if on.any():
            label = f"{source} ({on.sum()})"
            top.scatter(d.f1[on], d.f2[on], s=9, color=color, marker=marker,
                        edgecolors="black", linewidths=0.2, label=label)  # fmt: skip
    top.set_xlabel(d.labels[0])
    top.set_ylabel(d.labels[1])
    top.set_title(f"{d.scenario}, hybrid seed {d.seed}: what brought each point")
    if len(d.evaluations):
        cost = np.diff(np.concatenate([[d.start], d.evaluations]))
        total = np.maximum(np.cumsum(cost), 1)
        for op in dict.fromkeys(d.operators):
            color, marker = SOURCE_STYLES.get(op, (OKABE_ITO["grey"], "o"))
            share = np.cumsum(np.where(d.operators == op, cost, 0)) / total
            bottom.plot(d.evaluations - d.start, share, color=color, label=op)
        bottom.set_ylim(0, 1)
        bottom.legend(loc="upper right", ncol=3, fontsize=6)
    bottom.set_xlabel("evaluations since the loop began")
    bottom.set_ylabel("share of the loop's evaluations")
    legend(fig, top, True, ncol=3)
    return fig
