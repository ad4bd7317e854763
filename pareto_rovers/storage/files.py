"""Atomic writes and output folders: the only code that creates files.

Every file is written to a temporary sibling (created with mode ``0o666``, so the umask
applies as for any new file), flushed and fsynced, then renamed over the target: a killed run
leaves either the old file or the new one, never half of one.
"""

from __future__ import annotations

import contextlib
import errno
import io
import os
import secrets
from collections.abc import Callable, Iterator
from pathlib import Path
from typing import Any

from ..errors import InputError, OutputError, os_reason

__all__ = [
    "atomic_write_bytes",
    "atomic_write_text",
    "save_figure",
    "check_writable_dir",
    "prepare_output_dir",
    "exclusive_lock",
    "TMP_SUFFIX",
]

#: Suffix of the temporary files (``.<name>.<random>.tmp``) a write renames into place.
TMP_SUFFIX = ".tmp"


def atomic_write_bytes(path: str | Path, data: bytes) -> Path:
    """Write ``data`` to ``path`` atomically (temporary file in the same folder, then rename).

    The folder is created if needed. The file gets the permissions of any new file
    (``0o666`` minus the umask); the process umask is left alone.

    Raises
    ------
    OutputError
        The write failed (a full disk, no permission, ...); the temporary file is removed and
        ``path`` holds what it held before.
    """
    path = Path(path)
    tmp = path.parent / f".{path.name}.{secrets.token_hex(6)}{TMP_SUFFIX}"
    try:
        path.parent.mkdir(parents=True, exist_ok=True)
        fd = os.open(tmp, os.O_WRONLY | os.O_CREAT | os.O_EXCL | getattr(os, "O_CLOEXEC", 0), 0o666)
        try:
            _write(fd, data)
            os.fsync(fd)
        finally:
            os.close(fd)
        os.replace(tmp, path)
    except BaseException as e:
        with contextlib.suppress(OSError):
            tmp.unlink(missing_ok=True)
        if isinstance(e, OSError) and not isinstance(e, OutputError):
            raise OutputError(str(path), e) from e
        raise
    _fsync_folder(path.parent)
    return path


def _write(fd: int, data: bytes) -> None:
    """Write all of ``data`` to the file descriptor (the one place bytes reach a file)."""
    view = memoryview(data)
    while view:
        view = view[os.write(fd, view) :]


def _fsync_folder(folder: Path) -> None:
    """Make a rename in ``folder`` durable (where the platform allows opening folders)."""
    try:
        fd = os.open(folder, os.O_RDONLY)
    except OSError:
        return
    try:
        os.fsync(fd)
    except OSError:
        pass
    finally:
        os.close(fd)


def atomic_write_text(path: str | Path, text: str) -> Path:
    """Write UTF-8 text atomically."""
    return atomic_write_bytes(path, text.encode("utf-8"))


def save_figure(fig: Any, path: str | Path, dpi: int | None = None) -> Path:
    """Save a matplotlib Figure atomically; the format follows the file's extension."""
    path = Path(path)
    buf = io.BytesIO()
    kwargs = {"dpi": dpi} if dpi else {}
    fig.savefig(buf, format=path.suffix.lstrip(".") or "png", **kwargs)
    return atomic_write_bytes(path, buf.getvalue())


def check_writable_dir(path: str | Path) -> Path:
    """Refuse an output folder that could not be created or written; create nothing.

    Commands call this while validating their input, before any work, so that a folder
    that cannot be written is refused up front and nothing is written.

    Raises
    ------
    InputError
        The path is a file, a parent is a file, or the nearest existing folder is not
        writable (no permission, a read-only file system), naming the folder and why.
    """
    path = Path(path)
    try:
        existing = next((p for p in (path, *path.parents) if p.exists()), None)
    except OSError as e:  # a parent that cannot be entered
        raise InputError(str(path), None, f"cannot reach the folder ({os_reason(e)})") from None
    if existing is None:
        return path
    if not existing.is_dir():
        if existing == path:
            raise InputError(str(path), None, "exists and is not a folder")
        raise InputError(str(path), None, f"cannot create the folder: {existing} is a file")
    if not os.access(existing, os.W_OK | os.X_OK):
        why = "read-only file system" if _read_only(existing) else "permission denied"
        where = "" if existing == path else f" in {existing}"
        raise InputError(str(path), None, f"cannot create or write the folder{where} ({why})")
    return path


def _read_only(folder: Path) -> bool:
    try:
        return bool(os.statvfs(folder).f_flag & os.ST_RDONLY)
    except (OSError, AttributeError):
        return False


def prepare_output_dir(path: str | Path) -> Path:
    """Create an output folder (and its parents), refused as :func:`check_writable_dir` says.

    Raises
    ------
    InputError
        The folder cannot be created or written for want of permission (or on a read-only
        file system), naming it and why.
    OutputError
        It cannot be created for another reason: a full disk, say (not bad input).
    """
    path = check_writable_dir(path)
    try:
        path.mkdir(parents=True, exist_ok=True)
        probe = path / f".write-probe.{secrets.token_hex(6)}"
        os.close(os.open(probe, os.O_WRONLY | os.O_CREAT | os.O_EXCL, 0o600))
        probe.unlink(missing_ok=True)
    except OSError as e:  # what the checks above cannot see
        if e.errno in (errno.EACCES, errno.EPERM, errno.EROFS, errno.ENOTDIR):
            raise InputError(
                str(path), None, f"cannot create or write the folder ({os_reason(e)})"
            ) from None
        raise OutputError(str(path), e) from e
    return path


@contextlib.contextmanager
def exclusive_lock(path: str | Path, on_busy: Callable[[], None] | None = None) -> Iterator[None]:
    """Hold an exclusive advisory lock on ``path`` (created if missing) for the block.

    A second holder waits until the first lets go (or its process dies: the kernel releases
    the lock); ``on_busy`` is called once before it waits. Where ``fcntl`` does not exist the
    block runs unlocked.
    """
    try:
        import fcntl
    except ImportError:  # pragma: no cover - not on POSIX
        yield
        return
    fd = os.open(path, os.O_RDWR | os.O_CREAT | getattr(os, "O_CLOEXEC", 0), 0o666)
    try:
        try:
            fcntl.flock(fd, fcntl.LOCK_EX | fcntl.LOCK_NB)
        except BlockingIOError:
            if on_busy is not None:
                on_busy()
            fcntl.flock(fd, fcntl.LOCK_EX)
        yield
    finally:
        os.close(fd)
