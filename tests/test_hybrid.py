"""The hybrid: stage reuse gives the same bits, its hypervolume, and sweep deduplication."""

from __future__ import annotations

import shutil

import numpy as np
import pandas as pd
import pytest
from conftest import CONFIGS_DIR
from pymoo.problems import get_problem
from reference_model import reference_evaluate

from pareto_rovers import evaluate_designs, load_scenario
from pareto_rovers.analysis.indicators import bounds_of, hypervolume
from pareto_rovers.front import nondominated_mask
from pareto_rovers.solvers import epsilon_constraint_front, evolve_front, weighted_sum_front
from pareto_rovers.solvers.hybrid import hybrid_front
from pareto_rovers.storage import load_front, read_parquet_with_meta
from pareto_rovers.sweep.executors import SerialExecutor
from pareto_rovers.sweep.results import load_sweep
from pareto_rovers.sweep.runner import run_sweep
from pareto_rovers.sweep.spec import load_plan

WS = {"n_weights": 3, "starts": 1, "payoff_starts": 1}
EPS = {"n_points": 3, "starts": 1, "payoff_starts": 1}
EVO = {"pop_size": 16, "n_gen": 10, "n_focus": 5, "n_push": 5}
POLISH = 2
SPEC = """\
[sweep]
scenarios = {scenarios}
methods = ["weighted-sum", "epsilon-constraint", "nsga2", "hybrid"]
seeds = [0]

[methods.weighted-sum]
n_weights = 3
starts = 1
payoff_starts = 1

[methods.epsilon-constraint]
n_points = 3
starts = 1
payoff_starts = 1

[methods.nsga2]
pop_size = 16
n_gen = 10

[methods.hybrid]
pop_size = 16
n_gen = 10
n_focus = 5
n_push = 5
n_polish = 2
"""


def untimed(meta: dict) -> dict:
    return {k: v for k, v in meta.items() if k != "seconds"}


@pytest.fixture(scope="module")
def sim1():
    return load_scenario(CONFIGS_DIR / "sim1.toml")


@pytest.fixture(scope="module")
def sweeps(tmp_path_factory):
    """Sweep A: sim1 and its twin (other name and a1); sweep B: the twin alone."""
    folder = tmp_path_factory.mktemp("dedup")
    shutil.copy(CONFIGS_DIR / "sim1.toml", folder / "sim1.toml")
    text = (CONFIGS_DIR / "sim1.toml").read_text(encoding="utf-8")
    twin = text.replace('name = "sim1"', 'name = "twin"').replace("a1 = 0.5", "a1 = 0.3")
    assert "a1 = 0.3" in twin and 'name = "twin"' in twin
    (folder / "twin.toml").write_text(twin, encoding="utf-8")
    (folder / "a.toml").write_text(SPEC.format(scenarios='["sim1.toml", "twin.toml"]'))
    (folder / "b.toml").write_text(SPEC.format(scenarios='["twin.toml"]'))
    out = {}
    for name in ("a", "b"):
        out[name] = folder / f"out_{name}"
        result = run_sweep(load_plan(folder / f"{name}.toml"), out[name], SerialExecutor())
        assert result.failed == 0
    return out


@pytest.fixture(scope="module")
def pure(sweeps):
    """The pure methods' stored fronts of Simulation I, seed 0 (task files of sweep A)."""
    return {
        m: load_front(sweeps["a"] / "tasks" / f"sim1__{m}__seed0.parquet")
        for m in ("weighted-sum", "epsilon-constraint", "nsga2")
    }


@pytest.fixture(scope="module")
def by_itself(sim1):
    """The hybrid computing its own stages."""
    return hybrid_front(sim1, seed=0, n_polish=POLISH, weighted_sum=WS, epsilon=EPS, **EVO)


@pytest.fixture(scope="module")
def staged(sim1, pure, sweeps):
    """The hybrid started from the stored pure fronts: called here, and run by the sweep."""
    stages = (pure["weighted-sum"], pure["epsilon-constraint"])
    opts = {"seed": 0, "n_polish": POLISH, "weighted_sum": WS, "epsilon": EPS, **EVO}
    return {
        "called": hybrid_front(sim1, stages=stages, **opts),
        "in the sweep": load_front(sweeps["a"] / "tasks" / "sim1__hybrid__seed0.parquet"),
    }


@pytest.mark.parametrize("kind", ["called", "in the sweep"])
def test_stages_give_the_same_bits_as_computing_them(by_itself, staged, kind):
    h = staged[kind]
    assert len(h) > 0
    pd.testing.assert_frame_equal(h.data, by_itself.data, check_exact=True)
    if kind == "called":
        pd.testing.assert_frame_equal(h.trace, by_itself.trace, check_exact=True)
        pd.testing.assert_frame_equal(h.trace_points, by_itself.trace_points, check_exact=True)
    for key in ("options", "evaluations", "stages", "message"):
        assert h.meta[key] == by_itself.meta[key], key
    assert untimed(h.meta["payoff"]) == untimed(by_itself.meta["payoff"])


@pytest.mark.parametrize("eps_payoff_starts", [1, 2], ids=["shared table", "own table"])
def test_stage_reuse_holds_when_the_stage_options_differ(eps_payoff_starts):
    """ws and eps with different ``starts`` (and ``payoff_starts``): the stages still match.

    Each pure method computes its payoff table with its own ``payoff_starts``; a hybrid
    that computes its stages itself shares one table when those agree (whatever the
    ``starts``) and must reproduce each pure front either way, not another.
    """
    problem = get_problem("zdt3")
    ws_opts = {"n_weights": 3, "starts": 1, "payoff_starts": 1}
    eps_opts = {"n_points": 3, "starts": 2, "payoff_starts": eps_payoff_starts}
    ws = weighted_sum_front(problem, seed=0, **ws_opts)
    eps = epsilon_constraint_front(problem, seed=0, **eps_opts)
    opts = {"seed": 0, "pop_size": 16, "n_gen": 5, "n_polish": 2, "weighted_sum": ws_opts,
            "epsilon": eps_opts}  # fmt: skip
    a = hybrid_front(problem, **opts)
    b = hybrid_front(problem, stages=(ws, eps), **opts)
    assert a.meta["stages"]["epsilon_points"] == len(eps)
    pd.testing.assert_frame_equal(a.data, b.data, check_exact=True)
    # the shared table is paid for once
    shared = ws.meta["payoff"]["nfev"] if eps_payoff_starts == 1 else 0
    paid = a.meta["stages"]["slsqp_evaluations"]
    assert paid == ws.meta["evaluations"] + eps.meta["evaluations"] - shared


def test_hybrid_front_is_exactly_feasible(sim1, by_itself):
    h = by_itself
    assert set(h.data["method"]) == {"hybrid"} and set(h.data["seed"]) == {0}
    ev = evaluate_designs(sim1, h.X)
    np.testing.assert_array_equal(ev.f1, h.f1)
    np.testing.assert_array_equal(ev.f2, h.f2)
    assert ev.feasible.all()
    for x in h.X:
        r = reference_evaluate(sim1, list(x))
        assert r["feasible"], [c for c in r["checks"] if not c[1]][:3]
    assert nondominated_mask(h.F).all()


def test_hybrid_contains_the_slsqp_fronts(pure, by_itself):
    for method in ("weighted-sum", "epsilon-constraint"):
        for f in pure[method].F:
            assert np.any(np.all(by_itself.F <= f, axis=1)), (method, f)


def test_hybrid_hypervolume_is_at_least_every_pure_methods(pure, by_itself):
    ideal, nadir = bounds_of(by_itself.F, *(f.F for f in pure.values()))
    hv = {m: hypervolume(f.F, ideal, nadir) for m, f in pure.items()}
    hv_h = hypervolume(by_itself.F, ideal, nadir)
    assert hv_h > 0
    for method, value in hv.items():
        assert hv_h >= value, (method, value, hv_h)


def test_meta_of_the_hybrid(by_itself, pure):
    m = by_itself.meta
    # the resolved options: every stage option spelled out
    assert m["options"] == {
        **EVO,
        "n_polish": POLISH,
        "weighted_sum": {**WS, "scalarization": "normalized"},
        "epsilon": {**EPS, "reach_starts": 4},
    }
    assert untimed(m["payoff"]) == untimed(pure["weighted-sum"].meta["payoff"])
    assert m["stages"]["weighted_sum_points"] == len(pure["weighted-sum"])
    assert m["stages"]["epsilon_points"] == len(pure["epsilon-constraint"])
    assert m["stages"]["polished"] == POLISH
    # the polished designs that made it into the front, counted bit for bit
    assert 0 <= m["stages"]["polished_in_front"] <= POLISH
    # every stage counted once: ws + eps (payoff shared) + NSGA-II + polish
    shared = pure["weighted-sum"].meta["payoff"]["nfev"]
    slsqp = (
        pure["weighted-sum"].meta["evaluations"] + pure["epsilon-constraint"].meta["evaluations"]
    )
    assert m["evaluations"] > slsqp - shared + EVO["pop_size"] * EVO["n_gen"]
    assert by_itself.trace["generation"].tolist() == list(range(1, EVO["n_gen"] + 1))


def test_n_polish_must_be_a_nonnegative_integer(sim1):
    with pytest.raises(ValueError, match="n_polish"):
        hybrid_front(sim1, n_polish=-1)


# ---------------------------------------------------------------------------------------
# sweeps: deduplicated twins
# ---------------------------------------------------------------------------------------


def test_twin_in_the_same_sweep_equals_the_twin_alone(sweeps):
    a, b = load_sweep(sweeps["a"]), load_sweep(sweeps["b"])
    assert a.scenarios == ["sim1", "twin"] and b.scenarios == ["twin"]
    fa = a.fronts[a.fronts["scenario"] == "twin"].reset_index(drop=True)
    fb = b.fronts.reset_index(drop=True)
    assert len(fb) > 0
    pd.testing.assert_frame_equal(fa, fb, check_exact=True)
    # the same as sim1's, relabelled
    fs = a.fronts[a.fronts["scenario"] == "sim1"].reset_index(drop=True)
    pd.testing.assert_frame_equal(
        fa.drop(columns="scenario"), fs.drop(columns="scenario"), check_exact=True
    )
    for table in ("traces", "trace_points"):
        ta = getattr(a, table)
        ta = ta[ta["scenario"] == "twin"].reset_index(drop=True)
        pd.testing.assert_frame_equal(ta, getattr(b, table), check_exact=True)
    cols = ["task_id", "scenario", "method", "seed", "status", "evaluations", "n_points",
            "message"]  # fmt: skip
    ra = a.runs[a.runs["scenario"] == "twin"][cols].reset_index(drop=True)
    pd.testing.assert_frame_equal(ra, b.runs[cols], check_exact=True)
    for p in (sweeps["b"] / "csv").glob("*.csv"):
        assert (sweeps["a"] / "csv" / p.name).read_bytes() == p.read_bytes(), p.name
    # the twin's tasks were copies, not recomputations; its stored scenario keeps its a1
    assert a.tasks["twin__hybrid__seed0"]["reused_from"] == "sim1__hybrid__seed0"
    assert "reused_from" not in b.tasks["twin__hybrid__seed0"]
    assert a.scenario("twin").a1 == 0.3 and a.scenario("twin").name == "twin"
    _, meta = read_parquet_with_meta(sweeps["a"] / "tasks" / "twin__nsga2__seed0.parquet")
    assert meta["task"]["scenario"] == "twin"


def test_sweep_hybrid_does_not_depend_on_the_other_methods_of_the_sweep(tmp_path):
    """A hybrid task gives the same front whether its stage tasks are in the sweep or not."""
    spec = tmp_path / "zdt3.toml"
    spec.write_text(
        '[sweep]\nscenarios = ["pymoo:zdt3"]\n'
        'methods = ["weighted-sum", "epsilon-constraint", "hybrid"]\nseeds = [0]\n'
        "[methods.weighted-sum]\nn_weights = 3\nstarts = 1\npayoff_starts = 1\n"
        "[methods.epsilon-constraint]\nn_points = 3\nstarts = 2\npayoff_starts = 2\n"
        "[methods.hybrid]\npop_size = 16\nn_gen = 5\nn_polish = 2\n",
        encoding="utf-8",
    )
    with_stages = run_sweep(load_plan(spec), tmp_path / "all", SerialExecutor())
    alone = run_sweep(load_plan(spec, methods=["hybrid"]), tmp_path / "alone", SerialExecutor())
    assert with_stages.failed == alone.failed == 0
    a = load_sweep(tmp_path / "all").front("zdt3__hybrid__seed0").data
    b = load_sweep(tmp_path / "alone").front("zdt3__hybrid__seed0").data
    pd.testing.assert_frame_equal(a, b, check_exact=True)


def test_polished_in_front_counts_only_new_designs_kept_bit_for_bit():
    from pareto_rovers.solvers.hybrid import _new_in_front

    known = np.array([[0.1, 0.2], [0.3, 0.4]])  # seeds, NSGA-II's, the focus and push designs
    new_kept, new_dropped = np.array([0.5, 0.6]), np.array([0.7, 0.8])
    front = np.vstack([known[1], new_kept])
    polished = [known[1].copy(), new_kept, new_dropped, np.array([0.5, 0.6 + 1e-16]), new_kept]
    # the unchanged start is not counted, the dropped one neither, a near copy is another design
    assert _new_in_front(polished, known, front) == 1
    assert _new_in_front([], known, front) == 0
    assert _new_in_front([new_kept], known, front[:0]) == 0


def test_a_polish_ending_on_a_focus_or_push_design_is_not_new(monkeypatch):
    """The designs the focused run and the push found count as known, like NSGA-II's."""
    from pareto_rovers.solvers import hybrid as H

    seen = {}
    focus, evolve = H._focus, H.evolve_front

    def remember_focus(model, X, F, share, *args, **kwargs):
        r = focus(model, X, F, share, *args, **kwargs)
        seen["focus" if share else "push"] = r.X
        return r

    def remember_evo(*args, **kwargs):
        seen["evo"] = evolve(*args, **kwargs)
        return seen["evo"]

    def polish_onto_them(model, evo, bounds, n_polish, seed):
        # every design only the focused run or the push found, "polished" into itself
        old = H._row_keys(seen["evo"].X)
        mine = [x.copy() for x in np.vstack([seen["focus"], seen["push"]])]
        seen["polished"] = [x for x in mine if H._row_key(x) not in old]
        return seen["polished"], 0

    monkeypatch.setattr(H, "_focus", remember_focus)
    monkeypatch.setattr(H, "evolve_front", remember_evo)
    monkeypatch.setattr(H, "_polish", polish_onto_them)
    problem = get_problem("zdt3", n_var=6)
    front = H.hybrid_front(problem, seed=0, weighted_sum=WS, epsilon=EPS, **EVO)
    in_front = H._row_keys(front.X) & {H._row_key(x) for x in seen["polished"]}
    assert in_front  # some of them are in the front ...
    assert front.meta["stages"]["polished_in_front"] == 0  # ... and none is new


def test_hybrid_defaults_are_the_measured_ones():
    # measured in docs/methods.md: 20 polishes never reached the front; 200 x 400, a
    # 200-generation focused run on the largest areas and a 150-generation push beyond them pay
    from pareto_rovers.solvers.options import HybridOptions

    d = HybridOptions.from_mapping({})
    assert (d.pop_size, d.n_gen, d.n_focus, d.n_push, d.n_polish) == (200, 400, 200, 150, 0)


def test_the_focused_stage_searches_the_largest_areas(by_itself):
    m = by_itself.meta["stages"]
    floor = m["focus_f1_floor"]
    # the floor is inside the front's f1 range, near its top (FOCUS_SHARE of the range)
    assert floor is not None and by_itself.f1.min() <= floor <= by_itself.f1.max()
    assert m["focus_points"] > 0


def test_the_push_starts_at_the_largest_area_found_before_it(sim1):
    from pareto_rovers.solvers.hybrid import _focus
    from pareto_rovers.solvers.search import search_model
    from pareto_rovers.solvers.streams import Stream

    model = search_model(sim1)
    evo = evolve_front(model, pop_size=16, n_gen=5, seed=0)
    push = _focus(model, evo.X, evo.F, 0.0, 5, 8, 0, Stream.PUSH)
    # share 0: the floor is the largest area in the given front, every design it keeps is
    # an evaluated feasible design, and it starts from the design(s) holding that area
    assert push.floor == evo.f1.max() and push.evaluations > 0
    assert len(push.X) and np.all(np.isfinite(push.F))
    # its population starts with the largest-area design, so its front keeps that area
    assert model.senses.signs[0] * push.F[:, 0].min() >= push.floor
    none = _focus(model, evo.X, evo.F, 0.0, 0, 8, 0, Stream.PUSH)
    assert none.floor is None and len(none.X) == 0 and none.evaluations == 0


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
    from pareto_rovers.solvers.evolutionary import _Floored, _pymoo_seed
    from pareto_rovers.solvers.streams import Stream

    p = RoverProblem(sim1)
    X = np.random.default_rng(2).uniform(p.xl, p.xu, (5, p.n_var))
    inner = p.evaluate(X, return_as_dictionary=True)
    out = _Floored(p, -5000.0).evaluate(X, return_as_dictionary=True)
    np.testing.assert_array_equal(out["G"][:, :-1], inner["G"])
    np.testing.assert_array_equal(out["G"][:, -1], (inner["F"][:, 0] + 5000.0) / 5000.0)
    np.testing.assert_array_equal(out["F"], inner["F"])
    assert _pymoo_seed(3, Stream.POPULATION) == 3
    assert _pymoo_seed(3, Stream.FOCUS) == _pymoo_seed(3, Stream.FOCUS) != 3
    a = evolve_front(sim1, pop_size=8, n_gen=2, seed=0, stream=Stream.FOCUS, f1_floor=5000.0)
    b = evolve_front(sim1, pop_size=8, n_gen=2, seed=0, stream=Stream.FOCUS, f1_floor=5000.0)
    c = evolve_front(sim1, pop_size=8, n_gen=2, seed=0)
    np.testing.assert_array_equal(a.X, b.X)
    assert a.meta["options"]["f1_floor"] == 5000.0 and not np.array_equal(a.X, c.X)
