"""A stressed plan's files: ``stress.parquet`` (one row per trial), ``stress.json``, the figure."""

from __future__ import annotations

from pathlib import Path
from typing import Any

from .files import save_figure
from .tables import versions, write_json, write_parquet

__all__ = ["STRESS_FORMAT", "ROBUST_FORMAT", "save_stress", "save_robust"]

#: The ``format`` of a stress table's metadata.
STRESS_FORMAT = "pareto_rovers.stress/1"
#: The ``format`` of a robust front's tables.
ROBUST_FORMAT = "pareto_rovers.robust/1"


def save_stress(
    folder: str | Path, result, figure: Any = None, extra: dict | None = None
) -> list[Path]:
    """Write ``stress.parquet``, the figure ``stress.png`` and ``stress.json``, each atomically.

    ``stress.json`` is written last, so a folder whose ``stress.json`` is there holds every
    file it describes.

    Parameters
    ----------
    folder : str or pathlib.Path
        An existing, writable folder.
    result : pareto_rovers.analysis.stress.StressResult
        The stressed plan.
    figure : matplotlib.figure.Figure, optional
        Its figure.
    extra : dict, optional
        More fields for ``stress.json`` (the chosen point's provenance).

    Returns
    -------
    list of pathlib.Path
        ``stress.json`` first, then the table and the figure.
    """
    folder = Path(folder)
    summary = {**result.to_dict(), **(extra or {}), "versions": versions()}
    table = write_parquet(folder / "stress.parquet", result.data,
                          {"format": STRESS_FORMAT, **summary})  # fmt: skip
    files = [table]
    if figure is not None:
        files.append(save_figure(figure, folder / "stress.png"))
    return [write_json(folder / "stress.json", summary), *files]


def save_robust(folder: str | Path, front, provenance=None) -> list[Path]:
    """Write ``robust.parquet``, ``robust_trials.parquet`` and ``robust.json``, each atomically.

    Parameters
    ----------
    folder : str or pathlib.Path
        An existing, writable folder.
    front : pareto_rovers.analysis.robust.RobustFront
        The robust front.
    provenance : pandas.DataFrame, optional
        Columns to add to the points' table, one row per point (the method and run seed of
        each pooled-front point).

    Returns
    -------
    list of pathlib.Path
        ``robust.json`` first, then the two tables. ``robust.json`` is written last.
    """
    folder = Path(folder)
    summary = {**front.to_dict(), "versions": versions()}
    points = front.points
    if provenance is not None:
        points = points.join(provenance.reset_index(drop=True))
    meta = {"format": ROBUST_FORMAT, **summary}
    files = [
        write_parquet(folder / "robust.parquet", points, meta),
        write_parquet(folder / "robust_trials.parquet", front.trials_table, meta),
    ]
    return [write_json(folder / "robust.json", summary), *files]
