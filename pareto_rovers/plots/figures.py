"""Rendering the figures of a stored sweep to files (the I/O side of :mod:`.plots`)."""

from __future__ import annotations

from collections.abc import Mapping, Sequence
from pathlib import Path

from ..analysis.selection import Chosen
from ..storage import save_figure
from ..storage.sweep_results import SweepData
from .convergence import convergence_data, plot_convergence
from .formats import FORMATS
from .fronts import front_overlay_data, plot_front_overlay
from .headings import heading_data, plot_headings
from .operators import operator_data, plot_operators
from .paths import path_data, plot_paths
from .style import DPI
from .weights import plot_weights, weights_data

__all__ = ["FIGURE_KINDS", "FORMATS", "render_figures"]

FIGURE_KINDS = ("paths", "headings", "fronts", "convergence", "weights", "operators")


def render_figures(
    data: SweepData,
    out: Path,
    chosen: Mapping[str, Chosen | None],
    *,
    formats: Sequence[str] = ("png",),
    kinds: Sequence[str] = FIGURE_KINDS,
) -> dict[str, list[Path]]:
    """Write the figures of the scenarios in ``chosen``; returns the files per scenario.

    Parameters
    ----------
    data : SweepData
        The stored sweep.
    out : pathlib.Path
        Folder of the figures, named ``<kind>_<scenario>.<format>``.
    chosen : mapping
        Per scenario to draw, its chosen solution
        (:func:`~pareto_rovers.analysis.selection.choose_points`), or ``None``.
    formats : sequence of str
        Any of :data:`FORMATS`.
    kinds : sequence of str
        Which of :data:`FIGURE_KINDS` to draw (where they apply).

    Notes
    -----
    Rover scenarios with a chosen solution get paths, headings and weights; every scenario
    gets its fronts (the chosen point marked) and, when evolutionary runs are stored, the
    convergence figure; a scenario with a hybrid run, its operators figure.
    """
    written: dict[str, list[Path]] = {}
    for scenario, pick in chosen.items():
        figs = {}
        if pick is not None and data.is_rover(scenario):
            sc = data.scenario(scenario)
            figs["paths"] = lambda sc=sc, p=pick: plot_paths(
                path_data(sc, p.x, f"{p.method} seed {p.seed}: {p.how}")
            )
            figs["headings"] = lambda sc=sc, p=pick: plot_headings(heading_data(sc, p.x))
            figs["weights"] = lambda sc=sc, p=pick: plot_weights(weights_data(sc, p.x))
        figs["fronts"] = lambda s=scenario, p=pick: plot_front_overlay(
            front_overlay_data(data, s, chosen=p)
        )
        figs["convergence"] = lambda s=scenario: plot_convergence(convergence_data(data, s))
        ops = operator_data(data, scenario)
        if ops is not None:
            figs["operators"] = lambda d=ops: plot_operators(d)
        files = []
        for kind in FIGURE_KINDS:
            if kind in figs and kind in kinds:
                fig = figs[kind]()
                files += [
                    save_figure(fig, out / f"{kind}_{scenario}.{fmt}", DPI) for fmt in formats
                ]
        written[scenario] = files
    return written
