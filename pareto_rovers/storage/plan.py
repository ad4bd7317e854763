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
    """Write ``plan.json`` and ``rover_<agent>.csv`` for every rover, each atomically.

    Parameters
    ----------
    folder : str or pathlib.Path
        An existing, writable folder.
    plan : pareto_rovers.plan.Plan
        The plan.

    Returns
    -------
    list of pathlib.Path
        plan.json first, then the rovers' files in agent order.
    """
    folder = Path(folder)
    record = {**plan.to_dict(), "versions": versions()}
    record["rover_files"] = [rover_file(a) for a in range(plan.scenario.n_agents)]
    written = [write_json(folder / "plan.json", record)]
    for a in range(plan.scenario.n_agents):
        written.append(atomic_write_text(folder / rover_file(a), csv_text(plan.rover_table(a))))
    return written
