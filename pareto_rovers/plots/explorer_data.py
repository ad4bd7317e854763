"""What the explorer page shows, computed by the model: every stored point, simulated.

For each scenario of a sweep: every stored point (method, seed, f1, f2, its design), the
pooled non-dominated front, ideal and nadir, the decision-making picks (knee, the weighted-sum
choice at the scenario's ``a1``, the reference-point choice when asked for), and for rover
missions each point's trajectory, headings, weights, visited cells and bounding box from
:func:`~pareto_rovers.model.swarm.simulate`, stored as float32 so the page stays small and shows
what the model computes.
"""

from __future__ import annotations

import dataclasses

import numpy as np
import pandas as pd

from ..analysis.indicators import bounds_of
from ..analysis.selection import NoSuchPoint, Rule, choose_point, pooled_order
from ..errors import InputError
from ..front import KEY_COLUMNS, nondominated_mask
from ..model.objectives import cell_indices, objectives
from ..model.swarm import simulate
from ..storage.sweep_results import SweepData

__all__ = ["RoverViews", "RobustView", "ScenarioView", "explorer_data", "HIST_BINS"]


@dataclasses.dataclass(frozen=True, eq=False)
class RoverViews:
    """Per-point views of a rover scenario (``n`` points, ``m`` agents, ``T`` steps).

    Attributes
    ----------
    positions : numpy.ndarray
        ``(n, m, T+1, 2)`` float32.
    headings : numpy.ndarray
        ``(n, m, T+1)`` float32, radians.
    weights : numpy.ndarray
        ``(n, m-1, m)`` float32.
    cells : list of numpy.ndarray
        Per point, ``(k, 2)`` integer indices of the visited cells.
    bbox : numpy.ndarray
        ``(n, 4)``: min x, max x, min y, max y.
    area : numpy.ndarray
        ``(n,)`` bounding-box area.
    f1, f2 : numpy.ndarray
        ``(n,)`` the nominal mission's objectives (a robust scenario's points hold its
        quantiles instead).
    leader, cell_size, start, target
        The scenario's.
    """

    positions: np.ndarray
    headings: np.ndarray
    weights: np.ndarray
    cells: list[np.ndarray]
    bbox: np.ndarray
    area: np.ndarray
    f1: np.ndarray
    f2: np.ndarray
    leader: int
    cell_size: float
    start: np.ndarray
    target: np.ndarray


#: Bins of each histogram the page shows of a stressed point.
HIST_BINS = 20
#: The measures whose histograms the page shows, in order.
HIST_MEASURES = ("f1", "f2", "target_miss")


@dataclasses.dataclass(frozen=True, eq=False)
class RobustView:
    """What the page shows of a stressed scenario (``pareto-rovers stress --all``).

    Attributes
    ----------
    front : numpy.ndarray
        ``(k, 2)`` the robust front's quantile f1 and f2, by f1.
    label : str
        Its legend label (quantiles and trials).
    counts, edges : dict of numpy.ndarray
        Per measure of :data:`HIST_MEASURES`: ``(n, HIST_BINS)`` trial counts and
        ``(n, HIST_BINS + 1)`` bin edges of every point (zeros for points not stressed).
    """

    front: np.ndarray
    label: str
    counts: dict[str, np.ndarray]
    edges: dict[str, np.ndarray]


@dataclasses.dataclass(frozen=True, eq=False)
class ScenarioView:
    """One scenario of the page.

    Attributes
    ----------
    label : str
        The scenario's label in the sweep.
    points : pandas.DataFrame
        Every stored point: ``method, seed, f1, f2, n_cells`` (rovers) and ``point`` (its
        row number, the id the page uses); a robust scenario's also ``f1_nominal``,
        ``f2_nominal`` (its ``f1``, ``f2`` are the ``[robust]`` quantiles).
    designs : numpy.ndarray
        ``(n, n_var)`` design vectors, row ``point``.
    design_names : list of str
        Their names.
    pooled : numpy.ndarray
        ``(k, 2)`` natural-unit f1, f2 of the pooled non-dominated front, by ascending f1.
    ideal, nadir : (float, float)
        Of the pooled front, natural units.
    picks : dict
        ``name -> (point, how)`` of the decision-making picks.
    rover : RoverViews or None
        ``None`` for generic problems.
    robust : RobustView or None
        When the scenario was stressed; ``points`` then has ``kept_pct`` (the percentage of a
        point's trials that keep every constraint; NaN for points off the pooled front),
        ``f1_robust`` and ``f2_robust``.
    objective_names : (str, str)
        What f1 and f2 are
        (:meth:`~pareto_rovers.storage.sweep_results.SweepData.objective_names`).
    """

    label: str
    points: pd.DataFrame
    designs: np.ndarray
    design_names: list[str]
    pooled: np.ndarray
    ideal: tuple[float, float]
    nadir: tuple[float, float]
    picks: dict[str, tuple[int, str]]
    rover: RoverViews | None
    robust: RobustView | None = None
    objective_names: tuple[str, str] = ("", "")


def explorer_data(
    data: SweepData,
    scenarios: list[str],
    ref: tuple[float, float] | None = None,
    rule: Rule | None = None,
) -> list[ScenarioView]:
    """The page's data for some scenarios of a sweep (see the module docstring).

    Parameters
    ----------
    data : SweepData
        The sweep.
    scenarios : list of str
        Which of its scenarios.
    ref : (float, float), optional
        A reference point (natural units): its choice is marked too.
    rule : Rule, optional
        A ``--by`` rule: its choice is marked (pick ``"by"``) and shown first.

    Raises
    ------
    NoSuchPoint
        ``rule`` names a point that does not exist.
    """
    return [_scenario_view(data, s, ref, rule) for s in scenarios]


def _scenario_view(data: SweepData, label: str, ref, rule=None) -> ScenarioView:
    names = data.design_columns(label)
    frames = [data.front(t).data for t in data.task_ids(label)]
    rows = pd.concat(frames, ignore_index=True) if frames else pd.DataFrame()
    if rows.empty:
        rows = pd.DataFrame(columns=[*KEY_COLUMNS, *names])
    X = rows.reindex(columns=names).to_numpy(dtype=float)
    points = pd.DataFrame(
        {
            "point": np.arange(len(rows), dtype="int64"),
            "method": rows["method"].astype(str).to_numpy(),
            "seed": rows["seed"].astype("int64").to_numpy(),
            "f1": rows["f1"].astype(float).to_numpy(),
            "f2": rows["f2"].astype(float).to_numpy(),
        }
    )
    pooled = np.zeros((0, 2))
    ideal = nadir = (float("nan"), float("nan"))
    senses = data.senses(label)
    if len(rows):
        F = data.minimized(label, rows)
        nd = nondominated_mask(F)
        pooled = points.loc[nd, ["f1", "f2"]].sort_values(["f1", "f2"]).to_numpy()
        lo, hi = bounds_of(F)
        ideal = tuple(float(v) for v in senses.natural(lo))
        nadir = tuple(float(v) for v in senses.natural(hi))
    rover = _rover_views(data, label, X) if data.is_rover(label) and len(rows) else None
    if rover is not None:
        points["n_cells"] = np.array([len(c) for c in rover.cells], dtype="int64")
        points["area"] = rover.area
        if data.scenario(label).robust is not None:
            points["f1_nominal"], points["f2_nominal"] = rover.f1, rover.f2
    robust = None
    if label in data.robust and len(rows):
        robust = _robust_view(data, label, rows, points)
    return ScenarioView(
        robust=robust,
        label=label,
        points=points,
        designs=X,
        design_names=names,
        pooled=pooled,
        ideal=ideal,
        nadir=nadir,
        picks=_picks(data, label, points, X, ref, rule),
        rover=rover,
        objective_names=data.objective_names(label),
    )


def _rover_views(data: SweepData, label: str, X: np.ndarray) -> RoverViews:
    s = data.scenario(label)
    tr = simulate(s, X)
    P = tr.positions.transpose(0, 2, 1, 3)  # (n, m, T+1, 2)
    H = tr.headings.transpose(0, 2, 1)  # (n, m, T+1)
    ob = objectives(s, tr, margin=False)
    cells = [
        np.unique(cell_indices(P[i].reshape(-1, 2), s.cell_size), axis=0) for i in range(len(X))
    ]
    flat = P.reshape(len(X), -1, 2)
    bbox = np.column_stack(
        [flat[..., 0].min(1), flat[..., 0].max(1), flat[..., 1].min(1), flat[..., 1].max(1)]
    )
    return RoverViews(
        positions=P.astype(np.float32),
        headings=H.astype(np.float32),
        weights=tr.weights.astype(np.float32),
        cells=cells,
        bbox=bbox,
        area=np.asarray(ob.area, float),
        f1=np.asarray(ob.f1, float),
        f2=np.asarray(ob.f2, float),
        leader=s.leader,
        cell_size=float(s.cell_size),
        start=np.asarray(s.start_array, float),
        target=np.asarray(s.target_array, float),
    )


def _picks(data, label, points, X, ref, by=None) -> dict[str, tuple[int, str]]:
    """The decision-making picks, as row numbers of ``points`` (``by`` first, if asked)."""
    rules = {"by": by} if by is not None else {}
    rules.update({"knee": Rule("knee"), "a1": Rule("a1")})
    if ref is not None:
        rules["ref"] = Rule("ref", ref=tuple(ref))
    out: dict[str, tuple[int, str]] = {}
    for name, rule in rules.items():
        try:
            c = choose_point(data, label, rule=rule)
        except NoSuchPoint:
            if name == "by" and len(points):
                raise
            continue
        same = (
            (points["method"] == c.method).to_numpy()
            & (points["seed"] == c.seed).to_numpy()
            & np.all(X == c.x[None, :], axis=1)
        )
        hits = np.flatnonzero(same)
        if len(hits):
            out[name] = (int(hits[0]), c.how)
    return out


def _robust_view(data: SweepData, label: str, rows: pd.DataFrame, points: pd.DataFrame):
    """The robust front of a stressed scenario, its points' columns added to ``points``.

    The stored robust points are the pooled front's, in its order (ascending f1); they are
    matched to the stored points by position and checked by method, seed and nominal f1
    (a robust scenario's points: ``f1_nominal``); a robust front of an older sweep in the
    same folder is refused.
    """
    stored, trials, summary = data.robust[label]
    order = pooled_order(data, label, rows.reset_index(drop=True))
    nominal = points["f1_nominal" if "f1_nominal" in points else "f1"].to_numpy()
    same = len(order) == len(stored) and (
        np.array_equal(nominal[order], stored["f1"].to_numpy())
        and np.array_equal(points["method"].to_numpy()[order], stored["method"].to_numpy())
        and np.array_equal(points["seed"].to_numpy()[order], stored["run_seed"].to_numpy())
    )
    if not same:
        raise InputError(
            str(data.path / "stress" / label),
            None,
            "its robust front is not of this sweep's pooled front (run `stress --all` again)",
        )
    n = len(points)
    for col, src in (("kept_pct", "feasible_share"), ("f1_robust", "f1_robust"),
                     ("f2_robust", "f2_robust")):  # fmt: skip
        values = np.full(n, np.nan)
        values[order] = stored[src].to_numpy(float) * (100.0 if col == "kept_pct" else 1.0)
        points[col] = values
    counts, edges = {}, {}
    for m in HIST_MEASURES:
        c = np.zeros((n, HIST_BINS))
        e = np.zeros((n, HIST_BINS + 1))
        for k, g in trials.groupby("point", sort=True)[m]:
            v = g.to_numpy(float)
            v = v[np.isfinite(v)]
            if len(v):
                c[order[k]], e[order[k]] = np.histogram(v, bins=HIST_BINS)
        counts[m], edges[m] = c, e
    on = stored[stored["robust_front"]].sort_values("f1_robust", kind="stable")
    q = summary["quantiles"]
    return RobustView(
        front=on[["f1_robust", "f2_robust"]].to_numpy(float),
        label=f"robust front (q{q['f1']:g}/q{q['f2']:g}, {summary['trials']} trials)",
        counts=counts,
        edges=edges,
    )
