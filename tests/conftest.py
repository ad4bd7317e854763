"""Shared test setup: import paths, the hypothesis profiles and the session fixtures.

What is costly to build (a sweep, a scenario) is built once per test run, shared by every
test that only reads it and, under pytest-xdist, by every worker (:func:`built_once`, a file
lock); a test that changes what it got works on a copy.
"""

from __future__ import annotations

import os
import shutil
import subprocess
import sys
import tempfile
import tomllib
from collections.abc import Callable
from pathlib import Path

# The suite runs three pytest-xdist workers on two cores: the compiled kernel takes one thread
# in each (and in the processes they start) instead of one per core; a design's numbers do not
# depend on it (test_kernel runs a batch on two threads in a process of its own).
os.environ.setdefault("NUMBA_NUM_THREADS", "1")

import pytest  # noqa: E402
from filelock import FileLock  # noqa: E402
from hypothesis import HealthCheck, settings
from hypothesis.configuration import set_hypothesis_home_dir

TESTS_DIR = Path(__file__).resolve().parent
REPO_ROOT = TESTS_DIR.parent
CONFIGS_DIR = REPO_ROOT / "configs"

# ``import reference_model`` from the tests (and ``pareto_rovers`` without an install).
for p in (str(TESTS_DIR), str(REPO_ROOT)):
    if p not in sys.path:
        sys.path.insert(0, p)

# Hypothesis keeps its files (an example database, caches) in a temporary folder, never in
# the work tree; "ci" (default): deterministic, no example database at all.
set_hypothesis_home_dir(tempfile.mkdtemp(prefix="pareto-rovers-hypothesis-"))
# "dev": random exploration with more examples (HYPOTHESIS_PROFILE=dev).
settings.register_profile(
    "ci",
    derandomize=True,
    database=None,
    deadline=None,
    max_examples=60,
    suppress_health_check=[HealthCheck.too_slow],
)
settings.register_profile(
    "dev",
    database=None,
    deadline=None,
    max_examples=400,
    suppress_health_check=[HealthCheck.too_slow],
)
settings.load_profile(os.environ.get("HYPOTHESIS_PROFILE", "ci"))

#: A tiny sweep: Simulation I and ZDT1, a 3-point weighted sum and a small NSGA-II, seeds 0-1.
TINY_SPEC = f"""
[sweep]
scenarios = ["{(CONFIGS_DIR / "sim1.toml").as_posix()}", "pymoo:zdt1"]
methods = ["weighted-sum", "nsga2"]
seeds = [0, 1]

[payoff]
starts = 1

[methods.weighted-sum]
n_weights = 3
starts = 1

[methods.nsga2]
pop_size = 12
n_gen = 6
"""


#: Every front method on :func:`half_text`'s Simulation I on half the horizon, its twin
#: ``halfb`` (another name and a1 = 0.3) and ZDT1, seed 0, small options: the sweep
#: test_sweep_run and test_hybrid both read.
FOUR_METHOD_SPEC = """\
[sweep]
scenarios = ["half.toml", "halfb.toml", "pymoo:zdt1"]
methods = ["weighted-sum", "epsilon-constraint", "nsga2", "hybrid"]
seeds = [0]

[payoff]
starts = 1

[methods.weighted-sum]
n_weights = 3
starts = 1

[methods.epsilon-constraint]
n_points = 3
starts = 1

[methods.nsga2]
pop_size = 16
n_gen = 10

[methods.hybrid]
pop_size = 16
evaluations = 200
"""


def task_files(out: Path) -> list[Path]:
    """The stored (finished) task files of a sweep folder, sorted; none if there are none."""
    return sorted(p for p in (out / "tasks").glob("*.parquet") if ".trace." not in p.name)


def session_processes(sid: int) -> list[int]:
    """Live processes of a session (Linux ``/proc``), zombies excluded."""
    found = []
    for d in Path("/proc").iterdir():
        if not d.name.isdigit():
            continue
        try:
            fields = (d / "stat").read_text().rsplit(")", 1)[1].split()
        except OSError:
            continue
        if int(fields[3]) == sid and fields[0] != "Z":
            found.append(int(d.name))
    return found


def pytest_configure(config) -> None:
    """Compile the model's kernel once, before the xdist workers start (not in each).

    On a fresh install numba compiles it on first use (tens of seconds) and caches it on
    disk; compiled here, every worker and every process a test starts loads it from there.
    """
    if hasattr(config, "workerinput"):  # an xdist worker: the controller did it
        return
    from pareto_rovers.model import kernel

    kernel.warm()


def cli_env(cwd: Path | None = None) -> dict[str, str]:
    """The environment of the CLI in a subprocess: this checkout and ``tests/`` (for
    ``timed_problem``) first on ``PYTHONPATH``; with ``cwd``, matplotlib's cache in it."""
    env = dict(os.environ)
    parts = (str(REPO_ROOT), str(TESTS_DIR), env.get("PYTHONPATH", ""))
    env["PYTHONPATH"] = os.pathsep.join(p for p in parts if p)
    if cwd is not None:
        env["MPLCONFIGDIR"] = str(cwd / ".mpl")
    return env


def built_once(tmp_path_factory, name: str, build: Callable[[Path], None]) -> Path:
    """``root / name``, built by ``build(root / name)`` once per test run, however many workers.

    ``root`` is a folder every pytest-xdist worker of the run shares (the documented
    pattern: the parent of a worker's base temporary folder); the first worker to ask
    builds under a file lock, the others wait and read it. What it returns is shared: read
    it, or copy it before changing anything.
    """
    base = tmp_path_factory.getbasetemp()
    root = (base.parent if os.environ.get("PYTEST_XDIST_WORKER") else base) / "built-once"
    root.mkdir(exist_ok=True)
    with FileLock(str(root / f"{name}.lock")):
        if not (root / f"{name}.done").exists():
            build(root / name)
            (root / f"{name}.done").touch()
    return root / name


def _build_tiny(folder: Path) -> None:
    """Run :data:`TINY_SPEC` into ``folder / "tiny"`` the way a user does."""
    from pareto_rovers.cli import main

    folder.mkdir()
    spec = folder / "tiny.toml"
    spec.write_text(TINY_SPEC)
    assert main(["sweep", str(spec), "--out", str(folder / "tiny"), "--quiet"]) == 0


@pytest.fixture(scope="session")
def tiny_built(tmp_path_factory) -> Path:
    """The folder holding ``tiny.toml`` (:data:`TINY_SPEC`) and its sweep ``tiny/``: read only."""
    return built_once(tmp_path_factory, "tiny", _build_tiny)


def copy_sweep(built: Path, root: Path) -> Path:
    """A private copy of a built sweep: ``root / "tiny"`` (and its spec beside it)."""
    for p in built.iterdir():
        if p.is_dir():
            shutil.copytree(p, root / p.name)
        else:
            shutil.copy2(p, root / p.name)
    return root / "tiny"


def half_text() -> str:
    """Simulation I on half its horizon, named ``half``: 10 steps, the target half as far.

    The same swarm, start, spacing and weights as ``configs/sim1.toml``; the leader's
    displacement to the target, (-3, 10), is halved to (-1.5, 5). Its SLSQP solves take a
    ninth of Simulation I's (a 3-weight sum and a 3-bound epsilon front: 1.4 s against
    12 s), so the tests that run every method through sweeps, executors and faults run it.
    """
    text = (CONFIGS_DIR / "sim1.toml").read_text(encoding="utf-8")
    half = (
        text.replace('name = "sim1"', 'name = "half"')
        .replace("steps = 20", "steps = 10")
        .replace("target = [-3.0, 11.0]", "target = [-1.5, 6.0]")
    )
    assert half.count('"half"') == 1 and "steps = 10" in half and "[-1.5, 6.0]" in half
    return half


def write_half(folder: Path) -> Path:
    """``folder / "half.toml"``: :func:`half_text` as a user's scenario file."""
    path = folder / "half.toml"
    path.write_text(half_text(), encoding="utf-8")
    return path


def write_four_method_spec(folder: Path) -> Path:
    """``spec.toml`` (:data:`FOUR_METHOD_SPEC`) and its two scenario files in ``folder``."""
    text = write_half(folder).read_text(encoding="utf-8")
    twin = text.replace('name = "half"', 'name = "halfb"').replace("a1 = 0.5", "a1 = 0.3")
    assert twin != text and twin.count("halfb") == 1 and "a1 = 0.3" in twin
    (folder / "halfb.toml").write_text(twin, encoding="utf-8")
    spec = folder / "spec.toml"
    spec.write_text(FOUR_METHOD_SPEC, encoding="utf-8")
    return spec


def _build_four_methods(folder: Path) -> None:
    """The four-method sweep, uninterrupted and serial, by the CLI in a subprocess."""
    folder.mkdir()
    spec = write_four_method_spec(folder)
    proc = subprocess.run(
        [sys.executable, "-m", "pareto_rovers.cli", "sweep", str(spec), "--out",
         str(folder / "uninterrupted"), "--quiet"],
        capture_output=True, text=True, env=cli_env(), cwd=folder, timeout=600,
    )  # fmt: skip
    assert proc.returncode == 0, proc.stderr
    assert proc.stderr == ""


@pytest.fixture(scope="session")
def four_methods_built(tmp_path_factory) -> Path:
    """``spec.toml``, its scenarios and its uninterrupted sweep ``uninterrupted/``: read only.

    The sweep's ``sweep.json`` names the spec's path: a run compared with it byte for byte
    runs this very ``spec.toml`` (writing elsewhere).
    """
    return built_once(tmp_path_factory, "four-methods", _build_four_methods)


@pytest.fixture(scope="session")
def sim1():
    """Simulation I (a frozen :class:`~pareto_rovers.Scenario`)."""
    from pareto_rovers import load_scenario

    return load_scenario(CONFIGS_DIR / "sim1.toml")


@pytest.fixture(scope="session")
def half():
    """Simulation I on half its horizon (:func:`half_text`), the four-method sweep's."""
    from pareto_rovers import parse_scenario

    return parse_scenario(tomllib.loads(half_text()))


@pytest.fixture(scope="session")
def sim2():
    """Simulation II (a frozen :class:`~pareto_rovers.Scenario`)."""
    from pareto_rovers import load_scenario

    return load_scenario(CONFIGS_DIR / "sim2.toml")
