"""One mechanism per concept: senses, random streams, method options, results, feasibility.

Each test pins the single place a concept lives, through what its users see.
"""

from __future__ import annotations

import builtins
import dataclasses
import inspect
import json
import re

import numpy as np
import pytest

from pareto_rovers import evaluate_designs
from pareto_rovers.front import Front
from pareto_rovers.senses import MIN_SENSES, ROVER_SENSES, Senses
from pareto_rovers.solvers import (
    EpsilonOptions,
    EvolutionaryOptions,
    HybridOptions,
    OptionError,
    WeightedSumOptions,
    epsilon_constraint_front,
    evolve_front,
    hybrid_front,
    solve_weighted_sum,
    weighted_sum_front,
)
from pareto_rovers.solvers.hybrid_loop import spread
from pareto_rovers.solvers.rover_search import RoverSearchModel
from pareto_rovers.solvers.search import PymooSearchModel
from pareto_rovers.solvers.starts import make_starts
from pareto_rovers.solvers.streams import (
    OVERFLOW,
    STREAM_NUMBERS,
    Stream,
    child_rng,
    stream_entropy,
)
from pareto_rovers.sweep.runner import fingerprint
from pareto_rovers.sweep.spec import TaskSpec, stage_tasks

# ---------------------------------------------------------------------------------------
# senses
# ---------------------------------------------------------------------------------------


def test_senses_flip_by_hand():
    f = np.array([[100.0, 2.0], [300.0, 0.5]])
    np.testing.assert_array_equal(ROVER_SENSES.minimized(f), [[-100.0, 2.0], [-300.0, 0.5]])
    np.testing.assert_array_equal(ROVER_SENSES.natural(ROVER_SENSES.minimized(f)), f)
    np.testing.assert_array_equal(MIN_SENSES.minimized(f), f)
    np.testing.assert_array_equal(ROVER_SENSES.signs, [-1.0, 1.0])
    np.testing.assert_array_equal(
        ROVER_SENSES.minimized_columns([1.0, 2.0], [3.0, 4.0]), [[-1.0, 3.0], [-2.0, 4.0]]
    )
    assert ROVER_SENSES == ("max", "min") and json.loads(json.dumps(ROVER_SENSES)) == [
        "max",
        "min",
    ]
    assert ROVER_SENSES.label(0) == "maximize" and ROVER_SENSES.label(1) == "minimize"
    assert Senses.parse(["min", "min"]) == MIN_SENSES and Senses.parse(("max", "min")).f1 == "max"
    for bad in (["max", "max"], ["min"], "max", None, ["up", "down"]):
        with pytest.raises(ValueError, match="bad senses"):
            Senses.parse(bad)


def test_models_and_fronts_carry_the_senses(sim1):
    assert RoverSearchModel(sim1).senses is ROVER_SENSES
    assert PymooSearchModel.senses is MIN_SENSES
    front = Front.from_points(
        [[0.0], [1.0]], [10.0, 20.0], [1.0, 2.0], [True, True], names=["x_0"], scenario="s",
        method="m", seed=0, senses=("max", "min"),
    )  # fmt: skip
    assert isinstance(front.senses, Senses)
    # f1 maximized: (20, 2) and (10, 1) do not dominate each other
    assert len(front) == 2
    np.testing.assert_array_equal(front.F, [[-10.0, 1.0], [-20.0, 2.0]])


# ---------------------------------------------------------------------------------------
# random streams
# ---------------------------------------------------------------------------------------


def test_streams_are_disjoint_by_construction():
    """Every (purpose, index, part) gets its own entropy, even for thousands of points.

    SeedSequence pads entropy with zeros, so entropies equal but for trailing zeros would be
    the same stream: they are compared with trailing zeros stripped.
    """

    def key(entropy):
        words = list(entropy)
        while words and words[-1] == 0:
            words.pop()
        return tuple(words)

    seen = {}
    for purpose in Stream:
        indices = [0] if purpose is Stream.POPULATION else range(3001)
        for index in [*indices, 5000, 10**6]:
            for part in (0, 1):
                e = key(stream_entropy(7, purpose, index, part))
                assert e not in seen, (purpose, index, part, seen.get(e))
                seen[e] = (purpose, index, part)
    # the numbered ranges do not overlap and leave the population's stage alone
    spans = sorted(
        (first, first + count)
        for p, (first, count) in STREAM_NUMBERS.items()
        if p is not Stream.POPULATION
    )
    assert all(a[1] <= b[0] for a, b in zip(spans, spans[1:], strict=False))
    assert not any(lo <= STREAM_NUMBERS[Stream.POPULATION][0] < hi for lo, hi in spans)


def test_stream_numbering_is_pinned():
    """The numbering is fixed: stored results reproduce bit for bit."""
    assert stream_entropy(7, Stream.PAYOFF, 1, 0) == (7, 1, 0)
    assert stream_entropy(7, Stream.SOLVE, 0, 1) == (7, 10, 1)
    assert stream_entropy(7, Stream.WEIGHTED_SUM, 3, 1) == (7, 14, 1)
    assert stream_entropy(7, Stream.EPSILON, 998, 0) == (7, 1999, 0)
    assert stream_entropy(7, Stream.POPULATION) == (7, 2000)
    assert stream_entropy(7, Stream.LOOP, 0, 0) == (7, 2003, 0)
    assert stream_entropy(7, Stream.LOOP, 996, 0) == (7, 2999, 0)
    assert stream_entropy(7, Stream.LOOP, 997, 0) == (7, OVERFLOW, 8, 997, 0)
    assert stream_entropy(7, Stream.WEIGHTED_SUM, 990, 1) == (7, OVERFLOW, 2, 990, 1)
    assert stream_entropy(7, Stream.EPSILON, 999, 0) == (7, OVERFLOW, 3, 999, 0)
    a = child_rng(7, Stream.WEIGHTED_SUM, 5, 1).random(4)
    b = np.random.default_rng(np.random.SeedSequence([7, 16, 1])).random(4)
    np.testing.assert_array_equal(a, b)
    assert not np.array_equal(a, child_rng(8, Stream.WEIGHTED_SUM, 5, 1).random(4))
    with pytest.raises(ValueError, match=">= 0"):
        stream_entropy(-1, Stream.SOLVE)


def test_weighted_sum_and_epsilon_points_never_share_starts(sim1):
    model = RoverSearchModel(sim1)
    for k in (0, 5, 989, 990, 998, 999, 1000, 2000):
        ws = make_starts(model, 3, 0, Stream.WEIGHTED_SUM, k)
        eps = make_starts(model, 3, 0, Stream.EPSILON, k)
        for a, b in zip(ws, eps, strict=True):
            assert not np.array_equal(a, b)


@pytest.mark.slow
def test_no_method_touches_the_global_generators(half):
    """Every random draw comes from the run's own streams: the global state is untouched."""
    import random

    state, py_state = np.random.get_state(), random.getstate()  # noqa: NPY002 (read only)
    # the hybrid runs every other method: its payoff table, both SLSQP fronts, NSGA-II
    # two starts a solve: the dithered guess and one seeded random start
    stages = {
        "weighted_sum": {"n_weights": 2, "starts": 2},
        "epsilon": {"n_points": 2, "starts": 2},
    }
    hybrid_front(half, seed=0, pop_size=8, evaluations=50, payoff_starts=1, **stages)
    after = np.random.get_state()  # noqa: NPY002
    assert after[0] == state[0] and np.array_equal(after[1], state[1]) and after[2:] == state[2:]
    assert random.getstate() == py_state


# ---------------------------------------------------------------------------------------
# method options
# ---------------------------------------------------------------------------------------


@pytest.mark.parametrize(
    ("func", "cls"),
    [
        (weighted_sum_front, WeightedSumOptions),
        (epsilon_constraint_front, EpsilonOptions),
        (evolve_front, EvolutionaryOptions),
        (hybrid_front, HybridOptions),
    ],
)
def test_options_are_declared_once(func, cls):
    """A front function's signature holds no option defaults: the options class does."""
    params = inspect.signature(func).parameters
    assert not set(cls.names()) & set(params), func.__name__
    assert any(p.kind is inspect.Parameter.VAR_KEYWORD for p in params.values())
    assert cls.__doc__ and all(name in cls.__doc__ for name in cls.names())


def test_hybrid_stage_defaults_are_the_pure_methods_defaults():
    h = HybridOptions()
    assert h.weighted_sum == WeightedSumOptions() and h.epsilon == EpsilonOptions()
    assert HybridOptions.from_mapping({"weighted_sum": {}}).weighted_sum == WeightedSumOptions()
    assert HybridOptions.names(nested=False) == ("pop_size", "evaluations", "budget")


@pytest.mark.parametrize(
    ("cls", "options", "message"),
    [
        (WeightedSumOptions, {"n_weights": 1}, "n_weights must be >= 2, got 1"),
        (WeightedSumOptions, {"scalarization": "paper"}, "scalarization unknown option"),
        (WeightedSumOptions, {"colour": 1}, "colour unknown option (allowed: n_weights"),
        (EpsilonOptions, {"starts": True}, "starts must be an integer, got bool True"),
        (HybridOptions, {"weighted_sum": {"starts": 0}}, "weighted_sum.starts must be >= 1"),
        (HybridOptions, {"pop_size": 3}, "pop_size must be >= 4, got 3"),
        (EpsilonOptions, {"reach_starts": 1}, "reach_starts unknown option"),
    ],
)
def test_bad_options_raise_the_same_error_everywhere(cls, options, message):
    with pytest.raises(OptionError, match=re.escape(message)):
        cls.from_mapping(options)
    if not any(isinstance(v, dict) for v in options.values()) and "unknown" not in message:
        with pytest.raises(OptionError, match=re.escape(message)):
            cls(**options)


def _task(method, options=None, stage_options=None, scenario="zdt1", seed=0, payoff=None):
    return TaskSpec(
        task_id=f"{scenario}__{method}__seed{seed}", scenario=scenario, kind="pymoo", ref="zdt1",
        method=method, seed=seed, options=options or {}, stage_options=stage_options or {},
        payoff=payoff or {},
    )  # fmt: skip


def test_stage_reuse_and_dedup_compare_resolved_options():
    """An option spelled out at its default is the same computation."""
    ws = _task("weighted-sum", {"n_weights": 21, "starts": 4})
    eps = _task("epsilon-constraint", {})
    hybrid = _task("hybrid", {}, {"weighted_sum": {}, "epsilon": {"n_points": 21}})
    assert stage_tasks((ws, eps, hybrid), hybrid) == (ws, eps)
    other = _task("hybrid", {}, {"weighted_sum": {"n_weights": 5}, "epsilon": {}})
    assert stage_tasks((ws, eps, other), other) is None
    assert fingerprint(_task("nsga2", {})) == fingerprint(_task("nsga2", {"pop_size": 100}))
    assert fingerprint(_task("nsga2", {})) != fingerprint(_task("nsga2", {"pop_size": 50}))
    # the payoff settings are compared resolved too
    eight = _task("weighted-sum", payoff={"starts": 8})
    assert fingerprint(eight) == fingerprint(_task("weighted-sum"))
    assert fingerprint(eight) != fingerprint(_task("weighted-sum", payoff={"starts": 2}))


def test_the_stage_rule_wants_the_same_scenario_seed_and_payoff_table():
    ws, eps = _task("weighted-sum"), _task("epsilon-constraint")
    hybrid = _task("hybrid", {}, {"weighted_sum": {}, "epsilon": {}})
    assert stage_tasks((ws, eps, hybrid), hybrid) == (ws, eps)
    # another payoff table, seed or scenario: no stage of this hybrid
    assert stage_tasks((ws, eps), _task("hybrid", payoff={"starts": 2})) is None
    assert stage_tasks((ws, eps), _task("hybrid", seed=1)) is None
    assert stage_tasks((ws, eps), _task("hybrid", scenario="zdt2")) is None
    # two candidates: the first in sweep order
    ws2 = _task("weighted-sum", {"n_weights": 21})
    assert stage_tasks((ws, ws2, eps), hybrid) == (ws, eps)
    # a method that does not reuse stages has none, whatever the sweep holds
    fixed = _task("fixed-weights", {}, {"hybrid": {}})
    assert stage_tasks((ws, eps, hybrid), fixed) is None
    assert stage_tasks((ws, eps), ws) is None


def test_hybrid_refuses_stages_made_with_other_options():
    from pymoo.problems import get_problem

    problem = get_problem("zdt1")
    ws = weighted_sum_front(problem, n_weights=3, starts=1)
    eps = epsilon_constraint_front(problem, n_points=3, starts=1)
    with pytest.raises(ValueError, match="stored weighted-sum stage was computed with"):
        hybrid_front(problem, stages=(ws, eps), pop_size=8, evaluations=20, epsilon={"starts": 1})


# ---------------------------------------------------------------------------------------
# results
# ---------------------------------------------------------------------------------------


@pytest.mark.slow
def test_solve_weighted_sum_success_is_what_slsqp_said(sim1):
    res = solve_weighted_sum(sim1, starts=2, seed=0)
    best = res.runs[res.best_start]
    assert res.success == best.success and res.message == best.message
    assert res.status == best.status
    assert not res.message.startswith(("feasible", "no feasible"))
    assert res.feasible is True and isinstance(res.feasible, bool)
    assert res.nit == best.nit and res.nit_total == sum(r.nit for r in res.runs)


def test_front_is_frozen_and_built_once():
    empty = Front.from_points(
        [], [], [], [], names=[], scenario="s", method="m", seed=0, senses=MIN_SENSES
    )
    assert empty.message == "no feasible point found"
    with pytest.raises(dataclasses.FrozenInstanceError):
        empty.meta = {}  # type: ignore[misc]
    one = Front.from_points(
        [[1.0]], [1.0], [2.0], [True], names=["x_0"], scenario="s", method="m", seed=0,
        senses=MIN_SENSES, meta={"evaluations": 3},
    )  # fmt: skip
    assert one.message == "1 feasible non-dominated points"
    assert one.meta == {"evaluations": 3, "message": "1 feasible non-dominated points"}


def test_evolutionary_front_is_built_with_its_traces(sim1):
    front = evolve_front(sim1, pop_size=8, n_gen=2, seed=0)
    assert front.trace["generation"].tolist() == [1, 2]
    assert front.meta["options"] == {
        "algorithm": "nsga2",
        "budget": None,
        "pop_size": 8,
        "n_gen": 2,
    }


# ---------------------------------------------------------------------------------------
# one feasibility rule
# ---------------------------------------------------------------------------------------


def test_fronts_keep_exactly_what_constraints_call_feasible(sim1):
    """No second target tolerance: a leader 5e-4 off target (inside target_tol) counts."""
    model = RoverSearchModel(sim1)
    X = model.random_starts(30, np.random.default_rng(3))
    ev = evaluate_designs(sim1, X)
    assert ev.feasible.any()
    _, _, ok = model.exact(X)
    np.testing.assert_array_equal(ok, ev.feasible)
    # move the last heading slightly: the leader ends off target by less than target_tol
    x = X[np.flatnonzero(ev.feasible)[0]].copy()
    x[-1] += 1e-3
    end = evaluate_designs(sim1, x).trajectory.end(sim1.leader)[0]
    off = np.max(np.abs(end - sim1.target_array))
    assert 1e-6 < off <= sim1.target_tol
    assert evaluate_designs(sim1, x).feasible[0] == model.exact(x[None])[2][0]


# ---------------------------------------------------------------------------------------
# the hybrid's seeds
# ---------------------------------------------------------------------------------------


def test_a_population_starts_from_a_spread_of_the_archive():
    # 11 designs along the archive (sorted by F1): 5 fit, spread evenly, both ends included
    X = np.arange(11.0)[:, None]
    np.testing.assert_array_equal(spread(X, 5)[:, 0], [0, 2, 5, 8, 10])  # by hand
    np.testing.assert_array_equal(spread(X, 20), X)  # all fit: kept as given
    assert len(spread(X[:0], 3)) == 0


@pytest.mark.slow
def test_computation_writes_no_file(half, tmp_path, monkeypatch):
    """The model and the solvers never write: with every file open for writing refused, a
    front of each kind still computes, and the working folder stays empty."""
    real_open = builtins.open

    def refuse(file, mode="r", *args, **kwargs):
        if any(c in mode for c in "wax+"):
            raise AssertionError(f"opened {file} for writing ({mode})")
        return real_open(file, mode, *args, **kwargs)

    monkeypatch.chdir(tmp_path)
    monkeypatch.setattr(builtins, "open", refuse)
    weighted_sum_front(half, seed=0, n_weights=2, starts=1, payoff_starts=1)
    epsilon_constraint_front(half, seed=0, n_points=2, starts=1, payoff_starts=1)
    evolve_front(half, pop_size=8, n_gen=2, seed=0)
    evaluate_designs(half, RoverSearchModel(half).random_starts(4, np.random.default_rng(0)))
    assert list(tmp_path.iterdir()) == []


# ---------------------------------------------------------------------------------------
# the registry of methods
# ---------------------------------------------------------------------------------------


def test_every_method_is_one_complete_registry_entry():
    """Every evolutionary algorithm is a method; stage methods exist and fill options fields."""
    from pareto_rovers.solvers import ALGORITHMS, METHODS

    entries = list(METHODS.values())
    assert set(ALGORITHMS) <= set(METHODS)
    for m in entries:
        fields = {f.name for f in dataclasses.fields(m.options)}
        for field, stage in m.stages.items():
            assert field in fields and stage in METHODS, (m.name, field)
        assert not m.reuses_stages or m.stages, m.name
        assert m.summary and (m.extra is None) == (not m.requires)


def test_every_method_has_one_style_and_every_style_a_method():
    """The plots' table and the registry name the same methods; labels, colours and markers
    are distinct, and every marker has its Bokeh glyph."""
    from pareto_rovers.plots.style import BOKEH_MARKERS, METHOD_STYLES, method_style
    from pareto_rovers.solvers import METHODS

    assert set(METHOD_STYLES) == set(METHODS)
    for attr in ("label", "color", "marker"):
        values = [st[attr] for st in METHOD_STYLES.values()]
        assert len(set(values)) == len(values), attr
    for name, st in METHOD_STYLES.items():
        assert set(st) == {"label", "color", "marker"}, name
        assert re.fullmatch(r"#[0-9A-F]{6}", st["color"]) and st["marker"] in BOKEH_MARKERS
        assert method_style(name) == st and method_style(name) is not st
