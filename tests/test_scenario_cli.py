"""Scenario validation, run the way a user runs it: ``pareto-rovers check FILE``."""

from __future__ import annotations

import math
import os
import subprocess
import sys
import tomllib
from pathlib import Path

import pytest
import reference_model as ref
from scenario_reasons import REASONS

from pareto_rovers import InputError, load_scenario, parse_scenario
from pareto_rovers.cli import main

REPO = Path(__file__).resolve().parent.parent
CONFIGS = REPO / "configs"

#: The required keys (sim1's values); every case starts from these.
BASE = {
    "name": '"case"',
    "steps": "20",
    "target": "[-3.0, 11.0]",
    "min_spacing": "0.2",
    "max_spacing": "5.0",
}
FIVE = "[[-2.0, 0.0], [-1.0, 0.0], [1.0, 0.0], [2.0, 0.0], [0.0, 1.0]]"


def toml_text(**changes: str | None) -> str:
    """TOML from BASE with raw TOML values changed, added, or removed (None)."""
    keys = {**BASE, **changes}
    return "".join(f"{k} = {v}\n" for k, v in keys.items() if v is not None)


def case(id_, key, text=None, **changes):
    return pytest.param(text if text is not None else toml_text(**changes), key, id=id_)


BAD = [
    # unknown keys
    case("unknown-key", "n_rovers", n_rovers="4"),
    case("unknown-table", "extra", text=toml_text() + "[extra]\nx = 1\n"),
    # required keys
    case("missing-name", "name", name=None),
    case("missing-steps", "steps", steps=None),
    case("missing-target", "target", target=None),
    case("missing-min_spacing", "min_spacing", min_spacing=None),
    case("missing-max_spacing", "max_spacing", max_spacing=None),
    case("missing-start-m3", "start", n_agents="3"),
    case("missing-start-m5", "start", n_agents="5", topology='"ring"'),
    # wrong types
    case("steps-float", "steps", steps="20.0"),
    case("steps-exponent", "steps", steps="2e1"),
    case("steps-string", "steps", steps='"20"'),
    case("steps-bool", "steps", steps="true"),
    case("n_agents-float", "n_agents", n_agents="4.0"),
    case("n_agents-string", "n_agents", n_agents='"4"'),
    case("step_length-string", "step_length", step_length='"1"'),
    case("step_length-bool", "step_length", step_length="true"),
    case("target_tol-string", "target_tol", target_tol='"small"'),
    case("a1-list", "a1", a1="[0.5]"),
    case("cell_size-table", "cell_size", cell_size="{ x = 1 }"),
    case("name-int", "name", name="5"),
    case("spacing_norm-int", "spacing_norm", spacing_norm="1"),
    case("topology-int", "topology", topology="3"),
    case("start-string", "start", start='"diamond"'),
    case("target-number", "target", target="5.0"),
    case(
        "start-coordinate-string",
        "start",
        start='[[-1.0, 0.0], [0.0, -1.0], [1.0, 0.0], [0.0, "1"]]',
    ),
    case("weight_min-bool", "weight_min", weight_min="false"),
    # NaN and infinities
    case("step_length-nan", "step_length", step_length="nan"),
    case("step_length-inf", "step_length", step_length="inf"),
    case("target-nan", "target", target="[nan, 11.0]"),
    case("target-inf", "target", target="[-3.0, inf]"),
    case("start-nan", "start", start="[[-1.0, 0.0], [0.0, -1.0], [1.0, nan], [0.0, 1.0]]"),
    case("start-inf", "start", start="[[-inf, 0.0], [0.0, -1.0], [1.0, 0.0], [0.0, 1.0]]"),
    case("min_spacing-nan", "min_spacing", min_spacing="nan"),
    case("max_spacing-inf", "max_spacing", max_spacing="inf"),
    case("target_tol-inf", "target_tol", target_tol="inf"),
    case("cell_size-inf", "cell_size", cell_size="+inf"),
    case("weight_min-nan", "weight_min", weight_min="nan"),
    case("weight_max-nan", "weight_max", weight_max="-nan"),
    case("a1-nan", "a1", a1="nan"),
    case("steps-nan", "steps", steps="nan"),
    # wrong shapes
    case("start-3-points", "start", start="[[-1.0, 0.0], [0.0, -1.0], [0.0, 1.0]]"),
    case("start-5-points-m4", "start", start=FIVE),
    case("start-point-1d", "start", start="[[-1.0], [0.0, -1.0], [1.0, 0.0], [0.0, 1.0]]"),
    case(
        "start-point-3d", "start", start="[[-1.0, 0.0, 0.0], [0.0, -1.0], [1.0, 0.0], [0.0, 1.0]]"
    ),
    case("start-flat", "start", start="[-1.0, 0.0, 0.0, -1.0, 1.0, 0.0, 0.0, 1.0]"),
    case("target-1", "target", target="[-3.0]"),
    case("target-3", "target", target="[-3.0, 11.0, 0.0]"),
    case("target-nested", "target", target="[[-3.0, 11.0]]"),
    case("topology-3x3", "topology", topology="[[1, 1, 1], [1, 1, 1], [1, 1, 1]]"),
    case(
        "topology-row-short",
        "topology",
        topology="[[1, 1, 1, 1], [1, 1, 1], [1, 1, 1, 1], [1, 1, 1, 1]]",
    ),
    case(
        "topology-entry-2",
        "topology",
        topology="[[1, 2, 1, 1], [1, 1, 1, 1], [1, 1, 1, 1], [1, 1, 1, 1]]",
    ),
    case(
        "topology-entry-neg",
        "topology",
        topology="[[1, 1, 1, -1], [1, 1, 1, 1], [1, 1, 1, 1], [1, 1, 1, 1]]",
    ),
    case(
        "topology-entry-float",
        "topology",
        topology="[[1, 1, 1, 1.0], [1, 1, 1, 1], [1, 1, 1, 1], [1, 1, 1, 1]]",
    ),
    case(
        "topology-entry-bool",
        "topology",
        topology="[[1, 1, 1, true], [1, 1, 1, 1], [1, 1, 1, 1], [1, 1, 1, 1]]",
    ),
    case(
        "topology-entry-string",
        "topology",
        topology='[[1, 1, 1, "1"], [1, 1, 1, 1], [1, 1, 1, 1], [1, 1, 1, 1]]',
    ),
    # out of range
    case("steps-1", "steps", steps="1"),
    case("steps-0", "steps", steps="0"),
    case("steps-negative", "steps", steps="-5"),
    case("step_length-0", "step_length", step_length="0.0"),
    case("step_length-negative", "step_length", step_length="-1.0"),
    case("cell_size-0", "cell_size", cell_size="0"),
    case("cell_size-negative", "cell_size", cell_size="-0.5"),
    case("n_agents-1", "n_agents", n_agents="1", start="[[0.0, 1.0]]"),
    case("n_agents-0", "n_agents", n_agents="0", start="[]"),
    case("a1-negative", "a1", a1="-0.01"),
    case("a1-above-1", "a1", a1="1.01"),
    case("spacing_norm-unknown", "spacing_norm", spacing_norm='"manhattan"'),
    case("spacing_norm-case", "spacing_norm", spacing_norm='"Euclidean"'),
    case("topology-unknown", "topology", topology='"tree"'),
    case("topology-case", "topology", topology='"Complete"'),
    case("weight_min-negative", "weight_min", weight_min="-0.1"),
    case("weight_max-above-1", "weight_max", weight_max="1.5"),
    case("weight_max-0", "weight_max", weight_max="0.0"),
    case("weight_max-negative", "weight_max", weight_max="-0.5"),
    case(
        "weight_min-above-max",
        "weight_min",
        n_agents="2",
        start="[[0.0, 0.0], [0.0, 1.0]]",
        weight_min="0.5",
        weight_max="0.4",
    ),
    case("target_tol-0", "target_tol", target_tol="0.0"),
    case("target_tol-negative", "target_tol", target_tol="-1e-3"),
    case("min_spacing-negative", "min_spacing", min_spacing="-0.1"),
    case("max_spacing-0", "max_spacing", max_spacing="0.0"),
    case("max_spacing-negative", "max_spacing", max_spacing="-1.0"),
    # bad names (must match [A-Za-z0-9][A-Za-z0-9_.-]*)
    case("name-empty", "name", name='""'),
    case("name-leading-dash", "name", name='"-sim"'),
    case("name-leading-underscore", "name", name='"_sim"'),
    case("name-leading-dot", "name", name='".sim"'),
    case("name-space", "name", name='"sim 1"'),
    case("name-slash", "name", name='"runs/sim1"'),
    case("name-non-ascii", "name", name='"simé"'),
    case("name-trailing-newline", "name", name='"sim1\\n"'),
    # impossible combinations
    case("min-equals-max-spacing", "min_spacing", min_spacing="5.0", max_spacing="5.0"),
    case("min-above-max-spacing", "min_spacing", min_spacing="6.0", max_spacing="5.0"),
    # complete m = 4: k = 4; 4 * 0.26 > 1
    case("weight_min-complete", "weight_min", weight_min="0.26"),
    # ring m = 5: k = 3; 3 * 0.34 > 1
    case(
        "weight_min-ring",
        "weight_min",
        n_agents="5",
        start=FIVE,
        topology='"ring"',
        weight_min="0.34",
    ),
    # star m = 4: k = 2; 2 * 0.6 > 1
    case("weight_min-star", "weight_min", topology='"star"', weight_min="0.6"),
    # complete m = 4: 4 * 0.24 < 1
    case("weight_max-complete", "weight_max", weight_max="0.24"),
    # star: 2 * 0.49 < 1
    case("weight_max-star", "weight_max", topology='"star"', weight_max="0.49"),
    # line m = 4: agent 0 has k = 2 (others 3): 2 * 0.45 < 1
    case(
        "weight_max-line-end", "weight_max", topology='"line"', weight_max="0.45", weight_min="0.0"
    ),
    # custom: agent 0 hears only the leader (k = 2), others everyone
    case(
        "weight_max-custom-row",
        "weight_max",
        topology="[[0, 0, 0, 1], [1, 1, 1, 1], [1, 1, 1, 1], [0, 0, 0, 0]]",
        weight_max="0.4",
        weight_min="0.0",
    ),
    # leader starts at (0, 1); (0, 21.5) is 20.5 > 20 * 1 away
    case("target-too-far", "target", target="[0.0, 21.5]"),
    # 10.0099... > 20 * 0.5
    case("target-too-far-short-steps", "target", step_length="0.5", target="[0.0, 11.01]"),
    case("target-too-far-diagonal", "target", steps="2", target="[1.5, 2.5]"),
    # follower 0 hears only itself
    case(
        "unreachable-isolated",
        "topology",
        topology="[[1, 0, 0, 0], [1, 1, 1, 1], [1, 1, 1, 1], [0, 0, 0, 0]]",
    ),
    # followers 0 and 1 hear each other only; 2 hears the leader
    case(
        "unreachable-pair",
        "topology",
        topology="[[0, 1, 0, 0], [1, 0, 0, 0], [0, 0, 0, 1], [0, 0, 0, 0]]",
    ),
    # the leader hears everyone, but information flows j -> i only when i hears j
    case(
        "unreachable-wrong-direction",
        "topology",
        topology="[[1, 1, 1, 0], [1, 1, 1, 0], [1, 1, 1, 0], [1, 1, 1, 1]]",
    ),
    # the paper's future work: periodic paths
    case("path-unknown", "path", path='"loop"'),
    case("path-int", "path", path="2"),
    case("period-missing", "period", path='"periodic"'),
    case("period-float", "period", path='"periodic"', period="5.0"),
    case("period-one", "period", path='"periodic"', period="1"),
    case("period-not-dividing", "period", path='"periodic"', period="7"),
    case("period-without-periodic-path", "period", period="5"),
    # symmetric weights
    case("symmetric-not-bool", "symmetric_weights", symmetric_weights="1"),
    case("symmetric-string", "symmetric_weights", symmetric_weights='"yes"'),
    case(
        "symmetric-one-way-topology",
        "symmetric_weights",
        symmetric_weights="true",
        topology="[[1, 1, 0, 1], [0, 1, 1, 1], [0, 1, 1, 1], [0, 0, 0, 1]]",
    ),
    # every row alone is feasible, but a follower hearing only the leader needs its two
    # weights at 0.5 while one hearing two agents cannot have 0.5 on both edges
    case(
        "symmetric-no-feasible-centre",
        "symmetric_weights",
        symmetric_weights="true",
        weight_max="0.5",
        topology="[[1, 0, 0, 1], [0, 1, 1, 1], [0, 1, 1, 1], [0, 0, 0, 1]]",
    ),  # fmt: skip
    # fixed weights
    case("fixed-not-a-matrix", "fixed_weights", fixed_weights="0.25"),
    case("fixed-wrong-shape", "fixed_weights", fixed_weights="[[0.25, 0.25, 0.25, 0.25]]"),
    case(
        "fixed-row-sum",
        "fixed_weights",
        fixed_weights="[[0.1, 0.1, 0.1, 0.6], [0.1, 0.1, 0.1, 0.7], [0.1, 0.1, 0.1, 0.7]]",
    ),
    case(
        "fixed-below-weight_min",
        "fixed_weights",
        fixed_weights="[[0.05, 0.15, 0.1, 0.7], [0.1, 0.1, 0.1, 0.7], [0.1, 0.1, 0.1, 0.7]]",
    ),
    case(
        "fixed-off-an-edge",
        "fixed_weights",
        topology='"star"',
        fixed_weights="[[0.3, 0.0, 0.0, 0.7], [0.1, 0.2, 0.0, 0.7], [0.0, 0.0, 0.3, 0.7]]",
    ),
    case(
        "fixed-and-symmetric",
        "fixed_weights",
        symmetric_weights="true",
        fixed_weights="[[0.1, 0.1, 0.1, 0.7], [0.1, 0.1, 0.1, 0.7], [0.1, 0.1, 0.1, 0.7]]",
    ),
    case(
        "fixed-string-entry",
        "fixed_weights",
        fixed_weights='[["a", 0.1, 0.1, 0.7], [0.1, 0.1, 0.1, 0.7], [0.1, 0.1, 0.1, 0.7]]',
    ),
    # value maps
    case("value_map-missing-file", "value_map", value_map='"maps/none.csv"'),
    case("value_map-number", "value_map", value_map="3"),
    case("value_map-no-values", "value_map", value_map="{origin = [0.0, 0.0], cell_size = 1.0}"),
    case(
        "value_map-unknown-key",
        "value_map",
        value_map="{origin = [0, 0], cell_size = 1, values = [[1]], colour = 1}",
    ),
    case(
        "value_map-other-cell-size",
        "value_map",
        value_map="{origin = [0, 0], cell_size = 2.0, values = [[1]]}",
    ),
    case(
        "value_map-off-grid",
        "value_map",
        value_map="{origin = [0.5, 0], cell_size = 1.0, values = [[1]]}",
    ),
    case(
        "value_map-ragged",
        "value_map",
        value_map="{origin = [0, 0], cell_size = 1.0, values = [[1, 2], [3]]}",
    ),
    case(
        "value_map-negative",
        "value_map",
        value_map="{origin = [0, 0], cell_size = 1.0, values = [[1, -2]]}",
    ),
    case(
        "value_map-nan",
        "value_map",
        value_map="{origin = [0, 0], cell_size = 1.0, values = [[1, nan]]}",
    ),
]

MALFORMED = [
    pytest.param('name = "case\nsteps = 20\n', id="unterminated-string"),
    pytest.param(toml_text() + "steps = 30\n", id="duplicate-key"),
    pytest.param(toml_text() + "steps =\n", id="missing-value"),
    pytest.param("name = 'case'\ntarget = [-3.0, 11.0\n", id="unclosed-array"),
    pytest.param("this is not toml\n", id="prose"),
]


def run_check(path: Path, capsys) -> tuple[int, str, str]:
    code = main(["check", str(path)])
    out, err = capsys.readouterr()
    return code, out, err


def assert_refused(code, out, err, path: Path, key: str | None, tmp_path: Path, names):
    assert code == 2
    assert out == ""
    assert err.endswith("\n") and err.count("\n") == 1, repr(err)
    line = err.rstrip("\n")
    prefix = f"error: {path}: " + (f"{key}: " if key else "")
    assert line.startswith(prefix), line
    assert sorted(p.name for p in tmp_path.iterdir()) == sorted(names)


@pytest.mark.parametrize(("text", "key"), BAD)
def test_bad_scenario_is_refused(text, key, tmp_path, capsys, monkeypatch, request):
    monkeypatch.chdir(tmp_path)
    path = tmp_path / "bad.toml"
    path.write_text(text, encoding="utf-8")
    code, out, err = run_check(path, capsys)
    assert_refused(code, out, err, path, key, tmp_path, ["bad.toml"])
    # the library raises the same error
    with pytest.raises(InputError) as info:
        load_scenario(path)
    assert info.value.key == key and info.value.source == str(path)
    assert str(info.value) == err.rstrip("\n").removeprefix("error: ")
    # the reason, exactly: what is wrong, and what is allowed
    case_id = request.node.callspec.id
    assert info.value.reason == REASONS[case_id].replace("{folder}", str(tmp_path)), case_id


@pytest.mark.parametrize("text", MALFORMED)
def test_malformed_toml_is_refused(text, tmp_path, capsys, monkeypatch):
    monkeypatch.chdir(tmp_path)
    path = tmp_path / "broken.toml"
    path.write_text(text, encoding="utf-8")
    with pytest.raises(tomllib.TOMLDecodeError):
        tomllib.loads(text)
    code, out, err = run_check(path, capsys)
    assert_refused(code, out, err, path, None, tmp_path, ["broken.toml"])
    assert "malformed TOML" in err


def test_missing_file_is_refused(tmp_path, capsys, monkeypatch):
    monkeypatch.chdir(tmp_path)
    path = tmp_path / "nowhere.toml"
    code, out, err = run_check(path, capsys)
    assert_refused(code, out, err, path, None, tmp_path, [])


def test_directory_is_refused(tmp_path, capsys, monkeypatch):
    monkeypatch.chdir(tmp_path)
    (tmp_path / "dir.toml").mkdir()
    code, out, err = run_check(tmp_path / "dir.toml", capsys)
    assert_refused(code, out, err, tmp_path / "dir.toml", None, tmp_path, ["dir.toml"])


def test_non_utf8_file_is_refused(tmp_path, capsys, monkeypatch):
    monkeypatch.chdir(tmp_path)
    path = tmp_path / "latin1.toml"
    path.write_bytes(toml_text(name='"sim\xe9"').encode("latin-1"))
    code, out, err = run_check(path, capsys)
    assert_refused(code, out, err, path, None, tmp_path, ["latin1.toml"])


def test_one_bad_file_among_good_ones_prints_nothing(tmp_path, capsys, monkeypatch):
    monkeypatch.chdir(tmp_path)
    bad = tmp_path / "bad.toml"
    bad.write_text(toml_text(steps="1"), encoding="utf-8")
    code = main(["check", str(CONFIGS / "sim1.toml"), str(bad), str(CONFIGS / "sim2.toml")])
    out, err = capsys.readouterr()
    assert code == 2 and out == ""
    assert err.count("\n") == 1 and err.startswith(f"error: {bad}: steps: ")


def test_check_without_files_is_a_usage_error(capsys):
    code = main(["check"])
    out, err = capsys.readouterr()
    assert code == 2 and out == "" and err.count("\n") == 1 and err.startswith("error: ")


@pytest.mark.slow
@pytest.mark.timeout(120)
def test_subprocess_bad_scenario(tmp_path):
    path = tmp_path / "bad.toml"
    path.write_text(toml_text(weight_min="0.3"), encoding="utf-8")
    env = {**os.environ, "PYTHONPATH": str(REPO)}
    proc = subprocess.run(
        [sys.executable, "-m", "pareto_rovers.cli", "check", str(path)],
        cwd=tmp_path,
        env=env,
        capture_output=True,
        text=True,
        timeout=120,
    )
    assert proc.returncode == 2
    assert proc.stdout == ""
    assert proc.stderr.count("\n") == 1, proc.stderr
    assert proc.stderr.startswith(f"error: {path}: weight_min: ")
    assert [p.name for p in tmp_path.iterdir()] == ["bad.toml"]


@pytest.mark.slow
@pytest.mark.timeout(120)
def test_subprocess_good_scenarios(tmp_path):
    env = {**os.environ, "PYTHONPATH": str(REPO)}
    files = [str(CONFIGS / f"sim{i}.toml") for i in (1, 2, 3)]
    proc = subprocess.run(
        [sys.executable, "-m", "pareto_rovers.cli", "check", *files],
        cwd=tmp_path,
        env=env,
        capture_output=True,
        text=True,
        timeout=120,
    )
    assert proc.returncode == 0, proc.stderr
    assert proc.stderr == ""
    assert proc.stdout.count(": OK") == 3
    assert list(tmp_path.iterdir()) == []


# (file, variables, inequalities, reachability margin as printed, a1)
SHIPPED = [
    ("sim1", 32, 182, 20 - math.sqrt(109), "0.5"),
    ("sim2", 42, 272, 30 - math.sqrt(5**2 + 23**2), "0.5"),
    ("sim3", 42, 272, 30 - math.sqrt(5**2 + 23**2), "0.25"),
]


@pytest.mark.parametrize(("name", "n_var", "n_g", "margin", "a1"), SHIPPED)
def test_shipped_configs_check_ok(name, n_var, n_g, margin, a1, capsys, tmp_path, monkeypatch):
    monkeypatch.chdir(tmp_path)
    path = CONFIGS / f"{name}.toml"
    code = main(["check", str(path)])
    out, err = capsys.readouterr()
    assert code == 0 and err == ""
    assert out.startswith(f"{name} ({path}): OK")
    assert "agents:       4 (followers 0..2, leader 3)" in out
    assert f"variables:    {n_var} " in out
    assert f"constraints:  {n_g} inequalities" in out
    assert "3 equalities" in out
    assert f"reachability margin {margin:.4g}" in out
    assert f"a1 = {a1}" in out
    assert list(tmp_path.iterdir()) == []


def test_shipped_config_values():
    s1 = load_scenario(CONFIGS / "sim1.toml")
    assert (s1.name, s1.steps, s1.target, s1.min_spacing, s1.max_spacing, s1.a1) == (
        "sim1",
        20,
        (-3.0, 11.0),
        0.2,
        5.0,
        0.5,
    )
    s2 = load_scenario(CONFIGS / "sim2.toml")
    assert (s2.steps, s2.target, s2.min_spacing, s2.max_spacing, s2.a1) == (
        30,
        (5.0, 24.0),
        0.1,
        5.0,
        0.5,
    )
    s3 = load_scenario(CONFIGS / "sim3.toml")
    assert s3.replace(name="sim2", a1=0.5) == s2
    for s in (s1, s2, s3):
        assert s.n_agents == 4 and s.start == ((-1.0, 0.0), (0.0, -1.0), (1.0, 0.0), (0.0, 1.0))
        assert s.topology == "complete" and s.spacing_norm == "euclidean"
        assert (s.weight_min, s.weight_max, s.cell_size, s.target_tol) == (0.1, 1.0, 1.0, 1e-3)


def test_defaults_fill_in(tmp_path):
    path = tmp_path / "minimal.toml"
    path.write_text(toml_text(), encoding="utf-8")
    s = load_scenario(path)
    assert s == load_scenario(CONFIGS / "sim1.toml").replace(name="case")


GOOD_EDGES = [
    # exactly reachable: the leader's start (0, 1) is 20 * 1 from (0, 21)
    {"target": "[0.0, 21.0]"},
    # k * weight_min == 1 and k * weight_max == 1 are possible rows
    {"weight_min": "0.25"},
    {"weight_max": "0.25", "weight_min": "0.0"},
    {"a1": "0"},
    {"a1": "1"},
    {"min_spacing": "0.0"},
    {"steps": "2", "target": "[0.0, 2.5]"},
    {"name": '"A1._-b"'},
    {"n_agents": "2", "start": "[[0.0, 0.0], [0.0, 1.0]]"},
    {"step_length": "1", "cell_size": "2", "target_tol": "1"},  # integers where floats belong
    {"topology": "[[0, 0, 0, 1], [1, 0, 0, 0], [0, 1, 0, 0], [0, 0, 0, 0]]"},  # chain
    {"spacing_norm": '"axis"', "topology": '"line"'},
]


@pytest.mark.parametrize("changes", GOOD_EDGES, ids=lambda c: ",".join(c))
def test_edge_values_accepted(changes, tmp_path, capsys, monkeypatch):
    monkeypatch.chdir(tmp_path)
    path = tmp_path / "ok.toml"
    path.write_text(toml_text(**changes), encoding="utf-8")
    code, out, err = run_check(path, capsys)
    assert code == 0, err
    assert err == "" and ": OK" in out


@pytest.mark.parametrize("name", ["sim1", "sim2", "sim3"])
def test_to_toml_round_trip(name):
    s = load_scenario(CONFIGS / f"{name}.toml")
    again = parse_scenario(tomllib.loads(s.to_toml()))
    assert again == s
    custom = s.replace(
        topology=[[0, 1, 0, 0], [0, 0, 1, 0], [0, 0, 0, 1], [0, 0, 0, 0]],
        target_tol=1e-05,
        spacing_norm="axis",
    )
    assert parse_scenario(tomllib.loads(custom.to_toml())) == custom


def test_replace_validates():
    s = load_scenario(CONFIGS / "sim1.toml")
    with pytest.raises(InputError) as info:
        s.replace(steps=1)
    assert info.value.key == "steps"
    with pytest.raises(InputError) as info:
        s.replace(colour="red")
    assert info.value.key == "colour"


@pytest.mark.parametrize(
    ("matrix", "lost"),
    [
        ([[0, 0, 0, 1], [1, 0, 0, 0], [0, 1, 0, 0], [0, 0, 0, 0]], []),  # chain 3 -> 0 -> 1 -> 2
        ([[1, 0, 0, 0], [1, 1, 1, 1], [1, 1, 1, 1], [0, 0, 0, 0]], [0]),
        ([[0, 1, 0, 0], [1, 0, 0, 0], [0, 0, 0, 1], [0, 0, 0, 0]], [0, 1]),
        ([[1, 1, 1, 0], [1, 1, 1, 0], [1, 1, 1, 0], [1, 1, 1, 1]], [0, 1, 2]),
        ([[0, 0, 1, 0], [0, 0, 0, 1], [0, 1, 0, 0], [0, 0, 0, 0]], []),  # 3 -> 1 -> 2 -> 0
    ],
)
def test_reachability_rule_matches_the_reference(matrix, lost):
    assert ref.unreachable_followers(ref.neighbour_sets(matrix, 4)) == lost
    data = tomllib.loads(toml_text(weight_min="0.0"))
    data["topology"] = matrix
    if lost:
        with pytest.raises(InputError) as info:
            parse_scenario(data)
        assert info.value.key == "topology"
    else:
        assert parse_scenario(data).topology == tuple(map(tuple, matrix))
