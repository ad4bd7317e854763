"""A sweep's output folder: every file it holds is written and read here.

Layout::

    sweep.json                   the resolved tasks (compared on --resume)
    tasks/<task>.parquet         one finished task: its front and provenance (written last)
    tasks/<task>.trace.parquet   one finished task's progress (and per-generation trace)
    csv/<task>.csv               one front per task
    fronts.parquet               every task's front, one table; every task's provenance
    runs.parquet                 one row per task: status, seconds, evaluations, message
    traces.parquet               every evolutionary trace (one row per generation)
    progress.parquet             every task's front at fixed fractions of its run
    stress/<scenario>/           `pareto-rovers stress` output (robust.parquet with --all)
    .lock                        held by the sweep writing the folder

A task counts as finished when ``tasks/<task>.parquet`` exists and holds that task; it is
written atomically after the task's other files, so a run killed at any moment (even SIGKILL)
loses only unfinished tasks. The assembled tables hold no wall-clock values except the
``seconds`` of ``runs.parquet`` and ``progress.parquet``, so a resumed sweep ends with the
same other files as an uninterrupted one (for tasks without a time budget).
"""

from __future__ import annotations

import contextlib
import dataclasses
from collections.abc import Callable, Iterator, Mapping, Sequence
from pathlib import Path
from typing import Any

import pandas as pd

from ..front import KEY_COLUMNS, KEY_DTYPES, PROGRESS_COLUMNS, PROGRESS_DTYPES, Front
from .files import TMP_SUFFIX, atomic_write_text, exclusive_lock
from .fronts import front_metadata, load_front, validate_front_table
from .tables import csv_text, read_json, read_parquet_with_meta, versions, write_json, write_parquet

__all__ = [
    "FRONTS_FORMAT",
    "RUN_COLUMNS",
    "TaskRecord",
    "SweepTables",
    "SweepFolder",
]

FRONTS_FORMAT = "pareto_rovers.fronts/1"
RUNS_FORMAT = "pareto_rovers.runs/1"
TRACES_FORMAT = "pareto_rovers.traces/2"
PROGRESS_FORMAT = "pareto_rovers.progress/1"
RUN_COLUMNS = [
    "task_id",
    "scenario",
    "method",
    "seed",
    "status",
    "seconds",
    "evaluations",
    "n_points",
    "message",
]
RUN_DTYPES = {"seed": "int64", "seconds": "float64", "evaluations": "int64", "n_points": "int64"}
#: A trace's columns: one row per generation (the hybrid: per step of its loop) and the
#: operator that made it.
TRACE_COLUMNS = ["generation", "evaluations", "hv", "n_points", "operator"]
TRACE_DTYPES = {
    "generation": "int64", "evaluations": "int64", "hv": "float64", "n_points": "int64",
    "operator": "object",
}  # fmt: skip
#: The tables of a task's side file (its rows told apart by a ``kind`` column): the front's
#: attribute, its columns and their types.
_SIDE_TABLES = {
    "trace": (TRACE_COLUMNS, TRACE_DTYPES),
    "progress": (PROGRESS_COLUMNS, PROGRESS_DTYPES),
}
#: Metadata keys that hold wall-clock values (kept out of the assembled fronts).
_TIMING_KEYS = ("seconds",)


@dataclasses.dataclass(frozen=True, eq=False)
class TaskRecord:
    """One task as a sweep stores it.

    Attributes
    ----------
    task : dict
        The task's spec (``TaskSpec.to_dict()``); ``task["task_id"]`` names its files.
    front : Front
        Its front (empty for a failed task), with its progress and, for evolutionary ones,
        its trace.
    status : {"ok", "empty", "failed"}
        ``"empty"``: ran and found no feasible point; ``"failed"``: raised.
    seconds : float
        Wall time.
    evaluations : int
        Designs evaluated.
    message : str
        The method's message, or the error.
    """

    task: dict[str, Any]
    front: Front
    status: str
    seconds: float
    evaluations: int
    message: str

    @property
    def task_id(self) -> str:
        """The task's name."""
        return str(self.task["task_id"])


@dataclasses.dataclass(frozen=True, eq=False)
class SweepTables:
    """The assembled tables of a finished sweep, as read back (validated).

    Attributes
    ----------
    fronts : pandas.DataFrame
        Every task's front, design columns unioned.
    tasks : dict
        Per task id, in sweep order: its provenance (spec, senses, status, message, options,
        payoff table, ...); failed tasks included.
    runs, traces, progress : pandas.DataFrame
        ``runs.parquet``, ``traces.parquet``, ``progress.parquet``.
    """

    fronts: pd.DataFrame
    tasks: dict[str, dict[str, Any]]
    runs: pd.DataFrame
    traces: pd.DataFrame
    progress: pd.DataFrame


class SweepFolder:
    """The files of one sweep output folder.

    Parameters
    ----------
    path : str or pathlib.Path
        The folder.
    """

    def __init__(self, path: str | Path) -> None:
        self.path = Path(path)

    @property
    def spec_file(self) -> Path:
        """``sweep.json``."""
        return self.path / "sweep.json"

    def task_file(self, task_id: str) -> Path:
        """``tasks/<task>.parquet``: a finished task."""
        return self.path / "tasks" / f"{task_id}.parquet"

    def trace_file(self, task_id: str) -> Path:
        """``tasks/<task>.trace.parquet``: a finished task's progress and trace."""
        return self.path / "tasks" / f"{task_id}.trace.parquet"

    def csv_file(self, task_id: str) -> Path:
        """``csv/<task>.csv``."""
        return self.path / "csv" / f"{task_id}.csv"

    # -- the spec ----------------------------------------------------------------------

    def read_spec(self) -> dict[str, Any] | None:
        """The stored spec, or ``None`` when there is none; ``ValueError`` if unreadable."""
        return read_json(self.spec_file) if self.spec_file.exists() else None

    def write_spec(self, spec: Mapping[str, Any]) -> None:
        """Write ``sweep.json``."""
        write_json(self.spec_file, spec)

    @contextlib.contextmanager
    def lock(self, on_busy: Callable[[], None] | None = None) -> Iterator[None]:
        """Hold the folder's lock: a second sweep on the folder waits for the first.

        ``on_busy`` is called once if the lock is held by another process (before waiting).
        """
        self.path.mkdir(parents=True, exist_ok=True)
        with exclusive_lock(self.path / ".lock", on_busy=on_busy):
            yield

    def remove_temporaries(self) -> None:
        """Remove temporary files a killed writer left (call while holding :meth:`lock`)."""
        for sub in ("tasks", "csv", "."):
            folder = self.path / sub
            if folder.is_dir():
                for stale in folder.glob(f".*{TMP_SUFFIX}"):
                    stale.unlink(missing_ok=True)

    # -- one task ----------------------------------------------------------------------

    def write_task(self, record: TaskRecord) -> None:
        """Write a finished task: side file, CSV, then the task file (which marks it finished)."""
        front, task_id = record.front, record.task_id
        t = record.task
        if len(front) and not (
            (front.data["scenario"] == t["scenario"]).all()
            and (front.data["method"] == t["method"]).all()
            and (front.data["seed"] == t["seed"]).all()
        ):
            raise ValueError(f"the front of task {task_id} is labelled for another task")
        side = _encode_side(front)
        if side is not None:
            write_parquet(self.trace_file(task_id), side, {"task": task_id})
        atomic_write_text(self.csv_file(task_id), csv_text(front.data))
        extra = {
            "task": record.task,
            "status": record.status,
            "seconds": record.seconds,
            "evaluations": record.evaluations,
            "message": record.message,
        }
        write_parquet(self.task_file(task_id), front.data, front_metadata(front, extra))

    def read_task(
        self,
        task: Mapping[str, Any],
        same: Callable[[Mapping[str, Any], Mapping[str, Any]], bool] | None = None,
    ) -> TaskRecord | None:
        """The stored record of ``task``, or ``None`` if it is not finished here.

        A missing or damaged task file, one that holds another task (other options, say), or
        one written with other versions of the toolkit or of the packages that decide the
        numbers (:func:`~pareto_rovers.storage.tables.versions`) does not count as finished:
        ``--resume`` recomputes it, so a resumed sweep never mixes fronts of two versions of
        the code. ``same(stored, task)`` says whether the stored task is this one (default:
        equal dicts).
        """
        path, trace_path = self.task_file(task["task_id"]), self.trace_file(task["task_id"])
        if not path.exists():
            return None
        try:
            side = {}
            if trace_path.exists():
                side = _decode_side(read_parquet_with_meta(trace_path)[0])
            front = load_front(path, **side)
            m = front.meta
            if not isinstance(m.get("task"), dict) or not (same or _equal)(m["task"], task):
                return None
            if m.get("versions") != versions():
                return None
            return TaskRecord(
                task=dict(task),
                front=front,
                status=str(m["status"]),
                seconds=float(m["seconds"]),
                evaluations=int(m["evaluations"]),
                message=str(m["message"]),
            )
        except (ValueError, KeyError, TypeError):
            return None

    # -- the assembled tables ----------------------------------------------------------

    def write_tables(self, name: str, records: Sequence[TaskRecord]) -> pd.DataFrame:
        """Write ``fronts.parquet``, ``runs.parquet`` and the traces from every task's record.

        Records come in sweep order; failed tasks have empty fronts and appear in
        ``runs.parquet`` and in the fronts table's task provenance. Returns the runs table.
        """
        # fronts.parquet marks a finished assembly: it goes first and comes back last, so an
        # assembly cut short leaves a folder that reads as unfinished (--resume redoes it)
        (self.path / "fronts.parquet").unlink(missing_ok=True)
        tasks_meta = {r.task_id: _provenance(r) for r in records}
        fronts = _concat_fronts([r.front.data for r in records])
        runs = pd.DataFrame([_run_row(r) for r in records], columns=RUN_COLUMNS).astype(RUN_DTYPES)
        write_parquet(self.path / "runs.parquet", runs, {"format": RUNS_FORMAT})
        write_parquet(
            self.path / "traces.parquet", _stack(records, "trace"), {"format": TRACES_FORMAT}
        )
        write_parquet(
            self.path / "progress.parquet",
            _stack(records, "progress"),
            {"format": PROGRESS_FORMAT},
        )
        write_parquet(
            self.path / "fronts.parquet",
            fronts,
            {"format": FRONTS_FORMAT, "sweep": name, "tasks": tasks_meta, "versions": versions()},
        )
        return runs

    def read_robust(self) -> dict[str, tuple[pd.DataFrame, pd.DataFrame, dict[str, Any]]]:
        """Each stressed scenario's robust front (``stress/<scenario>/robust*.parquet``).

        Returns scenario -> (points, trials, summary); a folder without one is left out.
        """
        from .stress import ROBUST_FORMAT

        out = {}
        root = self.path / "stress"
        for f in sorted(root.glob("*/robust.parquet")) if root.is_dir() else []:
            tables = []
            for path in (f, f.with_name("robust_trials.parquet")):
                if not path.exists():
                    raise ValueError(f"{path}: missing beside {f.name}")
                table, meta = read_parquet_with_meta(path)
                if meta.get("format") != ROBUST_FORMAT:
                    raise ValueError(f"{path}: not a robust front's table ({meta.get('format')!r})")
                tables.append(table)
            out[f.parent.name] = (*tables, {k: v for k, v in meta.items() if k != "format"})
        return out

    def read_tables(self) -> SweepTables:
        """Read the assembled tables back, validated.

        Raises
        ------
        ValueError
            A missing, foreign or damaged table, naming the file and what is wrong.
        """
        fronts_file = self.path / "fronts.parquet"
        if not fronts_file.exists():
            raise ValueError(f"{fronts_file}: missing: not a finished sweep folder")
        fronts, meta = read_parquet_with_meta(fronts_file)
        if meta.get("format") != FRONTS_FORMAT or not isinstance(meta.get("tasks"), dict):
            raise ValueError(f"{fronts_file}: not a sweep's fronts table ({meta.get('format')!r})")
        validate_front_table(fronts, str(fronts_file))
        tables = {}
        for name, fmt in (
            ("runs", RUNS_FORMAT),
            ("traces", TRACES_FORMAT),
            ("progress", PROGRESS_FORMAT),
        ):
            path = self.path / f"{name}.parquet"
            tables[name], m = read_parquet_with_meta(path)
            if m.get("format") != fmt:
                raise ValueError(f"{path}: not a sweep's {name} table ({m.get('format')!r})")
        if list(tables["runs"].columns) != RUN_COLUMNS:
            raise ValueError(
                f"{self.path / 'runs.parquet'}: unexpected columns {list(tables['runs'].columns)}"
            )
        return SweepTables(fronts=fronts, tasks=meta["tasks"], **tables)


def _equal(a: Mapping[str, Any], b: Mapping[str, Any]) -> bool:
    return a == b


def _encode_side(front: Front) -> pd.DataFrame | None:
    """A front's progress and trace as one table, a ``kind`` column telling rows apart."""
    parts = [
        getattr(front, name)[cols].assign(kind=name)
        for name, (cols, _) in _SIDE_TABLES.items()
        if getattr(front, name) is not None
    ]
    return pd.concat(parts, ignore_index=True) if parts else None


def _decode_side(df: pd.DataFrame) -> dict[str, pd.DataFrame]:
    """The inverse of :func:`_encode_side`: the tables it holds, by attribute name."""
    out = {  # a column a table gained since the file was written reads as empty
        name: df[df["kind"] == name].reindex(columns=cols).reset_index(drop=True).astype(types)
        for name, (cols, types) in _SIDE_TABLES.items()
        if (df["kind"] == name).any()
    }
    if "trace" in out:
        out["trace"]["operator"] = out["trace"]["operator"].fillna("")
    return out


def _provenance(r: TaskRecord) -> dict[str, Any]:
    """A task's entry in the fronts table's metadata: its front file's, without timing."""
    meta = front_metadata(r.front, {"task": r.task, "status": r.status, "message": r.message})
    meta["evaluations"] = r.evaluations
    for key in ("format", "versions"):
        meta.pop(key, None)
    return _without_timing(meta)


def _without_timing(meta: Any) -> Any:
    """A copy of nested metadata without wall-clock entries (``seconds`` at any depth)."""
    if isinstance(meta, dict):
        return {k: _without_timing(v) for k, v in meta.items() if k not in _TIMING_KEYS}
    if isinstance(meta, list):
        return [_without_timing(v) for v in meta]
    return meta


def _run_row(r: TaskRecord) -> dict[str, Any]:
    t = r.task
    return {
        "task_id": r.task_id,
        "scenario": t["scenario"],
        "method": t["method"],
        "seed": t["seed"],
        "status": r.status,
        "seconds": float(r.seconds),
        "evaluations": int(r.evaluations),
        "n_points": len(r.front),
        "message": str(r.message),
    }


def _concat_fronts(frames: list[pd.DataFrame]) -> pd.DataFrame:
    """Every task's front in one table; design columns unioned (absent ones NaN).

    The columns come from every front, empty ones included, so a scenario whose tasks found
    nothing still has its design columns.
    """
    design: list[str] = []
    for f in frames:
        design += [c for c in f.columns if c not in KEY_COLUMNS and c not in design]
    cols = [*KEY_COLUMNS, *design]
    parts = [f.reindex(columns=cols).astype({c: "float64" for c in design}) for f in frames]
    parts = [p for p in parts if len(p)] or [
        pd.DataFrame({c: pd.Series(dtype="float64") for c in cols})
    ]
    return pd.concat(parts, ignore_index=True).astype(KEY_DTYPES)


def _stack(records: Sequence[TaskRecord], name: str) -> pd.DataFrame:
    """One table of every task's ``name`` side table, led by the task's identity."""
    lead = ["task_id", "scenario", "method", "seed"]
    cols, types = _SIDE_TABLES[name]
    parts = []
    for r in records:
        table = getattr(r.front, name)
        if table is None:
            continue
        t = r.task
        head = {"task_id": r.task_id, "scenario": t["scenario"], "method": t["method"]}
        parts.append(table[cols].assign(**head, seed=t["seed"]))
    if not parts:
        return pd.DataFrame(columns=[*lead, *cols]).astype({"seed": "int64", **types})
    df = pd.concat(parts, ignore_index=True)[[*lead, *cols]]
    return df.astype({"seed": "int64", **types})
