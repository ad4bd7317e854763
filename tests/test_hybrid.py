"""The hybrid: stage reuse gives the same bits, its stages, its hypervolume, deduplication."""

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
    EvolutionaryOptions,
    HybridOptions,
    OptionError,
    epsilon_constraint_front,
    evolve_front,
    weighted_sum_front,
)
from pareto_rovers.solvers.budget import Clock
from pareto_rovers.solvers.hybrid import hybrid_front
from pareto_rovers.storage import load_front, read_parquet_with_meta
from pareto_rovers.storage.sweep_results import load_sweep
from pareto_rovers.sweep.executors import SerialExecutor
from pareto_rovers.sweep.runner import run_sweep
from pareto_rovers.sweep.spec import load_spec

WS = {"n_weights": 3, "starts": 1}
EPS = {"n_points": 3, "starts": 1}
EVO = {"pop_size": 16, "n_gen": 10}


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
    opts = {"seed": 0, "pop_size": 16, "n_gen": 5, "payoff_starts": 2, "weighted_sum": ws_opts,
            "epsilon": eps_opts}  # fmt: skip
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
    opts = {"pop_size": 8, "n_gen": 2, "weighted_sum": WS, "epsilon": EPS}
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
    # every stage counted once: ws + eps (payoff shared) + NSGA-II + the focused run + the push
    shared = pure["weighted-sum"].meta["payoff"]["nfev"]
    slsqp = (
        pure["weighted-sum"].meta["evaluations"] + pure["epsilon-constraint"].meta["evaluations"]
    )
    assert st["slsqp_evaluations"] == slsqp - shared
    assert st["nsga2_evaluations"] == by_itself.trace["evaluations"].iloc[-1]
    assert m["evaluations"] == (
        st["slsqp_evaluations"]
        + st["nsga2_evaluations"]
        + st["focus_evaluations"]
        + st["push_evaluations"]
    )
    assert by_itself.trace["generation"].tolist() == list(range(1, EVO["n_gen"] + 1))


@pytest.mark.parametrize("option", ["n_polish", "n_focus", "n_push", "payoff_starts"])
def test_options_a_user_does_not_set_are_refused(sim1, option):
    with pytest.raises(OptionError, match=f"^{option} unknown option"):
        HybridOptions.from_mapping({option: 1})


@pytest.mark.slow
def test_the_side_stages_take_fixed_shares_of_the_generations(by_itself):
    """Half and 3/8 of NSGA-II's generations, at half its population: 200 and 150 of the
    default 400, and 5 and 4 (3.75 rounded) of the 10 here."""
    from pareto_rovers.solvers.hybrid import _side

    d = HybridOptions()
    assert (d.pop_size, d.n_gen) == (200, 400)
    assert _side(d, "focus") == EvolutionaryOptions(pop_size=100, n_gen=200)
    assert _side(d, "push") == EvolutionaryOptions(pop_size=100, n_gen=150)
    st = by_itself.meta["stages"]
    assert (st["focus_generations"], st["push_generations"]) == (5, 4)
    assert _side(HybridOptions(n_gen=1, pop_size=4), "push") == EvolutionaryOptions(4, 1)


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
        "[methods.hybrid]\npop_size = 16\nn_gen = 5\n",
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


@pytest.mark.slow
def test_the_focused_stage_searches_the_largest_areas(by_itself):
    m = by_itself.meta["stages"]
    floor = m["focus_f1_floor"]
    # the floor is inside the front's f1 range, near its top (FOCUS_SHARE of the range)
    assert floor is not None and by_itself.f1.min() <= floor <= by_itself.f1.max()
    assert m["focus_points"] > 0


def test_the_push_starts_at_the_largest_area_found_before_it(sim1):
    from pareto_rovers.solvers.hybrid import _focus
    from pareto_rovers.solvers.search_models import search_model
    from pareto_rovers.solvers.streams import Stream

    model = search_model(sim1)
    evo = evolve_front(model, pop_size=16, n_gen=5, seed=0)
    opts = EvolutionaryOptions(pop_size=8, n_gen=5)
    push = _focus(model, evo.X, evo.F, 0.0, opts, 0, Stream.PUSH, Clock(None, model.n_var))
    # share 0: the floor is the largest area in the given front, every design it keeps is
    # an evaluated feasible design, and it starts from the design(s) holding that area
    assert push.floor == evo.f1.max() and push.evaluations > 0
    assert len(push.X) and np.all(np.isfinite(push.F))
    # its population starts with the largest-area design, so its front keeps that area
    assert model.senses.signs[0] * push.F[:, 0].min() >= push.floor
    # one design has no range to focus on: nothing runs
    none = _focus(model, evo.X[:1], evo.F[:1], 0.0, opts, 0, Stream.PUSH, Clock(None, 1))
    assert none.floor is None and len(none.X) == 0 and none.evaluations == 0


@pytest.mark.slow
def test_the_hybrid_records_its_push(by_itself):
    m = by_itself.meta["stages"]
    # the push's floor is the largest area of the main and the focused runs: at or above
    # the focused run's floor, within the front's f1 range
    assert m["push_f1_floor"] >= m["focus_f1_floor"]
    assert by_itself.f1.min() <= m["push_f1_floor"] <= by_itself.f1.max()
    # it starts from the design holding that area, a feasible design at its own floor
    assert m["push_points"] >= 1


def test_f1_floor_adds_one_scaled_constraint_and_stages_get_their_own_stream(sim1):
    from pareto_rovers import RoverProblem
    from pareto_rovers.solvers.evolutionary import _evolve, _Floored, _pymoo_seed
    from pareto_rovers.solvers.streams import Stream, child_rng

    p = RoverProblem(sim1)
    X = np.random.default_rng(2).uniform(p.xl, p.xu, (5, p.n_var))
    inner = p.evaluate(X, return_as_dictionary=True)
    out = _Floored(p, -5000.0).evaluate(X, return_as_dictionary=True)
    np.testing.assert_array_equal(out["G"][:, :-1], inner["G"])
    np.testing.assert_array_equal(out["G"][:, -1], (inner["F"][:, 0] + 5000.0) / 5000.0)
    np.testing.assert_array_equal(out["F"], inner["F"])
    # a method's own run takes its seed; a stage draws pymoo's seed from its own stream
    assert _pymoo_seed(3, Stream.POPULATION) == 3
    drawn = int(child_rng(3, Stream.FOCUS, 0, 1).integers(2**31))
    assert _pymoo_seed(3, Stream.FOCUS) == drawn != _pymoo_seed(3, Stream.PUSH)
    opts = EvolutionaryOptions(pop_size=8, n_gen=2)
    a = _evolve(sim1, "nsga2", opts, 0, stream=Stream.FOCUS, f1_floor=5000.0)
    b = _evolve(sim1, "nsga2", opts, 0, stream=Stream.FOCUS, f1_floor=5000.0)
    c = evolve_front(sim1, pop_size=8, n_gen=2, seed=0)
    np.testing.assert_array_equal(a.X, b.X)
    assert a.meta["options"]["f1_floor"] == 5000.0 and not np.array_equal(a.X, c.X)
