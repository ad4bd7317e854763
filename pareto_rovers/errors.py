"""Error types and exit codes: bad input, stops (signals, a lost cluster) and failed writes.

The CLI turns each into one line on stderr and an exit code (:func:`describe`,
:func:`exit_code`); a library user catches them like any exception.
"""

from __future__ import annotations

import errno
import signal

__all__ = [
    "STOP_SIGNALS",
    "InputError",
    "OutputError",
    "Terminated",
    "ExecutorLost",
    "SweepInterrupted",
    "describe",
    "exit_code",
    "os_reason",
    "EXIT_FAILED",
    "EXIT_BAD_INPUT",
    "EXIT_INTERRUPTED",
]

#: Signals that stop a command: Ctrl-C and the stop signals (where the platform has them).
STOP_SIGNALS = tuple(
    getattr(signal, name) for name in ("SIGINT", "SIGTERM", "SIGHUP") if hasattr(signal, name)
)

#: Exit code of a command that failed while it ran (a task, a write, a lost cluster).
EXIT_FAILED = 1
#: Exit code of a command refused for bad input (:class:`InputError`).
EXIT_BAD_INPUT = 2
#: Exit code of a command stopped by Ctrl-C (128 + SIGINT, as shells report it).
EXIT_INTERRUPTED = 130


class InputError(ValueError):
    """Bad input named by its source, the offending key and the reason.

    ``str(err)`` is the one line the CLI prints: ``"<source>: <key>: <reason>"``.

    Parameters
    ----------
    source : str
        Where the input came from: a file path, ``"--a1"`` for a flag, ``"<dict>"``.
    key : str or None
        The key (or flag) that is wrong; ``None`` when the whole input is (malformed TOML,
        missing file).
    reason : str
        Why it is refused, in a few words.
    """

    def __init__(self, source: str, key: str | None, reason: str) -> None:
        self.source = str(source)
        self.key = key
        self.reason = reason
        parts = [self.source] + ([key] if key else []) + [reason]
        super().__init__(": ".join(parts))


class OutputError(OSError):
    """A file could not be written (a full disk, a folder made read-only, ...).

    An :class:`OSError` with ``errno``, ``strerror`` and ``filename`` of the failed write;
    ``str(err)`` is ``"cannot write <path> (<reason>)"``. Nothing is left under the file's
    name but what was there before, and no temporary file stays behind.
    """

    def __init__(self, path: str, cause: OSError) -> None:
        super().__init__(cause.errno, cause.strerror or str(cause), str(path))

    def __str__(self) -> str:
        return f"cannot write {self.filename} ({os_reason(self)})"


class Terminated(BaseException):
    """A stop signal (SIGTERM, SIGHUP) arrived; raised where the program was.

    A :class:`BaseException`, like :class:`KeyboardInterrupt`, so that no ``except
    Exception`` swallows it and every clean-up on the way out runs.

    Parameters
    ----------
    signum : int
        The signal's number.
    """

    def __init__(self, signum: int) -> None:
        self.signum = int(signum)
        super().__init__(signal.Signals(self.signum).name)


class ExecutorLost(RuntimeError):
    """The cluster that ran the tasks went away (its scheduler); finished tasks are kept."""


class SweepInterrupted(Exception):
    """A sweep stopped before its end; every task that had finished is stored.

    ``str(err)`` is ``"<why>: <finished> of <total> tasks finished"``.

    Attributes
    ----------
    finished, total : int
        Tasks stored in the folder, tasks in the spec.
    cause : BaseException
        What stopped it: :class:`KeyboardInterrupt` (Ctrl-C), :class:`Terminated`,
        :class:`ExecutorLost` or an :class:`OSError` (a write that failed).
    """

    def __init__(self, finished: int, total: int, cause: BaseException) -> None:
        self.finished = finished
        self.total = total
        self.cause = cause
        super().__init__(f"{describe(cause)}: {finished} of {total} tasks finished")


#: What the CLI says for a stop signal.
_SIGNAL_WORDS = {"SIGTERM": "terminated", "SIGHUP": "hung up"}


def describe(exc: BaseException) -> str:
    """The few words the CLI prints for an error or a stop (without the task counts)."""
    if isinstance(exc, KeyboardInterrupt):
        return "interrupted"
    if isinstance(exc, Terminated):
        name = signal.Signals(exc.signum).name
        return _SIGNAL_WORDS.get(name, f"stopped by {name}")
    if isinstance(exc, OutputError):
        return f"error: {exc}"
    if isinstance(exc, OSError):
        where = f"{exc.filename}: " if exc.filename else ""
        return f"error: {where}{os_reason(exc)}"
    return f"error: {exc}"


def exit_code(exc: BaseException) -> int:
    """The exit code for an error or a stop: 128 + the signal for a signal, else 1 or 2."""
    if isinstance(exc, KeyboardInterrupt):
        return EXIT_INTERRUPTED
    if isinstance(exc, Terminated):
        return 128 + exc.signum
    if isinstance(exc, InputError):
        return EXIT_BAD_INPUT
    return EXIT_FAILED


def os_reason(e: OSError) -> str:
    """A few words for an OS error."""
    why = {
        errno.EACCES: "permission denied",
        errno.EPERM: "operation not permitted",
        errno.ENOSPC: "no space left on the device",
        errno.EDQUOT: "disk quota exceeded",
        errno.EROFS: "read-only file system",
    }
    return why.get(e.errno or 0, e.strerror or str(e))
