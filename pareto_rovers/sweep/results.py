"""Reading a finished sweep folder back, validated, for compare, plots and the report."""

from __future__ import annotations

import dataclasses
import tomllib
from pathlib import Path
from typing import Any

import numpy as np
import pandas as pd

from ..design import DesignLayout
from ..errors import InputError
from ..front import KEY_COLUMNS, Front
from ..scenario import Scenario, parse_scenario
from ..storage import read_parquet_with_meta, validate_front_table
from .runner import FRONTS_FORMAT, RUN_COLUMNS

__all__ = ["SweepData", "load_sweep"]


@dataclasses.dataclass(frozen=True, eq=False)
class SweepData:
    """A sweep's stored results.

    Attributes
    ----------
    path : pathlib.Path
        The folder.
    fronts : pandas.DataFrame
        Every task's front (``fronts.parquet``).
    tasks : dict
        Per-task provenance (task spec, options, payoff table, message, senses, ...).
    runs : pandas.DataFrame
        ``runs.parquet``.
    traces, trace_points : pandas.DataFrame
        Evolutionary traces (possibly empty).
    """

    path: Path
    fronts: pd.DataFrame
    tasks: dict[str, dict[str, Any]]
    runs: pd.DataFrame
    traces: pd.DataFrame
    trace_points: pd.DataFrame

    @property
    def scenarios(self) -> list[str]:
        """Scenario labels in plan order."""
        seen: list[str] = []
        for meta in self.tasks.values():
            name = meta["task"]["scenario"]
            if name not in seen:
                seen.append(name)
        return seen

    def task_ids(self, scenario: str) -> list[str]:
        """Tasks of one scenario, in plan order."""
        return [k for k, m in self.tasks.items() if m["task"]["scenario"] == scenario]

    def senses(self, scenario: str) -> tuple[str, str]:
        """Objective senses of a scenario's fronts."""
        return tuple(self.tasks[self.task_ids(scenario)[0]]["senses"])

    def is_rover(self, scenario: str) -> bool:
        """Whether a scenario is a rover mission (else a generic problem)."""
        return self.tasks[self.task_ids(scenario)[0]]["task"]["kind"] == "rover"

    def scenario(self, scenario: str) -> Scenario:
        """The rover Scenario stored with a scenario's tasks."""
        ref = self.tasks[self.task_ids(scenario)[0]]["task"]["ref"]
        return parse_scenario(tomllib.loads(ref), source=f"{self.path}/fronts.parquet")

    def front(self, task_id: str) -> Front:
        """One task's front with its own design columns."""
        meta = self.tasks[task_id]
        t = meta["task"]
        rows = self.fronts[
            (self.fronts["scenario"] == t["scenario"])
            & (self.fronts["method"] == t["method"])
            & (self.fronts["seed"] == t["seed"])
        ]
        # the scenario's own columns in its variable order (the table unions every scenario's)
        rows = rows[[*KEY_COLUMNS, *self.design_columns(t["scenario"], rows)]]
        return Front(data=rows.reset_index(drop=True), senses=tuple(meta["senses"]), meta=meta)

    def design_columns(self, scenario: str, rows: pd.DataFrame | None = None) -> list[str]:
        """A scenario's design column names in design-vector order."""
        if self.is_rover(scenario):
            return list(DesignLayout(self.scenario(scenario)).names)
        rows = self.fronts[self.fronts["scenario"] == scenario] if rows is None else rows
        present = [c for c in rows.columns if c.startswith("x_") and rows[c].notna().any()]
        return sorted(present, key=lambda c: int(c[2:]))

    def payoff(self, scenario: str) -> dict[str, Any] | None:
        """The payoff table stored by any SLSQP-based task of a scenario."""
        for task_id in self.task_ids(scenario):
            if "payoff" in self.tasks[task_id]:
                return self.tasks[task_id]["payoff"]
        return None

    def minimized(self, scenario: str, rows: pd.DataFrame) -> np.ndarray:
        """``(n, 2)`` minimized objectives of some rows of a scenario."""
        s = np.array([-1.0 if k == "max" else 1.0 for k in self.senses(scenario)])
        return rows[["f1", "f2"]].to_numpy(dtype=float) * s


def load_sweep(path: str | Path) -> SweepData:
    """Read a sweep folder written by ``pareto-rovers sweep``.

    Raises
    ------
    InputError
        Missing files, foreign or corrupt tables, naming the file and what is wrong.
    """
    path = Path(path)
    if not path.is_dir():
        raise InputError(str(path), None, "no such sweep folder")
    fronts_file = path / "fronts.parquet"
    if not fronts_file.exists():
        raise InputError(str(fronts_file), None, "missing: not a finished sweep folder")
    try:
        fronts, meta = read_parquet_with_meta(fronts_file)
        if meta.get("format") != FRONTS_FORMAT:
            raise ValueError(f"{fronts_file}: not a sweep's fronts table ({meta.get('format')!r})")
        validate_front_table(fronts, str(fronts_file))
        runs, _ = read_parquet_with_meta(path / "runs.parquet")
        if list(runs.columns) != RUN_COLUMNS:
            raise ValueError(f"{path / 'runs.parquet'}: unexpected columns {list(runs.columns)}")
        traces, _ = read_parquet_with_meta(path / "traces.parquet")
        points, _ = read_parquet_with_meta(path / "trace_points.parquet")
    except ValueError as e:
        raise InputError(str(path), None, str(e)) from None
    return SweepData(
        path=path, fronts=fronts, tasks=meta["tasks"], runs=runs, traces=traces,
        trace_points=points,
    )  # fmt: skip
