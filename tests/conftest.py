"""Shared test setup: import paths and the hypothesis profiles."""

from __future__ import annotations

import os
import sys
import tempfile
from pathlib import Path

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


def tiny_sweep(root: Path) -> Path:
    """Run :data:`TINY_SPEC` into ``root / "tiny"`` the way a user does; its folder."""
    from pareto_rovers.cli import main

    spec = root / "tiny.toml"
    spec.write_text(TINY_SPEC)
    out = root / "tiny"
    assert main(["sweep", str(spec), "--out", str(out), "--quiet"]) == 0
    return out
