"""Plan files of ``pareto-rovers export`` (and ``solve --out``): plan.json, one CSV per rover."""

from __future__ import annotations

from pathlib import Path

from .files import atomic_write_text
from .tables import csv_text, versions, write_json

__all__ = ["save_plan", "rover_file"]


def rover_file(agent: int) -> str:
    """File name of one rover's waypoints."""
    return f"rover_{agent}.csv"


def save_plan(folder: str | Path, plan) -> list[Path]:
    """Write ``rover_<agent>.csv`` for every rover, then ``plan.json``, each atomically.

    ``plan.json`` is written last, so it only ever lists files that are complete; rover files
    of an earlier plan with more rovers are removed.

    Parameters
    ----------
    folder : str or pathlib.Path
        An existing, writable folder.
    plan : pareto_rovers.export.plan.Plan
        The plan.

    Returns
    -------
    list of pathlib.Path
        plan.json first, then the rovers' files in agent order.
    """
    folder = Path(folder)
    record = {**plan.to_dict(), "versions": versions()}
    names = [rover_file(a) for a in range(plan.scenario.n_agents)]
    record["rover_files"] = names
    # the rovers' files first, plan.json last: a plan.json names only files that are there
    rovers = [
        atomic_write_text(folder / n, csv_text(plan.rover_table(a))) for a, n in enumerate(names)
    ]
    for old in folder.glob("rover_*.csv"):  # a previous plan with more rovers
        if old.name not in names:
            old.unlink()
    return [write_json(folder / "plan.json", record), *rovers]
