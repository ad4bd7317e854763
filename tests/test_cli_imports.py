"""The command line starts light: help and argument errors load no numerical library."""

from __future__ import annotations

import importlib
import subprocess
import sys

import pytest
from conftest import CONFIGS_DIR

import pareto_rovers
import pareto_rovers.solvers
import pareto_rovers.storage
import pareto_rovers.sweep
from pareto_rovers.cli import COMMANDS

#: What ``--help`` and a refused flag must not load (numpy ideally not either: it is listed).
HEAVY = ("numpy", "pandas", "scipy", "pymoo", "matplotlib", "bokeh", "dask", "distributed")


def _imported(stderr: str) -> set[str]:
    """Top-level packages named by ``python -X importtime`` on stderr."""
    names = set()
    for line in stderr.splitlines():
        if line.startswith("import time:") and "|" in line:
            name = line.rsplit("|", 1)[1].strip()
            if name != "imported package":
                names.add(name.split(".")[0])
    return names


@pytest.mark.parametrize(
    "argv",
    [["--help"], ["sweep", "--help"], ["sweep", str(CONFIGS_DIR / "sim1.toml"), "--bogus"]],
    ids=["help", "sweep-help", "bad-flag"],
)
def test_help_and_a_bad_flag_load_no_numerical_library(argv, tmp_path):
    proc = subprocess.run(
        [sys.executable, "-X", "importtime", "-m", "pareto_rovers", *argv],
        capture_output=True, text=True, cwd=tmp_path, timeout=60,
    )  # fmt: skip
    assert proc.returncode == (0 if "--help" in argv else 2), proc.stderr
    loaded = _imported(proc.stderr)
    assert "pareto_rovers" in loaded  # the timing lines were read
    assert not loaded & set(HEAVY), sorted(loaded & set(HEAVY))
    assert not list(tmp_path.iterdir())  # nothing written


#: Argument errors of every kind: an unknown flag, bad values of each shared type.
BAD = [
    ["solve", "x.toml", "--a1", "2"],
    ["solve", "x.toml", "--budget", "5x"],
    ["solve", "x.toml", "--scalarization", "nope"],
    ["sweep", "x.toml", "--methods", "nsga9"],
    ["sweep", "x.toml", "--seeds", "-1"],
    ["sweep", "x.toml", "--workers", "0"],
    ["compare", "d", "--budget", "soon"],
    ["pick", "d", "--by", "kne"],
    ["export", "d", "--point", "-1"],
    ["explore", "d", "--ref", "1"],
    ["plot", "d", "--format", "jpg"],
    ["stress", "d", "--link-loss", "2"],
    ["stress", "d", "--seed", str(2**32)],
    ["animate", "d", "--nope"],
    ["report", "d", "--by", "a1=7"],
    ["check"],
]

PROBE = """
import sys
from pareto_rovers.cli import main
for argv in {argvs!r}:
    try:
        code = main(argv)
    except SystemExit as e:
        code = e.code
    print("exit", code)
print("loaded", *sorted({{m.split(".")[0] for m in sys.modules}}))
"""


def test_every_help_and_argument_error_loads_no_numerical_library(tmp_path):
    argvs = [[c.NAME, "--help"] for c in COMMANDS] + BAD
    proc = subprocess.run(
        [sys.executable, "-c", PROBE.format(argvs=argvs)],
        capture_output=True, text=True, cwd=tmp_path, timeout=60,
    )  # fmt: skip
    lines = proc.stdout.splitlines()
    codes = [line.split()[1] for line in lines if line.startswith("exit ")]
    loaded = set(lines[-1].split()[1:])
    assert codes == ["0"] * len(COMMANDS) + ["2"] * len(BAD), proc.stderr
    errors = [line for line in proc.stderr.splitlines() if line.strip()]
    assert len(errors) == len(BAD) and all(e.startswith("error: ") for e in errors), errors
    assert not loaded & set(HEAVY), sorted(loaded & set(HEAVY))
    assert not list(tmp_path.iterdir())


PACKAGES = [pareto_rovers, pareto_rovers.solvers, pareto_rovers.storage, pareto_rovers.sweep]


@pytest.mark.parametrize("package", PACKAGES, ids=lambda p: p.__name__)
def test_every_public_name_of_a_lazy_package_loads(package):
    for name in package.__all__:
        assert name in dir(package), name
        value = getattr(package, name)
        assert value is not None, name
    with pytest.raises(AttributeError, match="no attribute 'nope'"):
        package.nope  # noqa: B018
    names = {}
    exec(f"from {package.__name__} import *", names)
    assert set(package.__all__) <= set(names)


def test_the_packages_import_nothing_heavy(tmp_path):
    code = (
        "import sys, pareto_rovers, pareto_rovers.solvers, pareto_rovers.storage, "
        "pareto_rovers.sweep, pareto_rovers.cli; print(' '.join(sys.modules))"
    )
    proc = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, timeout=60)
    loaded = {m.split(".")[0] for m in proc.stdout.split()}
    assert "pareto_rovers" in loaded and not loaded & set(HEAVY), sorted(loaded & set(HEAVY))


def test_the_light_name_lists_agree_with_what_they_name():
    from pareto_rovers.plots import figures
    from pareto_rovers.plots.formats import FORMATS
    from pareto_rovers.solvers import constants, registry, scalarize, streams

    assert tuple(registry.METHODS) == constants.METHOD_NAMES == registry.METHOD_NAMES
    assert set(constants.DEFAULT_METHODS) <= set(registry.METHODS)
    assert scalarize.SCALARIZATIONS is constants.SCALARIZATIONS
    assert streams.MAX_SEED is constants.MAX_SEED == 2**32
    assert figures.FORMATS is FORMATS
    for name in constants.SCALARIZATIONS:  # each one a scalarization make_scalar builds
        made = scalarize.make_scalar(name, 0.5, [2.0, 1.0], [1.0, 2.0], scalarize.ROVER_SENSES)
        assert callable(made)


def test_moved_names_stay_where_they_were():
    from pareto_rovers.analysis import rules, selection
    from pareto_rovers.solvers import budget, options

    assert selection.Rule is rules.Rule and selection.RULE_FORMS is rules.RULE_FORMS
    assert budget.Budget is options.Budget
    assert importlib.import_module("pareto_rovers").RoverProblem.__name__ == "RoverProblem"
