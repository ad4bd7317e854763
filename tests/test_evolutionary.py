"""evolve_front: every pymoo algorithm on a rover scenario, traces, seeds, ZDT1, no-feasible."""

from __future__ import annotations

import importlib.util

import numpy as np
import pandas as pd
import pytest
from conftest import CONFIGS_DIR
from pymoo.core.problem import Problem
from pymoo.problems import get_problem
from reference_model import reference_evaluate, reference_recheck

from pareto_rovers import evaluate_designs, load_scenario
from pareto_rovers.analysis.indicators import bounds_of, hypervolume
from pareto_rovers.front import KEY_COLUMNS, nondominated_mask
from pareto_rovers.solvers.budget import CHECKPOINTS
from pareto_rovers.solvers.evolutionary import ALGORITHMS, evolve_front

RUNNABLE = ("nsga2", "nsga3", "moead", "smsemoa")
POP, GEN = 16, 10
HAS_NUMBA = importlib.util.find_spec("numba") is not None


@pytest.fixture(scope="module")
def fronts(sim1):
    """Each algorithm once on Simulation I, seed 0."""
    return {a: evolve_front(sim1, algorithm=a, pop_size=POP, n_gen=GEN, seed=0) for a in RUNNABLE}


class NeverFeasible(Problem):
    """Two objectives, one constraint that always fails (G = 1)."""

    def __init__(self):
        super().__init__(n_var=3, n_obj=2, n_ieq_constr=1, xl=0.0, xu=1.0)

    def _evaluate(self, x, out, *args, **kwargs):
        out["F"] = np.column_stack([x[:, 0], 1.0 - x[:, 0] + x[:, 1]])
        out["G"] = np.ones((len(x), 1))


def test_algorithm_names():
    assert ALGORITHMS == ("nsga2", "nsga3", "moead", "smsemoa", "agemoea2")


@pytest.mark.parametrize("algorithm", RUNNABLE)
def test_rover_front_is_exactly_feasible_by_the_reference(sim1, fronts, algorithm):
    front = fronts[algorithm]
    assert len(front) >= 1, front.message
    assert front.message == f"{len(front)} feasible non-dominated points"
    d = front.data
    assert list(d.columns[: len(KEY_COLUMNS)]) == list(KEY_COLUMNS)
    assert set(d["method"]) == {algorithm} and set(d["scenario"]) == {"sim1"}
    assert set(d["seed"]) == {0} and d["feasible"].all()
    ev = evaluate_designs(sim1, front.X)
    np.testing.assert_array_equal(ev.f1, front.f1)  # stored objectives are exact
    np.testing.assert_array_equal(ev.f2, front.f2)
    assert ev.feasible.all()
    end = ev.trajectory.end(sim1.leader)
    assert np.all(np.abs(end - sim1.target_array) <= 1e-6)
    for x, f1, f2 in zip(front.X, front.f1, front.f2, strict=True):
        r = reference_evaluate(sim1, list(x))
        assert r["feasible"], [c for c in r["checks"] if not c[1]][:3]
        assert reference_recheck(sim1, list(x), f1=f1, f2=f2, feasible=True) == []
    assert nondominated_mask(front.F).all()
    assert np.all(np.diff(front.f1) >= 0)  # sorted by f1


@pytest.mark.parametrize("algorithm", RUNNABLE)
def test_trace_and_progress(fronts, algorithm):
    front = fronts[algorithm]
    tr, pts = front.trace, front.progress
    assert list(tr.columns) == ["generation", "evaluations", "hv", "n_points", "operator"]
    assert set(tr["operator"]) == {algorithm}
    assert list(pts.columns) == ["checkpoint", "seconds", "evaluations", "f1", "f2"]
    assert tr["generation"].tolist() == list(range(1, GEN + 1))
    assert str(tr["generation"].dtype) == "int64" and str(tr["n_points"].dtype) == "int64"
    assert np.all(np.diff(tr["evaluations"]) >= 0)
    assert tr["evaluations"].iloc[-1] == front.meta["evaluations"]
    # the archive only improves: its hypervolume (final normalization) never drops
    assert np.all(np.diff(tr["hv"].to_numpy()) >= -1e-12), tr["hv"].tolist()
    assert tr["hv"].iloc[-1] > 0
    # progress: the archive at 64 checkpoints of the evaluations; the last one is the front
    assert pts["checkpoint"].unique().tolist() == list(range(1, CHECKPOINTS + 1))
    assert tr["n_points"].iloc[-1] == len(front)
    by = pts.groupby("checkpoint")["evaluations"].first()
    assert np.all(np.diff(by.to_numpy()) >= 0)
    assert by.iloc[-1] == front.meta["evaluations"]
    last = pts[pts["checkpoint"] == CHECKPOINTS].sort_values(["f1", "f2"])
    np.testing.assert_array_equal(last["f1"].to_numpy(), front.f1)
    np.testing.assert_array_equal(last["f2"].to_numpy(), front.f2)
    ideal, nadir = bounds_of(front.F)
    assert tr["hv"].iloc[-1] == pytest.approx(hypervolume(front.F, ideal, nadir), abs=1e-12)


@pytest.mark.parametrize("algorithm", RUNNABLE)
def test_meta_records_options_and_counts(fronts, algorithm):
    meta = fronts[algorithm].meta
    assert meta["options"] == {
        "algorithm": algorithm,
        "budget": None,
        "pop_size": POP,
        "n_gen": GEN,
    }
    # every evaluation counted: what the trace's last generation says pymoo had evaluated
    assert meta["evaluations"] == fronts[algorithm].trace["evaluations"].iloc[-1] >= GEN
    assert meta["penalized"] is (algorithm == "moead")


@pytest.mark.parametrize("algorithm", ["nsga2", "moead"])
def test_same_seed_same_front_other_seed_other_front(sim1, fronts, algorithm):
    again = evolve_front(sim1, algorithm=algorithm, pop_size=POP, n_gen=GEN, seed=0)
    pd.testing.assert_frame_equal(again.data, fronts[algorithm].data, check_exact=True)
    pd.testing.assert_frame_equal(again.trace, fronts[algorithm].trace, check_exact=True)
    cols = ["checkpoint", "evaluations", "f1", "f2"]  # seconds are wall time
    pd.testing.assert_frame_equal(again.progress[cols], fronts[algorithm].progress[cols])
    other = evolve_front(sim1, algorithm=algorithm, pop_size=POP, n_gen=GEN, seed=1)
    assert set(other.data["seed"]) == {1}
    a = fronts[algorithm].data[["f1", "f2", *fronts[algorithm].design_columns]].to_numpy()
    b = other.data[["f1", "f2", *other.design_columns]].to_numpy()
    assert a.shape != b.shape or not np.array_equal(a, b)


def test_generic_problem_same_seed_same_bits():
    p = get_problem("zdt2")
    a = evolve_front(p, algorithm="smsemoa", pop_size=12, n_gen=5, seed=4)
    b = evolve_front(get_problem("zdt2"), algorithm="smsemoa", pop_size=12, n_gen=5, seed=4)
    pd.testing.assert_frame_equal(a.data, b.data, check_exact=True)
    assert a.senses == ("min", "min")
    assert a.design_columns == [f"x_{k}" for k in range(30)]


def test_initial_designs_are_in_the_archive():
    # ZDT1's Pareto-optimal designs are (t, 0, ..., 0): seeded, nothing can dominate them, so
    # the archive keeps each one's objectives (t, 1 - sqrt(t)) exactly
    problem = get_problem("zdt1")
    t = np.array([0.0, 0.09, 0.25, 0.64, 1.0])
    seeds = np.zeros((len(t), problem.n_var))
    seeds[:, 0] = t
    front = evolve_front(problem, algorithm="nsga3", pop_size=12, n_gen=2, seed=9, initial=seeds)
    assert front.meta["options"]["n_initial"] == len(t)
    F = problem.evaluate(seeds)
    np.testing.assert_allclose(F[:, 1], 1.0 - np.sqrt(t), atol=1e-15)
    got = {tuple(f) for f in front.F}
    for f in F:
        assert tuple(f) in got, f
    assert len(front) >= len(t)


@pytest.mark.parametrize("algorithm", RUNNABLE)
def test_no_feasible_point_gives_an_empty_front_with_a_message(algorithm):
    front = evolve_front(NeverFeasible(), algorithm=algorithm, pop_size=8, n_gen=3, seed=0)
    assert len(front) == 0
    assert list(front.data.columns) == [*KEY_COLUMNS, "x_0", "x_1", "x_2"]
    n = front.meta["evaluations"]
    assert n > 0
    assert front.message == f"no feasible point found in {n} evaluations"
    assert front.trace["n_points"].tolist() == [0, 0, 0]
    assert front.trace["hv"].tolist() == [0.0, 0.0, 0.0]
    assert front.progress["f1"].isna().all()  # every checkpoint empty


def test_agemoea2_needs_numba(sim1):
    if HAS_NUMBA:
        front = evolve_front(sim1, algorithm="agemoea2", pop_size=POP, n_gen=3, seed=0)
        for x in front.X:
            assert reference_evaluate(sim1, list(x))["feasible"]
    else:
        with pytest.raises(ValueError, match="numba"):
            evolve_front(sim1, algorithm="agemoea2", pop_size=POP, n_gen=3, seed=0)


@pytest.mark.parametrize(
    ("kwargs", "fragment"),
    [
        ({"algorithm": "nsga4"}, "unknown algorithm 'nsga4'"),
        ({"pop_size": 3}, "pop_size must be >= 4, got 3"),
        ({"pop_size": 10.5}, "pop_size must be an integer, got float 10.5"),
        ({"n_gen": 0}, "n_gen must be >= 1, got 0"),
    ],
)
def test_bad_arguments_raise(sim1, kwargs, fragment):
    with pytest.raises(ValueError, match=fragment):
        evolve_front(sim1, **kwargs)


def test_nsga2_on_zdt1_reaches_95_percent_of_the_analytic_hypervolume():
    problem = get_problem("zdt1")
    front = evolve_front(problem, algorithm="nsga2", pop_size=100, n_gen=200, seed=0)
    pf = problem.pareto_front()
    ideal, nadir = np.zeros(2), np.ones(2)
    np.testing.assert_allclose(pf.min(axis=0), ideal, atol=1e-12)
    np.testing.assert_allclose(pf.max(axis=0), nadir, atol=1e-12)
    # the continuous front f2 = 1 - sqrt(f1) leaves 1.21 - int_0^1 (1 - sqrt x) dx
    # = 1.21 - 1/3 = 0.87667 of the 1.1 x 1.1 box; the 100 sampled points a bit less
    hv_pf = hypervolume(pf, ideal, nadir)
    assert 0.86 < hv_pf <= 1.21 - 1 / 3
    hv = hypervolume(front.F, ideal, nadir)
    assert hv >= 0.95 * hv_pf, (hv, hv_pf)
    assert front.meta["evaluations"] == 100 * 200


def test_moead_penalty_is_the_same_whatever_the_batch():
    # the penalty sums each row contiguously, so a design's penalized objectives do not
    # depend on what it is evaluated with
    from pareto_rovers import DesignLayout, RoverProblem
    from pareto_rovers.solvers.evolutionary import _Penalized

    s = load_scenario(CONFIGS_DIR / "swarm16.toml")
    lay = DesignLayout(s)
    X = np.random.default_rng(5).uniform(lay.lower, lay.upper, (20, lay.n_var))
    p = _Penalized(RoverProblem(s))
    batch = p.evaluate(X)
    alone = np.vstack([p.evaluate(x[None]) for x in X])
    np.testing.assert_array_equal(batch, alone)
    ev = evaluate_designs(s, X)
    single = np.array([evaluate_designs(s, x).constraints.violation[0] for x in X])
    np.testing.assert_array_equal(ev.constraints.violation, single)
