"""A disk that fills up (or a folder that refuses writes) while a command writes.

Every command that writes ends in one line on stderr naming the file it could not write and
why, exit code 1, no temporary file left behind, and nothing partial under the file's final
name; a sweep also says how many tasks it kept, and ``--resume`` (with room again) ends with
exactly the files of an uninterrupted run. The full disk is simulated where the storage
layer writes its bytes (``storage.files._write`` raises ``OSError(ENOSPC)`` once K bytes
are written, after writing what fits, as a real disk does), and, where the tests run as root
and may mount, made real with a small tmpfs.
"""

from __future__ import annotations

import errno
import os
import re
import shutil
import subprocess
import sys
from pathlib import Path

import pytest
from conftest import CONFIGS_DIR, REPO_ROOT, TINY_SPEC, copy_sweep, task_files

from pareto_rovers.cli import main
from pareto_rovers.storage import files

#: Files a sweep leaves byte for byte the same, however often it was stopped and resumed
#: (and wherever its spec file lies).
IDENTICAL = ["fronts.parquet", "traces.parquet"]
#: What each errno is called in the line.
REASONS = {errno.ENOSPC: "no space left on the device", errno.EROFS: "read-only file system"}


class FillingDisk:
    """A stand-in for ``files._write``: the disk holds ``room`` more bytes, then refuses.

    ``room=None`` never refuses (it only counts).
    """

    def __init__(self, room: int | None, code: int = errno.ENOSPC) -> None:
        self.room, self.code, self.written = room, code, 0
        self._write = files._write

    def __call__(self, fd: int, data: bytes) -> None:
        if self.room is not None and self.written + len(data) > self.room:
            fits = self.room - self.written
            if fits > 0:
                self._write(fd, bytes(data[:fits]))
                self.written += fits
            raise OSError(self.code, os.strerror(self.code))
        self._write(fd, data)
        self.written += len(data)


@pytest.fixture(scope="module")
def sweep_dir(tiny_built, tmp_path_factory) -> Path:
    return copy_sweep(tiny_built, tmp_path_factory.mktemp("disk"))


#: Every command that writes, as ``(sweep folder, output path) -> argv``; the sweep folder
#: is a fresh copy (report writes into it).
COMMANDS = {
    "solve": lambda d, out: [
        "solve",
        str(CONFIGS_DIR / "sim1.toml"),
        "--starts",
        "1",
        "--budget",
        "3000",  # a quick solve: what is tested is how it writes
        "--out",
        str(out),
    ],  # fmt: skip
    "compare": lambda d, out: ["compare", str(d), "--out", str(out)],
    "plot": lambda d, out: ["plot", str(d), "--out", str(out), "--scenario", "sim1"],
    "report": lambda d, out: ["report", str(d)],
    "explore": lambda d, out: ["explore", str(d), "--out", str(out)],
    "export": lambda d, out: ["export", str(d), "--scenario", "sim1", "--out", str(out)],
    "animate": lambda d, out: [
        "animate",
        str(d),
        "--scenario",
        "sim1",
        "--out",
        str(out),
    ],  # fmt: skip
}


def _run(command: str, sweep_dir: Path, root: Path, disk: FillingDisk, monkeypatch, capsys):
    """Run ``command`` on a fresh copy of the sweep, writing under ``root``; code and stderr."""
    d = root / "sweep"
    shutil.copytree(sweep_dir, d)
    capsys.readouterr()
    with monkeypatch.context() as m:
        m.setattr(files, "_write", disk)
        code = main(COMMANDS[command](d, root / "out"))
    return code, capsys.readouterr().err


def _files(root: Path) -> dict[str, bytes]:
    return {p.relative_to(root).as_posix(): p.read_bytes() for p in root.rglob("*") if p.is_file()}


@pytest.fixture(scope="module")
def complete(sweep_dir, tmp_path_factory):
    """What each command writes with room enough: ``{command: (bytes written, files)}``."""
    done: dict[str, tuple[int, dict[str, bytes]]] = {}

    def get(command: str, monkeypatch, capsys) -> tuple[int, dict[str, bytes]]:
        if command not in done:
            root = tmp_path_factory.mktemp(f"complete-{command}")
            disk = FillingDisk(None)
            assert _run(command, sweep_dir, root, disk, monkeypatch, capsys)[0] == 0
            done[command] = disk.written, _files(root)
        return done[command]

    return get


CASES = [(c, at, errno.ENOSPC) for c in COMMANDS for at in ("first byte", "half way")]
CASES += [("compare", "half way", errno.EROFS)]


@pytest.mark.slow
@pytest.mark.parametrize(("command", "at", "code"), CASES)
def test_a_failed_write_ends_in_one_line_and_leaves_nothing_partial(
    sweep_dir, complete, tmp_path, monkeypatch, capsys, command, at, code
):
    written, whole = complete(command, monkeypatch, capsys)
    room = 0 if at == "first byte" else written // 2
    exit_code, err = _run(
        command, sweep_dir, tmp_path, FillingDisk(room, code), monkeypatch, capsys
    )
    assert exit_code == 1, err
    lines = err.strip().splitlines()
    assert len(lines) == 1, err
    m = re.fullmatch(rf"error: cannot write (.+) \({REASONS[code]}\)", lines[0])
    assert m, lines[0]
    failed = Path(m.group(1))
    assert failed.is_relative_to(tmp_path), failed
    assert not list(tmp_path.rglob("*.tmp")), "a temporary file was left"
    before = {f"sweep/{k}": v for k, v in _files(sweep_dir).items()}
    left = _files(tmp_path)
    name = failed.relative_to(tmp_path).as_posix()
    assert left.get(name) == before.get(name), f"{name} was left half-written"
    # every other file is as it was, or one the command writes, whole
    new = {k for k, v in left.items() if before.get(k) != v}
    assert new <= set(whole), new - set(whole)
    if at == "first byte":
        assert new == set(), new
    else:
        assert sum(len(left[k]) for k in new) <= room


def test_a_full_disk_when_the_output_folder_is_made_ends_in_one_line(
    sweep_dir, tmp_path, monkeypatch, capsys
):
    out = tmp_path / "compare"
    mkdir = Path.mkdir

    def full(self, *args, **kwargs):
        if self == out:
            raise OSError(errno.ENOSPC, os.strerror(errno.ENOSPC), str(self))
        return mkdir(self, *args, **kwargs)

    monkeypatch.setattr(Path, "mkdir", full)
    assert main(["compare", str(sweep_dir), "--out", str(out)]) == 1
    err = capsys.readouterr().err
    assert err == f"error: cannot write {out} (no space left on the device)\n", err
    assert list(tmp_path.iterdir()) == []


def _size(folder: Path) -> int:
    return sum(p.stat().st_size for p in folder.rglob("*") if p.is_file())


@pytest.mark.slow
def test_a_sweep_on_a_full_disk_keeps_finished_tasks_and_resumes(
    sweep_dir, tmp_path, monkeypatch, capsys
):
    spec = tmp_path / "tiny.toml"
    spec.write_text(TINY_SPEC)
    out = tmp_path / "failing"
    real_write = files._write
    monkeypatch.setattr(files, "_write", FillingDisk(_size(sweep_dir) // 2))
    exit_code = main(["sweep", str(spec), "--out", str(out), "--quiet"])
    captured = capsys.readouterr()
    assert exit_code == 1 and captured.out == "", captured.err
    lines = captured.err.strip().splitlines()
    assert len(lines) == 1, captured.err
    finished = len(task_files(out))
    m = re.fullmatch(
        rf"error: cannot write (.+) \(no space left on the device\): {finished} of 8 tasks "
        r"finished; run again with --resume",
        lines[0],
    )
    assert m, lines[0]
    assert Path(m.group(1)).is_relative_to(out) and not Path(m.group(1)).exists()
    assert 1 <= finished < 8
    assert not list(out.rglob("*.tmp")), "a temporary file was left"
    monkeypatch.setattr(files, "_write", real_write)  # room again
    assert main(["sweep", str(spec), "--out", str(out), "--quiet", "--resume"]) == 0
    assert f"({8 - finished} run now, {finished} already finished, 0 failed)" in (
        capsys.readouterr().out
    )
    for name in IDENTICAL:
        assert (out / name).read_bytes() == (sweep_dir / name).read_bytes(), name


def _mount(*args: str) -> bool:
    return subprocess.run(["mount", *args], capture_output=True).returncode == 0


@pytest.fixture
def small_tmpfs(tmp_path):
    """A real file system of a few pages (root and ``mount`` needed; skipped otherwise)."""
    if not sys.platform.startswith("linux") or os.geteuid() != 0 or not shutil.which("mount"):
        pytest.skip("mounting a tmpfs needs Linux and root")
    where = tmp_path / "small"
    where.mkdir()
    if not _mount("-t", "tmpfs", "-o", "size=96k", "tmpfs", str(where)):
        pytest.skip("mount -t tmpfs is not allowed here")
    try:
        yield where
    finally:
        subprocess.run(["umount", str(where)], capture_output=True)


@pytest.mark.slow
@pytest.mark.timeout(120)
def test_a_sweep_on_a_real_full_disk_resumes_once_there_is_room(sweep_dir, small_tmpfs, tmp_path):
    spec = tmp_path / "tiny.toml"
    spec.write_text(TINY_SPEC)
    env = dict(os.environ, PYTHONPATH=str(REPO_ROOT), MPLCONFIGDIR=str(tmp_path / ".mpl"))

    def sweep(out: Path, *flags: str) -> subprocess.CompletedProcess:
        return subprocess.run(
            [sys.executable, "-m", "pareto_rovers.cli", "sweep", str(spec), "--out", str(out),
             "--quiet", *flags],
            capture_output=True, text=True, env=env, cwd=tmp_path, timeout=600,
        )  # fmt: skip

    assert _size(sweep_dir) > 96 * 1024, "the tmpfs would hold the whole sweep"
    out = small_tmpfs / "out"
    proc = sweep(out)
    assert proc.returncode == 1, proc.stderr
    assert "Traceback" not in proc.stderr and proc.stdout == ""
    lines = proc.stderr.strip().splitlines()
    assert len(lines) == 1, proc.stderr
    assert re.fullmatch(
        rf"error: cannot write {re.escape(str(out))}/.+ \(no space left on the device\): "
        rf"{len(task_files(out))} of 8 tasks finished; run again with --resume",
        lines[0],
    ), lines[0]
    assert 1 <= len(task_files(out)) < 8
    assert not list(out.rglob("*.tmp")), "a temporary file was left"
    assert _mount("-o", "remount,size=64m", str(small_tmpfs)), "could not grow the tmpfs"
    again = sweep(out, "--resume")
    assert again.returncode == 0, again.stderr
    for name in IDENTICAL:
        assert (out / name).read_bytes() == (sweep_dir / name).read_bytes(), name
