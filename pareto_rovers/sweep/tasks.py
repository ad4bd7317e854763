"""Running one task: pure computation, picklable in and out (local processes or Dask)."""

from __future__ import annotations

import dataclasses
import time
import traceback

from ..front import Front
from ..solvers.registry import METHODS
from ..solvers.search_models import search_model
from .problems import build_problem
from .spec import TaskSpec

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


def run_task(task: TaskSpec, stages: dict[str, Front] | None = None) -> TaskOutcome:
    """Build the task's problem, run its method, and return the outcome (never raises).

    ``stages``: for a method that reuses its stages (the hybrid), the finished fronts of its
    stage tasks (:func:`~pareto_rovers.sweep.spec.stage_tasks`) by task id, in the order of
    its stages; their ids are recorded in the front's ``meta["stages_from"]``.
    """
    t0 = time.perf_counter()
    try:
        # fronts carry the task's label (a pymoo problem's own name may differ from it)
        target = search_model(build_problem(task), name=task.scenario)
        front = METHODS[task.method].run(
            target,
            task.method_options(),
            seed=task.seed,
            payoff=task.payoff_options(),
            stages=None if stages is None else tuple(stages.values()),
        )
    except Exception as e:  # a task's failure is its result; the sweep goes on
        detail = traceback.format_exception_only(type(e), e)[-1].strip()
        return TaskOutcome.failure(task, detail, time.perf_counter() - t0)
    if stages is not None:
        front = dataclasses.replace(front, meta={**front.meta, "stages_from": list(stages)})
    return TaskOutcome(
        task=task,
        status="ok" if len(front) else "empty",
        front=front,
        seconds=time.perf_counter() - t0,
        evaluations=int(front.meta.get("evaluations", 0)),
        message=front.message,
    )
