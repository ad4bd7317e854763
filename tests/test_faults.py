"""Faults a user meets, tried the way a user meets them: the CLI in a subprocess.

Each fault ends in one line on stderr, an exit code, no traceback, and nothing half-written:
an output folder that cannot be written (a parent is a file, no permission) for every
command that writes; Ctrl-C, SIGTERM and SIGHUP during a sweep (to the sweep alone or to its
whole process group, as a terminal, SLURM or systemd send them); a folder made read-only
while a sweep writes; a truncated task file; two sweeps on one folder; a damaged fronts
table; solve run twice in two processes. A full disk: ``test_full_disk.py``.
"""

from __future__ import annotations

import ctypes
import hashlib
import json
import os
import shutil
import signal
import stat
import subprocess
import sys
import time
from pathlib import Path

import pytest
import timed_problem
from conftest import (
    REPO_ROOT,
    cli_env,
    session_processes,
    task_files,
    write_half,
)

from pareto_rovers.cli import main

pytestmark = [pytest.mark.slow, pytest.mark.timeout(120)]

SPEC = """\
[sweep]
scenarios = ["half.toml"]
methods = ["weighted-sum", "nsga2"]
seeds = [0]

[payoff]
starts = 1

[methods.weighted-sum]
n_weights = 2
starts = 1

[methods.nsga2]
pop_size = 12
n_gen = 4
"""
#: Tasks of the timed sweep (``timed_problem.SPEC``), the one stopped and resumed.
N_TIMED = len(timed_problem.SEEDS)


def cli(*args: str, cwd: Path, preexec=None, timeout: float = 120) -> subprocess.CompletedProcess:
    env = cli_env(cwd)
    return subprocess.run(
        [sys.executable, "-m", "pareto_rovers.cli", *args],
        capture_output=True,
        text=True,
        env=env,
        cwd=cwd,
        timeout=timeout,
        preexec_fn=preexec,
    )


def in_process(argv: list[str], cwd: Path, monkeypatch, capsys) -> subprocess.CompletedProcess:
    """``main(argv)`` in the test process, run from ``cwd``, as a finished process's record."""
    monkeypatch.chdir(cwd)
    code = main(argv)
    captured = capsys.readouterr()
    return subprocess.CompletedProcess(argv, code, captured.out, captured.err)


def one_error_line(proc: subprocess.CompletedProcess) -> str:
    assert "Traceback" not in proc.stderr, proc.stderr
    lines = proc.stderr.strip().splitlines()
    assert len(lines) == 1, proc.stderr
    assert lines[0].startswith("error: "), proc.stderr
    return lines[0]


def snapshot(folder: Path) -> dict[str, str]:
    """Every file and folder under ``folder`` (but matplotlib's cache): content hashes."""
    out = {}
    for p in sorted(folder.rglob("*")):
        rel = p.relative_to(folder).as_posix()
        if rel.startswith(".mpl"):
            continue
        out[rel] = hashlib.sha256(p.read_bytes()).hexdigest() if p.is_file() else "dir"
    return out


def _drop_dac_override() -> None:
    """In the child: as root, give up the capability to write where permissions forbid."""
    libc = ctypes.CDLL(None, use_errno=True)
    for cap in (1, 2):  # CAP_DAC_OVERRIDE, CAP_DAC_READ_SEARCH
        if libc.prctl(24, cap, 0, 0, 0) != 0:  # PR_CAPBSET_DROP
            raise OSError(ctypes.get_errno(), "prctl(PR_CAPBSET_DROP)")


def unprivileged():
    """A ``preexec_fn`` under which folder permissions hold (root drops DAC override)."""
    if os.geteuid() != 0:
        return None
    if not sys.platform.startswith("linux"):
        pytest.skip("dropping root's override needs Linux")
    probe = subprocess.run(["true"], preexec_fn=_drop_dac_override, capture_output=True)
    if probe.returncode != 0:
        pytest.skip("cannot drop CAP_DAC_OVERRIDE here")
    return _drop_dac_override


@pytest.fixture(scope="module")
def work(tmp_path_factory) -> Path:
    """A folder with the scenario, the spec and a finished sweep (``done``)."""
    folder = tmp_path_factory.mktemp("faults")
    write_half(folder)  # Simulation I on half its horizon (conftest's): its sweep, its solves
    (folder / "spec.toml").write_text(SPEC, encoding="utf-8")
    (folder / "slow.toml").write_text(timed_problem.SPEC, encoding="utf-8")
    proc = cli("sweep", "spec.toml", "--out", "done", "--quiet", cwd=folder)
    assert proc.returncode == 0, proc.stderr
    return folder


# ---------------------------------------------------------------------------------------
# output folders that cannot be written
# ---------------------------------------------------------------------------------------

COMMANDS = {
    "sweep": lambda out: ["sweep", "spec.toml", "--out", out, "--quiet"],
    "solve": lambda out: ["solve", "half.toml", "--starts", "1", "--out", out],
    "plot": lambda out: ["plot", "done", "--out", out],
    "animate": lambda out: ["animate", "done", "--scenario", "half", "--out", out],
    "explore": lambda out: ["explore", "done", "--out", out],
    "report": lambda out: ["report", "done", "--out", out],
    "compare": lambda out: ["compare", "done", "--out", out],
}


@pytest.mark.parametrize("command", list(COMMANDS))
def test_out_under_a_file_is_refused_in_one_line(work, command, tmp_path, monkeypatch, capsys):
    blocker = tmp_path / "a-file"
    blocker.write_text("not a folder\n", encoding="utf-8")
    out = blocker / "out"
    before = snapshot(work), snapshot(tmp_path)
    proc = in_process(COMMANDS[command](str(out)), work, monkeypatch, capsys)
    assert proc.returncode == 2, proc.stderr
    line = one_error_line(proc)
    assert str(out) in line and f"{blocker} is a file" in line, line
    assert proc.stdout == "" or command == "solve"  # solve prints its result only on success
    assert (snapshot(work), snapshot(tmp_path)) == before


@pytest.mark.parametrize("command", list(COMMANDS))
def test_out_without_permission_is_refused_in_one_line(work, command, tmp_path_factory):
    preexec = unprivileged()
    locked = tmp_path_factory.mktemp("locked")
    locked.chmod(0o555)
    out = locked / "out"
    try:
        before = snapshot(work), snapshot(locked)
        proc = cli(*COMMANDS[command](str(out)), cwd=work, preexec=preexec)
        assert proc.returncode == 2, proc.stderr
        line = one_error_line(proc)
        assert str(out) in line and "permission denied" in line, line
        assert (snapshot(work), snapshot(locked)) == before
    finally:
        locked.chmod(0o755)


def test_report_into_a_folder_without_permission_is_refused(work, tmp_path):
    preexec = unprivileged()
    copy = tmp_path / "done"
    shutil.copytree(work / "done", copy)
    for p in [copy, *copy.rglob("*")]:
        p.chmod(p.stat().st_mode & ~(stat.S_IWUSR | stat.S_IWGRP | stat.S_IWOTH))
    try:
        before = snapshot(copy)
        proc = cli("report", str(copy), cwd=work, preexec=preexec)
        assert proc.returncode == 2, proc.stderr
        line = one_error_line(proc)
        assert str(copy) in line and "permission denied" in line, line
        assert snapshot(copy) == before
    finally:
        for p in [copy, *copy.rglob("*")]:
            p.chmod(p.stat().st_mode | stat.S_IWUSR)


def test_report_with_figures_blocked_by_a_file_is_refused(work, tmp_path):
    copy = tmp_path / "done"
    shutil.copytree(work / "done", copy)
    (copy / "figures").write_text("in the way\n", encoding="utf-8")
    before = snapshot(copy)
    proc = cli("report", str(copy), cwd=work)
    assert proc.returncode == 2, proc.stderr
    line = one_error_line(proc)
    assert str(copy / "figures") in line and "not a folder" in line, line
    assert snapshot(copy) == before


# ---------------------------------------------------------------------------------------
# Ctrl-C and stop signals during a sweep
# ---------------------------------------------------------------------------------------


def _start_slow_sweep(work: Path, out: Path | str, *flags: str, preexec=None) -> subprocess.Popen:
    """Start the timed sweep in its own session and wait until a task has finished."""
    env = cli_env(work)
    cmd = [sys.executable, "-m", "pareto_rovers.cli", "sweep", "slow.toml", "--out", str(out),
           "--quiet", *flags]  # fmt: skip

    def child() -> None:
        # as started from a terminal: a background shell ignores Ctrl-C, nohup the hangup
        for sig in (signal.SIGINT, signal.SIGTERM, signal.SIGHUP):
            signal.signal(sig, signal.SIG_DFL)
        if preexec is not None:
            preexec()

    proc = subprocess.Popen(
        cmd,
        stdout=subprocess.PIPE,
        stderr=subprocess.PIPE,
        text=True,
        env=env,
        cwd=work,
        start_new_session=True,
        preexec_fn=child,
    )
    deadline = time.monotonic() + 60
    while time.monotonic() < deadline and proc.poll() is None:
        if task_files(work / out):
            break
        time.sleep(0.02)
    assert proc.poll() is None, "the sweep ended before the fault; give it more work"
    return proc


def _no_process_left(sid: int) -> None:
    """The sweep's session holds no process any more (the process table, polled with a bound)."""
    if not sys.platform.startswith("linux"):
        return
    deadline = time.monotonic() + 10
    while session_processes(sid) and time.monotonic() < deadline:
        time.sleep(0.05)
    assert session_processes(sid) == [], "worker processes outlived the sweep"


def _stopped_in_one_line(proc, stdout: str, stderr: str, out: Path, code: int) -> tuple[str, int]:
    """What every stop leaves: its exit code, one line, some tasks kept, nothing else.

    Returns the line and the number of stored tasks.
    """
    assert proc.returncode == code, stderr
    assert "Traceback" not in stderr and stdout == ""
    lines = stderr.strip().splitlines()
    assert len(lines) == 1, stderr
    finished = len(task_files(out))
    assert 1 <= finished < N_TIMED
    assert not list(out.rglob("*.tmp")), "a temporary file was left"
    _no_process_left(proc.pid)
    return lines[0], finished


def _resume_gives_the_reference(work: Path, out: Path, finished: int, reference: Path) -> None:
    again = cli("sweep", "slow.toml", "--out", str(out), "--quiet", "--resume", cwd=work)
    assert again.returncode == 0, again.stderr
    assert f"({N_TIMED - finished} run now, {finished} already finished, 0 failed)" in again.stdout
    for name in ("fronts.parquet", "traces.parquet", "sweep.json"):
        assert (out / name).read_bytes() == (reference / name).read_bytes(), name


@pytest.fixture(scope="module")
def slow_reference(work) -> Path:
    """The timed sweep, undisturbed (on two processes: the files do not depend on it)."""
    proc = cli("sweep", "slow.toml", "--out", "undisturbed", "--quiet", "--workers", "2", cwd=work)
    assert proc.returncode == 0, proc.stderr
    return work / "undisturbed"


STOPS = {
    # name: signal, to the whole group?, workers, the line's first words, exit code
    "ctrl-c serial": (signal.SIGINT, True, "1", "interrupted", 130),
    "ctrl-c 2 workers": (signal.SIGINT, True, "2", "interrupted", 130),
    "kill 2 workers": (signal.SIGTERM, False, "2", "terminated", 143),
    "batch system 2 workers": (signal.SIGTERM, True, "2", "terminated", 143),
    "hangup serial": (signal.SIGHUP, False, "1", "hung up", 129),
    "hangup 2 workers": (signal.SIGHUP, True, "2", "hung up", 129),
}


@pytest.mark.parametrize("stop", list(STOPS))
def test_a_stopped_sweep_keeps_finished_tasks_and_resume_completes(work, stop, slow_reference):
    sig, group, workers, words, code = STOPS[stop]
    out = work / ("stopped-" + stop.replace(" ", "-"))
    proc = _start_slow_sweep(work, out, "--workers", workers)
    if group:  # a terminal, SLURM, systemd: every process of the job
        os.killpg(proc.pid, sig)
    else:  # kill, docker stop: the sweep alone
        proc.send_signal(sig)
    stdout, stderr = proc.communicate(timeout=120)
    line, finished = _stopped_in_one_line(proc, stdout, stderr, out, code)
    assert line == f"{words}: {finished} of {N_TIMED} tasks finished; run again with --resume"
    _resume_gives_the_reference(work, out, finished, slow_reference)


def test_a_sweep_started_with_nohup_survives_the_hangup(work, slow_reference):
    out = work / "nohup"
    proc = _start_slow_sweep(
        work, out, "--workers", "2", preexec=lambda: signal.signal(signal.SIGHUP, signal.SIG_IGN)
    )
    os.killpg(proc.pid, signal.SIGHUP)  # the terminal closes
    stdout, stderr = proc.communicate(timeout=300)
    assert proc.returncode == 0, stderr
    assert stderr == "" and f"({N_TIMED} run now, 0 already finished, 0 failed)" in stdout
    for name in ("fronts.parquet", "traces.parquet", "sweep.json"):
        assert (out / name).read_bytes() == (slow_reference / name).read_bytes(), name


def test_a_folder_made_read_only_mid_sweep_ends_in_one_line(work, slow_reference):
    preexec = unprivileged()
    out = work / "made-read-only"
    proc = _start_slow_sweep(work, out, "--workers", "2", preexec=preexec)
    blocked = [out / "tasks", out / "csv"]
    try:
        for sub in blocked:
            sub.chmod(0o555)
        stdout, stderr = proc.communicate(timeout=300)
    finally:
        for sub in blocked:
            sub.chmod(0o755)
    line, finished = _stopped_in_one_line(proc, stdout, stderr, out, 1)
    assert line.startswith(f"error: cannot write {out}/"), line
    assert line.endswith(
        f" (permission denied): {finished} of {N_TIMED} tasks finished; run again with --resume"
    ), line
    _resume_gives_the_reference(work, out, finished, slow_reference)


# ---------------------------------------------------------------------------------------
# what already held, tried as a user
# ---------------------------------------------------------------------------------------


def test_truncated_task_file_is_recomputed_on_resume(work, tmp_path):
    copy = tmp_path / "done"
    shutil.copytree(work / "done", copy)
    task = copy / "tasks" / "half__nsga2__seed0.parquet"
    original = task.read_bytes()
    task.write_bytes(original[: len(original) // 2])
    proc = cli("sweep", "spec.toml", "--out", str(copy), "--quiet", "--resume", cwd=work)
    assert proc.returncode == 0, proc.stderr
    assert "(1 run now, 1 already finished, 0 failed)" in proc.stdout
    assert task.read_bytes() != original[: len(original) // 2]
    for name in ("fronts.parquet", "traces.parquet", "sweep.json"):
        assert (copy / name).read_bytes() == (work / "done" / name).read_bytes(), name


def test_two_sweeps_on_one_folder_end_with_the_right_fronts(work):
    env = cli_env(work)
    cmd = [sys.executable, "-m", "pareto_rovers.cli", "sweep", "spec.toml", "--out", "twice",
           "--resume", "--quiet"]  # fmt: skip
    procs = [
        subprocess.Popen(
            cmd, stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True, env=env, cwd=work
        )  # fmt: skip
        for _ in range(2)
    ]
    results = [p.communicate(timeout=600) for p in procs]
    for p, (_, stderr) in zip(procs, results, strict=True):
        assert p.returncode == 0, stderr
        assert "Traceback" not in stderr
    # one of them ran the tasks; the other waited, then found them finished
    ran = sorted(int(s.split(" run now")[0].rsplit("(", 1)[1]) for s, _ in results)
    assert ran == [0, 2], [s for s, _ in results]
    for name in ("fronts.parquet", "traces.parquet", "sweep.json"):
        assert (work / "twice" / name).read_bytes() == (work / "done" / name).read_bytes(), name
    assert not list((work / "twice").rglob("*.tmp"))


@pytest.mark.parametrize("command", ["compare", "plot", "report", "animate"])
def test_damaged_fronts_table_is_refused_in_one_line(work, tmp_path, command, monkeypatch, capsys):
    copy = tmp_path / "done"
    shutil.copytree(work / "done", copy)
    fronts = copy / "fronts.parquet"
    fronts.write_bytes(fronts.read_bytes()[:100])
    before = snapshot(copy)
    args = [command, str(copy)] + (["--scenario", "half"] if command == "animate" else [])
    proc = in_process(args, work, monkeypatch, capsys)
    assert proc.returncode == 2, proc.stderr
    line = one_error_line(proc)
    assert "fronts.parquet" in line and "not a readable parquet file" in line, line
    assert snapshot(copy) == before


def test_solve_is_deterministic_across_processes(work):
    records = []
    for k in range(2):
        proc = cli("solve", "half.toml", "--starts", "1", "--seed", "3", "--out", f"sol{k}",
                   cwd=work)  # fmt: skip
        assert proc.returncode == 0, proc.stderr
        record = json.loads((work / f"sol{k}" / "solution.json").read_text(encoding="utf-8"))
        assert record["format"] == "pareto_rovers.solution/1"
        records.append({k: v for k, v in record.items() if k not in ("seconds", "payoff")})
        records[-1]["payoff"] = {k: v for k, v in record["payoff"].items() if k != "seconds"}
    assert records[0] == records[1]
    assert records[0]["feasible"] is True


DYING = """\
import os

from pymoo.core.problem import Problem

class Dying(Problem):
    def __init__(self):
        super().__init__(n_var=2, n_obj=2, xl=0.0, xu=1.0)

    def _evaluate(self, x, out, *args, **kwargs):
        os._exit(3)  # the worker process dies, as when killed or out of memory
"""


def test_a_worker_that_dies_fails_its_tasks_in_one_line_each(tmp_path):
    (tmp_path / "dying_problem.py").write_text(DYING, encoding="utf-8")
    spec = '[sweep]\nscenarios = ["dying_problem:Dying"]\nmethods = ["nsga2"]\nseeds = [0, 1]\n'
    spec += "[methods.nsga2]\npop_size = 8\nn_gen = 2\n"
    (tmp_path / "spec.toml").write_text(spec, encoding="utf-8")
    env = dict(
        os.environ,
        PYTHONPATH=os.pathsep.join([str(REPO_ROOT), str(tmp_path)]),
        MPLCONFIGDIR=str(tmp_path / ".mpl"),
    )
    proc = subprocess.run(
        [sys.executable, "-m", "pareto_rovers.cli", "sweep", "spec.toml", "--out", "out",
         "--quiet", "--workers", "2"],
        capture_output=True, text=True, env=env, cwd=tmp_path, timeout=300,
    )  # fmt: skip
    assert proc.returncode == 1, proc.stderr
    assert "Traceback" not in proc.stderr
    lines = proc.stderr.strip().splitlines()
    assert len(lines) == 2 and all("worker process died" in line for line in lines), lines
    assert (tmp_path / "out" / "fronts.parquet").exists()


def test_out_below_a_folder_that_cannot_be_entered_is_refused(work, tmp_path_factory):
    preexec = unprivileged()
    closed = tmp_path_factory.mktemp("closed")
    closed.chmod(0o000)
    out = closed / "sub" / "figs"
    try:
        proc = cli("plot", "done", "--out", str(out), cwd=work, preexec=preexec)
        assert proc.returncode == 2, proc.stderr
        line = one_error_line(proc)
        assert str(out) in line and "permission denied" in line, line
    finally:
        closed.chmod(0o755)
