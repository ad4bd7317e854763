"""Where tasks run: in this process, in local worker processes, or on a Dask cluster.

Every executor yields outcomes as tasks finish (in any order); results never depend on the
executor, because each task carries its own seed and streams (see ``docs/model.md``).
"""

from __future__ import annotations

import multiprocessing
from collections.abc import Iterator, Sequence
from concurrent.futures import ProcessPoolExecutor, as_completed

from ..errors import InputError
from ..front import Front
from .spec import TaskSpec
from .tasks import TaskOutcome, run_task

__all__ = ["Job", "SerialExecutor", "ProcessExecutor", "DaskExecutor", "make_executor"]

#: A task and, for a hybrid, its finished stage fronts (or None).
Job = tuple[TaskSpec, tuple[Front, Front] | None]


class SerialExecutor:
    """Run tasks one after another in this process."""

    description = "this process"

    def run(self, jobs: Sequence[Job]) -> Iterator[TaskOutcome]:
        """Yield each task's outcome as it finishes."""
        for task, stages in jobs:
            yield run_task(task, stages)

    def close(self) -> None:
        """Nothing to release."""


class ProcessExecutor:
    """Run tasks on ``workers`` local processes (spawned: no state leaks from this one).

    Parameters
    ----------
    workers : int
        Number of processes, ``>= 1``.
    """

    def __init__(self, workers: int) -> None:
        self.workers = int(workers)
        self.description = f"{self.workers} local processes"

    def run(self, jobs: Sequence[Job]) -> Iterator[TaskOutcome]:
        """Yield outcomes in completion order."""
        if not jobs:
            return
        ctx = multiprocessing.get_context("spawn")
        with ProcessPoolExecutor(max_workers=self.workers, mp_context=ctx) as pool:
            futures = [pool.submit(run_task, t, st) for t, st in jobs]
            try:
                for fut in as_completed(futures):
                    yield fut.result()
            except BaseException:
                for fut in futures:
                    fut.cancel()
                raise

    def close(self) -> None:
        """The pool closes with each run."""


class DaskExecutor:
    """Run tasks on a running Dask distributed cluster; results come back here.

    Parameters
    ----------
    address : str
        The scheduler, e.g. ``tcp://127.0.0.1:8786``.
    timeout : float
        Seconds to wait for the scheduler.

    Raises
    ------
    InputError
        The scheduler cannot be reached (raised at construction, before any task).
    """

    def __init__(self, address: str, timeout: float = 10.0) -> None:
        try:
            from distributed import Client
        except ImportError:
            raise InputError(
                "--scheduler", None, "needs dask: pip install 'pareto-rovers[dask]'"
            ) from None
        _check_address(address)
        try:
            self.client = Client(address, timeout=f"{timeout}s", set_as_default=False)
        except (OSError, TimeoutError, ValueError) as e:
            raise InputError("--scheduler", None, f"cannot reach {address!r} ({e})") from None
        self.description = f"Dask scheduler {address}"

    def run(self, jobs: Sequence[Job]) -> Iterator[TaskOutcome]:
        """Submit every task, yield outcomes as they complete."""
        from distributed import as_completed as dask_completed

        if not jobs:
            return
        futures = [self.client.submit(run_task, t, st, key=t.task_id, pure=False) for t, st in jobs]
        try:
            # the client is not the process default (no global state): give its loop
            for fut in dask_completed(futures, loop=self.client.loop):
                yield fut.result()
        except BaseException:
            self.client.cancel(futures)
            raise

    def close(self) -> None:
        """Disconnect from the scheduler."""
        self.client.close()


def _check_address(address: str) -> None:
    """Refuse a malformed scheduler address before any connection attempt."""
    from distributed.comm.addressing import parse_address, parse_host_port

    try:
        scheme, location = parse_address(address)
        if scheme in ("tcp", "tls", "ws", "wss"):
            parse_host_port(location)
    except (ValueError, TypeError) as e:
        raise InputError("--scheduler", None, f"malformed address {address!r} ({e})") from None


def make_executor(workers: int = 1, scheduler: str | None = None):
    """The executor the CLI flags ask for (``--scheduler`` wins over ``--workers``)."""
    if scheduler:
        return DaskExecutor(scheduler)
    return SerialExecutor() if workers <= 1 else ProcessExecutor(workers)
