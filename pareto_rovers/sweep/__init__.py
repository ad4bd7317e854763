"""Sweeps: specs to tasks, executors (local processes, Dask), resumable runs, stored fronts."""

from .spec import DEFAULT_METHODS, METHODS, SweepPlan, TaskSpec, load_plan
from .tasks import TaskOutcome, run_task

__all__ = [
    "DEFAULT_METHODS",
    "METHODS",
    "SweepPlan",
    "TaskOutcome",
    "TaskSpec",
    "load_plan",
    "run_task",
]
