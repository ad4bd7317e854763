"""Budgets: parsing, every method stops within one and is only stopped by it, progress, the CLI."""

from __future__ import annotations

import time

import numpy as np
import pandas as pd
import pytest
from conftest import CONFIGS_DIR, TINY_SPEC

from pareto_rovers.analysis.indicators import bounds_of, hypervolume
from pareto_rovers.cli import main
from pareto_rovers.solvers import OptionError
from pareto_rovers.solvers.budget import CHECKPOINTS, Budget, Clock, progress_front
from pareto_rovers.solvers.options import EvolutionaryOptions, PayoffOptions, WeightedSumOptions
from pareto_rovers.solvers.registry import METHODS
from pareto_rovers.storage.sweep_results import load_sweep

#: Small stage options, so that a budget of a few thousand evaluations runs past them (on
#: conftest's ``half``, Simulation I on half its horizon, whose payoff table of one start an
#: objective costs 3,170 evaluations: Simulation I's costs 20,700).
SMALL = {
    "weighted-sum": {"n_weights": 3, "starts": 1},
    "epsilon-constraint": {"n_points": 3, "starts": 1},
    "nsga2": {"pop_size": 20},
    "hybrid": {
        "pop_size": 20,
        "weighted_sum": {"n_weights": 3, "starts": 1},
        "epsilon": {"n_points": 3, "starts": 1},
    },
}


#: The evaluation budget of the budgeted fronts most tests read.
EVALS = 6000


def run(scenario, name, budget, seed=0, **extra):
    m = METHODS[name]
    opts = m.options.from_mapping({**SMALL[name], **extra, "budget": budget})
    return m.run(scenario, opts, seed=seed, payoff=PayoffOptions(starts=1))


# -- parsing -------------------------------------------------------------------------------


@pytest.mark.parametrize(
    ("value", "seconds", "evaluations", "canonical"),
    [
        ("90s", 90.0, None, "90s"),
        ("1.5min", 90.0, None, "90s"),
        ("2 m", 120.0, None, "120s"),
        ("0.5h", 1800.0, None, "1800s"),
        (".5s", 0.5, None, "0.5s"),
        (200000, None, 200000, 200000),
    ],
)
def test_a_budget_is_seconds_or_evaluations(value, seconds, evaluations, canonical):
    b = Budget.parse(value)
    assert (b.seconds, b.evaluations, b.canonical()) == (seconds, evaluations, canonical)
    assert WeightedSumOptions(budget=value).budget == canonical
    assert Budget.parse(None) is None


@pytest.mark.parametrize("value", ["90", "90 days", "-1s", "0s", 0, -5, 1.5, True, "s", [90]])
def test_anything_else_is_refused_naming_the_option(value):
    with pytest.raises(ValueError):
        Budget.parse(value)
    with pytest.raises(OptionError) as e:
        EvolutionaryOptions.from_mapping({"budget": value})
    assert e.value.option == "budget"


def test_every_method_takes_a_budget():
    for m in METHODS.values():
        assert "budget" in m.options.names(), m.name
        assert m.options().budget is None


# -- every method stops within its budget --------------------------------------------------


@pytest.fixture(scope="module")
def budgeted(half):
    """Every method's front at an evaluation budget of :data:`EVALS`."""
    return {name: run(half, name, EVALS) for name in SMALL}


@pytest.mark.slow
@pytest.mark.parametrize("name", list(SMALL))
def test_an_evaluation_budget_stops_within_five_percent_and_is_used(half, budgeted, name):
    front = budgeted[name]
    spent = front.meta["evaluations"]
    assert 0.95 * EVALS <= spent <= 1.05 * EVALS, spent
    assert len(front) > 0
    # the same budget, the same front, bit for bit
    again = run(half, name, EVALS)
    pd.testing.assert_frame_equal(front.data, again.data, check_exact=True)


@pytest.mark.slow
@pytest.mark.parametrize("name", list(SMALL))
def test_a_time_budget_stops_the_run(half, name):
    t0 = time.perf_counter()
    front = run(half, name, "2s")
    wall = time.perf_counter() - t0
    last = front.progress["seconds"].max()
    assert 1.9 <= last <= 2.0 * 1.05, last  # the run's own clock: within 5%
    assert wall < 2.0 * 1.05 + 1.0  # and building the front after it is quick
    assert len(front) > 0


@pytest.mark.slow
def test_slsqp_stops_inside_a_start_when_the_budget_is_spent(sim1):
    # one weighted sum with many iterations' worth of budget left out: the start is cut short
    from pareto_rovers.solvers import solve_weighted_sum

    full = solve_weighted_sum(sim1, 0.5, starts=1, seed=0)
    cut = solve_weighted_sum(sim1, 0.5, starts=1, seed=0, budget=full.nfev // 2)
    assert cut.nfev <= 1.05 * (full.nfev // 2) < full.nfev


def test_a_budget_spent_before_anything_ended_keeps_nothing_and_says_so():
    # BNH (constrained): the payoff table's first solve takes more than 10 evaluations, and
    # a first generation of 20 more than 10
    from pymoo.problems import get_problem

    bnh = get_problem("bnh")
    for name, words in (("weighted-sum", "the payoff table was done"),
                        ("hybrid", "the loop's first step was done"),
                        ("nsga2", "the first generation ended")):  # fmt: skip
        front = run(bnh, name, 10)
        assert len(front) == 0 and front.meta["evaluations"] > 10
        assert front.meta["message"].startswith(f"the budget ran out before {words}")
        assert front.progress["f1"].isna().all()


def test_a_larger_budget_refines_the_slsqp_fronts():
    # the rounds are the same code on any problem; BNH (constrained) solves in a blink, where
    # Simulation I takes seconds a front (every method's budget on it: the tests above)
    from pymoo.problems import get_problem

    bnh = get_problem("bnh")
    for name, key in (("weighted-sum", "a1"), ("epsilon-constraint", "eps")):
        opts = METHODS[name].options.from_mapping(SMALL[name])
        plain = METHODS[name].run(bnh, opts, seed=0, payoff=PayoffOptions(starts=1))
        more = run(bnh, name, 2 * plain.meta["evaluations"])
        assert len(more.meta[key]) > len(plain.meta[key])  # rounds of halfway solves
        ideal, nadir = bounds_of(plain.F, more.F)
        assert hypervolume(more.F, ideal, nadir) >= hypervolume(plain.F, ideal, nadir)


def test_coarse_to_fine_spans_the_range_first():
    from pareto_rovers.arrays import coarse_to_fine

    assert coarse_to_fine(11) == [5, 2, 7, 1, 3, 6, 8, 4, 9, 0, 10]  # by hand: gaps halved
    assert coarse_to_fine(3) == [1, 0, 2]
    assert coarse_to_fine(2) == [0, 1] and coarse_to_fine(1) == [0] and coarse_to_fine(0) == []
    for n in range(30):
        assert sorted(coarse_to_fine(n)) == list(range(n))


@pytest.mark.slow
@pytest.mark.parametrize("name", ["weighted-sum", "epsilon-constraint"])
def test_the_slsqp_fronts_solve_in_one_order_with_or_without_a_budget(half, name):
    """The weighted sum walks its weights; the epsilon bounds go coarse to fine; a budget
    past the run without one adds halfway rounds after the same solves."""
    key, n = ("a1", "n_weights") if name == "weighted-sum" else ("eps", "n_points")
    plain = METHODS[name].run(half, METHODS[name].options.from_mapping(SMALL[name]), seed=0,
                              payoff=PayoffOptions(starts=1))  # fmt: skip
    p = plain.meta["payoff"]
    if name == "weighted-sum":
        assert plain.meta[key] == [0.0, 0.5, 1.0]
    else:  # the middle one first, the ends last
        grid = np.linspace(p["ideal"][0], p["nadir"][0], SMALL[name][n])
        assert plain.meta[key] == list(grid[[1, 0, 2]])
    more = run(half, name, 3 * plain.meta["evaluations"])
    assert more.meta[key][:3] == plain.meta[key] and len(more.meta[key]) > 3


def _front_at(front, checkpoint: int) -> pd.DataFrame:
    """A run's front at one checkpoint of its progress, ``f1``, ``f2`` sorted."""
    p = front.progress
    at = p[p["checkpoint"] == checkpoint][["f1", "f2"]].dropna()
    return at.sort_values(["f1", "f2"]).reset_index(drop=True)


def _sorted(front) -> pd.DataFrame:
    return front.data[["f1", "f2"]].sort_values(["f1", "f2"]).reset_index(drop=True)


@pytest.mark.slow
@pytest.mark.parametrize("name", ["weighted-sum", "epsilon-constraint", "nsga2", "hybrid"])
def test_a_budget_only_stops_the_run(half, name):
    """The run given B is the run given 2B stopped at B, bit for bit: the 2B run's front
    when it had spent B (its progress at checkpoint 32 of 64) is the B run's front. B = 0.6
    of the run without a budget, and one evaluation more than that run costs: then the B
    run is the run without a budget (what it started after that is not kept). The hybrid
    without a budget starts its loop from both SLSQP fronts, with one from nothing: its B
    are two thirds and all of :data:`EVALS`, and its steps are a prefix of the 2B run's."""
    key = {"weighted-sum": "a1", "epsilon-constraint": "eps"}.get(name)
    if name == "hybrid":
        budgets = (2 * EVALS // 3, EVALS)
    else:
        plain = METHODS[name].run(half, METHODS[name].options.from_mapping(SMALL[name]),
                                  seed=0, payoff=PayoffOptions(starts=1))  # fmt: skip
        n = plain.meta["evaluations"]
        budgets = (round(0.6 * n), n + 1)
    for b in budgets:  # stopped inside it (after the payoff table); past it
        small = run(half, name, b)
        large = run(half, name, 2 * b)
        assert len(small) > 0 and small.meta["evaluations"] >= b  # spent, then stopped
        pd.testing.assert_frame_equal(_sorted(small), _front_at(large, CHECKPOINTS // 2),
                                      check_exact=True)  # fmt: skip
        if key:  # the same solves, in the same order
            done = small.meta[key]
            assert large.meta[key][: len(done)] == done
        if name == "hybrid":  # the same operators, in the same order, at the same cost (but
            # the last, which the budget cut)
            steps = small.trace[["operator", "evaluations"]].iloc[:-1]
            pd.testing.assert_frame_equal(large.trace[["operator", "evaluations"]].iloc[
                : len(steps)], steps, check_exact=True)  # fmt: skip
            assert len(large.trace) > len(steps)
    if name != "hybrid":
        pd.testing.assert_frame_equal(small.data, plain.data, check_exact=True)
        assert small.meta["evaluations"] > n  # it went on, and kept nothing of what it started


def test_a_clock_keeps_what_was_met_before_its_budget_was_spent():
    clock = Clock(Budget(evaluations=100), n_var=1)
    X, F, ok = np.zeros((1, 1)), np.array([[1.0, 2.0]]), np.array([True])
    clock.spend(99)
    assert not clock.late() and clock.offer(X, F, ok) and len(clock.archive) == 1
    clock.spend(1)  # exactly spent: what ends now came as it ran out
    assert clock.late() and clock.exhausted()
    assert clock.offer(X + 1, F - 1, ok) is False and len(clock.archive) == 1
    timed = Clock(Budget(seconds=10.0), n_var=1)
    assert not timed.late() and timed.late(seconds=10.0) and not timed.late(seconds=9.9)
    assert Clock(None, n_var=1).late() is False


# -- progress ------------------------------------------------------------------------------


@pytest.mark.slow
@pytest.mark.parametrize("name", list(SMALL))
def test_progress_never_loses_a_point_and_ends_at_the_front(budgeted, name):
    front = budgeted[name]
    p = front.progress
    assert p["checkpoint"].unique().tolist() == list(range(1, CHECKPOINTS + 1))
    ideal, nadir = bounds_of(front.F)
    hv = []
    for _, g in p.groupby("checkpoint"):
        g = g.dropna()
        hv.append(hypervolume(front.senses.minimized_columns(g.f1, g.f2), ideal, nadir))
    assert np.all(np.diff(hv) >= -1e-12), hv
    evals = p.groupby("checkpoint")["evaluations"].first().to_numpy()
    np.testing.assert_array_equal(evals[:-1], np.round(EVALS * np.arange(1, 64) / 64))
    last = p[p["checkpoint"] == CHECKPOINTS].sort_values(["f1", "f2"])
    np.testing.assert_array_equal(last["f1"].to_numpy(), front.f1)
    np.testing.assert_array_equal(last["f2"].to_numpy(), front.f2)


def test_progress_front_reads_the_last_checkpoint_within_a_budget():
    p = pd.DataFrame(
        {
            "checkpoint": [1, 2, 2, 3],
            "seconds": [1.0, 2.0, 2.0, 3.0],
            "evaluations": [10, 20, 20, 30],
            "f1": [np.nan, 1.0, 2.0, 3.0],
            "f2": [np.nan, 1.0, 0.5, 0.1],
        }
    )
    assert len(progress_front(p, Budget(seconds=1.5))) == 0  # empty at checkpoint 1
    assert progress_front(p, Budget(evaluations=20))["f1"].tolist() == [1.0, 2.0]
    assert progress_front(p, Budget(seconds=2.09))["f1"].tolist() == [1.0, 2.0]  # 5% grace
    assert progress_front(p, Budget(seconds=0.5)).empty


# -- the commands --------------------------------------------------------------------------


@pytest.fixture(scope="module")
def budget_sweep(tmp_path_factory):
    d = tmp_path_factory.mktemp("budget")
    spec = d / "b.toml"
    spec.write_text(TINY_SPEC)  # Simulation I and ZDT1
    out = d / "out"
    args = ["--methods", "weighted-sum,nsga2,hybrid", "--seeds", "0", "--budget", "4000"]
    assert main(["sweep", str(spec), "--out", str(out), *args, "--quiet"]) == 0
    return out


@pytest.mark.slow
def test_sweep_budget_reaches_every_task_and_its_progress_is_stored(budget_sweep):
    data = load_sweep(budget_sweep)
    for t, meta in data.tasks.items():
        assert meta["options"]["budget"] == 4000, t
        assert 0.95 * 4000 <= meta["evaluations"] <= 1.05 * 4000, t
        assert "stages_from" not in meta  # a budgeted hybrid starts from nothing
    assert set(data.progress["task_id"]) == set(data.tasks)
    assert (budget_sweep / "progress.parquet").exists()
    assert not (budget_sweep / "trace_points.parquet").exists()


@pytest.mark.slow
def test_compare_scores_every_run_at_the_same_budget(budget_sweep, capsys):
    out = budget_sweep / "cmp"
    assert main(["compare", str(budget_sweep), "--at", "1000", "--out", str(out)]) == 0
    at = pd.read_csv(out / "compare.csv")
    assert main(["compare", str(budget_sweep), "--out", str(out)]) == 0
    whole = pd.read_csv(out / "compare.csv")
    assert "scored by the front it held at 1000 evaluations" in capsys.readouterr().out
    assert (at["hv"] <= whole["hv"] + 1e-12).all()
    assert (at["hv"] < whole["hv"]).any()


@pytest.mark.parametrize("flag", ["5x", "0", "-3s", "1.5"])
def test_a_bad_budget_flag_is_one_line_and_exit_2(tmp_path, capsys, flag):
    out = tmp_path / "o"
    args = ["solve", str(CONFIGS_DIR / "sim1.toml"), "--budget", flag, "--out", str(out)]
    assert main(args) == 2
    err = capsys.readouterr().err.strip().splitlines()
    assert len(err) == 1 and "--budget" in err[0]
    assert not out.exists()


def test_a_bad_budget_in_a_sweep_file_names_the_key(tmp_path, capsys):
    spec = tmp_path / "s.toml"
    spec.write_text(TINY_SPEC + '\n[methods.epsilon-constraint]\nbudget = "soon"\n')
    assert main(["sweep", str(spec), "--out", str(tmp_path / "o"), "--quiet"]) == 2
    err = capsys.readouterr().err.strip()
    assert len(err.splitlines()) == 1
    assert "methods.epsilon-constraint.budget" in err and str(spec) in err
    assert not (tmp_path / "o").exists()


def test_solve_budget_is_recorded(tmp_path, capsys):
    import json

    out = tmp_path / "s"
    args = ["solve", str(CONFIGS_DIR / "sim1.toml"), "--starts", "2", "--budget", "3000"]
    assert main([*args, "--out", str(out)]) == 0
    rec = json.loads((out / "solution.json").read_text())
    assert rec["options"]["budget"] == 3000
