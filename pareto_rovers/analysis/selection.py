"""Which stored solution to show: a rule (``--by``) applied to a stored sweep.

Rules (:meth:`Rule.parse`): ``a1=A`` (the weighted-sum choice at ``a1 = A``), ``knee``
(pymoo's ``HighTradeoffPoints`` on the pooled front), ``ref=F1,F2`` (the pooled-front point
nearest a reference point in natural units by pymoo's achievement scalarizing function
``ASF``), ``point=N`` (entry N of the pooled front; ``--point N`` is the same). Without a
rule (``Rule()``), the choice is the weighted-sum choice at the scenario's a1
(:data:`~pareto_rovers.analysis.rules.DEFAULT_CHOICE`). pymoo's decision making minimizes:
every rule works on the minimized objectives normalized by the pooled front's ideal and nadir
(0 ideal, 1 nadir).

The ``a1`` choice is the weighted-sum point (of a method whose registry entry is
``scalarized``) that minimizes the scenario's normalized weighted sum
at its ``a1``, each point scalarized with the payoff table (ideal and nadir) of its own run,
the normalization that run's SLSQP solves used; over several seeds the smallest such value
wins. Without a weighted-sum front (or payoff table), it is the point of all stored fronts
that minimizes the same sum on the union's ideal and nadir (the front point nearest to the
weighted-sum choice after normalization). ``point=N`` picks entry N of the scenario's pooled
non-dominated front (all methods and seeds, sorted by ascending f1).

Every command that shows a chosen solution (pick, export, stress, plot, animate, explore,
report) chooses it here, before anything is drawn or written.
"""

from __future__ import annotations

import dataclasses
from collections.abc import Sequence

import numpy as np
import pandas as pd

from ..front import KEY_COLUMNS, nondominated_mask
from ..solvers.registry import METHODS
from ..solvers.scalarize import normalized
from ..storage.sweep_results import SweepData
from .indicators import bounds_of, normalize
from .rules import RULE_FORMS, Rule

__all__ = [
    "Chosen",
    "NoSuchPoint",
    "Rule",
    "RULE_FORMS",
    "pooled_front",
    "pooled_order",
    "choose_point",
    "choose_points",
]


class NoSuchPoint(ValueError):
    """The asked-for point does not exist (no feasible point, or N beyond the front)."""


@dataclasses.dataclass(frozen=True)
class Chosen:
    """The solution a figure shows.

    Attributes
    ----------
    x : numpy.ndarray
        Its design vector.
    f1, f2 : float
        Its stored objectives.
    method : str
        The method whose front holds it.
    seed : int
        That run's seed.
    how : str
        How it was chosen (for captions and the report).
    """

    x: np.ndarray
    f1: float
    f2: float
    method: str
    seed: int
    how: str


def pooled_front(data: SweepData, scenario: str) -> pd.DataFrame:
    """All stored points of a scenario that no other stored point dominates, by f1."""
    rows = _rows(data, data.task_ids(scenario))
    if rows.empty:
        return rows
    return rows.iloc[pooled_order(data, scenario, rows)].reset_index(drop=True)


def pooled_order(data: SweepData, scenario: str, rows: pd.DataFrame) -> np.ndarray:
    """The pooled front as row numbers of ``rows``, in its order (by f1, then f2).

    ``rows``: every stored point of the scenario, its fronts in sweep order, numbered from 0.
    """
    nd = rows[nondominated_mask(data.minimized(scenario, rows))]
    return nd.sort_values(["f1", "f2"], kind="stable").index.to_numpy()


def choose_point(
    data: SweepData, scenario: str, point: int | None = None, rule: Rule | None = None
) -> Chosen:
    """The solution to show for a scenario by a rule (see the module docstring).

    Parameters
    ----------
    data : SweepData
        The sweep.
    scenario : str
        Its label.
    point : int, optional
        Shorthand for ``Rule("point", point=point)``.
    rule : Rule, optional
        The rule (default: the weighted-sum choice at the scenario's ``a1``).

    Raises
    ------
    NoSuchPoint
        No stored feasible point, or ``point`` beyond the pooled front.
    """
    if point is not None:
        rule = Rule("point", point=point)
    rule = rule or Rule()
    if rule.kind in ("knee", "ref"):
        return _by_pooled_rule(data, scenario, rule)
    if rule.kind == "point":
        return _by_point(data, scenario, rule.point)
    return _by_a1(data, scenario, rule.a1)


def _by_point(data: SweepData, scenario: str, point: int) -> Chosen:
    """Entry ``point`` of the pooled front (by f1)."""
    front = pooled_front(data, scenario)
    if not len(front):
        raise NoSuchPoint(f"{scenario} has no feasible point to pick from")
    if not 0 <= point < len(front):
        raise NoSuchPoint(
            f"{point} is out of range: {scenario} has {len(front)} points on its pooled "
            f"front (0..{len(front) - 1})"
        )
    return _chosen(front.iloc[point], f"point {point} of {len(front)} on the pooled front (by f1)")


def _by_a1(data: SweepData, scenario: str, a1: float | None) -> Chosen:
    """The weighted-sum choice at ``a1`` (``None``: the scenario's)."""
    if a1 is None:
        a1 = data.scenario(scenario).a1 if data.is_rover(scenario) else 0.5
    ws = [
        t
        for t in data.task_ids(scenario)
        if METHODS[data.tasks[t]["task"]["method"]].scalarized and data.payoff(t) is not None
    ]
    best: tuple[float, pd.Series] | None = None
    for t in ws:  # each run's points on that run's own payoff normalization
        rows = data.front(t).data
        if len(rows):
            value, row = _best(data, scenario, rows, a1, data.payoff(t))
            if best is None or value < best[0]:
                best = (value, row)
    if best is not None:
        how = f"weighted-sum point best at a1 = {a1:g} (its run's payoff normalization)"
        return _chosen(best[1], how)
    rows = _rows(data, data.task_ids(scenario))
    if rows.empty:
        raise NoSuchPoint(f"{scenario} has no stored feasible point")
    ideal, nadir = bounds_of(data.minimized(scenario, rows))
    _, row = _best(data, scenario, rows, a1, None, ideal, nadir)
    return _chosen(row, f"stored point nearest the weighted sum at a1 = {a1:g} (union-normalized)")


def choose_points(
    data: SweepData,
    scenarios: Sequence[str],
    point: int | None = None,
    rule: Rule | None = None,
) -> dict[str, Chosen | None]:
    """The chosen solution of each scenario, or ``None``.

    Without ``point`` or ``rule``: the default choice of every rover scenario with a stored
    feasible point, ``None`` for the others (generic problems, rover scenarios without
    points). With either: that rule on every scenario, generic problems included; a
    scenario without points, or with a front shorter than ``point``, raises
    :class:`NoSuchPoint`.
    """
    asked = point is not None or rule is not None
    out: dict[str, Chosen | None] = {}
    for s in scenarios:
        has_points = data.is_rover(s) and len(pooled_front(data, s)) > 0
        out[s] = choose_point(data, s, point, rule) if has_points or asked else None
    return out


def _by_pooled_rule(data: SweepData, scenario: str, rule: Rule) -> Chosen:
    """The knee or the reference-point choice on the pooled front's normalization."""
    from pymoo.decomposition.asf import ASF
    from pymoo.mcdm.high_tradeoff import HighTradeoffPoints

    front = pooled_front(data, scenario)
    if not len(front):
        raise NoSuchPoint(f"{scenario} has no feasible point to pick from")
    F = data.minimized(scenario, front)
    ideal, nadir = bounds_of(F)
    Z = normalize(F, ideal, nadir)
    asf = ASF()
    if rule.kind == "ref":
        senses = data.senses(scenario)
        r = normalize(senses.minimized(rule.ref)[None], ideal, nadir)[0]
        k = int(np.argmin(asf.do(Z, np.ones(2), utopian_point=r)))
        how = (
            f"nearest the reference point f1 = {rule.ref[0]:g}, f2 = {rule.ref[1]:g} "
            "(ASF, pooled-front normalization)"
        )
        return _chosen(front.iloc[k], how)
    knees = HighTradeoffPoints().do(Z) if len(Z) >= 3 else None
    if knees is None or not len(knees):
        k = int(np.argmin(asf.do(Z, np.ones(2), utopian_point=np.zeros(2))))
        how = (
            "no pronounced knee on the pooled front (pymoo HighTradeoffPoints); "
            "the point nearest the ideal (ASF)"
        )
        return _chosen(front.iloc[k], how)
    knees = np.asarray(knees, int)
    # of several high trade-off points, the one nearest the ideal
    k = int(knees[np.argmin(asf.do(Z[knees], np.ones(2), utopian_point=np.zeros(2)))])
    how = f"knee of the pooled front (pymoo HighTradeoffPoints, {len(knees)} candidate(s))"
    return _chosen(front.iloc[k], how)


def _rows(data: SweepData, task_ids: Sequence[str]) -> pd.DataFrame:
    return pd.concat([data.front(t).data for t in task_ids], ignore_index=True)


def _best(data, scenario, rows, a1, payoff, ideal=None, nadir=None) -> tuple[float, pd.Series]:
    """The row minimizing the normalized weighted sum, and its value."""
    senses = data.senses(scenario)
    if payoff is not None:
        ideal, nadir = senses.minimized(payoff["ideal"]), senses.minimized(payoff["nadir"])
    values = normalized(data.minimized(scenario, rows), a1, ideal, nadir)
    k = int(np.argmin(values))
    return float(values[k]), rows.iloc[k]


def _chosen(row: pd.Series, how: str) -> Chosen:
    design = row.drop(labels=list(KEY_COLUMNS)).dropna().to_numpy(dtype=float)
    return Chosen(
        x=design,
        f1=float(row["f1"]),
        f2=float(row["f2"]),
        method=str(row["method"]),
        seed=int(row["seed"]),
        how=how,
    )
