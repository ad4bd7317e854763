"""Running one task: pure computation, picklable in and out (local processes or Dask)."""

from __future__ import annotations

import dataclasses
import time
import traceback

from ..front import Front
from ..solvers import epsilon_constraint_front, weighted_sum_front
from ..solvers.evolutionary import ALGORITHMS, evolve_front
from ..solvers.hybrid import hybrid_front
from .spec import TaskSpec, build_problem

__all__ = ["TaskOutcome", "run_task"]


@dataclasses.dataclass(frozen=True, eq=False)
class TaskOutcome:
    """What a task produced.

    Attributes
    ----------
    task : TaskSpec
        The task.
    status : {"ok", "empty", "failed"}
        ``"empty"``: ran, found no feasible point; ``"failed"``: raised (``message`` says
        what).
    front : Front or None
        The front (``None`` when failed).
    seconds : float
        Wall time of the task.
    evaluations : int
        Designs evaluated.
    message : str
        The method's message, or the error.
    """

    task: TaskSpec
    status: str
    front: Front | None
    seconds: float
    evaluations: int
    message: str


def run_task(task: TaskSpec, stages: tuple[Front, Front] | None = None) -> TaskOutcome:
    """Build the task's problem, run its method, and return the outcome (never raises).

    ``stages``: for a hybrid, the finished weighted-sum and epsilon-constraint fronts of the
    same problem, seed and options (see :func:`~pareto_rovers.solvers.hybrid.hybrid_front`).
    """
    t0 = time.perf_counter()
    try:
        target = build_problem(task)
        front = _run_method(target, task, stages)
    except Exception as e:  # a task's failure is its result; the sweep goes on
        detail = traceback.format_exception_only(type(e), e)[-1].strip()
        return TaskOutcome(task, "failed", None, time.perf_counter() - t0, 0, detail)
    status = "ok" if len(front) else "empty"
    return TaskOutcome(
        task=task,
        status=status,
        front=front,
        seconds=time.perf_counter() - t0,
        evaluations=int(front.meta.get("evaluations", 0)),
        message=front.message or f"{len(front)} feasible non-dominated points",
    )


def _run_method(target, task: TaskSpec, stages) -> Front:
    o, seed = task.options, task.seed
    if task.method == "weighted-sum":
        return weighted_sum_front(target, seed=seed, **o)
    if task.method == "epsilon-constraint":
        return epsilon_constraint_front(target, seed=seed, **o)
    if task.method in ALGORITHMS:
        return evolve_front(target, algorithm=task.method, seed=seed, **o)
    if task.method == "hybrid":
        return hybrid_front(
            target,
            seed=seed,
            weighted_sum=task.stage_options.get("weighted_sum"),
            epsilon=task.stage_options.get("epsilon"),
            stages=stages,
            **o,
        )
    raise ValueError(f"unknown method {task.method!r}")
