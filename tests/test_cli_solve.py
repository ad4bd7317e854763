"""``pareto-rovers solve`` as a user runs it."""

import json
import subprocess
import sys

import numpy as np
import pandas as pd
import pytest
from conftest import CONFIGS_DIR, REPO_ROOT, write_half

from pareto_rovers import DesignLayout, evaluate_designs, load_scenario
from pareto_rovers.cli import main
from pareto_rovers.storage import read_parquet_with_meta

SIM1 = str(CONFIGS_DIR / "sim1.toml")


@pytest.mark.parametrize(
    "flags, flag",
    [
        (["--a1", "1.5"], "--a1"),
        (["--a1", "-0.1"], "--a1"),
        (["--a1", "nan"], "--a1"),
        (["--a1", "half"], "--a1"),
        (["--starts", "0"], "--starts"),
        (["--starts", "2.5"], "--starts"),
        (["--seed", "-1"], "--seed"),
        (["--scalarization", "fancy"], "--scalarization"),
        (["--bogus", "1"], "--bogus"),
    ],
)
def test_bad_flags_exit_2_one_line_nothing_written(tmp_path, capsys, flags, flag):
    out = tmp_path / "out"
    code = main(["solve", SIM1, "--out", str(out), *flags])
    captured = capsys.readouterr()
    assert code == 2
    lines = captured.err.strip().splitlines()
    assert len(lines) == 1 and flag in lines[0]
    assert captured.out == ""
    assert not out.exists()


def test_bad_scenario_file_exit_2(tmp_path, capsys):
    bad = tmp_path / "bad.toml"
    bad.write_text(
        'name = "x"\nsteps = 1\ntarget = [0.0, 1.0]\nmin_spacing = 0.1\nmax_spacing = 5.0\n'
    )
    out = tmp_path / "out"
    assert main(["solve", str(bad), "--out", str(out)]) == 2
    err = capsys.readouterr().err.strip().splitlines()
    assert len(err) == 1 and str(bad) in err[0] and "steps" in err[0]
    assert not out.exists()


@pytest.mark.slow
@pytest.mark.timeout(120)
def test_solve_writes_json_and_parquet(tmp_path):
    out = tmp_path / "sol"
    proc = subprocess.run(
        [sys.executable, "-m", "pareto_rovers.cli", "solve", SIM1, "--starts", "1", "--seed", "2",
         "--out", str(out)],
        capture_output=True, text=True, cwd=REPO_ROOT, timeout=300,
    )  # fmt: skip
    assert proc.returncode == 0, proc.stderr
    for word in ("f1 (explored area)", "f2 (consensus error)", "target error",
                 "smallest spacing slack", "agent 3", "nit", "nfev"):  # fmt: skip
        assert word in proc.stdout
    rec = json.loads((out / "solution.json").read_text())
    df, meta = read_parquet_with_meta(out / "solution.parquet")
    s = load_scenario(SIM1)
    names = list(DesignLayout(s).names)
    assert list(df.columns) == ["scenario", "method", "seed", "a1", "f1", "f2", "feasible", *names]
    assert len(df) == 1
    row = df.iloc[0]
    assert row["scenario"] == "sim1" and row["method"] == "weighted-sum" and row["seed"] == 2
    assert row["f1"] == rec["f1"] and row["f2"] == rec["f2"] and bool(row["feasible"])
    x = df[names].to_numpy()[0]
    np.testing.assert_array_equal(x, [rec["design"][n] for n in names])
    ev = evaluate_designs(s, x)  # the stored numbers re-derive bit for bit
    assert ev.f1[0] == row["f1"] and ev.f2[0] == row["f2"]
    assert meta["scenario"] == "sim1" and "pymoo" in meta["versions"]
    assert load_scenario_text(rec["scenario_toml"]) == s
    assert np.asarray(rec["weights"]).shape == (3, 4)
    # the same plan an export writes, beside solution.json
    plan = json.loads((out / "plan.json").read_text())
    assert plan["format"] == "pareto_rovers.export.plan/1" and plan["f1"] == rec["f1"]
    np.testing.assert_array_equal(plan["design"], x)
    assert plan["rover_files"] == [f"rover_{a}.csv" for a in range(4)]
    assert all((out / f).exists() for f in plan["rover_files"])


def load_scenario_text(text):
    import tomllib

    from pareto_rovers import parse_scenario

    return parse_scenario(tomllib.loads(text))


@pytest.mark.slow
def test_parquet_is_plain_pandas_readable(tmp_path):
    out = tmp_path / "sol"  # on Simulation I on half its horizon: the same file, sooner
    assert main(["solve", str(write_half(tmp_path)), "--starts", "1", "--out", str(out)]) == 0
    assert len(pd.read_parquet(out / "solution.parquet")) == 1
