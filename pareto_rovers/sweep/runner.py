"""A resumable sweep on disk: task files as tasks end, then the assembled tables.

Layout of the output folder::

    plan.json                    the resolved tasks (compared on --resume)
    tasks/<task>.parquet         one finished task: its front and provenance (written last)
    tasks/<task>.trace.parquet   evolutionary tasks: per-generation trace and archive points
    csv/<task>.csv               one front per task
    fronts.parquet               every task's front, one table
    runs.parquet                 one row per task: status, seconds, evaluations, message
    traces.parquet               every evolutionary trace
    trace_points.parquet         every evolutionary archive, per generation

A task counts as finished when ``tasks/<task>.parquet`` exists; it is written atomically after
the task's other files, so a run killed at any moment (even SIGKILL) loses only unfinished
tasks. The assembled tables hold no wall-clock values except ``runs.parquet``'s ``seconds``,
so a resumed sweep ends with the same files as an uninterrupted one.
"""

from __future__ import annotations

import dataclasses
import json
import tomllib
from collections.abc import Callable, Iterable
from pathlib import Path
from typing import Any

import pandas as pd

from ..errors import InputError
from ..front import KEY_COLUMNS, KEY_DTYPES, Front
from ..storage import (
    atomic_write_text,
    front_csv_text,
    load_front,
    read_parquet_with_meta,
    to_jsonable,
    versions,
    write_json,
    write_parquet,
)
from .spec import SweepPlan, TaskSpec
from .tasks import TaskOutcome

__all__ = [
    "SweepResult",
    "check_output_dir",
    "run_sweep",
    "fingerprint",
    "FRONTS_FORMAT",
    "RUN_COLUMNS",
]

FRONTS_FORMAT = "pareto_rovers.fronts/1"
RUN_COLUMNS = [
    "task_id", "scenario", "method", "seed", "status", "seconds", "evaluations", "n_points",
    "message",
]  # fmt: skip
#: Metadata keys that hold wall-clock values (kept out of the assembled fronts).
_TIMING_KEYS = ("seconds",)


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


def check_output_dir(out: Path, plan: SweepPlan, resume: bool) -> None:
    """Refuse a non-empty folder without ``--resume``, or one that holds another sweep.

    Raises
    ------
    InputError
        With the folder as source.
    """
    if not out.exists():
        return
    if not out.is_dir():
        raise InputError(str(out), None, "output path exists and is not a folder")
    if not any(out.iterdir()):
        return
    if not resume:
        raise InputError(
            str(out), None, "output folder is not empty (use --resume or another --out)"
        )
    plan_file = out / "plan.json"
    if not plan_file.exists():
        raise InputError(str(out), "plan.json", "missing: the folder holds no sweep to resume")
    try:
        stored = json.loads(plan_file.read_text(encoding="utf-8"))
    except (OSError, json.JSONDecodeError) as e:
        raise InputError(str(plan_file), None, f"unreadable ({e})") from None
    # the same tasks make the same sweep, however the spec's path was spelled
    if {k: v for k, v in stored.items() if k != "source"} != {
        k: v for k, v in to_jsonable(plan.to_dict()).items() if k != "source"
    }:
        raise InputError(
            str(plan_file), None, "the folder holds a different sweep; use another --out"
        )


def run_sweep(
    plan: SweepPlan,
    out: Path,
    executor,
    *,
    on_start: Callable[[int, int], None] | None = None,
    on_done: Callable[[TaskOutcome], None] | None = None,
) -> SweepResult:
    """Run the plan's unfinished tasks on ``executor``, writing each as it ends, then assemble.

    Parameters
    ----------
    plan : SweepPlan
        The tasks.
    out : pathlib.Path
        Output folder (checked with :func:`check_output_dir` by the caller).
    executor
        Serial, process or Dask executor.
    on_start : callable, optional
        Called with ``(total, already_finished)`` before tasks run.
    on_done : callable, optional
        Called with each outcome as it is written.
    """
    out.mkdir(parents=True, exist_ok=True)
    (out / "tasks").mkdir(exist_ok=True)
    (out / "csv").mkdir(exist_ok=True)
    for stale in list((out / "tasks").glob(".*.tmp")) + list((out / "csv").glob(".*.tmp")):
        stale.unlink(missing_ok=True)
    write_json(out / "plan.json", plan.to_dict())
    finished = {t.task_id for t in plan.tasks if _is_finished(out, t)}
    pending = [t for t in plan.tasks if t.task_id not in finished]
    if on_start:
        on_start(len(plan.tasks), len(finished))
    failures: dict[str, TaskOutcome] = {}

    def record(outcome: TaskOutcome) -> None:
        if outcome.status == "failed":
            failures[outcome.task.task_id] = outcome
        else:
            _write_task(out, outcome)
        if on_done:
            on_done(outcome)

    # Tasks that differ only in the scenario's name and a1 compute the same front: the
    # first in plan order runs, the others are copies (relabelled) of its stored result.
    first: dict[str, TaskSpec] = {}
    for t in plan.tasks:
        first.setdefault(fingerprint(t), t)
    copies = [t for t in pending if first[fingerprint(t)] is not t]
    own = [t for t in pending if first[fingerprint(t)] is t]
    # Hybrids whose weighted-sum and epsilon-constraint stages are tasks of this plan run
    # after them and start from their stored fronts (the same bits as recomputing).
    staged = {t.task_id: _stage_tasks(plan, t) for t in own if t.method == "hybrid"}
    later = [t for t in own if staged.get(t.task_id)]
    now = sorted((t for t in own if not staged.get(t.task_id)), key=_cost_rank)
    for outcome in executor.run([(t, None) for t in now]):
        record(outcome)
    jobs = []
    for t in later:
        ws, eps = staged[t.task_id]
        if _is_finished(out, ws) and _is_finished(out, eps):
            jobs.append((t, (load_front(_task_file(out, ws)), load_front(_task_file(out, eps)))))
        else:  # a stage failed: the hybrid computes its stages itself
            jobs.append((t, None))
    for outcome in executor.run(jobs):
        record(outcome)
    for t in copies:
        src = first[fingerprint(t)]
        if _is_finished(out, src):
            record(_copy_outcome(out, src, t))
        else:
            record(TaskOutcome(t, "failed", None, 0.0, 0, f"same computation as {src.task_id}, "
                               f"which failed"))  # fmt: skip
    runs = _assemble(out, plan, failures)
    return SweepResult(out=out, runs=runs, ran=len(pending), skipped=len(finished))


def fingerprint(task: TaskSpec) -> str:
    """What decides a task's numbers: everything but its labels and the scenario's a1.

    ``a1`` only picks a point on a front; no front method reads it.
    """
    ref: Any = task.ref
    if task.kind == "rover":
        ref = {k: v for k, v in tomllib.loads(task.ref).items() if k not in ("name", "a1")}
    key = {
        "kind": task.kind, "ref": ref, "method": task.method, "seed": task.seed,
        "options": task.options, "stage_options": task.stage_options,
    }  # fmt: skip
    return json.dumps(to_jsonable(key), sort_keys=True)


def _stage_tasks(plan: SweepPlan, hybrid: TaskSpec) -> tuple[TaskSpec, TaskSpec] | None:
    """The plan's weighted-sum and epsilon-constraint tasks a hybrid can start from."""
    want = {
        "weighted-sum": hybrid.stage_options.get("weighted_sum", {}),
        "epsilon-constraint": hybrid.stage_options.get("epsilon", {}),
    }
    found = {}
    for t in plan.tasks:
        if (t.scenario, t.seed) == (hybrid.scenario, hybrid.seed) and t.method in want:
            if t.options == want[t.method]:
                found[t.method] = t
    if len(found) < 2:
        return None
    return found["weighted-sum"], found["epsilon-constraint"]


def _copy_outcome(out: Path, src: TaskSpec, task: TaskSpec) -> TaskOutcome:
    """A finished task's result relabelled for a task with the same fingerprint."""
    front = load_front(_task_file(out, src))
    data = front.data.assign(scenario=pd.Series([task.scenario] * len(front), dtype="string"))
    meta = {k: v for k, v in front.meta.items() if k not in ("task", "status", "seconds")}
    meta["reused_from"] = src.task_id
    trace_file = out / "tasks" / f"{src.task_id}.trace.parquet"
    trace = points = None
    if trace_file.exists():
        df, _ = read_parquet_with_meta(trace_file)
        trace = df[df["kind"] == "generation"][["generation", "evaluations", "hv", "n_points"]]
        points = df[df["kind"] == "point"][["generation", "evaluations", "f1", "f2"]]
    copy = Front(data=data, senses=front.senses, meta=meta, trace=trace, trace_points=points)
    return TaskOutcome(task, front.meta["status"], copy, 0.0, front.meta["evaluations"],
                       front.meta["message"])  # fmt: skip


def _cost_rank(task: TaskSpec) -> int:
    order = {"hybrid": 0, "epsilon-constraint": 1, "weighted-sum": 2}
    return order.get(task.method, 3)


def _task_file(out: Path, task: TaskSpec) -> Path:
    return out / "tasks" / f"{task.task_id}.parquet"


def _is_finished(out: Path, task: TaskSpec) -> bool:
    path = _task_file(out, task)
    if not path.exists():
        return False
    try:
        front = load_front(path)
    except ValueError:
        return False
    return front.meta.get("task") == to_jsonable(task.to_dict())


def _write_task(out: Path, outcome: TaskOutcome) -> None:
    task, front = outcome.task, outcome.front
    if front.trace is not None:
        trace = front.trace.assign(kind="generation", f1=float("nan"), f2=float("nan"))
        pts = front.trace_points.assign(kind="point", hv=float("nan"), n_points=-1)
        both = pd.concat([trace, pts[trace.columns]], ignore_index=True)
        write_parquet(out / "tasks" / f"{task.task_id}.trace.parquet", both, {"task": task.task_id})
    atomic_write_text(out / "csv" / f"{task.task_id}.csv", front_csv_text(front.data))
    meta = {
        "format": "pareto_rovers.front/1",
        "senses": list(front.senses),
        **to_jsonable(front.meta),
        "task": task.to_dict(),
        "status": outcome.status,
        "seconds": outcome.seconds,
        "evaluations": outcome.evaluations,
        "message": outcome.message,
        "versions": versions(),
    }
    write_parquet(_task_file(out, task), front.data, meta)  # last: marks the task finished


def _assemble(out: Path, plan: SweepPlan, failures: dict[str, TaskOutcome]) -> pd.DataFrame:
    fronts, runs, traces, tasks_meta = [], [], [], {}
    for task in plan.tasks:
        if task.task_id in failures:
            o = failures[task.task_id]
            runs.append(_run_row(task, "failed", o.seconds, 0, 0, o.message))
            continue
        front = load_front(_task_file(out, task))
        m = front.meta
        fronts.append(front.data)
        runs.append(
            _run_row(task, m["status"], m["seconds"], m["evaluations"], len(front), m["message"])
        )
        tasks_meta[task.task_id] = _without_timing(m)
        trace_file = out / "tasks" / f"{task.task_id}.trace.parquet"
        if trace_file.exists():
            df, _ = read_parquet_with_meta(trace_file)
            head = {"task_id": task.task_id, "scenario": task.scenario, "method": task.method,
                    "seed": task.seed}  # fmt: skip
            traces.append(df.assign(**head))
    table = _concat_fronts(fronts)
    write_parquet(
        out / "fronts.parquet",
        table,
        {"format": FRONTS_FORMAT, "sweep": plan.name, "tasks": tasks_meta, "versions": versions()},
    )
    runs_df = pd.DataFrame(runs, columns=RUN_COLUMNS).astype(
        {"seed": "int64", "seconds": "float64", "evaluations": "int64", "n_points": "int64"}
    )
    write_parquet(out / "runs.parquet", runs_df, {"format": "pareto_rovers.runs/1"})
    _write_traces(out, traces)
    return runs_df


def _without_timing(meta: Any) -> Any:
    """A copy of nested metadata without wall-clock entries (``seconds`` at any depth)."""
    if isinstance(meta, dict):
        return {k: _without_timing(v) for k, v in meta.items() if k not in _TIMING_KEYS}
    if isinstance(meta, list):
        return [_without_timing(v) for v in meta]
    return meta


def _run_row(task: TaskSpec, status, seconds, evaluations, n_points, message) -> dict[str, Any]:
    return {
        "task_id": task.task_id, "scenario": task.scenario, "method": task.method,
        "seed": task.seed, "status": status, "seconds": float(seconds),
        "evaluations": int(evaluations), "n_points": int(n_points), "message": str(message),
    }  # fmt: skip


def _concat_fronts(frames: Iterable[pd.DataFrame]) -> pd.DataFrame:
    frames = list(frames)
    if not frames:
        return pd.DataFrame({c: pd.Series(dtype=t) for c, t in KEY_DTYPES.items()})
    design: list[str] = []
    for f in frames:
        design += [c for c in f.columns if c not in KEY_COLUMNS and c not in design]
    cols = [*KEY_COLUMNS, *design]
    parts = [f.reindex(columns=cols).astype({c: "float64" for c in design}) for f in frames]
    table = pd.concat([p for p in parts if len(p)] or parts[:1], ignore_index=True)
    return table.astype(KEY_DTYPES)


def _write_traces(out: Path, traces: list[pd.DataFrame]) -> None:
    lead = ["task_id", "scenario", "method", "seed", "generation", "evaluations"]
    if traces:
        df = pd.concat(traces, ignore_index=True)
    else:
        df = pd.DataFrame(columns=[*lead, "kind", "hv", "n_points", "f1", "f2"])
    gen = df[df["kind"] == "generation"][[*lead, "hv", "n_points"]]
    pts = df[df["kind"] == "point"][[*lead, "f1", "f2"]]
    types = {"seed": "int64", "generation": "int64", "evaluations": "int64"}
    write_parquet(
        out / "traces.parquet",
        gen.astype({**types, "hv": "float64", "n_points": "int64"}).reset_index(drop=True),
        {"format": "pareto_rovers.traces/1"},
    )
    write_parquet(
        out / "trace_points.parquet",
        pts.astype({**types, "f1": "float64", "f2": "float64"}).reset_index(drop=True),
        {"format": "pareto_rovers.trace_points/1"},
    )
