"""Where tasks run: in this process, in local worker processes, or on a Dask cluster.

Every executor yields outcomes as tasks finish (in any order); results never depend on the
executor, because each task carries its own seed and streams (see ``docs/model.md``). When
the consumer stops early (Ctrl-C, an error), closing the generator stops the work: local
worker processes are terminated, Dask futures cancelled.
"""

from __future__ import annotations

import contextlib
import multiprocessing
import os
import signal
import threading
from collections.abc import Iterator, Sequence
from concurrent.futures import Future, ProcessPoolExecutor, as_completed
from concurrent.futures.process import BrokenProcessPool

from ..errors import STOP_SIGNALS, ExecutorLost, InputError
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

    The workers ignore Ctrl-C (SIGINT reaches the whole process group from a terminal): the
    parent handles it, and terminates them; it does the same when a stop signal (SIGTERM,
    SIGHUP) raises :class:`~pareto_rovers.errors.Terminated` in it. A stop signal sent to
    the whole group (as SLURM and systemd do) also ends the workers directly.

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
        futures: dict[Future, TaskSpec] = {}
        # The pool starts multiprocessing's resource tracker, and submit spawns the workers:
        # with the stop signals blocked here they start blocked (the initializer unblocks
        # what a worker obeys; the tracker, which ignores Ctrl-C and SIGTERM itself, keeps
        # SIGHUP blocked), and a signal meanwhile is delivered, to this process only, right
        # after.
        with _stop_signals_blocked():
            pool = ProcessPoolExecutor(
                max_workers=self.workers, mp_context=ctx, initializer=_worker_init,
                initargs=(kernel_threads(self.workers),),
            )  # fmt: skip
        try:
            with _stop_signals_blocked():
                futures = {pool.submit(run_task, t, st): t for t, st in jobs}
            for fut in as_completed(futures):
                try:
                    yield fut.result()
                except BrokenProcessPool as e:  # a worker died (killed, out of memory)
                    yield TaskOutcome.failure(futures[fut], f"worker process died ({e})")
        except BaseException:
            for fut in futures:
                fut.cancel()
            _terminate_workers(pool)
            raise
        finally:
            pool.shutdown(wait=True, cancel_futures=True)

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
        self.address, self.timeout, self._lost = address, timeout, False
        self.description = f"Dask scheduler {address}"

    def run(self, jobs: Sequence[Job]) -> Iterator[TaskOutcome]:
        """Submit every task, yield outcomes as they complete.

        Raises
        ------
        ExecutorLost
            The client lost its scheduler: the cluster dropped every task it held.
        """
        from distributed import as_completed as dask_completed

        if not jobs:
            return
        futures: dict = {}
        try:
            for t, st in jobs:
                futures[self.client.submit(run_task_on_dask, t, st, key=t.task_id, pure=False)] = t
            # the client is not the process default (no global state): give its loop
            for fut in dask_completed(list(futures), loop=self.client.loop):
                try:
                    outcome = fut.result()
                except Exception as e:  # (distributed's FutureCancelledError is one)
                    # distributed cancels every future when the scheduler goes away
                    if getattr(e, "reason", None) == "scheduler-connection-lost" or (
                        self.client.status not in ("running", "newly-created")
                    ):
                        self._lost = True
                        raise ExecutorLost(f"lost the Dask scheduler {self.address}") from None
                    # a task lost otherwise (its worker died too often, ...)
                    outcome = TaskOutcome.failure(futures[fut], f"the cluster lost the task ({e})")
                yield outcome
        except BaseException:
            with contextlib.suppress(Exception):
                self.client.cancel(list(futures))
            raise

    def close(self) -> None:
        """Disconnect from the scheduler (at once if it is gone)."""
        with contextlib.suppress(Exception):
            self.client.close(timeout=0.5 if self._lost else self.timeout)


#: Signals blocked while workers are spawned: Ctrl-C and the stop signals.
_SPAWN_BLOCKED = set(STOP_SIGNALS)


def usable_cores() -> int:
    """Cores this process may run on (its CPU affinity: a batch system's share, say)."""
    if hasattr(os, "sched_getaffinity"):
        return max(1, len(os.sched_getaffinity(0)))
    return max(1, os.cpu_count() or 1)


def kernel_threads(workers: int) -> int:
    """Threads each of ``workers`` concurrent tasks gives the compiled kernel: the cores shared."""
    return max(1, usable_cores() // max(1, workers))


def _set_kernel_threads(threads: int) -> None:
    import numba

    numba.set_num_threads(max(1, min(threads, numba.config.NUMBA_NUM_THREADS)))


def run_task_on_dask(task: TaskSpec, stages: dict | None) -> TaskOutcome:
    """:func:`run_task` in a Dask worker's thread, the kernel given its share of the cores.

    A worker runs as many tasks at once as it has threads; numba's thread count is per
    calling thread, so each task's kernel takes ``cores // nthreads``.
    """
    from distributed import get_worker

    _set_kernel_threads(kernel_threads(get_worker().state.nthreads))
    return run_task(task, stages)


def _worker_init(threads: int) -> None:
    """Worker initializer: Ctrl-C is the parent's to handle; a stop signal ends the worker.

    The mission kernel runs on ``threads`` threads here (:func:`kernel_threads`), so that
    the workers together do not ask for more cores than the machine has.
    """
    signal.signal(signal.SIGINT, signal.SIG_IGN)
    if hasattr(signal, "pthread_sigmask"):
        signal.pthread_sigmask(signal.SIG_UNBLOCK, _SPAWN_BLOCKED - {signal.SIGINT})
    _set_kernel_threads(threads)


@contextlib.contextmanager
def _stop_signals_blocked() -> Iterator[None]:
    """Block Ctrl-C and the stop signals in this thread for the block.

    Children spawned meanwhile inherit the mask.
    """
    usable = (
        hasattr(signal, "pthread_sigmask") and threading.current_thread() is threading.main_thread()
    )
    if not usable:
        yield
        return
    old = signal.pthread_sigmask(signal.SIG_BLOCK, _SPAWN_BLOCKED)
    try:
        yield
    finally:
        signal.pthread_sigmask(signal.SIG_SETMASK, old)


def _terminate_workers(pool: ProcessPoolExecutor) -> None:
    """Stop a pool's running workers now (``shutdown`` alone waits for their tasks)."""
    if hasattr(pool, "terminate_workers"):  # Python >= 3.14
        pool.terminate_workers()
        return
    # before 3.14 there is no public way; the pool's process table is stable since 3.8
    procs = getattr(pool, "_processes", None) or {}
    for proc in list(procs.values()):
        with contextlib.suppress(Exception):
            proc.terminate()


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
