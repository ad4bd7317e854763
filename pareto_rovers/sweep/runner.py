"""A resumable sweep: which tasks run, in what order, on which stored results; then assembly.

The folder's files and formats are :class:`~pareto_rovers.storage.SweepFolder`'s; this module
only schedules tasks and hands finished ones to storage. A task's file is written as soon as
it ends, so an interrupted or killed run loses only unfinished tasks, and ``--resume`` skips
the finished ones.
"""

from __future__ import annotations

import contextlib
import dataclasses
import json
import tomllib
from collections.abc import Callable
from pathlib import Path
from typing import Any

import pandas as pd

from ..errors import ExecutorLost, InputError, SweepInterrupted, Terminated
from ..front import Front
from ..solvers.registry import METHODS
from ..storage import SweepFolder, TaskRecord, to_jsonable
from .spec import SweepSpec, TaskSpec, stage_tasks
from .tasks import TaskOutcome

__all__ = ["SweepResult", "SweepInterrupted", "check_output_dir", "run_sweep", "fingerprint"]


@dataclasses.dataclass(frozen=True)
class SweepResult:
    """What a sweep did: the rows of ``runs.parquet`` and how many tasks ran now."""

    out: Path
    runs: pd.DataFrame
    ran: int
    skipped: int

    @property
    def failed(self) -> int:
        """Tasks that raised."""
        return int((self.runs["status"] == "failed").sum())


def check_output_dir(out: Path, spec: SweepSpec, resume: bool) -> None:
    """Refuse a non-empty folder without ``--resume``, or one that holds another sweep.

    Raises
    ------
    InputError
        With the folder as source.
    """
    try:
        if not out.exists():
            return
        if not out.is_dir():
            raise InputError(str(out), None, "output path exists and is not a folder")
        # hidden files (the lock of a sweep just starting here, a write probe) do not count
        if not any(not p.name.startswith(".") for p in out.iterdir()):
            return
    except PermissionError:
        raise InputError(str(out), None, "cannot read the folder (permission denied)") from None
    if not resume:
        raise InputError(
            str(out), None, "output folder is not empty (use --resume or another --out)"
        )
    _check_same_spec(SweepFolder(out), spec, missing_ok=False)


def _check_same_spec(folder: SweepFolder, spec: SweepSpec, *, missing_ok: bool) -> None:
    """The folder's stored spec must be ``spec`` (however the spec's path was spelled)."""
    try:
        stored = folder.read_spec()
    except ValueError as e:
        raise InputError(str(folder.spec_file), None, str(e).split(": ", 1)[-1]) from None
    if stored is None:
        if missing_ok:
            return
        raise InputError(
            str(folder.path), "sweep.json", "missing: the folder holds no sweep to resume"
        )
    if _comparable(stored) != _comparable(to_jsonable(spec.to_dict())):
        raise InputError(
            str(folder.spec_file), None, "the folder holds a different sweep; use another --out"
        )


def _same_task(stored: dict[str, Any], task: dict[str, Any]) -> bool:
    """A stored task is this task when they compare equal with their options resolved."""
    return _comparable({"tasks": [stored]}) == _comparable({"tasks": [task]})


def _comparable(spec: dict[str, Any]) -> Any:
    """A spec as compared on ``--resume``: without its source path, options resolved.

    The same tasks make the same sweep however the spec's path was spelled, and an option
    spelled out at its default is the same option.
    """
    try:
        tasks = [TaskSpec(**t) for t in spec["tasks"]]
        resolved = [{**t.to_dict(), **_resolved(t)} for t in tasks]
    except (KeyError, TypeError, ValueError):  # another version's spec: compare as written
        return {k: v for k, v in spec.items() if k != "source"}
    return {"name": spec.get("name"), "tasks": resolved}


def run_sweep(
    spec: SweepSpec,
    out: Path,
    executor,
    *,
    on_start: Callable[[int, int], None] | None = None,
    on_done: Callable[[TaskOutcome], None] | None = None,
    on_wait: Callable[[], None] | None = None,
) -> SweepResult:
    """Run the sweep's unfinished tasks on ``executor``, storing each as it ends, then assemble.

    The folder is locked while the sweep runs: a second sweep on the same folder waits for
    the first, then finds its tasks finished.

    Parameters
    ----------
    spec : SweepSpec
        The tasks.
    out : pathlib.Path
        Output folder (checked with :func:`check_output_dir` by the caller).
    executor
        Serial, process or Dask executor.
    on_start : callable, optional
        Called with ``(total, already_finished)`` before tasks run.
    on_done : callable, optional
        Called with each outcome as it is stored.
    on_wait : callable, optional
        Called if another sweep holds the folder (before waiting for it).

    Raises
    ------
    SweepInterrupted
        On Ctrl-C, a stop signal (:class:`~pareto_rovers.errors.Terminated`), a lost cluster
        (:class:`~pareto_rovers.errors.ExecutorLost`) or a write that failed (an
        :class:`OSError`: a full disk, say), once the executor has stopped; every task that
        had finished is stored, and its ``cause`` says what stopped the sweep.
    InputError
        The folder came to hold another sweep while this one waited for it.
    """
    folder = SweepFolder(out)
    done: set[str] = set()
    writing: list[TaskSpec] = []  # the task whose files are being written
    with folder.lock(on_busy=on_wait):
        try:
            _check_same_spec(folder, spec, missing_ok=True)
            folder.remove_temporaries()
            folder.write_spec(spec.to_dict())
            done |= {
                t.task_id
                for t in spec.tasks
                if folder.read_task(t.to_dict(), _same_task) is not None
            }
            pending = [t for t in spec.tasks if t.task_id not in done]
            if on_start:
                on_start(len(spec.tasks), len(done))
            failures: dict[str, TaskOutcome] = {}

            def record(outcome: TaskOutcome) -> None:
                if outcome.status == "failed":
                    failures[outcome.task.task_id] = outcome
                else:
                    writing[:] = [outcome.task]
                    folder.write_task(_record(outcome))
                    done.add(outcome.task.task_id)
                if on_done:
                    on_done(outcome)

            _run_pending(spec, folder, executor, pending, record)
            records = [
                _record(failures[t.task_id])
                if t.task_id in failures
                else folder.read_task(t.to_dict(), _same_task)
                for t in spec.tasks
            ]
            runs = folder.write_tables(spec.name, records)
        except (KeyboardInterrupt, Terminated, ExecutorLost, OSError) as e:
            # a task stopped between its file's rename and the return of write_task is stored
            for task in writing:
                if task.task_id not in done and folder.read_task(task.to_dict(), _same_task):
                    done.add(task.task_id)
            raise SweepInterrupted(len(done), len(spec.tasks), e) from e
    return SweepResult(out=out, runs=runs, ran=len(pending), skipped=len(spec.tasks) - len(pending))


def _run_pending(spec, folder: SweepFolder, executor, pending, record) -> None:
    """Run the pending tasks: independent ones first, then staged hybrids, then copies."""
    # Tasks that differ only in the scenario's name and a1 compute the same front: the
    # first in sweep order runs, the others are copies (relabelled) of its stored result.
    first: dict[str, TaskSpec] = {}
    for t in spec.tasks:
        first.setdefault(fingerprint(t), t)
    copies = [t for t in pending if first[fingerprint(t)] is not t]
    own = [t for t in pending if first[fingerprint(t)] is t]
    # Tasks whose stages are tasks of this spec (stage_tasks) run after them and start from
    # their stored fronts (the same bits as recomputing).
    staged = {t.task_id: stage_tasks(spec.tasks, t) for t in own}
    later = [t for t in own if staged[t.task_id]]
    now = [t for t in own if not staged[t.task_id]]
    now.sort(key=lambda t: -METHODS[t.method].cost)  # the costliest first
    _run_jobs(executor, [(t, None) for t in now], record)
    jobs = []
    for t in later:
        stored = [folder.read_task(s.to_dict(), _same_task) for s in staged[t.task_id]]
        # a stage that failed: the task computes its stages itself
        fronts = None if None in stored else {r.task_id: r.front for r in stored}
        jobs.append((t, fronts))
    _run_jobs(executor, jobs, record)
    for t in copies:
        src = first[fingerprint(t)]
        stored = folder.read_task(src.to_dict(), _same_task)
        if stored is None:
            record(TaskOutcome.failure(t, f"same computation as {src.task_id}, which failed"))
        else:
            record(_copy_outcome(stored, t))


def _run_jobs(executor, jobs, record) -> None:
    """Record each job's outcome as it ends; an exception stops the executor's run at once."""
    with contextlib.closing(executor.run(jobs)) as outcomes:
        for outcome in outcomes:
            record(outcome)


def fingerprint(task: TaskSpec) -> str:
    """What decides a task's numbers: everything but its labels and the scenario's a1.

    ``a1`` only picks a point on a front; no front method reads it. Options are compared
    resolved, so an option spelled out at its default is the same computation.
    """
    ref: Any = task.ref
    if task.kind == "rover":
        ref = {k: v for k, v in tomllib.loads(task.ref).items() if k not in ("name", "a1")}
    key = {
        "kind": task.kind,
        "ref": ref,
        "method": task.method,
        "seed": task.seed,
        **_resolved(task),
    }
    return json.dumps(to_jsonable(key), sort_keys=True)


def _resolved(task: TaskSpec) -> dict[str, Any]:
    """A task's options and payoff settings with their defaults filled in."""
    payoff = task.payoff_options().to_dict() if METHODS[task.method].payoff else {}
    return {"options": task.method_options().to_dict(), "payoff": payoff}


def _copy_outcome(stored: TaskRecord, task: TaskSpec) -> TaskOutcome:
    """A finished task's result relabelled for a task with the same fingerprint."""
    front = stored.front
    data = front.data.assign(scenario=pd.Series([task.scenario] * len(front), dtype="string"))
    meta = {k: v for k, v in front.meta.items() if k not in ("task", "status", "seconds")}
    meta["reused_from"] = stored.task_id
    copy = Front(data, front.senses, meta, front.trace, front.progress)
    return TaskOutcome(task, stored.status, copy, 0.0, stored.evaluations, stored.message)


def _record(outcome: TaskOutcome) -> TaskRecord:
    return TaskRecord(
        task=outcome.task.to_dict(),
        front=outcome.front,
        status=outcome.status,
        seconds=outcome.seconds,
        evaluations=outcome.evaluations,
        message=outcome.message,
    )
