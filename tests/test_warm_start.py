"""What both SLSQP front methods share: the designs met, the second pass, f1 solved again."""

from __future__ import annotations

import numpy as np
import pytest
from pymoo.core.problem import Problem
from scipy.optimize import OptimizeResult

from pareto_rovers.senses import MIN_SENSES
from pareto_rovers.solvers import weighted_sum_front
from pareto_rovers.solvers.payoff import PayoffTable
from pareto_rovers.solvers.search import PymooSearchModel
from pareto_rovers.solvers.warm_start import Candidate, Walk, reach_starts
from pareto_rovers.solvers.weighted_sum import _better_design

#: The weights the second pass solves again on Simulation I on half its horizon (conftest's
#: ``half``), seed 0, 5 weights, 2 starts.
REVISITED = [0.75, 0.5, 0.25, 0.0]


class Curve(Problem):
    """F = (x, (1 - x)**2) on [0, 1]."""

    def __init__(self):
        super().__init__(n_var=1, n_obj=2, xl=0.0, xu=1.0)

    def _evaluate(self, x, out, *args, **kwargs):
        out["F"] = np.column_stack([x[:, 0], (1 - x[:, 0]) ** 2])


def answer(v):
    return OptimizeResult(x=np.array([v]), f1=v, f2=(1 - v) ** 2, feasible=True, nfev=1)


def curve_walk():
    payoff = PayoffTable((0.0, 0.0), (1.0, 1.0), np.zeros(1), np.ones(1), (False, False), 0, 0.0,
                         MIN_SENSES)  # fmt: skip
    return Walk(PymooSearchModel(Curve()), payoff)


def test_a_later_design_that_beats_an_answer_on_its_own_scalar_is_chosen_again():
    walk = curve_walk()
    for v in (0.0, 0.5, 0.9):
        walk.meet(answer(v))

    def scalar(a):
        return lambda F: a * F[:, 0] + (1 - a) * F[:, 1]

    # at a = 1 (F1 alone) x = 0 beats the answer 0.9; at a = 0.5 the answer 0.5 (0.375)
    # beats 0 (0.5) and 0.9 (0.455); at a = 0 (F2 alone) 0.9 (0.01) beats the answer 0 (1)
    assert _better_design(walk, walk.answer(answer(0.9)), scalar(1.0)).tolist() == [0.0]
    assert _better_design(walk, walk.answer(answer(0.5)), scalar(0.5)) is None
    assert _better_design(walk, walk.answer(answer(0.0)), scalar(0.0)).tolist() == [0.9]
    # an infeasible answer is beaten by the best feasible design
    lost = walk.answer(OptimizeResult(answer(0.5), feasible=False))
    assert _better_design(walk, lost, scalar(0.5)).tolist() == [0.5]


@pytest.mark.slow
def test_weighted_sum_front_solves_beaten_weights_again_and_keeps_both_answers(half):
    front = weighted_sum_front(half, seed=0, n_weights=5, starts=2, payoff_starts=2)
    # pinned: on this run the second pass solves a1 = 0.75, 0.5, 0.25 and 0 again (that a front is
    # the same bits run again is test_hybrid's: the sweep's stages against the hybrid's own)
    assert front.meta["revisited"] == REVISITED


def test_every_starts_answer_is_a_front_candidate():
    # one solve, two starts: the best start's answer (x = 0.2) and another start's answer
    # (x = 0.7) that loses on the solve's scalar but is non-dominated: both are candidates and
    # in the front, with the payoff designs 0 and 1; every evaluation counts
    walk = curve_walk()
    best, other = answer(0.2), answer(0.7)
    walk.meet(OptimizeResult(best, runs=[best, other], nfev=2))
    assert [round(float(c.x[0]), 6) for c in walk.candidates] == [0.0, 1.0, 0.2, 0.7]
    front = walk.front("epsilon-constraint", 0, {})
    assert sorted(np.round(front.X[:, 0], 6).tolist()) == [0.0, 0.2, 0.7, 1.0]
    assert walk.nfev == 2


def test_payoff_starts_sets_the_payoff_tables_starts():
    from pymoo.problems import get_problem

    from pareto_rovers.solvers import epsilon_constraint_front, payoff_table

    s = get_problem("bnh")  # the same code on any problem; Simulation I takes seconds a table
    table = payoff_table(s, starts=2, seed=0).to_dict()
    table.pop("seconds")
    assert table["starts"] == 2
    for front in (
        weighted_sum_front(s, seed=0, n_weights=2, starts=1, payoff_starts=2),
        epsilon_constraint_front(s, seed=0, n_points=2, starts=1, payoff_starts=2),
    ):
        assert {k: v for k, v in front.meta["payoff"].items() if k != "seconds"} == table


def test_reach_starts_are_the_front_s_designs_in_the_better_half_of_its_f1_range():
    """Feasible, non-dominated, once each, the better half of F1, evenly by rank, worst F1
    first, the best F1 always among them."""

    def c(f1, f2, feasible=True, tag=0.0):
        return Candidate(np.array([f1, f2, tag]), np.array([f1, f2]), feasible)

    front = [c(0.0, 1.0), c(0.2, 0.6), c(0.4, 0.4), c(0.6, 0.2), c(0.7, 0.1), c(0.8, 0.05),
             c(1.0, 0.0)]  # fmt: skip
    # dominated, infeasible, and a repeat of (0.2, 0.6) met later with another design
    extra = [c(0.45, 0.5), c(-1.0, -1.0, feasible=False), c(0.2, 0.6, tag=1.0)]
    got = [tuple(x) for x in reach_starts(front + extra, 3)]
    # minimized F1: the better half is F1 <= 0.5: (0.4, 0.4) (0.2, 0.6) (0.0, 1.0), worst first,
    # and the repeat is not a start of its own (the first design met stands for it)
    assert got == [(0.4, 0.4, 0.0), (0.2, 0.6, 0.0), (0.0, 1.0, 0.0)]
    assert [tuple(x) for x in reach_starts(front, 2)] == [(0.4, 0.4, 0.0), (0.0, 1.0, 0.0)]
    assert [tuple(x) for x in reach_starts(front, 1)] == [(0.0, 1.0, 0.0)]  # the best F1
    assert len(reach_starts(front, 10)) == 3
    assert [tuple(x) for x in reach_starts([c(0.3, 0.3)], 4)] == [(0.3, 0.3, 0.0)]
    assert reach_starts(front, 0) == [] and reach_starts([c(0.0, 0.0, False)], 3) == []


@pytest.mark.slow
def test_epsilon_reach_solves_add_to_the_front_and_keep_the_rest(
    half, four_methods_built, monkeypatch
):
    """The f1-alone solves come after the bounds: the bounds are the same, every point of the
    front without them is kept bit for bit or beaten by a new one, and meta records the best
    f1 before and after."""
    from pareto_rovers.solvers import epsilon, epsilon_constraint_front
    from pareto_rovers.storage import load_front

    s = half
    opts = {"n_points": 3, "starts": 1, "payoff_starts": 1}
    # with its reach solves: the shared sweep's task of these very options
    task = four_methods_built / "uninterrupted" / "tasks" / "half__epsilon-constraint__seed0"
    reach = load_front(task.with_suffix(".parquet"))
    assert reach.meta["options"] == {"n_points": 3, "starts": 1, "budget": None}
    monkeypatch.setattr(epsilon, "REACH_STARTS", 0)
    without = epsilon_constraint_front(s, seed=0, **opts)
    assert "reach" not in without.meta
    assert reach.meta["eps"] == without.meta["eps"]
    r = reach.meta["reach"]
    assert r["before"] == pytest.approx(without.f1.max())
    assert r["after"] > r["before"]  # 2,066 against 1,966
    assert reach.f1.max() == pytest.approx(r["after"])
    assert reach.meta["evaluations"] > without.meta["evaluations"]
    kept = {x.tobytes() for x in reach.X}
    old = {x.tobytes() for x in without.X}
    new = [i for i, x in enumerate(reach.X) if x.tobytes() not in old]
    assert new
    for x, f1, f2 in zip(without.X, without.f1, without.f2, strict=True):
        beaten = (reach.f1[new] >= f1) & (reach.f2[new] <= f2)
        assert x.tobytes() in kept or beaten.any(), (f1, f2)


def test_reach_reports_f1_in_its_own_sense_on_a_minimized_problem(monkeypatch):
    """ZDT3 minimizes f1: the reach's best f1 is the smallest, never worse after the solves."""
    from pymoo.problems import get_problem

    from pareto_rovers.solvers import epsilon, epsilon_constraint_front

    opts = {"n_points": 4, "starts": 1, "payoff_starts": 1}
    front = epsilon_constraint_front(get_problem("zdt3", n_var=6), seed=0, **opts)
    monkeypatch.setattr(epsilon, "REACH_STARTS", 0)
    without = epsilon_constraint_front(get_problem("zdt3", n_var=6), seed=0, **opts)
    r = front.meta["reach"]
    assert r["before"] == pytest.approx(without.f1.min())
    assert r["after"] <= r["before"] and front.f1.min() == pytest.approx(r["after"])
