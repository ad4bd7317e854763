"""Sweeps: specs to tasks, executors (local processes, Dask), resumable runs, stored fronts."""

from .spec import SweepSpec, TaskSpec, load_spec
from .tasks import TaskOutcome, run_task

__all__ = [
    "SweepSpec",
    "TaskOutcome",
    "TaskSpec",
    "load_spec",
    "run_task",
]
