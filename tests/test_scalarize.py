"""Scalarization formulas, pinned by hand."""

import numpy as np
import pytest

from pareto_rovers.solvers.scalarize import make_scalar, normalized, paper

ROVER = ("max", "min")


def F_of(f1, f2):
    """Natural rover objectives -> minimized."""
    return np.array([[-f1, f2]], dtype=float)


def test_normalized_ideal_is_zero_nadir_is_one():
    s = make_scalar("normalized", 0.3, ideal=(100.0, 1.0), nadir=(50.0, 11.0), senses=ROVER)
    assert s(F_of(100.0, 1.0))[0] == pytest.approx(0.0)
    assert s(F_of(50.0, 11.0))[0] == pytest.approx(1.0)


def test_normalized_by_hand():
    # ideal (f1*, f2*) = (100, 1), nadir = (50, 11)
    # f = (90, 6): area term (100 - 90) / (100 - 50) = 0.2, consensus (6 - 1) / (11 - 1) = 0.5
    # a1 = 0.25: 0.25 * 0.2 + 0.75 * 0.5 = 0.425
    s = make_scalar("normalized", 0.25, ideal=(100.0, 1.0), nadir=(50.0, 11.0), senses=ROVER)
    assert s(F_of(90.0, 6.0))[0] == pytest.approx(0.425, abs=1e-15)
    # a1 = 1 keeps only the area term, a1 = 0 only the consensus term
    s1 = make_scalar("normalized", 1.0, ideal=(100.0, 1.0), nadir=(50.0, 11.0), senses=ROVER)
    s0 = make_scalar("normalized", 0.0, ideal=(100.0, 1.0), nadir=(50.0, 11.0), senses=ROVER)
    assert s1(F_of(90.0, 6.0))[0] == pytest.approx(0.2)
    assert s0(F_of(90.0, 6.0))[0] == pytest.approx(0.5)


def test_normalized_generic_minimized_senses():
    # both minimized: ideal (0, 0), nadir (1, 2); F = (0.5, 0.5): 0.5 * 0.5 + 0.5 * 0.25
    s = make_scalar("normalized", 0.5, ideal=(0.0, 0.0), nadir=(1.0, 2.0), senses=("min", "min"))
    assert s(np.array([[0.5, 0.5]]))[0] == pytest.approx(0.375)


def test_normalized_degenerate_range_uses_one():
    v = normalized(np.array([[3.0, 2.0]]), 0.5, ideal_min=[1.0, 2.0], nadir_min=[1.0, 2.0])
    assert v[0] == pytest.approx(0.5 * 2.0)


def test_paper_by_hand():
    # f1* = 100, f2* = 2; f = (50, 6): phi1 = 100 / 50 = 2, phi2 = |6 - 2| / 2 = 2
    s = make_scalar("paper", 0.5, ideal=(100.0, 2.0), nadir=(10.0, 50.0), senses=ROVER)
    assert s(F_of(50.0, 6.0))[0] == pytest.approx(2.0)
    # at the utopia point: phi1 = 1, phi2 = 0 -> a1
    s = make_scalar("paper", 0.25, ideal=(100.0, 2.0), nadir=(10.0, 50.0), senses=ROVER)
    assert s(F_of(100.0, 2.0))[0] == pytest.approx(0.25)
    # more area is better (the paper's literal phi1 would reward less)
    assert s(F_of(80.0, 2.0))[0] > s(F_of(90.0, 2.0))[0]


def test_paper_direct_function_and_nonpositive_area():
    v = paper(np.array([[0.0, 3.0]]), 0.5, 10.0, 1.0)
    assert np.isinf(v[0])


@pytest.mark.parametrize(
    "kwargs, match",
    [
        ({"name": "weird"}, "unknown scalarization"),
        ({"a1": 1.5}, "a1 must be in"),
        ({"a1": -0.1}, "a1 must be in"),
        ({"name": "paper", "senses": ("min", "min")}, "rover problems only"),
    ],
)
def test_make_scalar_refuses(kwargs, match):
    args = {"name": "normalized", "a1": 0.5, "ideal": (1, 1), "nadir": (0, 2), "senses": ROVER}
    args.update(kwargs)
    with pytest.raises(ValueError, match=match):
        make_scalar(**args)


def test_paper_needs_positive_f2_star():
    with pytest.raises(ValueError, match="f2"):
        make_scalar("paper", 0.5, ideal=(10.0, 0.0), nadir=(1.0, 5.0), senses=ROVER)
