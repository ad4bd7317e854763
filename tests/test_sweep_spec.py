"""Sweep specs: what a good file expands to, and every bad one refused the CLI's way.

The bad-input rule: exit code 2, exactly one line on stderr naming the file (or flag), the
key and the reason, and nothing written (no output folder, not even the default one).
"""

from __future__ import annotations

import json
import os
import shutil
import subprocess
import sys
import tomllib

import pytest
from conftest import CONFIGS_DIR, REPO_ROOT

from pareto_rovers import load_scenario, parse_scenario
from pareto_rovers.cli import main
from pareto_rovers.solvers.registry import DEFAULT_METHODS, METHODS
from pareto_rovers.sweep.spec import load_spec

HEAD = '[sweep]\nscenarios = ["sim1.toml"]\nmethods = ["nsga2"]\nseeds = [0]\n'


def sweep_text(scenarios='["sim1.toml"]', methods='["nsga2"]', seeds="[0]", rest=""):
    return f"[sweep]\nscenarios = {scenarios}\nmethods = {methods}\nseeds = {seeds}\n{rest}"


@pytest.fixture
def folder(tmp_path, monkeypatch):
    """A working folder holding sim1.toml; the current directory (so defaults land here)."""
    shutil.copy(CONFIGS_DIR / "sim1.toml", tmp_path / "sim1.toml")
    monkeypatch.chdir(tmp_path)
    return tmp_path


def listing(folder):
    return sorted(str(p.relative_to(folder)) for p in folder.rglob("*"))


def refuse(folder, capsys, argv, source, key=None, *fragments):
    """Run the CLI in-process; check exit 2, one stderr line, nothing written."""
    before = listing(folder)
    code = main(argv)
    captured = capsys.readouterr()
    assert code == 2, captured
    lines = captured.err.strip().splitlines()
    assert len(lines) == 1, captured.err
    line = lines[0]
    head = f"error: {source}: " + (f"{key}: " if key else "")
    assert line.startswith(head), line
    for frag in fragments:
        assert frag in line, line
    assert captured.out == ""
    assert listing(folder) == before  # no output folder, no default results/ either
    return line


# ---------------------------------------------------------------------------------------
# bad sweep files
# ---------------------------------------------------------------------------------------

M = "[methods.{}]\n{}\n"
BAD_SPECS = [
    # methods
    ("unknown-method", sweep_text(methods='["nsga2", "simplex"]'), "sweep.methods",
     "unknown method 'simplex'"),
    ("unknown-method-table", HEAD + M.format("simplex", "pop_size = 10"), "methods.simplex",
     "unknown method"),
    ("unknown-option", HEAD + M.format("nsga2", "popsize = 10"), "methods.nsga2.popsize",
     "unknown option"),
    ("pop_size-2", HEAD + M.format("nsga2", "pop_size = 2"), "methods.nsga2.pop_size",
     "must be >= 4, got 2"),
    ("n_gen-0", HEAD + M.format("nsga2", "n_gen = 0"), "methods.nsga2.n_gen", "must be >= 1"),
    ("ws-starts-0", HEAD + M.format("weighted-sum", "starts = 0"),
     "methods.weighted-sum.starts", "must be >= 1"),
    ("eps-starts-0", HEAD + M.format("epsilon-constraint", "starts = 0"),
     "methods.epsilon-constraint.starts", "must be >= 1"),
    ("eps-n_points-1", HEAD + M.format("epsilon-constraint", "n_points = 1"),
     "methods.epsilon-constraint.n_points", "must be >= 2"),
    ("ws-n_weights-1", HEAD + M.format("weighted-sum", "n_weights = 1"),
     "methods.weighted-sum.n_weights", "must be >= 2"),
    ("scalarization-in-a-front", HEAD + M.format("weighted-sum", 'scalarization = "paper"'),
     "methods.weighted-sum.scalarization", "unknown option (allowed: n_weights, starts, budget)"),
    ("payoff-starts-0", HEAD + "[payoff]\nstarts = 0\n", "payoff.starts", "must be >= 1"),
    ("payoff-unknown", HEAD + "[payoff]\nrefine = true\n", "payoff.refine", "unknown option"),
    ("payoff-in-a-method", HEAD + M.format("epsilon-constraint", "payoff_starts = 2"),
     "methods.epsilon-constraint.payoff_starts", "unknown option"),
    ("pop_size-float", HEAD + M.format("nsga2", "pop_size = 20.0"), "methods.nsga2.pop_size",
     "must be an integer"),
    ("n_gen-bool", HEAD + M.format("smsemoa", "n_gen = true"), "methods.smsemoa.n_gen",
     "must be an integer"),
    ("n_gen-string", HEAD + M.format("moead", 'n_gen = "10"'), "methods.moead.n_gen",
     "must be an integer"),
    ("n_polish-removed", HEAD + M.format("hybrid", "n_polish = 1"),
     "methods.hybrid.n_polish", "unknown option (allowed: pop_size, evaluations, budget)"),
    ("hybrid-foreign-option", HEAD + M.format("hybrid", "starts = 2"),
     "methods.hybrid.starts", "unknown option"),
    ("method-not-a-table", HEAD + "[methods]\nnsga2 = 5\n", "methods.nsga2", "table"),
    # fixed weights
    ("fixed-weights-rule", sweep_text(methods='["fixed-weights"]')
     + M.format("fixed-weights", 'weights = "random"'), "methods.fixed-weights.weights",
     "must be one of metropolis, uniform, paper or a matrix"),
    ("fixed-weights-paper-of-another", sweep_text(methods='["fixed-weights"]')
     + "[grid]\nmin_spacing = [0.3]\n" + M.format("fixed-weights", 'weights = "paper"'),
     "methods.fixed-weights.weights", "not 'sim1-min_spacing-0.3'"),
    ("fixed-weights-shape", sweep_text(methods='["fixed-weights"]')
     + M.format("fixed-weights", "weights = [[0.5, 0.5]]"), "methods.fixed-weights.weights",
     "must be 3 x 4"),
    ("fixed-weights-bounds", sweep_text(methods='["fixed-weights"]')
     + M.format("fixed-weights", "weights = [[0.0, 0.2, 0.1, 0.7], [0.1, 0.1, 0.1, 0.7], "
                "[0.1, 0.1, 0.1, 0.7]]"), "methods.fixed-weights.weights", "outside"),
    ("fixed-weights-generic", sweep_text(scenarios='["pymoo:zdt1"]', methods='["fixed-weights"]'),
     "sweep.methods", "fixed-weights needs rover scenarios, not zdt1"),
    # tables and keys
    ("unknown-table", HEAD + "[extra]\nx = 1\n", "extra", "unknown table"),
    ("unknown-top-key", "verbose = true\n" + HEAD, "verbose", "unknown"),
    ("unknown-sweep-key", HEAD + "metods = []\n", "sweep.metods", "unknown key"),
    ("sweep-not-a-table", "sweep = 3\n", "sweep", "must be a table"),
    ("missing-scenarios", '[sweep]\nmethods = ["nsga2"]\n', "sweep.scenarios", "missing"),
    ("grid-not-a-table", "grid = 3\n" + HEAD, "grid", "must be a table"),
    # lists
    ("empty-scenarios", sweep_text(scenarios="[]"), "sweep.scenarios", "non-empty list"),
    ("empty-methods", sweep_text(methods="[]"), "sweep.methods", "non-empty list"),
    ("empty-seeds", sweep_text(seeds="[]"), "sweep.seeds", "non-empty list"),
    ("scenarios-not-list", sweep_text(scenarios='"sim1.toml"'), "sweep.scenarios", "list"),
    ("seed-negative", sweep_text(seeds="[0, -1]"), "sweep.seeds", ">= 0"),
    ("seed-huge", sweep_text(seeds="[4294967296]"), "sweep.seeds", "< 2**32"),
    ("seed-string", sweep_text(seeds='["0"]'), "sweep.seeds", "int"),
    ("seed-float", sweep_text(seeds="[1.5]"), "sweep.seeds", "int"),
    ("seed-bool", sweep_text(seeds="[true]"), "sweep.seeds", ""),
    ("seeds-repeated", sweep_text(seeds="[1, 1]"), "sweep.seeds", "repeated"),
    ("methods-repeated", sweep_text(methods='["nsga2", "nsga2"]'), "sweep.methods", "repeated"),
    # problems
    ("missing-scenario-file", sweep_text(scenarios='["nowhere.toml"]'), "sweep.scenarios",
     "'nowhere.toml' not found"),
    ("unknown-pymoo", sweep_text(scenarios='["pymoo:zdt99"]'), "sweep.scenarios",
     "unknown pymoo problem 'zdt99'"),
    ("pymoo-three-objectives", sweep_text(scenarios='["pymoo:dtlz2"]'), "sweep.scenarios",
     "need 2"),
    ("import-no-module", sweep_text(scenarios='["no_such_module_xyz:Problem"]'),
     "sweep.scenarios", "cannot import 'no_such_module_xyz:Problem'"),
    ("import-no-attr", sweep_text(scenarios='["pymoo.problems.multi.zdt:ZDT99"]'),
     "sweep.scenarios", "cannot import"),
    ("import-not-a-problem", sweep_text(scenarios='["math:pi"]'), "sweep.scenarios",
     "not a pymoo Problem"),
    ("scenarios-repeated", sweep_text(scenarios='["sim1.toml", "sim1.toml"]'),
     "sweep.scenarios", "repeated"),
    ("two-named-sim1", sweep_text(scenarios='["sim1.toml", "twin.toml"]'), "sweep.scenarios",
     "share the name 'sim1'"),
    ("rover-named-like-pymoo", sweep_text(scenarios='["zdt1.toml", "pymoo:zdt1"]'),
     "sweep.scenarios", "share the name 'zdt1'"),
    # grids
    ("grid-unknown-key", HEAD + "[grid]\nfoo = [1, 2]\n", "grid.foo", ""),
    ("grid-unknown-key-no-rover",
     sweep_text(scenarios='["pymoo:zdt1"]', rest="[grid]\nfoo = [1, 2]\n"), "grid.foo", ""),
    ("grid-bad-value", HEAD + "[grid]\nmin_spacing = [0.1, 10.0]\n", "grid.min_spacing", ""),
    ("grid-steps-1", HEAD + "[grid]\nsteps = [1]\n", "grid.steps", ""),
    ("grid-steps-float", HEAD + "[grid]\nsteps = [20.0]\n", "grid.steps", ""),
    ("grid-empty", HEAD + "[grid]\nmin_spacing = []\n", "grid.min_spacing", "non-empty"),
    ("grid-not-list", HEAD + "[grid]\nmin_spacing = 0.1\n", "grid.min_spacing", "list"),
    ("grid-same-names", HEAD + '[grid]\nname = ["a", "a"]\n', "sweep.scenarios",
     "share the name 'a'"),
    # the file itself
    ("malformed", HEAD + "[methods.nsga2\n", None, "malformed TOML"),
]  # fmt: skip


@pytest.mark.parametrize(("text", "key", "fragment"), [c[1:] for c in BAD_SPECS],
                         ids=[c[0] for c in BAD_SPECS])  # fmt: skip
def test_bad_spec_is_refused(folder, capsys, text, key, fragment):
    twin = (CONFIGS_DIR / "sim1.toml").read_text(encoding="utf-8").replace("a1 = 0.5", "a1 = 0.2")
    (folder / "twin.toml").write_text(twin, encoding="utf-8")  # another file, name "sim1"
    zdt = twin.replace('name = "sim1"', 'name = "zdt1"')
    (folder / "zdt1.toml").write_text(zdt, encoding="utf-8")
    spec = folder / "bad.toml"
    spec.write_text(text, encoding="utf-8")
    refuse(folder, capsys, ["sweep", str(spec)], spec, key, fragment)
    refuse(folder, capsys, ["sweep", str(spec), "--out", str(folder / "out")], spec, key)


def test_missing_spec_file_is_refused(folder, capsys):
    spec = folder / "absent.toml"
    refuse(folder, capsys, ["sweep", str(spec)], spec, None, "no such file")


def test_bad_scenario_file_in_a_sweep_names_that_file_and_key(folder, capsys):
    bad = folder / "bad_scenario.toml"
    bad.write_text(
        (CONFIGS_DIR / "sim1.toml").read_text(encoding="utf-8").replace("steps = 20", "steps = 1"),
        encoding="utf-8",
    )
    spec = folder / "spec.toml"
    spec.write_text(sweep_text(scenarios='["sim1.toml", "bad_scenario.toml"]'), encoding="utf-8")
    refuse(folder, capsys, ["sweep", str(spec)], bad.resolve(), "steps")


def test_bad_scenario_file_as_spec_is_refused(folder, capsys):
    bad = folder / "scen.toml"
    bad.write_text(
        (CONFIGS_DIR / "sim1.toml").read_text(encoding="utf-8") + "n_rovers = 4\n",
        encoding="utf-8",
    )
    refuse(folder, capsys, ["sweep", str(bad)], bad, "n_rovers")


# ---------------------------------------------------------------------------------------
# bad flags
# ---------------------------------------------------------------------------------------

BAD_FLAGS = [
    ("workers-0", ["--workers", "0"], "--workers", "must be >= 1"),
    ("workers-x", ["--workers", "x"], "--workers", "integer"),
    ("methods-foo", ["--methods", "foo"], "--methods", "unknown value 'foo'"),
    ("methods-partly-foo", ["--methods", "nsga2,foo"], "--methods", "'foo'"),
    ("methods-repeated", ["--methods", "nsga2,nsga2"], "--methods", "repeated"),
    ("methods-empty-item", ["--methods", "nsga2,"], "--methods", "comma-separated"),
    ("seeds-letters", ["--seeds", "a,b"], "--seeds", "must be an integer, got 'a'"),
    ("seeds-huge", ["--seeds", "1,4294967296"], "--seeds", "must be < 2**32"),
    ("seeds-repeated", ["--seeds", "1,1"], "--seeds", "repeated"),
    ("seeds-negative", ["--seeds", "0,-1"], "--seeds", ">= 0"),
    ("seeds-empty", ["--seeds", ""], "--seeds", "comma-separated"),
]


@pytest.mark.parametrize(("flags", "flag", "fragment"), [c[1:] for c in BAD_FLAGS],
                         ids=[c[0] for c in BAD_FLAGS])  # fmt: skip
def test_bad_flag_is_refused(folder, capsys, flags, flag, fragment):
    spec = folder / "spec.toml"
    spec.write_text(HEAD, encoding="utf-8")
    line = refuse(folder, capsys, ["sweep", str(spec), *flags], "pareto-rovers sweep", None,
                  flag, fragment)  # fmt: skip
    assert line.count("error:") == 1


def test_unknown_flag_is_refused(folder, capsys):
    spec = folder / "spec.toml"
    spec.write_text(HEAD, encoding="utf-8")
    argv = ["sweep", str(spec), "--frobnicate"]
    refuse(folder, capsys, argv, "pareto-rovers", None, "unrecognized arguments: --frobnicate")


def test_missing_spec_argument_is_refused(folder, capsys):
    refuse(folder, capsys, ["sweep"], "pareto-rovers sweep", None, "required")


@pytest.mark.slow
@pytest.mark.timeout(120)
def test_bad_spec_via_a_subprocess(folder):
    spec = folder / "bad.toml"
    spec.write_text(HEAD + M.format("nsga2", "pop_size = 2"), encoding="utf-8")
    env = dict(os.environ)
    env["PYTHONPATH"] = os.pathsep.join(p for p in (str(REPO_ROOT), env.get("PYTHONPATH")) if p)
    before = listing(folder)
    for argv in (["bad.toml", "--out", "out"], ["bad.toml", "--workers", "0"]):
        proc = subprocess.run(
            [sys.executable, "-m", "pareto_rovers.cli", "sweep", *argv],
            capture_output=True, text=True, cwd=folder, env=env, timeout=120,
        )  # fmt: skip
        assert proc.returncode == 2, proc
        assert proc.stdout == ""
        lines = proc.stderr.splitlines()
        assert len(lines) == 1, proc.stderr
        if "--workers" in argv:
            assert lines[0].startswith("error: pareto-rovers sweep: argument --workers: ")
        else:
            assert lines[0] == ("error: bad.toml: methods.nsga2.pop_size: must be >= 4, got 2"), (
                lines[0]
            )
        assert listing(folder) == before


# ---------------------------------------------------------------------------------------
# what a good spec expands to
# ---------------------------------------------------------------------------------------

GOOD = """\
[sweep]
scenarios = ["sim1.toml", "pymoo:zdt1", "pymoo.problems.multi.zdt:ZDT2"]
methods = ["weighted-sum", "nsga2", "hybrid"]
seeds = [3, 1]

[grid]
min_spacing = [0.1, 0.3]

[methods.weighted-sum]
n_weights = 3
starts = 2

[methods.nsga2]
pop_size = 12

[methods.hybrid]
evaluations = 50

[payoff]
starts = 3
"""


def test_good_spec_expands_to_the_task_product(folder):
    spec = folder / "good.toml"
    spec.write_text(GOOD, encoding="utf-8")
    plan = load_spec(spec)
    assert plan.name == "good" and plan.source == str(spec)
    labels = ["sim1-min_spacing-0.1", "sim1-min_spacing-0.3", "zdt1", "zdt2"]
    methods = ["weighted-sum", "nsga2", "hybrid"]
    expected = [f"{s}__{m}__seed{k}" for s in labels for m in methods for k in (3, 1)]
    assert [t.task_id for t in plan.tasks] == expected
    by_id = {t.task_id: t for t in plan.tasks}
    t = by_id["sim1-min_spacing-0.3__nsga2__seed1"]
    assert (t.scenario, t.kind, t.method, t.seed) == ("sim1-min_spacing-0.3", "rover", "nsga2", 1)
    assert t.options == {"pop_size": 12} and t.stage_options == {} and t.payoff == {}
    scenario = parse_scenario(tomllib.loads(t.ref))
    sim1 = load_scenario(CONFIGS_DIR / "sim1.toml")
    assert scenario.min_spacing == 0.3 and scenario.name == "sim1-min_spacing-0.3"
    assert scenario.replace(name="sim1", min_spacing=0.2).to_toml() == sim1.to_toml()
    assert by_id["zdt1__nsga2__seed3"].kind == "pymoo"
    assert by_id["zdt1__nsga2__seed3"].ref == "zdt1"
    z2 = by_id["zdt2__weighted-sum__seed3"]
    assert (z2.kind, z2.ref) == ("import", "pymoo.problems.multi.zdt:ZDT2")
    assert z2.options == {"n_weights": 3, "starts": 2} and z2.payoff == {"starts": 3}
    h = by_id["zdt1__hybrid__seed1"]
    assert h.options == {"evaluations": 50} and h.payoff == {"starts": 3}
    assert h.stage_options == {"weighted_sum": {"n_weights": 3, "starts": 2}, "epsilon": {}}
    # JSON-ready, and the same plan every time it is read
    assert json.loads(json.dumps(plan.to_dict())) == plan.to_dict()
    assert load_spec(spec).to_dict() == plan.to_dict()


def test_flags_override_methods_and_seeds(folder):
    spec = folder / "good.toml"
    spec.write_text(GOOD, encoding="utf-8")
    plan = load_spec(spec, methods=["epsilon-constraint"], seeds=[7])
    assert [t.task_id for t in plan.tasks] == [
        "sim1-min_spacing-0.1__epsilon-constraint__seed7",
        "sim1-min_spacing-0.3__epsilon-constraint__seed7",
        "zdt1__epsilon-constraint__seed7",
        "zdt2__epsilon-constraint__seed7",
    ]


def test_scenario_file_is_a_one_scenario_sweep(folder):
    plan = load_spec(folder / "sim1.toml")
    assert plan.name == "sim1"
    assert [t.task_id for t in plan.tasks] == [f"sim1__{m}__seed0" for m in DEFAULT_METHODS]
    assert DEFAULT_METHODS == ("weighted-sum", "epsilon-constraint", "nsga2", "hybrid")
    assert set(DEFAULT_METHODS) <= set(METHODS)
    assert all(t.options == {} for t in plan.tasks)
    sim1 = load_scenario(CONFIGS_DIR / "sim1.toml")
    assert parse_scenario(tomllib.loads(plan.tasks[0].ref)).to_toml() == sim1.to_toml()


def test_every_method_accepts_its_documented_options(folder, monkeypatch):
    import importlib.util

    monkeypatch.setattr(importlib.util, "find_spec", lambda name, *a: object())  # numba or not

    rest = "".join(
        M.format(m, "pop_size = 8\nn_gen = 2")
        for m in ("nsga2", "nsga3", "moead", "smsemoa", "agemoea2")
    )
    rest += M.format("weighted-sum", "n_weights = 2\nstarts = 1")
    rest += M.format("epsilon-constraint", "n_points = 2\nstarts = 1")
    rest += M.format("hybrid", "pop_size = 8\nevaluations = 2")
    rest += M.format("fixed-weights", 'weights = "uniform"')
    rest += "[payoff]\nstarts = 2\n"
    spec = folder / "all.toml"
    spec.write_text(sweep_text(methods=json.dumps(list(METHODS)), rest=rest), encoding="utf-8")
    plan = load_spec(spec)
    assert [t.method for t in plan.tasks] == list(METHODS)
    by_method = {t.method: t for t in plan.tasks}
    hybrid, fixed = by_method["hybrid"], by_method["fixed-weights"]
    assert hybrid.options == {"pop_size": 8, "evaluations": 2}
    stages = {
        "weighted_sum": {"n_weights": 2, "starts": 1},
        "epsilon": {"n_points": 2, "starts": 1},
    }
    assert hybrid.stage_options == stages
    # the fixed-weights method runs the sweep's hybrid, with the hybrid's own stages
    assert fixed.options == {"weights": "uniform"}
    assert fixed.stage_options == {"hybrid": {"pop_size": 8, "evaluations": 2, **stages}}
    resolved = fixed.method_options()
    assert resolved.hybrid == hybrid.method_options() and resolved.weights == "uniform"
    # the payoff settings go to every method that computes a payoff table, and only to them
    with_payoff = {t.method for t in plan.tasks if t.payoff == {"starts": 2}}
    assert with_payoff == {m for m, e in METHODS.items() if e.payoff}
    assert with_payoff == {"weighted-sum", "epsilon-constraint", "hybrid", "fixed-weights"}


@pytest.mark.parametrize("name", ["paper.toml", "seeds.toml", "swarms.toml"])
def test_every_shipped_sweep_file_plans(name):
    # the shipped sweep files load and expand (a stale option would stop the README's jobs)
    plan = load_spec(CONFIGS_DIR / name)
    spec = tomllib.loads((CONFIGS_DIR / name).read_text())["sweep"]
    assert len(plan.tasks) == len(spec["scenarios"]) * len(spec["methods"]) * len(spec["seeds"])


def test_a_method_whose_extra_is_missing_is_refused_before_anything_runs(
    folder, monkeypatch, capsys
):
    """agemoea2 needs numba: without it the sweep file is refused with the install line."""
    import importlib.util

    real = importlib.util.find_spec
    monkeypatch.setattr(
        importlib.util, "find_spec", lambda name, *a: None if name == "numba" else real(name, *a)
    )
    spec = folder / "age.toml"
    spec.write_text(sweep_text(methods='["agemoea2"]'), encoding="utf-8")
    out = folder / "age_out"
    assert main(["sweep", str(spec), "--out", str(out), "--quiet"]) == 2
    err = capsys.readouterr().err.strip().splitlines()
    assert err == [
        f'error: {spec}: sweep.methods: agemoea2 needs numba: pip install "pareto-rovers[agemoea2]"'
    ]
    assert not out.exists()
    # with numba there, the same file plans
    monkeypatch.setattr(importlib.util, "find_spec", lambda name, *a: object())
    assert [t.method for t in load_spec(spec).tasks] == ["agemoea2"]
