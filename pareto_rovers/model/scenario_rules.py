"""The rules a scenario's keys must follow: one function per group of keys.

:func:`~pareto_rovers.model.scenario.parse_scenario` calls them in file order; each raises the
``InputError`` its ``err`` builds (naming the file, the key and the reason).
"""

from __future__ import annotations

import math
import re
from collections.abc import Mapping
from pathlib import Path
from typing import Any

import numpy as np

from .perturbation import PerturbationError
from .topology import NAMED_TOPOLOGIES, neighbour_matrix, unreachable_followers
from .trial_settings import RobustSettings
from .value_map import ValueMap, read_value_map, value_map_from_table

__all__ = [
    "DIAMOND",
    "SPACING_NORMS",
    "PATHS",
    "FIXED_ROW_TOL",
    "name_rule",
    "motion",
    "spacing",
    "weight_bounds",
    "number",
    "topology_rule",
    "check_combination",
    "design_space",
    "value_map_rule",
    "symmetric_centre",
]

#: The paper's start formation (followers first, leader last).
DIAMOND = ((-1.0, 0.0), (0.0, -1.0), (1.0, 0.0), (0.0, 1.0))
SPACING_NORMS = ("euclidean", "axis")
PATHS = ("free", "periodic")
#: Largest ``abs(sum - 1)`` of a row of ``fixed_weights``.
FIXED_ROW_TOL = 1e-9
_NAME_RE = re.compile(r"[A-Za-z0-9][A-Za-z0-9_.-]*")


def name_rule(name: Any, err: Any) -> str:
    """``name``: letters, digits, ``_ . -`` (it names files and table rows)."""
    if not isinstance(name, str) or not _NAME_RE.fullmatch(name):
        raise err("name", "must be a non-empty string of letters, digits, '_', '.', '-'")
    return name


def motion(get: dict[str, Any], has_start: bool, err: Any) -> dict[str, Any]:
    """Agents, steps, step length, start formation, target and its tolerance."""
    m = _integer(get["n_agents"], "n_agents", err, minimum=2)
    steps = _integer(get["steps"], "steps", err, minimum=2)
    step_length = number(get["step_length"], "step_length", err, above=0.0)
    if not has_start and m != len(DIAMOND):
        raise err("start", f"required when n_agents != {len(DIAMOND)} (the default is a diamond)")
    return {
        "n_agents": m,
        "steps": steps,
        "step_length": step_length,
        "start": _points(get["start"], "start", err, rows=m),
        "target": _points([get["target"]], "target", err, rows=1, flat=True)[0],
        "target_tol": number(get["target_tol"], "target_tol", err, above=0.0),
    }


def spacing(get: dict[str, Any], err: Any) -> dict[str, Any]:
    """The paper's minTol and maxTol, and how minimum spacing is measured."""
    min_sp = number(get["min_spacing"], "min_spacing", err, at_least=0.0)
    max_sp = number(get["max_spacing"], "max_spacing", err, above=0.0)
    if min_sp >= max_sp:
        raise err("min_spacing", f"must be < max_spacing ({min_sp} >= {max_sp})")
    norm = get["spacing_norm"]
    if norm not in SPACING_NORMS:
        raise err("spacing_norm", f"must be one of {', '.join(SPACING_NORMS)}, got {norm!r}")
    return {"min_spacing": min_sp, "max_spacing": max_sp, "spacing_norm": norm}


def weight_bounds(get: dict[str, Any], err: Any) -> dict[str, Any]:
    """Bounds on every edge weight."""
    wmin = number(get["weight_min"], "weight_min", err, at_least=0.0)
    wmax = number(get["weight_max"], "weight_max", err)
    if not 0 < wmax <= 1:
        raise err("weight_max", f"must be in (0, 1], got {wmax}")
    if wmin > wmax:
        raise err("weight_min", f"must be <= weight_max ({wmin} > {wmax})")
    return {"weight_min": wmin, "weight_max": wmax}


def check_combination(v: dict[str, Any], err: Any) -> None:
    """What the keys allow together: weight rows, a connected swarm, a reachable target."""
    m = v["n_agents"]
    neighbours = neighbour_matrix(v["topology"], m)
    for i in range(m - 1):
        k = int(neighbours[i].sum())
        if k * v["weight_min"] > 1:
            why = f"agent {i}'s {k} weights cannot sum to 1 when each is >= {v['weight_min']}"
            raise err("weight_min", why)
        if k * v["weight_max"] < 1:
            why = f"agent {i}'s {k} weights cannot sum to 1 when each is <= {v['weight_max']}"
            raise err("weight_max", why)
    lost = unreachable_followers(neighbours)
    if lost:
        raise err("topology", f"follower(s) {lost} have no path from the leader")
    (tx, ty), (lx, ly) = v["target"], v["start"][m - 1]
    dist, reach = math.hypot(tx - lx, ty - ly), v["steps"] * v["step_length"]
    if dist > reach:
        raise err(
            "target",
            f"{dist:.6g} from the leader's start, farther than steps * step_length = {reach:.6g}",
        )


def design_space(get: dict[str, Any], v: dict[str, Any], err: Any) -> dict[str, Any]:
    """The paper's future work: a periodic leader path, symmetric or fixed weights."""
    path = get["path"]
    if path not in PATHS:
        raise err("path", f"must be one of {', '.join(PATHS)}, got {path!r}")
    period = None
    if path == "periodic":
        if get["period"] is None:
            raise err("period", 'required when path = "periodic"')
        period = _integer(get["period"], "period", err, minimum=2)
        if v["steps"] % period:
            raise err("period", f"must divide steps ({v['steps']}), got {period}")
    elif get["period"] is not None:
        raise err("period", 'only with path = "periodic"')
    symmetric = get["symmetric_weights"]
    if not isinstance(symmetric, bool):
        raise err("symmetric_weights", f"must be true or false, got {symmetric!r}")
    neighbours = neighbour_matrix(v["topology"], v["n_agents"])
    f = v["n_agents"] - 1
    if symmetric:
        asym = [(i, j) for i in range(f) for j in range(f) if neighbours[i, j] != neighbours[j, i]]
        if asym:
            i, j = asym[0]
            raise err("symmetric_weights", f"needs followers that hear each other both ways "
                      f"(agent {i} and agent {j} do not)")  # fmt: skip
        if symmetric_centre(neighbours, v["weight_min"], v["weight_max"]) is None:
            raise err("symmetric_weights", "no symmetric weights meet weight_min and weight_max "
                      "on every row")  # fmt: skip
    fixed = None
    if get["fixed_weights"] is not None:
        if symmetric:
            raise err("fixed_weights", "cannot be combined with symmetric_weights")
        fixed = _fixed_weights(get["fixed_weights"], neighbours, v, err)
    return {"path": path, "period": period, "symmetric_weights": symmetric, "fixed_weights": fixed}


def symmetric_centre(neighbours: np.ndarray, wmin: float, wmax: float) -> float | None:
    """A weight ``c`` that, on every edge, gives each row a diagonal within the bounds.

    Follower ``i`` with ``k_i`` heard agents besides itself gets the diagonal ``1 - k_i c``;
    ``c`` is the middle of the interval of values that keep every diagonal and ``c`` itself
    within ``[wmin, wmax]``; ``None`` when that interval is empty.
    """
    f = neighbours.shape[0] - 1
    k = neighbours[:f].sum(axis=1) - 1
    lo = max([wmin, *((1 - wmax) / k[k > 0])])
    hi = min([wmax, *((1 - wmin) / k[k > 0])])
    return None if lo > hi else 0.5 * (lo + hi)


def _fixed_weights(w: Any, neighbours: np.ndarray, v: dict[str, Any], err: Any) -> tuple:
    m = v["n_agents"]
    shape = f"an {m - 1} x {m} matrix (rows: followers, columns: agents)"
    if not isinstance(w, list | tuple) or len(w) != m - 1:
        raise err("fixed_weights", f"must be {shape}")
    rows = []
    for i, r in enumerate(w):
        if not isinstance(r, list | tuple) or len(r) != m:
            raise err("fixed_weights", f"must be {shape}")
        row = tuple(number(x, "fixed_weights", err) for x in r)
        for j, x in enumerate(row):
            if not neighbours[i, j] and x != 0:
                raise err("fixed_weights", f"w_{i}_{j} = {x:g} but agent {i} does not hear {j}")
            if neighbours[i, j] and not v["weight_min"] <= x <= v["weight_max"]:
                raise err("fixed_weights", f"w_{i}_{j} = {x:g} is outside [weight_min, "
                          f"weight_max] = [{v['weight_min']:g}, {v['weight_max']:g}]")  # fmt: skip
        if abs(sum(row) - 1.0) > FIXED_ROW_TOL:
            raise err("fixed_weights", f"row {i} sums to {sum(row):.12g}, not 1")
        rows.append(row)
    return tuple(rows)


def value_map_rule(v: Any, cell_size: float, source: str, err: Any) -> ValueMap | None:
    """A value map given as a file (relative to the scenario file) or inline table."""
    if v is None:
        return None
    try:
        if isinstance(v, str):
            base = Path(source).parent if source not in ("<dict>", "") else Path.cwd()
            return read_value_map(base / v, cell_size)
        if isinstance(v, Mapping):
            return value_map_from_table(v, cell_size)
    except ValueError as e:
        raise err("value_map", str(e)) from None
    raise err("value_map", "must be a file name (CSV) or an inline table")


def robust_rule(v: Any, err: Any) -> RobustSettings | None:
    """The ``[robust]`` table: :class:`~pareto_rovers.model.trial_settings.RobustSettings`.

    ``target_tol`` is required where the leader's own path is perturbed (heading noise, or a
    leader that can fail): it flies open loop, and no noisy trial lands within a scenario's
    ``target_tol``.
    """
    if v is None:
        return None
    if not isinstance(v, Mapping):
        raise err("robust", "must be a table")
    try:
        settings = RobustSettings.from_mapping(dict(v))
    except PerturbationError as e:
        raise err(f"robust.{e.key}", e.why) from None
    if settings.target_tol is None and (settings.heading_noise > 0 or settings.leader_can_fail):
        raise err(
            "robust.target_tol",
            "required with heading noise or a leader that can fail (the leader flies open "
            "loop: no perturbed trial lands within the scenario's target_tol)",
        )
    return settings


def _integer(v: Any, key: str, err: Any, *, minimum: int) -> int:
    if isinstance(v, bool) or not isinstance(v, int):
        raise err(key, f"must be an integer, got {type(v).__name__} {v!r}")
    if v < minimum:
        raise err(key, f"must be >= {minimum}, got {v}")
    return v


def number(
    v: Any,
    key: str,
    err: Any,
    *,
    above: float | None = None,
    at_least: float | None = None,
    within: tuple[float, float] | None = None,
) -> float:
    """A finite number (bools refused), optionally ``> above``, ``>= at_least`` or within."""
    if isinstance(v, bool) or not isinstance(v, int | float):
        raise err(key, f"must be a number, got {type(v).__name__} {v!r}")
    v = float(v)
    if not math.isfinite(v):
        raise err(key, f"must be finite, got {v}")
    if above is not None and not v > above:
        raise err(key, f"must be > {above:g}, got {v}")
    if at_least is not None and not v >= at_least:
        raise err(key, f"must be >= {at_least:g}, got {v}")
    if within is not None and not within[0] <= v <= within[1]:
        raise err(key, f"must be in [{within[0]:g}, {within[1]:g}], got {v}")
    return v


def _points(v: Any, key: str, err: Any, *, rows: int, flat: bool = False) -> tuple:
    what = "[x, y]" if flat else f"a list of {rows} [x, y] points"
    if not isinstance(v, list | tuple) or len(v) != rows:
        raise err(key, f"must be {what}")
    out = []
    for p in v:
        if not isinstance(p, list | tuple) or len(p) != 2:
            raise err(key, f"must be {what}")
        out.append(tuple(number(c, key, err) for c in p))
    return tuple(out)


def topology_rule(v: Any, err: Any, m: int) -> str | tuple[tuple[int, ...], ...]:
    """``topology``: a named topology or an ``m x m`` 0/1 matrix."""
    if isinstance(v, str):
        if v not in NAMED_TOPOLOGIES:
            raise err(
                "topology",
                f"must be one of {', '.join(NAMED_TOPOLOGIES)} or an {m} x {m} 0/1 matrix, "
                f"got {v!r}",
            )
        return v
    shape_msg = f"must be a named topology or an {m} x {m} matrix of 0/1"
    if not isinstance(v, list | tuple) or len(v) != m:
        raise err("topology", shape_msg)
    rows = []
    for r in v:
        if not isinstance(r, list | tuple) or len(r) != m:
            raise err("topology", shape_msg)
        if any(isinstance(x, bool) or x not in (0, 1) or isinstance(x, float) for x in r):
            raise err("topology", f"matrix entries must be the integers 0 or 1, got {list(r)}")
        rows.append(tuple(int(x) for x in r))
    return tuple(rows)
