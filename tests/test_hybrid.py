"""The hybrid: stage reuse gives the same bits, its search loop, its hypervolume, deduplication."""

from __future__ import annotations

import numpy as np
import pandas as pd
import pytest
from conftest import FOUR_METHOD_SPEC, write_four_method_spec
from pymoo.problems import get_problem
from reference_model import reference_evaluate

from pareto_rovers import evaluate_designs
from pareto_rovers.analysis.indicators import bounds_of, hypervolume
from pareto_rovers.front import nondominated_mask
from pareto_rovers.solvers import (
    HybridOptions,
    OptionError,
    epsilon_constraint_front,
    weighted_sum_front,
)
from pareto_rovers.solvers.budget import Clock
from pareto_rovers.solvers.hybrid import hybrid_front
from pareto_rovers.solvers.hybrid_loop import OPERATORS, LoopSettings, choice_probabilities
from pareto_rovers.storage import load_front, read_parquet_with_meta
from pareto_rovers.storage.sweep_results import load_sweep
from pareto_rovers.sweep.executors import SerialExecutor
from pareto_rovers.sweep.runner import run_sweep
from pareto_rovers.sweep.spec import load_spec

WS = {"n_weights": 3, "starts": 1}
EPS = {"n_points": 3, "starts": 1}
EVO = {"pop_size": 16, "evaluations": 200}


def untimed(meta: dict) -> dict:
    return {k: v for k, v in meta.items() if k != "seconds"}


@pytest.fixture(scope="module")
def sweeps(four_methods_built, tmp_path_factory):
    """Sweep A: half (Simulation I on half the horizon), its twin halfb (other name and a1)
    and ZDT1 (conftest's, read only); sweep B: the twin alone."""
    folder = tmp_path_factory.mktemp("dedup")
    write_four_method_spec(folder)
    spec_b = folder / "b.toml"
    spec_b.write_text(
        FOUR_METHOD_SPEC.replace('"half.toml", "halfb.toml", "pymoo:zdt1"', '"halfb.toml"'),
        encoding="utf-8",
    )
    assert '["halfb.toml"]' in spec_b.read_text() and "seeds = [0]\n" in spec_b.read_text()
    result = run_sweep(load_spec(spec_b), folder / "out_b", SerialExecutor())
    assert result.failed == 0
    return {"a": four_methods_built / "uninterrupted", "b": folder / "out_b"}


@pytest.fixture(scope="module")
def pure(sweeps):
    """The pure methods' stored fronts of ``half``, seed 0 (task files of sweep A)."""
    return {
        m: load_front(sweeps["a"] / "tasks" / f"half__{m}__seed0.parquet")
        for m in ("weighted-sum", "epsilon-constraint", "nsga2")
    }


@pytest.fixture(scope="module")
def by_itself(half):
    """The hybrid computing its own stages."""
    return hybrid_front(half, seed=0, payoff_starts=1, weighted_sum=WS, epsilon=EPS, **EVO)


@pytest.fixture(scope="module")
def staged(half, pure, sweeps):
    """The hybrid started from the stored pure fronts: called here, and run by the sweep."""
    stages = (pure["weighted-sum"], pure["epsilon-constraint"])
    opts = {"seed": 0, "payoff_starts": 1, "weighted_sum": WS, "epsilon": EPS, **EVO}
    return {
        "called": hybrid_front(half, stages=stages, **opts),
        "in the sweep": load_front(sweeps["a"] / "tasks" / "half__hybrid__seed0.parquet"),
    }


@pytest.mark.slow
@pytest.mark.parametrize("kind", ["called", "in the sweep"])
def test_stages_give_the_same_bits_as_computing_them(by_itself, staged, kind):
    h = staged[kind]
    assert len(h) > 0
    pd.testing.assert_frame_equal(h.data, by_itself.data, check_exact=True)
    if kind == "called":
        pd.testing.assert_frame_equal(h.trace, by_itself.trace, check_exact=True)
        cols = ["checkpoint", "evaluations", "f1", "f2"]  # seconds are wall time
        pd.testing.assert_frame_equal(h.progress[cols], by_itself.progress[cols], check_exact=True)
    for key in ("options", "evaluations", "stages", "message"):
        assert h.meta[key] == by_itself.meta[key], key
    assert untimed(h.meta["payoff"]) == untimed(by_itself.meta["payoff"])


def test_stage_reuse_holds_when_the_stage_options_differ():
    """ws and eps with different ``starts``: the stages still match, one payoff table.

    A hybrid that computes its stages itself shares one payoff table between them and must
    reproduce each pure front computed with that table's settings, not another.
    """
    problem = get_problem("zdt3")
    ws_opts, eps_opts = {"n_weights": 3, "starts": 1}, {"n_points": 3, "starts": 2}
    ws = weighted_sum_front(problem, seed=0, payoff_starts=2, **ws_opts)
    eps = epsilon_constraint_front(problem, seed=0, payoff_starts=2, **eps_opts)
    opts = {"seed": 0, "pop_size": 16, "evaluations": 100, "payoff_starts": 2,
            "weighted_sum": ws_opts, "epsilon": eps_opts}  # fmt: skip
    a = hybrid_front(problem, **opts)
    b = hybrid_front(problem, stages=(ws, eps), **opts)
    assert a.meta["stages"]["epsilon_points"] == len(eps)
    pd.testing.assert_frame_equal(a.data, b.data, check_exact=True)
    # the shared table is paid for once
    paid = a.meta["stages"]["slsqp_evaluations"]
    assert paid == ws.meta["evaluations"] + eps.meta["evaluations"] - ws.meta["payoff"]["nfev"]


def test_stored_stages_with_another_payoff_table_are_refused():
    problem = get_problem("zdt3")
    ws = weighted_sum_front(problem, seed=0, payoff_starts=1, **WS)
    eps = epsilon_constraint_front(problem, seed=0, payoff_starts=1, **EPS)
    opts = {"pop_size": 8, "evaluations": 20, "weighted_sum": WS, "epsilon": EPS}
    with pytest.raises(ValueError, match="payoff table had 1 starts per objective, not .* 2"):
        hybrid_front(problem, stages=(ws, eps), payoff_starts=2, **opts)
    with pytest.raises(ValueError, match="computed with options"):
        other = {**opts, "epsilon": {"n_points": 3, "starts": 2}}
        hybrid_front(problem, stages=(ws, eps), payoff_starts=1, **other)


@pytest.mark.slow
def test_hybrid_front_is_exactly_feasible(half, by_itself):
    h = by_itself
    assert set(h.data["method"]) == {"hybrid"} and set(h.data["seed"]) == {0}
    ev = evaluate_designs(half, h.X)
    np.testing.assert_array_equal(ev.f1, h.f1)
    np.testing.assert_array_equal(ev.f2, h.f2)
    assert ev.feasible.all()
    for x in h.X:
        r = reference_evaluate(half, list(x))
        assert r["feasible"], [c for c in r["checks"] if not c[1]][:3]
    assert nondominated_mask(h.F).all()


@pytest.mark.slow
def test_hybrid_contains_the_slsqp_fronts(pure, by_itself):
    for method in ("weighted-sum", "epsilon-constraint"):
        for f in pure[method].F:
            assert np.any(np.all(by_itself.F <= f, axis=1)), (method, f)


@pytest.mark.slow
def test_hybrid_hypervolume_is_at_least_every_pure_methods(pure, by_itself):
    ideal, nadir = bounds_of(by_itself.F, *(f.F for f in pure.values()))
    hv = {m: hypervolume(f.F, ideal, nadir) for m, f in pure.items()}
    hv_h = hypervolume(by_itself.F, ideal, nadir)
    assert hv_h > 0
    for method, value in hv.items():
        assert hv_h >= value, (method, value, hv_h)


@pytest.mark.slow
def test_meta_of_the_hybrid(by_itself, pure):
    m = by_itself.meta
    # the resolved options: every stage option spelled out
    no_budget = {"budget": None}
    assert m["options"] == {
        **EVO,
        **no_budget,
        "weighted_sum": {**WS, **no_budget},
        "epsilon": {**EPS, **no_budget},
    }
    assert untimed(m["payoff"]) == untimed(pure["weighted-sum"].meta["payoff"])
    st = m["stages"]
    assert st["weighted_sum_points"] == len(pure["weighted-sum"])
    assert st["epsilon_points"] == len(pure["epsilon-constraint"])
    # every stage counted once: ws + eps (payoff shared), then the loop's steps
    shared = pure["weighted-sum"].meta["payoff"]["nfev"]
    slsqp = (
        pure["weighted-sum"].meta["evaluations"] + pure["epsilon-constraint"].meta["evaluations"]
    )
    assert st["slsqp_evaluations"] == slsqp - shared
    loop = m["loop"]
    assert loop["settings"] == LoopSettings().to_dict()
    ops = loop["operators"]
    assert m["evaluations"] == st["slsqp_evaluations"] + sum(o["evaluations"] for o in ops.values())
    # the loop ran until it had spent its evaluations: the last step crossed them
    last = by_itself.trace["evaluations"].to_numpy()
    assert last[-1] == m["evaluations"] and last[-2] < st["slsqp_evaluations"] + EVO["evaluations"]
    assert last[-1] >= st["slsqp_evaluations"] + EVO["evaluations"]


@pytest.mark.slow
def test_the_loop_records_what_each_operator_did(by_itself):
    m, tr = by_itself.meta, by_itself.trace
    ops = m["loop"]["operators"]
    assert set(ops) <= set(OPERATORS) and "nsga2" in ops
    # one trace row per step, numbered, with its operator; the counts agree with the meta
    assert (
        tr["generation"].tolist()
        == list(range(1, len(tr) + 1))
        == list(range(1, m["loop"]["steps"] + 1))
    )
    assert tr["operator"].value_counts().to_dict() == {k: v["steps"] for k, v in ops.items()}
    steps = np.diff(np.concatenate([[m["stages"]["slsqp_evaluations"]], tr["evaluations"]]))
    for op, row in ops.items():
        assert steps[tr["operator"] == op].sum() == row["evaluations"], op
    assert np.all(np.diff(tr["hv"]) >= -1e-12)  # the archive never loses hypervolume
    # every front point names what brought it; the loop's count theirs
    sources = m["sources"]
    assert len(sources) == len(by_itself)
    assert set(sources) <= set(OPERATORS) | {"weighted-sum", "epsilon-constraint"}
    for op, row in ops.items():
        assert row["points"] == sources.count(op), op
    # the operators are tried in their order first: from a started archive (the payoff
    # optima and both fronts are in it) every one is available
    ran = tr["operator"].tolist()[: len(OPERATORS)]
    assert ran == list(OPERATORS)[: len(ran)] and len(ran) >= 4


@pytest.mark.parametrize("option", ["n_polish", "n_focus", "n_push", "n_gen", "payoff_starts"])
def test_options_a_user_does_not_set_are_refused(sim1, option):
    with pytest.raises(OptionError, match=f"^{option} unknown option"):
        HybridOptions.from_mapping({option: 1})


def test_a_budgeted_hybrid_computes_everything_itself(half):
    ws = weighted_sum_front(half, seed=0, payoff_starts=1, **WS)
    with pytest.raises(ValueError, match="computes everything itself"):
        hybrid_front(half, stages=(ws, ws), budget=1000)


def test_the_choice_probabilities_spend_each_share_by_hand():
    # two operators: a gains 0.2 in 2 steps of 50 evaluations, b nothing in 1 step of 1,000.
    # Credits 0.002 and 0: shares of the evaluations 0.05 + 0.9 * 1 and 0.05 + 0; per step,
    # over mean costs 50 and 1,000: 0.95 / 50 = 0.019 and 0.05 / 1000 = 0.00005
    p = choice_probabilities([[(0.1, 50), (0.1, 50)], [(0.0, 1000)]], floor=0.05)
    np.testing.assert_allclose(p, np.array([0.019, 0.00005]) / 0.01905, rtol=1e-12)
    # nobody gained: even shares, still spent by cost
    p = choice_probabilities([[(0.0, 10)], [(0.0, 30)]], floor=0.05)
    np.testing.assert_allclose(p, [0.75, 0.25], rtol=1e-12)


# ---------------------------------------------------------------------------------------
# sweeps: deduplicated twins
# ---------------------------------------------------------------------------------------


@pytest.mark.slow
def test_twin_in_the_same_sweep_equals_the_twin_alone(sweeps):
    a, b = load_sweep(sweeps["a"]), load_sweep(sweeps["b"])
    assert a.scenarios == ["half", "halfb", "zdt1"] and b.scenarios == ["halfb"]

    def seed0(df, scenario):
        return df[(df["scenario"] == scenario) & (df["seed"] == 0)].reset_index(drop=True)

    fa = seed0(a.fronts, "halfb").dropna(axis=1, how="all")
    fb = b.fronts.reset_index(drop=True).dropna(axis=1, how="all")
    assert len(fb) > 0
    pd.testing.assert_frame_equal(fa, fb, check_exact=True)
    # the same as half's, relabelled
    fs = seed0(a.fronts, "half").dropna(axis=1, how="all")
    pd.testing.assert_frame_equal(
        fa.drop(columns="scenario"), fs.drop(columns="scenario"), check_exact=True
    )
    for table in ("traces", "progress"):
        ta, tb = seed0(getattr(a, table), "halfb"), getattr(b, table)
        keep = [c for c in tb.columns if c != "seconds"]  # progress seconds are wall time
        pd.testing.assert_frame_equal(ta[keep], tb[keep], check_exact=True)
    cols = ["task_id", "scenario", "method", "seed", "status", "evaluations", "n_points",
            "message"]  # fmt: skip
    ra = seed0(a.runs, "halfb")[cols]
    pd.testing.assert_frame_equal(ra, b.runs[cols], check_exact=True)
    csv_b = sorted((sweeps["b"] / "csv").glob("*.csv"))
    assert len(csv_b) == 4
    for p in csv_b:
        assert (sweeps["a"] / "csv" / p.name).read_bytes() == p.read_bytes(), p.name
    # the twin's tasks were copies, not recomputations; its stored scenario keeps its a1
    assert a.tasks["halfb__hybrid__seed0"]["reused_from"] == "half__hybrid__seed0"
    assert "reused_from" not in b.tasks["halfb__hybrid__seed0"]
    assert a.scenario("halfb").a1 == 0.3 and a.scenario("halfb").name == "halfb"
    _, meta = read_parquet_with_meta(sweeps["a"] / "tasks" / "halfb__nsga2__seed0.parquet")
    assert meta["task"]["scenario"] == "halfb"


def test_sweep_hybrid_does_not_depend_on_the_other_methods_of_the_sweep(tmp_path):
    """A hybrid task gives the same front whether its stage tasks are in the sweep or not."""
    spec = tmp_path / "zdt3.toml"
    spec.write_text(
        '[sweep]\nscenarios = ["pymoo:zdt3"]\n'
        'methods = ["weighted-sum", "epsilon-constraint", "hybrid"]\nseeds = [0]\n'
        "[payoff]\nstarts = 2\n"
        "[methods.weighted-sum]\nn_weights = 3\nstarts = 1\n"
        "[methods.epsilon-constraint]\nn_points = 3\nstarts = 2\n"
        "[methods.hybrid]\npop_size = 16\nevaluations = 100\n",
        encoding="utf-8",
    )
    with_stages = run_sweep(load_spec(spec), tmp_path / "all", SerialExecutor())
    alone = run_sweep(load_spec(spec, methods=["hybrid"]), tmp_path / "alone", SerialExecutor())
    assert with_stages.failed == alone.failed == 0
    a, b = load_sweep(tmp_path / "all"), load_sweep(tmp_path / "alone")
    task = "zdt3__hybrid__seed0"
    pd.testing.assert_frame_equal(a.front(task).data, b.front(task).data, check_exact=True)
    # the one stage rule, recorded: the first started from its sweep's stored stages
    assert a.stages_from(task) == ["zdt3__weighted-sum__seed0", "zdt3__epsilon-constraint__seed0"]
    assert b.stages_from(task) == []
    # its seconds count those stages' seconds too, in compare as in the record
    own = a.runs.set_index("task_id")["seconds"]
    assert a.seconds(task) == own[task] + sum(own[s] for s in a.stages_from(task))
    assert b.seconds(task) == b.runs.set_index("task_id")["seconds"][task]
    from pareto_rovers.analysis.compare import compare_sweep

    rows = compare_sweep(a).runs
    assert rows.loc[rows["method"] == "hybrid", "seconds"].tolist() == [a.seconds(task)]


def test_f1_floor_adds_one_scaled_constraint(sim1):
    from pareto_rovers import RoverProblem
    from pareto_rovers.solvers.evolutionary import _Floored

    p = RoverProblem(sim1)
    X = np.random.default_rng(2).uniform(p.xl, p.xu, (5, p.n_var))
    inner = p.evaluate(X, return_as_dictionary=True)
    out = _Floored(p, -5000.0).evaluate(X, return_as_dictionary=True)
    np.testing.assert_array_equal(out["G"][:, :-1], inner["G"])
    np.testing.assert_array_equal(out["G"][:, -1], (inner["F"][:, 0] + 5000.0) / 5000.0)
    np.testing.assert_array_equal(out["F"], inner["F"])


def _population(half, n=12, floor=None, seed=0):
    from pareto_rovers import RoverProblem
    from pareto_rovers.model.repair import RoverRepair
    from pareto_rovers.solvers.populations import SteppedNSGA2
    from pareto_rovers.solvers.search_models import search_model

    model = search_model(half)
    X0 = model.population_starts(n, np.random.default_rng(seed))
    return model, SteppedNSGA2(model, RoverProblem(half), RoverRepair(half, smooth=True), X0,
                               seed, floor)  # fmt: skip


def test_a_stepped_population_counts_each_generation_on_the_clock(half):
    model, pop = _population(half)
    clock = Clock(None, model.n_var)
    first = pop.step(clock).get("X")  # the initial population
    assert len(first) == 12 and clock.evaluations == 12
    pop.step(clock)
    assert clock.evaluations == 24 and len(pop.algo.pop) == 12
    # the same seed, the same generations
    _, again = _population(half)
    other = Clock(None, model.n_var)
    np.testing.assert_array_equal(again.step(other).get("X"), first)


def test_a_floored_population_is_held_at_its_moving_floor(half):
    model, pop = _population(half, floor=0.0)  # minimized F1 <= 0: every area counts
    clock = Clock(None, model.n_var)
    pop.step(clock)
    F = pop.algo.pop.get("F")
    bound = float(np.median(F[:, 0]))  # half of them above the floor now
    pop.set_floor(bound)
    G = pop.algo.pop.get("G")
    np.testing.assert_array_equal(G[:, -1], (pop.algo.pop.get("F")[:, 0] - bound) / abs(bound))
    assert pop.problem.bound == bound and clock.evaluations == 12  # nothing simulated again
    # the survivors were ranked again: the CV pymoo ranks by is the new one, and the
    # feasible ones (those at the floor among them) come first
    from pymoo.core.individual import calc_cv

    cv = pop.algo.pop.get("CV")[:, 0]
    want = [np.ravel(calc_cv(G=i.G, H=i.H, config=i.config))[0] for i in pop.algo.pop]
    np.testing.assert_array_equal(cv, want)
    assert (cv > 0).any()  # the floor left some out
    assert np.all(np.diff((cv > 0).astype(int)) >= 0)


def test_designs_found_elsewhere_join_a_population(half):
    from pareto_rovers.solvers import weighted_sum_front

    model, pop = _population(half)
    clock = Clock(None, model.n_var)
    pop.step(clock)
    best = weighted_sum_front(half, seed=0, payoff_starts=1, **WS)
    pop.inject(best.X, clock)
    assert clock.evaluations == 12 + len(best)  # evaluated once more, as NSGA-II's own
    X = pop.algo.pop.get("X")
    assert len(X) == 12
    # the SLSQP front dominates random designs: its designs survive
    for x in best.X:
        assert np.any(np.all(X == x, axis=1))


@pytest.mark.slow
def test_the_operators_figure_shows_what_built_the_front(sweeps, tmp_path):
    from matplotlib.image import imread

    from pareto_rovers.plots.operators import operator_data, plot_operators
    from pareto_rovers.storage import save_figure

    data = load_sweep(sweeps["a"])
    d = operator_data(data, "half")
    task = "half__hybrid__seed0"
    front = data.front(task)
    assert d.seed == 0 and len(d.sources) == len(front) == len(d.f1)
    np.testing.assert_array_equal(d.f1, front.data["f1"])
    assert list(d.sources) == data.tasks[task]["sources"]
    steps = data.traces[data.traces["task_id"] == task]
    assert list(d.operators) == steps["operator"].tolist() and len(d.operators) > 0
    assert operator_data(data, "zdt1") is not None  # any problem the hybrid ran on
    path = save_figure(plot_operators(d), tmp_path / "operators_half.png", 200)
    img = imread(path)
    assert img.shape[0] > 200 and img.reshape(-1, img.shape[-1]).std(axis=0).max() > 0.05


def test_a_generation_is_read_exactly_off_nsga2s_own_values(half):
    """No design is simulated twice: the objectives and feasibility a generation offers are
    the model's exact ones, bit for bit (floored or not)."""
    for floor in (None, -1e9):
        model, pop = _population(half, floor=floor)
        clock = Clock(None, model.n_var)
        for _ in range(3):
            infills = pop.step(clock)
            F, ok = pop.exact(infills)
            f1, f2, want = model.exact(infills.get("X"))
            np.testing.assert_array_equal(F, model.senses.minimized_columns(f1, f2))
            np.testing.assert_array_equal(ok, want)
