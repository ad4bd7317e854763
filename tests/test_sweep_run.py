"""Sweeps run the way a user runs them: the CLI in a subprocess, killed, resumed, distributed.

The four-method sweep of conftest (its uninterrupted serial run is the reference, shared
with test_hybrid) runs again SIGKILLed mid-way and resumed, on two local processes and on a
real Dask ``LocalCluster``: each must leave the same bytes. The Dask faults (a busy worker
killed mid-sweep; a scheduler that goes away, then a resume on another cluster) run the
timed problem of ``timed_problem.py``, whose tasks take a known short time, against its own
undisturbed run. The reference run's stored rover points are then re-checked by the
plain-loop reference model.
"""

from __future__ import annotations

import hashlib
import os
import re
import shutil
import signal
import subprocess
import sys
import time
from pathlib import Path

import numpy as np
import pandas as pd
import pytest
import timed_problem
from conftest import (
    FOUR_METHOD_SPEC,
    cli_env,
    task_files,
    write_four_method_spec,
)
from reference_model import reference_evaluate, reference_recheck

from pareto_rovers import evaluate_designs, load_scenario
from pareto_rovers.cli import main
from pareto_rovers.front import KEY_COLUMNS, nondominated_mask
from pareto_rovers.storage import read_parquet_with_meta
from pareto_rovers.storage.sweep_results import load_sweep

pytestmark = [pytest.mark.slow, pytest.mark.timeout(240)]

METHODS = ["weighted-sum", "epsilon-constraint", "nsga2", "hybrid"]
SEEDS = [0]
SCENARIOS = ["half", "halfb", "zdt1"]
N_TASKS = len(SCENARIOS) * len(METHODS) * len(SEEDS)
#: The sweep every run here makes (conftest's, shared with test_hybrid).
SPEC = FOUR_METHOD_SPEC
#: Files every run must leave byte for byte the same (plus every csv/*.csv).
IDENTICAL = ["fronts.parquet", "traces.parquet", "sweep.json"]


def sweep_cmd(spec: Path, out: Path, *extra: str) -> list[str]:
    return [sys.executable, "-m", "pareto_rovers.cli", "sweep", str(spec), "--out", str(out),
            "--quiet", *extra]  # fmt: skip


def run_cli(spec: Path, out: Path, *extra: str) -> subprocess.CompletedProcess:
    return subprocess.run(
        sweep_cmd(spec, out, *extra), capture_output=True, text=True, env=cli_env(),
        cwd=spec.parent, timeout=600,
    )  # fmt: skip


def snapshot(folder: Path) -> dict[str, tuple[int, str]]:
    """Every file under ``folder``: mtime and content hash."""
    return {
        str(p.relative_to(folder)): (
            p.stat().st_mtime_ns,
            hashlib.sha256(p.read_bytes()).hexdigest(),
        )
        for p in sorted(folder.rglob("*"))
        if p.is_file()
    }


def assert_same_sweep_files(a: Path, b: Path, n_tasks: int = N_TASKS) -> None:
    for name in IDENTICAL:
        assert (a / name).read_bytes() == (b / name).read_bytes(), name
    csv_a = sorted(p.name for p in (a / "csv").glob("*.csv"))
    csv_b = sorted(p.name for p in (b / "csv").glob("*.csv"))
    assert csv_a == csv_b and len(csv_a) == n_tasks
    for name in csv_a:
        assert (a / "csv" / name).read_bytes() == (b / "csv" / name).read_bytes(), name
    runs_a, meta_a = read_parquet_with_meta(a / "runs.parquet")
    runs_b, meta_b = read_parquet_with_meta(b / "runs.parquet")
    assert meta_a == meta_b
    pd.testing.assert_frame_equal(
        runs_a.drop(columns="seconds"), runs_b.drop(columns="seconds"), check_exact=True
    )
    assert [p.name for p in task_files(a)] == [p.name for p in task_files(b)]


def one_error_line(err: str) -> str:
    lines = err.strip().splitlines()
    assert len(lines) == 1, err
    assert lines[0].startswith("error: "), err
    return lines[0]


@pytest.fixture(scope="module")
def spec(four_methods_built) -> Path:
    """The shared spec file (read only: runs compared with the reference run use it)."""
    return four_methods_built / "spec.toml"


@pytest.fixture(scope="module")
def work(tmp_path_factory) -> Path:
    """This module's folder for the sweeps it runs."""
    return tmp_path_factory.mktemp("sweep_run")


@pytest.fixture(scope="module")
def reference_run(four_methods_built) -> Path:
    """An uninterrupted serial run (conftest's; stderr was empty)."""
    return four_methods_built / "uninterrupted"


@pytest.fixture(scope="module")
def resumed_run(spec, work, reference_run):
    """A run SIGKILLed once a task file exists, then resumed; also what the kill left."""
    out = work / "killed"
    proc = subprocess.Popen(
        sweep_cmd(spec, out), stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL,
        env=cli_env(), cwd=spec.parent,
    )  # fmt: skip
    deadline = time.monotonic() + 300
    try:
        while proc.poll() is None and time.monotonic() < deadline:
            if (out / "tasks").is_dir() and task_files(out):
                proc.send_signal(signal.SIGKILL)
                break
            time.sleep(0.02)
    finally:
        if proc.poll() is None and time.monotonic() >= deadline:
            proc.kill()
        proc.wait(timeout=60)
    really_killed = proc.returncode == -signal.SIGKILL
    if not really_killed:  # finished before the kill: simulate one by removing results
        assert proc.returncode == 0
        for p in task_files(out)[::2]:
            p.unlink()
        (out / "fronts.parquet").unlink()
    left = len(task_files(out))
    kill = {"really_killed": really_killed, "left": left,
            "fronts_existed": (out / "fronts.parquet").exists()}  # fmt: skip
    again = run_cli(spec, out, "--resume")
    assert again.returncode == 0, again.stderr
    return out, kill, again


# ---------------------------------------------------------------------------------------
# the reference run
# ---------------------------------------------------------------------------------------


def test_uninterrupted_run_writes_every_table(reference_run):
    out = reference_run
    runs, _ = read_parquet_with_meta(out / "runs.parquet")
    assert len(runs) == N_TASKS
    assert set(runs["status"]) == {"ok"}, runs[["task_id", "status", "message"]]
    assert runs["task_id"].tolist() == [
        f"{s}__{m}__seed{k}" for s in SCENARIOS for m in METHODS for k in SEEDS
    ]
    assert len(task_files(out)) == N_TASKS
    data = load_sweep(out)
    assert data.scenarios == SCENARIOS
    counts = data.fronts.groupby(["scenario", "method", "seed"]).size()
    np.testing.assert_array_equal(
        counts.reindex(pd.MultiIndex.from_frame(runs[["scenario", "method", "seed"]])).to_numpy(),
        runs["n_points"].to_numpy(),
    )
    # evolutionary tasks (nsga2 and hybrid) have traces: NSGA-II's 10 generations each, the
    # hybrid's loop steps
    assert set(data.traces["method"]) == {"nsga2", "hybrid"}
    steps = data.traces.groupby("task_id").size()
    for t in data.tasks:
        method = data.method(t)
        if method == "nsga2":
            assert steps[t] == 10, t
        elif method == "hybrid":
            assert steps[t] == data.tasks[t]["loop"]["steps"] > 0, t


def test_twin_scenario_is_a_relabelled_copy(reference_run):
    """halfb differs from half only in name and a1: its fronts are half's, relabelled."""
    data = load_sweep(reference_run)
    a = data.fronts[data.fronts["scenario"] == "half"].dropna(axis=1, how="all")
    b = data.fronts[data.fronts["scenario"] == "halfb"].dropna(axis=1, how="all")
    assert len(a) > 0
    pd.testing.assert_frame_equal(
        a.drop(columns="scenario").reset_index(drop=True),
        b.drop(columns="scenario").reset_index(drop=True),
        check_exact=True,
    )
    for method in METHODS:
        meta = data.tasks[f"halfb__{method}__seed0"]
        assert meta["reused_from"] == f"half__{method}__seed0"


# ---------------------------------------------------------------------------------------
# resume after a kill
# ---------------------------------------------------------------------------------------


def test_kill_landed_mid_run(resumed_run):
    _, kill, _ = resumed_run
    assert kill["really_killed"], "the sweep finished before the kill; increase its work"
    assert not kill["fronts_existed"]
    assert 1 <= kill["left"] < N_TASKS


def test_resume_runs_only_unfinished_tasks(resumed_run):
    _, kill, again = resumed_run
    m = re.search(
        r"(\d+) tasks on this process \((\d+) run now, (\d+) already finished", again.stdout
    )
    assert m, again.stdout
    total, ran, skipped = map(int, m.groups())
    assert total == N_TASKS
    assert skipped == kill["left"]
    assert ran == N_TASKS - kill["left"]


def test_resume_after_kill_leaves_identical_files(resumed_run, reference_run):
    out, _, _ = resumed_run
    assert_same_sweep_files(reference_run, out)
    assert not list(out.rglob("*.tmp")), "temporary files left behind"


def test_resume_of_a_finished_sweep_changes_nothing(spec, reference_run, tmp_path):
    out = tmp_path / "done"
    shutil.copytree(reference_run, out)
    proc = run_cli(spec, out, "--resume")
    assert proc.returncode == 0, proc.stderr
    assert f"(0 run now, {N_TASKS} already finished, 0 failed)" in proc.stdout
    assert_same_sweep_files(reference_run, out)


def test_resume_recomputes_a_task_written_by_another_version(spec, reference_run, tmp_path):
    from pareto_rovers.storage import write_parquet

    out = tmp_path / "old"
    shutil.copytree(reference_run, out)
    # ZDT1's NSGA-II task (a cheap one), stored by an older pareto_rovers
    path = next(p for p in task_files(out) if p.name == "zdt1__nsga2__seed0.parquet")
    df, meta = read_parquet_with_meta(path)
    # the same task, stored by an older pareto_rovers: its numbers may be another code's
    old = {**meta, "versions": {**meta["versions"], "pareto_rovers": "0.1.0"}}
    write_parquet(path, df, old)
    proc = run_cli(spec, out, "--resume")
    assert proc.returncode == 0, proc.stderr
    assert f"(1 run now, {N_TASKS - 1} already finished, 0 failed)" in proc.stdout
    assert read_parquet_with_meta(path)[1]["versions"] == meta["versions"]
    assert_same_sweep_files(reference_run, out)


def test_non_empty_out_is_refused_without_resume(spec, reference_run, capsys):
    before = snapshot(reference_run)
    code = main(["sweep", str(spec), "--out", str(reference_run), "--quiet"])
    captured = capsys.readouterr()
    assert code == 2
    line = one_error_line(captured.err)
    assert str(reference_run) in line and "not empty" in line and "--resume" in line
    assert captured.out == ""
    assert snapshot(reference_run) == before


@pytest.mark.parametrize("change", ["other-spec", "seeds-flag", "methods-flag"])
def test_resume_with_a_different_spec_is_refused(spec, reference_run, capsys, change, tmp_path):
    before = snapshot(reference_run)
    args = ["sweep", str(spec), "--out", str(reference_run), "--resume", "--quiet"]
    if change == "other-spec":
        other = write_four_method_spec(tmp_path)
        other.write_text(SPEC.replace("n_gen = 10\n", "n_gen = 11\n", 1), encoding="utf-8")
        args[1] = str(other)
    elif change == "seeds-flag":
        args += ["--seeds", "1"]
    else:
        args += ["--methods", "nsga2"]
    code = main(args)
    captured = capsys.readouterr()
    assert code == 2
    line = one_error_line(captured.err)
    assert "sweep.json" in line and "different sweep" in line
    assert snapshot(reference_run) == before


def test_resume_into_a_folder_without_a_sweep_is_refused(spec, tmp_path, capsys):
    out = tmp_path / "stuff"
    out.mkdir()
    (out / "notes.txt").write_text("mine\n", encoding="utf-8")
    code = main(["sweep", str(spec), "--out", str(out), "--resume", "--quiet"])
    captured = capsys.readouterr()
    assert code == 2
    line = one_error_line(captured.err)
    assert str(out) in line and "sweep.json" in line
    assert sorted(p.name for p in out.iterdir()) == ["notes.txt"]


# ---------------------------------------------------------------------------------------
# executors
# ---------------------------------------------------------------------------------------


def test_two_local_processes_give_identical_files(spec, work, reference_run):
    out = work / "workers2"
    proc = run_cli(spec, out, "--workers", "2")
    assert proc.returncode == 0, proc.stderr
    assert "on 2 local processes" in proc.stdout
    assert_same_sweep_files(reference_run, out)


@pytest.fixture(scope="module")
def cluster():
    """One Dask ``LocalCluster`` for the tests that do not kill or close it."""
    with _local_cluster() as c:
        yield c


def test_dask_local_cluster_gives_identical_files(spec, work, reference_run, cluster):
    out = work / "dask"
    address = cluster.scheduler_address
    proc = run_cli(spec, out, "--scheduler", address)
    assert proc.returncode == 0, proc.stderr[-3000:]
    assert f"on Dask scheduler {address}" in proc.stdout
    assert_same_sweep_files(reference_run, out)


def _local_cluster():
    distributed = pytest.importorskip("distributed")
    return distributed.LocalCluster(
        n_workers=2, threads_per_worker=1, processes=True, dashboard_address=":0"
    )


def _start_sweep(spec: Path, out: Path, *extra: str) -> subprocess.Popen:
    return subprocess.Popen(
        sweep_cmd(spec, out, *extra), stdout=subprocess.PIPE, stderr=subprocess.PIPE,
        text=True, env=cli_env(), cwd=spec.parent,
    )  # fmt: skip


def _wait(proc: subprocess.Popen, condition, what: str) -> None:
    """Poll ``condition`` (bounded); fail if the sweep ends first or it never holds."""
    deadline = time.monotonic() + 300
    while not condition():
        assert proc.poll() is None, f"the sweep ended before {what}"
        assert time.monotonic() < deadline, f"gave up waiting for {what}"
        time.sleep(0.02)


#: Tasks of the timed sweep (``timed_problem``: a known short time each), the one the Dask
#: fault tests stop and resume.
N_TIMED = len(timed_problem.SEEDS)


@pytest.fixture(scope="module")
def timed_spec(work) -> Path:
    path = work / "timed.toml"
    path.write_text(timed_problem.SPEC, encoding="utf-8")
    return path


@pytest.fixture(scope="module")
def timed_reference(timed_spec) -> Path:
    """The timed sweep, undisturbed (on two local processes: the files do not depend on it)."""
    out = timed_spec.parent / "timed-reference"
    proc = run_cli(timed_spec, out, "--workers", "2")
    assert proc.returncode == 0, proc.stderr
    return out


def test_a_dask_worker_killed_mid_sweep_changes_no_front(timed_spec, work, timed_reference):
    out = work / "dask-worker-killed"
    with _local_cluster() as cluster:
        proc = _start_sweep(timed_spec, out, "--scheduler", cluster.scheduler_address)
        try:
            busy: list = []

            def a_worker_is_busy() -> bool:
                if not task_files(out):
                    return False
                try:  # the scheduler's own thread changes its tables meanwhile
                    workers = list(cluster.scheduler.workers.values())
                except RuntimeError:
                    return False
                for ws in workers:
                    if ws.processing:
                        busy[:] = [ws.address, len(task_files(out))]
                        return True
                return False

            _wait(proc, a_worker_is_busy, "a task had finished and another was running")
            nanny = next(n for n in cluster.workers.values() if n.worker_address == busy[0])
            os.kill(nanny.pid, signal.SIGKILL)  # its nanny starts a new one
            stdout, stderr = proc.communicate(timeout=600)
        finally:
            if proc.poll() is None:
                proc.kill()
    assert busy[1] < N_TIMED, "every task had finished before the kill"
    assert proc.returncode == 0, stderr[-3000:]
    assert f"({N_TIMED} run now, 0 already finished, 0 failed)" in stdout
    assert_same_sweep_files(timed_reference, out, N_TIMED)


def test_a_lost_scheduler_ends_in_one_line_and_resume_on_a_new_cluster_completes(
    timed_spec, work, timed_reference, cluster
):
    out = work / "dask-scheduler-lost"
    lost = _local_cluster()
    try:
        address = lost.scheduler_address
        proc = _start_sweep(timed_spec, out, "--scheduler", address)
        try:
            _wait(proc, lambda: task_files(out), "a task had finished")
        finally:
            lost.close()
        stdout, stderr = proc.communicate(timeout=120)
    finally:
        lost.close()
        if proc.poll() is None:
            proc.kill()
    assert proc.returncode == 1, stderr[-3000:]
    assert "Traceback" not in stderr and stdout == ""
    line = one_error_line(stderr)
    finished = len(task_files(out))
    assert line == (
        f"error: lost the Dask scheduler {address}: {finished} of {N_TIMED} tasks finished; "
        "run again with --resume"
    )
    assert 1 <= finished < N_TIMED
    assert not list(out.rglob("*.tmp"))
    # resumed on another cluster (the shared one: its scheduler was never this sweep's)
    resumed = run_cli(timed_spec, out, "--resume", "--scheduler", cluster.scheduler_address)
    assert resumed.returncode == 0, resumed.stderr[-3000:]
    assert f"{N_TIMED - finished} run now, {finished} already finished, 0 failed" in resumed.stdout
    assert_same_sweep_files(timed_reference, out, N_TIMED)


def test_unreachable_scheduler_is_refused_before_anything_is_written(
    spec, tmp_path, capsys, monkeypatch
):
    pytest.importorskip("distributed")
    from pareto_rovers.sweep import executors

    # the CLI's own path (flags -> make_executor -> DaskExecutor), waiting 1 s, not 10 s
    monkeypatch.setattr(executors.DaskExecutor.__init__, "__defaults__", (1.0,))
    out = tmp_path / "never"
    monkeypatch.chdir(tmp_path)
    code = main(["sweep", str(spec), "--out", str(out), "--scheduler", "tcp://127.0.0.1:1"])
    captured = capsys.readouterr()
    assert code == 2
    line = one_error_line(captured.err)
    assert line.startswith("error: --scheduler: ") and "tcp://127.0.0.1:1" in line
    assert captured.out == ""
    assert not out.exists()
    assert list(tmp_path.iterdir()) == []


# ---------------------------------------------------------------------------------------
# every stored rover point, re-checked
# ---------------------------------------------------------------------------------------


def test_every_stored_rover_point_is_rechecked_by_the_reference(reference_run, half):
    data = load_sweep(reference_run)
    scenario = load_scenario(reference_run.parent / "half.toml")
    assert scenario == half
    assert data.scenario("half").to_toml() == scenario.to_toml()
    rows = data.fronts[data.fronts["scenario"].isin(["half", "halfb"])]
    rows = rows.dropna(axis=1, how="all")
    assert set(rows["method"]) == set(METHODS)
    X = rows[[c for c in rows.columns if c not in KEY_COLUMNS]].to_numpy(float)
    assert X.shape == (len(rows), 3 * 4 + 10)  # weights, headings
    ev = evaluate_designs(scenario, X)
    # the toolkit re-derives every stored objective bit for bit, and calls every point feasible
    np.testing.assert_array_equal(ev.f1, rows["f1"].to_numpy())
    np.testing.assert_array_equal(ev.f2, rows["f2"].to_numpy())
    assert ev.feasible.all()
    assert rows["feasible"].all()
    end = ev.trajectory.end(scenario.leader)
    assert np.all(np.abs(end - scenario.target_array) <= 1e-6)
    # the plain-loop reference agrees (f1 up to the documented boundary ambiguity)
    for x, f1, f2 in zip(X, rows["f1"], rows["f2"], strict=True):
        r = reference_evaluate(scenario, list(x))
        assert r["feasible"], [c for c in r["checks"] if not c[1]][:3]
        assert reference_recheck(scenario, list(x), f1=f1, f2=f2, feasible=True) == []


def test_every_stored_front_is_non_dominated_and_sorted(reference_run):
    data = load_sweep(reference_run)
    for scenario in data.scenarios:
        for task_id in data.task_ids(scenario):
            front = data.front(task_id)
            assert len(front) > 0, task_id
            assert nondominated_mask(front.F).all(), task_id
            assert np.all(np.diff(front.f1) >= 0), task_id
            csv = pd.read_csv(reference_run / "csv" / f"{task_id}.csv")
            np.testing.assert_array_equal(csv["f1"].to_numpy(), front.f1)
            np.testing.assert_array_equal(csv["f2"].to_numpy(), front.f2)
