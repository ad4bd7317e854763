"""Quality indicators against values computed by hand on small 2-D fronts."""

from __future__ import annotations

import math

import numpy as np
import pytest

from pareto_rovers.analysis.indicators import (
    REFERENCE,
    bounds_of,
    coverage,
    hypervolume,
    igd_plus,
    normalize,
    spacing,
)

#: Raw points that normalize to (0, 1), (0.5, 0.5), (1, 0) with ideal (2, 10), nadir (6, 30).
RAW = np.array([[2.0, 30.0], [4.0, 20.0], [6.0, 10.0]])
IDEAL = np.array([2.0, 10.0])
NADIR = np.array([6.0, 30.0])
UNIT = (np.zeros(2), np.ones(2))


def test_reference_point_is_1_1():
    assert REFERENCE == 1.1


def test_the_hypervolume_lives_below_the_solvers_and_analysis_re_exports_it():
    from pareto_rovers import hypervolume as hv

    for name in hv.__all__:
        assert getattr(hv, name) is globals()[name], name


def test_normalize_maps_ideal_to_0_and_nadir_to_1():
    np.testing.assert_allclose(normalize(RAW, IDEAL, NADIR), [[0, 1], [0.5, 0.5], [1, 0]])
    # a zero range is replaced by 1: only the shift applies on that axis
    Z = normalize([[3.0, 7.0]], [1.0, 7.0], [5.0, 7.0])
    np.testing.assert_array_equal(Z, [[0.5, 0.0]])


def test_hypervolume_of_three_points_by_hand():
    # Normalized points (0, 1), (0.5, 0.5), (1, 0), reference (1.1, 1.1). Sweeping x:
    #   x in [0, 0.5]:   only (0, 1) dominates,  height 1.1 - 1.0 = 0.1 -> 0.5 * 0.1 = 0.05
    #   x in [0.5, 1]:   (0.5, 0.5) is lowest,   height 1.1 - 0.5 = 0.6 -> 0.5 * 0.6 = 0.30
    #   x in [1, 1.1]:   (1, 0) is lowest,       height 1.1 - 0.0 = 1.1 -> 0.1 * 1.1 = 0.11
    # total 0.46
    assert hypervolume(RAW, IDEAL, NADIR) == pytest.approx(0.46, abs=1e-12)


def test_hypervolume_single_points_and_empty():
    # the ideal alone dominates the whole 1.1 x 1.1 box
    assert hypervolume([[2.0, 10.0]], IDEAL, NADIR) == pytest.approx(1.21, abs=1e-12)
    # the nadir alone: 0.1 x 0.1
    assert hypervolume([[6.0, 30.0]], IDEAL, NADIR) == pytest.approx(0.01, abs=1e-12)
    # other reference point: (0.5, 0.5) against 2.0 -> 1.5 * 1.5
    assert hypervolume([[4.0, 20.0]], IDEAL, NADIR, ref=2.0) == pytest.approx(2.25, abs=1e-12)
    assert hypervolume(np.zeros((0, 2)), IDEAL, NADIR) == 0.0


def test_hypervolume_ignores_dominated_points_and_points_beyond_the_reference():
    extra = np.vstack([RAW, [[5.0, 25.0]], [[6.6, 0.0]], [[0.0, 33.0]], [[7.0, 40.0]]])
    # (5, 25) -> (0.75, 0.75) is dominated by (0.5, 0.5); (6.6, 0) -> (1.15, -0.5) and
    # (0, 33) -> (-0.5, 1.15) lie beyond the reference on one axis; (7, 40) on both
    assert hypervolume(extra, IDEAL, NADIR) == pytest.approx(0.46, abs=1e-12)


def test_hypervolume_of_a_minimized_rover_front():
    # rovers are (max f1, min f2): the minimized matrix is (-f1, f2). Areas 100, 200, 300
    # with errors 0, 5, 10 make the same staircase as RAW, mirrored onto x.
    F = np.array([[-300.0, 10.0], [-200.0, 5.0], [-100.0, 0.0]])
    ideal, nadir = bounds_of(F)
    np.testing.assert_array_equal(ideal, [-300.0, 0.0])
    np.testing.assert_array_equal(nadir, [-100.0, 10.0])
    assert hypervolume(F, ideal, nadir) == pytest.approx(0.46, abs=1e-12)


def test_bounds_of_union_uses_only_non_dominated_points():
    a = np.array([[0.0, 1.0], [0.5, 0.5]])
    b = np.array([[1.0, 0.0], [2.0, 2.0]])  # (2, 2) is dominated: not part of the nadir
    ideal, nadir = bounds_of(a, b)
    np.testing.assert_array_equal(ideal, [0.0, 0.0])
    np.testing.assert_array_equal(nadir, [1.0, 1.0])
    with pytest.raises(ValueError):
        bounds_of(np.zeros((0, 2)))


def test_igd_plus_by_hand():
    R = np.array([[0.0, 1.0], [0.5, 0.5], [1.0, 0.0]])
    # d+(a, z) = sqrt(sum max(a_k - z_k, 0)^2); IGD+ = mean over z of min over a.
    # A = {(0.5, 0.5)}: z=(0,1) -> (0.5, 0) -> 0.5; z=(0.5,0.5) -> 0; z=(1,0) -> 0.5
    assert igd_plus([[0.5, 0.5]], R, *UNIT) == pytest.approx(1 / 3, abs=1e-12)
    # A = {(0.1, 1.1), (0.6, 0.6)}:
    #   z=(0,1):     (0.1, 0.1) -> sqrt(0.02);  (0.6, 0) -> 0.6      => sqrt(0.02)
    #   z=(0.5,0.5): (0, 0.6) -> 0.6;           (0.1, 0.1) -> sqrt(0.02) => sqrt(0.02)
    #   z=(1,0):     (0, 1.1) -> 1.1;           (0, 0.6) -> 0.6      => 0.6
    expected = (2 * math.sqrt(0.02) + 0.6) / 3
    assert igd_plus([[0.1, 1.1], [0.6, 0.6]], R, *UNIT) == pytest.approx(expected, abs=1e-12)
    # points better than the reference cost nothing; the reference itself scores 0
    assert igd_plus(R, R, *UNIT) == 0.0
    assert igd_plus([[-1.0, -1.0]], R, *UNIT) == 0.0
    assert igd_plus(np.zeros((0, 2)), R, *UNIT) == math.inf


def test_igd_plus_normalizes_both_sets():
    R = RAW
    A = np.array([[4.0, 20.0]])  # (0.5, 0.5) normalized: as above
    assert igd_plus(A, R, IDEAL, NADIR) == pytest.approx(1 / 3, abs=1e-12)


def test_coverage_by_hand():
    A = np.array([[0.0, 1.0], [0.5, 0.5]])
    B = np.array([[0.5, 0.5], [0.6, 0.7], [1.0, 0.0], [0.0, 2.0]])
    # C(A, B): (0.5,0.5) equal -> weakly dominated; (0.6,0.7) by (0.5,0.5); (1,0) by none;
    # (0,2) by (0,1): 3 of 4
    assert coverage(A, B) == 0.75
    # C(B, A): (0,1) by none of B ((0,2) is worse on f2); (0.5,0.5) by its equal: 1 of 2
    assert coverage(B, A) == 0.5
    assert coverage(A, A) == 1.0  # weak dominance: a set covers itself
    assert coverage([[0.0, 0.0]], B) == 1.0
    assert coverage(np.zeros((0, 2)), B) == 0.0
    assert math.isnan(coverage(A, np.zeros((0, 2))))


def test_spacing_by_hand():
    # evenly spaced: every nearest-neighbour L1 distance is 1 -> 0
    assert spacing(RAW, IDEAL, NADIR) == pytest.approx(0.0, abs=1e-15)
    # (0,1), (0.25,0.75), (1,0): d = 0.5, 0.5, 1.5; mean 5/6; deviations -1/3, -1/3, 2/3
    # sum of squares 2/3, over n - 1 = 2 -> 1/3; sqrt -> 1/sqrt(3)
    F = [[0.0, 1.0], [0.25, 0.75], [1.0, 0.0]]
    assert spacing(F, *UNIT) == pytest.approx(1 / math.sqrt(3), abs=1e-12)
    # the same points in raw units give the same (normalized) value
    raw = [[2.0, 30.0], [3.0, 25.0], [6.0, 10.0]]
    assert spacing(raw, IDEAL, NADIR) == pytest.approx(1 / math.sqrt(3), abs=1e-12)
    assert math.isnan(spacing([[0.0, 1.0]], *UNIT))
    assert math.isnan(spacing(np.zeros((0, 2)), *UNIT))
