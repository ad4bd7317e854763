"""Sweeps: specs to tasks, executors (local processes, Dask), resumable runs, stored fronts.

The names below load on first use.
"""

from .._lazy import lazy_exports

__all__ = [
    "SweepSpec",
    "TaskOutcome",
    "TaskSpec",
    "load_spec",
    "run_task",
]

__getattr__, __dir__ = lazy_exports(
    __name__,
    {
        ".spec": ["SweepSpec", "TaskSpec", "load_spec"],
        ".tasks": ["TaskOutcome", "run_task"],
    },
)
