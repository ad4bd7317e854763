"""Running one task: pure computation, picklable in and out (local processes or Dask)."""

from __future__ import annotations

import dataclasses
import time
import traceback

from ..front import Front
from ..solvers import epsilon_constraint_front, weighted_sum_front
from ..solvers.evolutionary import ALGORITHMS, evolve_front
from ..solvers.fixed_weights import fixed_weights_front
from ..solvers.hybrid import hybrid_front
from ..solvers.search import search_model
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
    front : Front
        The front (empty when failed).
    seconds : float
        Wall time of the task.
    evaluations : int
        Designs evaluated.
    message : str
        The method's message, or the error.
    """

    task: TaskSpec
    status: str
    front: Front
    seconds: float
    evaluations: int
    message: str

    @classmethod
    def failure(cls, task: TaskSpec, message: str, seconds: float = 0.0) -> TaskOutcome:
        """A failed task: an empty front of the task's senses and the error message."""
        empty = Front.from_points(
            [],
            [],
            [],
            [],
            names=[],
            scenario=task.scenario,
            method=task.method,
            seed=task.seed,
            senses=task.senses,
            meta={"message": message},
        )
        return cls(task, "failed", empty, seconds, 0, message)


def run_task(task: TaskSpec, stages: tuple[Front, Front] | None = None) -> TaskOutcome:
    """Build the task's problem, run its method, and return the outcome (never raises).

    ``stages``: for a hybrid, the finished weighted-sum and epsilon-constraint fronts of the
    same problem, seed and options (see :func:`~pareto_rovers.solvers.hybrid.hybrid_front`).
    """
    t0 = time.perf_counter()
    try:
        # fronts carry the task's label (a pymoo problem's own name may differ from it)
        target = search_model(build_problem(task), name=task.scenario)
        front = _run_method(target, task, stages)
    except Exception as e:  # a task's failure is its result; the sweep goes on
        detail = traceback.format_exception_only(type(e), e)[-1].strip()
        return TaskOutcome.failure(task, detail, time.perf_counter() - t0)
    return TaskOutcome(
        task=task,
        status="ok" if len(front) else "empty",
        front=front,
        seconds=time.perf_counter() - t0,
        evaluations=int(front.meta.get("evaluations", 0)),
        message=front.message,
    )


def _run_method(target, task: TaskSpec, stages) -> Front:
    options = task.method_options().to_dict()
    if task.method == "weighted-sum":
        return weighted_sum_front(target, seed=task.seed, **options)
    if task.method == "epsilon-constraint":
        return epsilon_constraint_front(target, seed=task.seed, **options)
    if task.method in ALGORITHMS:
        return evolve_front(target, algorithm=task.method, seed=task.seed, **options)
    if task.method == "hybrid":
        return hybrid_front(target, seed=task.seed, stages=stages, **options)
    if task.method == "fixed-weights":
        return fixed_weights_front(target.scenario, seed=task.seed, **options)
    raise ValueError(f"unknown method {task.method!r}")
