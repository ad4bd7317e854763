"""The package's layers hold: `lint-imports` keeps every contract of pyproject.toml.

The contracts (``[tool.importlinter]``) put the modules in layers, base modules to the
command line, and forbid import cycles and a few misplaced imports. A module that imports one
above it, even inside a function, fails here.
"""

from __future__ import annotations

import os
import shutil
import subprocess
import sys
from pathlib import Path

import pytest
from conftest import REPO_ROOT

LINT_IMPORTS = Path(sys.executable).parent / "lint-imports"


def _lint(root: Path) -> subprocess.CompletedProcess:
    """``lint-imports`` on the package under ``root`` (not an installed copy elsewhere)."""
    env = {**os.environ, "PYTHONPATH": str(root)}
    return subprocess.run(
        [str(LINT_IMPORTS), "--no-cache"],
        cwd=root,
        env=env,
        capture_output=True,
        text=True,
        timeout=120,
    )


def test_every_import_contract_is_kept():
    run = _lint(REPO_ROOT)
    assert run.returncode == 0, run.stdout + run.stderr
    assert "0 broken" in run.stdout


@pytest.mark.parametrize(
    ("module", "line", "broken"),
    [
        ("sweep/spec.py", "from ..analysis.stress import StressSettings", "Layers"),
        ("solvers/search.py", "from .search_models import search_model", "No import cycle"),
        ("plots/style.py", "from ..solvers.registry import METHODS", "Storage keeps its own"),
    ],
)
def test_a_back_arrow_breaks_a_contract(tmp_path, module, line, broken):
    """The same contracts on a copy of the package with one import added inside a function."""
    shutil.copytree(
        REPO_ROOT / "pareto_rovers",
        tmp_path / "pareto_rovers",
        ignore=shutil.ignore_patterns("__pycache__"),
    )
    shutil.copy(REPO_ROOT / "pyproject.toml", tmp_path / "pyproject.toml")
    path = tmp_path / "pareto_rovers" / module
    path.write_text(path.read_text() + f"\n\ndef _back():\n    {line}\n")
    run = _lint(tmp_path)
    assert run.returncode != 0, run.stdout
    assert broken in run.stdout.split("Broken contracts")[-1], run.stdout


def test_moved_names_keep_their_documented_paths():
    """Names that moved down a layer are still importable where they were."""
    from pareto_rovers import front, hypervolume, solvers
    from pareto_rovers.analysis import indicators, stress
    from pareto_rovers.model import trial_settings
    from pareto_rovers.solvers import budget, search_models
    from pareto_rovers.storage import sweep_results
    from pareto_rovers.sweep import results

    assert results.load_sweep is sweep_results.load_sweep
    assert results.SweepData is sweep_results.SweepData
    assert stress.StressSettings is trial_settings.StressSettings
    assert indicators.hypervolume is hypervolume.hypervolume
    assert indicators.bounds_of is hypervolume.bounds_of
    assert budget.PROGRESS_COLUMNS is front.PROGRESS_COLUMNS
    assert solvers.search_model is search_models.search_model
