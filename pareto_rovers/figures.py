"""Rendering every figure of a stored sweep to files (the I/O side of :mod:`.plots`)."""

from __future__ import annotations

from collections.abc import Sequence
from pathlib import Path

from .plots.convergence import convergence_data, plot_convergence
from .plots.fronts import front_overlay_data, plot_front_overlay
from .plots.headings import heading_data, plot_headings
from .plots.paths import path_data, plot_paths
from .plots.style import DPI
from .plots.weights import plot_weights, weights_data
from .selection import choose_point, pooled_front
from .solvers.evolutionary import ALGORITHMS
from .storage import save_figure
from .sweep.results import SweepData

__all__ = ["FIGURE_KINDS", "FORMATS", "render_figures"]

FIGURE_KINDS = ("paths", "headings", "fronts", "convergence", "weights")
FORMATS = ("png", "pdf", "svg")


def render_figures(
    data: SweepData,
    out: Path,
    *,
    formats: Sequence[str] = ("png",),
    scenarios: Sequence[str] | None = None,
    point: int | None = None,
) -> dict[str, list[Path]]:
    """Write every figure of every (chosen) scenario; returns the files per scenario.

    Rover scenarios get paths, headings, fronts, convergence (when evolutionary runs are
    stored) and weights; generic problems, and rover scenarios without any feasible stored
    point, get fronts and convergence. Files are named ``<kind>_<scenario>.<format>``.
    """
    written: dict[str, list[Path]] = {}
    for scenario in scenarios or data.scenarios:
        figs = {}
        chosen = None
        if data.is_rover(scenario) and len(pooled_front(data, scenario)):
            sc = data.scenario(scenario)
            chosen = choose_point(data, scenario, point)
            caption = f"{chosen.method} seed {chosen.seed}: {chosen.how}"
            figs["paths"] = plot_paths(path_data(sc, chosen.x, caption))
            figs["headings"] = plot_headings(heading_data(sc, chosen.x))
            figs["weights"] = plot_weights(weights_data(sc, chosen.x))
        label = "chosen solution" if chosen is None else f"chosen ({chosen.method})"
        figs["fronts"] = plot_front_overlay(
            front_overlay_data(
                data, scenario, chosen=None if chosen is None else (chosen.f1, chosen.f2),
                chosen_label=label,
            )
        )  # fmt: skip
        methods = {data.tasks[t]["task"]["method"] for t in data.task_ids(scenario)}
        if methods & {*ALGORITHMS, "hybrid"}:
            figs["convergence"] = plot_convergence(convergence_data(data, scenario))
        files = []
        for kind in FIGURE_KINDS:
            if kind in figs:
                for fmt in formats:
                    files.append(save_figure(figs[kind], out / f"{kind}_{scenario}.{fmt}", DPI))
        written[scenario] = files
    return written
