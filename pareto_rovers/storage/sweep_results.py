"""A finished sweep read back, validated, for compare, plots, selection and the report.

:func:`load_sweep` reads what :class:`~pareto_rovers.storage.sweep_folder.SweepFolder` wrote
and gives it as a :class:`SweepData`.
"""

from __future__ import annotations

import dataclasses
import functools
import tomllib
from pathlib import Path
from typing import Any

import numpy as np
import pandas as pd

from ..errors import InputError
from ..front import KEY_COLUMNS, Front
from ..model.design import DesignLayout
from ..model.scenario import Scenario, parse_scenario
from ..senses import Senses
from .sweep_folder import SweepFolder

__all__ = ["SweepData", "load_sweep", "RobustTables"]

#: A stressed scenario's robust front as stored: points, trials, summary.
RobustTables = tuple[pd.DataFrame, pd.DataFrame, dict[str, Any]]


@dataclasses.dataclass(frozen=True, eq=False)
class SweepData:
    """A sweep's stored results.

    Every task of the spec is here, failed ones included (with an empty front, their status
    and message).

    Attributes
    ----------
    path : pathlib.Path
        The folder.
    fronts : pandas.DataFrame
        Every task's front (``fronts.parquet``).
    tasks : dict
        Per-task provenance, in sweep order (task spec, senses, status, message, options,
        payoff table, ...).
    runs : pandas.DataFrame
        ``runs.parquet``.
    traces : pandas.DataFrame
        Evolutionary traces, one row per generation (possibly empty).
    progress : pandas.DataFrame
        Every task's front at fixed fractions of its run
        (:func:`~pareto_rovers.solvers.budget.Clock.progress`).
    robust : dict
        Per stressed scenario (``pareto-rovers stress --all``): ``(points, trials, summary)``,
        its robust front's points table, per-trial table and ``robust.json``'s fields.
    """

    path: Path
    fronts: pd.DataFrame
    tasks: dict[str, dict[str, Any]]
    runs: pd.DataFrame
    traces: pd.DataFrame
    progress: pd.DataFrame
    robust: dict[str, RobustTables] = dataclasses.field(default_factory=dict)

    @property
    def scenarios(self) -> list[str]:
        """Scenario labels in sweep order."""
        return list(dict.fromkeys(m["task"]["scenario"] for m in self.tasks.values()))

    def task_ids(self, scenario: str, method: str | None = None) -> list[str]:
        """Tasks of one scenario (and method), in sweep order."""
        return [
            k
            for k, m in self.tasks.items()
            if m["task"]["scenario"] == scenario and method in (None, m["task"]["method"])
        ]

    def stages_from(self, task_id: str) -> list[str]:
        """The tasks whose stored fronts a task started from (its stages), in stage order.

        Empty for a task that computed its stages itself or has none; the runner decides
        this by :func:`~pareto_rovers.sweep.spec.stage_tasks` and records it with the front.
        """
        return list(self.tasks[task_id].get("stages_from", []))

    @functools.cached_property
    def _run_seconds(self) -> pd.Series:
        """``runs.parquet``'s seconds by task id (read once)."""
        return self.runs.set_index("task_id")["seconds"]

    def seconds(self, task_id: str) -> float:
        """A run's wall time, its stages included.

        Its own seconds (a copy's are its source's), plus those of the stage tasks it started
        from (:meth:`stages_from`): what the run cost, whether its stages ran in it or before.
        Each stage task computed its own payoff table, so a hybrid that started from two of
        them counts that table's time twice, where one computing its stages pays for it once.
        """
        runs = self._run_seconds
        timed = self.tasks[task_id].get("reused_from", task_id)
        own = float(runs.get(timed if timed in runs.index else task_id, float("nan")))
        return own + sum(self.seconds(s) for s in self.stages_from(task_id) if s in runs.index)

    def methods(self, scenario: str) -> list[str]:
        """Methods of a scenario's tasks, in sweep order."""
        return list(dict.fromkeys(self.method(t) for t in self.task_ids(scenario)))

    def method(self, task_id: str) -> str:
        """A task's method."""
        return str(self.tasks[task_id]["task"]["method"])

    def seed(self, task_id: str) -> int:
        """A task's seed."""
        return int(self.tasks[task_id]["task"]["seed"])

    def status(self, task_id: str) -> str:
        """``"ok"``, ``"empty"`` or ``"failed"``."""
        return str(self.tasks[task_id]["status"])

    def message(self, task_id: str) -> str:
        """What the task's method said, or its error."""
        return str(self.tasks[task_id].get("message", ""))

    def senses(self, scenario: str) -> Senses:
        """Objective senses of a scenario's fronts."""
        return Senses.parse(self.tasks[self.task_ids(scenario)[0]]["senses"])

    def is_rover(self, scenario: str) -> bool:
        """Whether a scenario is a rover mission (else a generic problem)."""
        return self.tasks[self.task_ids(scenario)[0]]["task"]["kind"] == "rover"

    def objective_names(self, scenario: str) -> tuple[str, str]:
        """What f1 and f2 of a scenario's fronts are, for axis labels (a generic problem: "")."""
        if not self.is_rover(scenario):
            return "", ""
        robust = self.scenario(scenario).robust
        if robust is None:
            return "explored area", "consensus error"
        q1, q2 = robust.percents
        return f"explored area, {q1:g}% quantile", f"consensus error, {q2:g}% quantile"

    def scenario(self, scenario: str) -> Scenario:
        """The rover Scenario stored with a scenario's tasks."""
        ref = self.tasks[self.task_ids(scenario)[0]]["task"]["ref"]
        return parse_scenario(tomllib.loads(ref), source=f"{self.path}/fronts.parquet")

    def front(self, task_id: str) -> Front:
        """One task's front with its own design columns (empty for a failed task)."""
        meta = self.tasks[task_id]
        t = meta["task"]
        rows = self.fronts[
            (self.fronts["scenario"] == t["scenario"])
            & (self.fronts["method"] == t["method"])
            & (self.fronts["seed"] == t["seed"])
        ]
        # the scenario's own columns in its variable order (the table unions every scenario's)
        rows = rows.reindex(columns=[*KEY_COLUMNS, *self.design_columns(t["scenario"], rows)])
        return Front(data=rows.reset_index(drop=True), senses=meta["senses"], meta=meta)

    def design_columns(self, scenario: str, rows: pd.DataFrame | None = None) -> list[str]:
        """A scenario's design column names in design-vector order."""
        if self.is_rover(scenario):
            return list(DesignLayout(self.scenario(scenario)).names)
        rows = self.fronts[self.fronts["scenario"] == scenario] if rows is None else rows
        present = [c for c in rows.columns if c.startswith("x_") and rows[c].notna().any()]
        return sorted(present, key=lambda c: int(c[2:]))

    def payoff(self, task_id: str) -> dict[str, Any] | None:
        """The payoff table a task stored (SLSQP-based methods), else ``None``."""
        return self.tasks[task_id].get("payoff")

    def scenario_payoff(self, scenario: str) -> dict[str, Any] | None:
        """The first payoff table stored by a scenario's tasks (sweep order), else ``None``."""
        return next((p for t in self.task_ids(scenario) if (p := self.payoff(t)) is not None), None)

    def minimized(self, scenario: str, rows: pd.DataFrame) -> np.ndarray:
        """``(n, 2)`` minimized objectives of some rows of a scenario (its senses')."""
        return self.senses(scenario).minimized_columns(rows["f1"], rows["f2"])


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
    folder = SweepFolder(path)
    try:
        t = folder.read_tables()
        robust = folder.read_robust()
    except ValueError as e:
        raise InputError(str(path), None, str(e)) from None
    return SweepData(
        path=path,
        fronts=t.fronts,
        tasks=t.tasks,
        runs=t.runs,
        traces=t.traces,
        progress=t.progress,
        robust=robust,
    )
