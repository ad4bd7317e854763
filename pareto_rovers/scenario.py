"""The Scenario: one mission's settings, read from TOML and validated before any work.

A scenario file holds the keys of :data:`SCENARIO_KEYS`; every key but ``name``, ``steps``,
``target``, ``min_spacing`` and ``max_spacing`` has a default. Anything wrong raises
:class:`~pareto_rovers.errors.InputError` naming the file, the key and the reason.
"""

from __future__ import annotations

import dataclasses
import math
import re
import tomllib
from collections.abc import Mapping
from functools import cached_property
from pathlib import Path
from typing import Any

import numpy as np

from .errors import InputError
from .topology import NAMED_TOPOLOGIES, neighbour_matrix, unreachable_followers

__all__ = ["SCENARIO_KEYS", "REQUIRED_KEYS", "Scenario", "load_scenario", "parse_scenario"]

DIAMOND = ((-1.0, 0.0), (0.0, -1.0), (1.0, 0.0), (0.0, 1.0))

#: Every key a scenario file may hold, in file order, with its default (``None``: required).
SCENARIO_KEYS: dict[str, Any] = {
    "name": None,
    "n_agents": 4,
    "steps": None,
    "step_length": 1.0,
    "start": DIAMOND,
    "target": None,
    "target_tol": 1e-3,
    "min_spacing": None,
    "max_spacing": None,
    "spacing_norm": "euclidean",
    "weight_min": 0.1,
    "weight_max": 1.0,
    "cell_size": 1.0,
    "topology": "complete",
    "a1": 0.5,
}
REQUIRED_KEYS = tuple(k for k, v in SCENARIO_KEYS.items() if v is None)
SPACING_NORMS = ("euclidean", "axis")
_NAME_RE = re.compile(r"[A-Za-z0-9][A-Za-z0-9_.-]*")


@dataclasses.dataclass(frozen=True)
class Scenario:
    """One validated mission. Build it with :func:`load_scenario` or :func:`parse_scenario`.

    Attributes
    ----------
    name : str
        Identifier used in file names and tables (letters, digits, ``_ . -``).
    n_agents : int
        ``m >= 2``; agent ``m-1`` is the leader, the others follow.
    steps : int
        ``T >= 2`` time steps.
    step_length : float
        ``alpha > 0``, the distance every rover moves per step.
    start : tuple of (float, float)
        ``m`` start points, followers first, leader last.
    target : (float, float)
        The leader's required final position.
    target_tol : float
        Feasibility band on the target, per axis.
    min_spacing, max_spacing : float
        The paper's minTol and maxTol.
    spacing_norm : {"euclidean", "axis"}
        How minimum spacing is measured (see ``docs/model.md``).
    weight_min, weight_max : float
        Bounds on every edge weight.
    cell_size : float
        Side of the exploration grid's square cells.
    topology : str or tuple of tuple of int
        ``"complete"``, ``"ring"``, ``"line"``, ``"star"`` or an ``m x m`` 0/1 matrix.
    a1 : float
        Weight of explored area in the weighted sum; ``a2 = 1 - a1``.
    source : str
        Where it was read from (a path, or ``"<dict>"``); not part of equality.
    """

    name: str
    n_agents: int
    steps: int
    step_length: float
    start: tuple[tuple[float, float], ...]
    target: tuple[float, float]
    target_tol: float
    min_spacing: float
    max_spacing: float
    spacing_norm: str
    weight_min: float
    weight_max: float
    cell_size: float
    topology: str | tuple[tuple[int, ...], ...]
    a1: float
    source: str = dataclasses.field(default="<dict>", compare=False, repr=False)

    @property
    def leader(self) -> int:
        """Index of the leader, ``m - 1``."""
        return self.n_agents - 1

    @property
    def n_followers(self) -> int:
        """Number of followers, ``m - 1``."""
        return self.n_agents - 1

    @property
    def a2(self) -> float:
        """Weight of consensus in the weighted sum, ``1 - a1``."""
        return 1.0 - self.a1

    @cached_property
    def neighbours(self) -> np.ndarray:
        """Read-only ``(m, m)`` boolean matrix: ``[i, j]`` is True when agent i hears j."""
        a = neighbour_matrix(self.topology, self.n_agents)
        a.setflags(write=False)
        return a

    @property
    def start_array(self) -> np.ndarray:
        """Start positions as an ``(m, 2)`` float array (a fresh copy)."""
        return np.array(self.start, dtype=float)

    @property
    def target_array(self) -> np.ndarray:
        """Target as a ``(2,)`` float array (a fresh copy)."""
        return np.array(self.target, dtype=float)

    @property
    def reach_margin(self) -> float:
        """``steps * step_length`` minus the leader's straight-line distance to the target."""
        d = math.hypot(*(self.target_array - self.start_array[self.leader]))
        return self.steps * self.step_length - d

    def to_dict(self) -> dict[str, Any]:
        """Return the scenario as plain TOML-ready values, keys in file order."""
        out: dict[str, Any] = {}
        for key in SCENARIO_KEYS:
            v = getattr(self, key)
            if key in ("start",):
                v = [list(p) for p in v]
            elif key == "target":
                v = list(v)
            elif key == "topology" and not isinstance(v, str):
                v = [list(r) for r in v]
            out[key] = v
        return out

    def to_toml(self) -> str:
        """Return TOML text that :func:`parse_scenario` reads back to an equal scenario."""
        return "".join(f"{k} = {_toml_value(v)}\n" for k, v in self.to_dict().items())

    def replace(self, **changes: Any) -> Scenario:
        """Return a copy with some keys changed, validated like a file.

        Raises
        ------
        InputError
            If a changed key is unknown or its value is bad.
        """
        data = self.to_dict()
        data.update(changes)
        return parse_scenario(data, source=self.source)


def _toml_value(v: Any) -> str:
    if isinstance(v, bool):
        return "true" if v else "false"
    if isinstance(v, str):
        return '"' + v.replace("\\", "\\\\").replace('"', '\\"') + '"'
    if isinstance(v, int):
        return str(v)
    if isinstance(v, float):
        return repr(v)
    if isinstance(v, list | tuple):
        return "[" + ", ".join(_toml_value(x) for x in v) + "]"
    raise TypeError(f"cannot write {type(v).__name__} as TOML")


def load_scenario(path: str | Path) -> Scenario:
    """Read and validate a scenario TOML file.

    Parameters
    ----------
    path : str or pathlib.Path
        The file.

    Returns
    -------
    Scenario

    Raises
    ------
    InputError
        Missing or unreadable file, malformed TOML, or any bad key (see ``docs/model.md``).
    """
    return parse_scenario(read_toml(path), source=str(path))


def read_toml(path: str | Path) -> dict[str, Any]:
    """Read a TOML file; a missing, unreadable or malformed file raises ``InputError``."""
    path = Path(path)
    try:
        text = path.read_text(encoding="utf-8")
    except FileNotFoundError:
        raise InputError(str(path), None, "no such file") from None
    except (OSError, UnicodeDecodeError) as e:
        raise InputError(str(path), None, f"cannot read file ({e})") from None
    try:
        return tomllib.loads(text)
    except tomllib.TOMLDecodeError as e:
        raise InputError(str(path), None, f"malformed TOML ({e})") from None


def parse_scenario(data: Mapping[str, Any], *, source: str = "<dict>") -> Scenario:
    """Validate a mapping of scenario keys and build the :class:`Scenario`.

    Parameters
    ----------
    data : Mapping
        Keys of :data:`SCENARIO_KEYS`.
    source : str
        Named in error messages.

    Returns
    -------
    Scenario

    Raises
    ------
    InputError
        Unknown key, missing required key, wrong type, NaN/inf, wrong shape, value out of
        range, or an impossible combination.
    """

    def err(key: str, reason: str) -> InputError:
        return InputError(source, key, reason)

    unknown = [k for k in data if k not in SCENARIO_KEYS]
    if unknown:
        raise err(unknown[0], f"unknown key (allowed: {', '.join(SCENARIO_KEYS)})")
    for key in REQUIRED_KEYS:
        if key not in data:
            raise err(key, "required key is missing")
    get = {k: data.get(k, d) for k, d in SCENARIO_KEYS.items()}
    name = get["name"]
    if not isinstance(name, str) or not _NAME_RE.fullmatch(name):
        raise err("name", "must be a non-empty string of letters, digits, '_', '.', '-'")
    values = {
        "name": name,
        **_motion(get, "start" in data, err),
        **_spacing(get, err),
        **_weight_bounds(get, err),
        "cell_size": _number(get["cell_size"], "cell_size", err, above=0.0),
        "a1": _number(get["a1"], "a1", err, within=(0.0, 1.0)),
    }
    values["topology"] = _topology(get["topology"], err, values["n_agents"])
    _check_combination(values, err)
    return Scenario(**values, source=source)


def _motion(get: dict[str, Any], has_start: bool, err: Any) -> dict[str, Any]:
    """Agents, steps, step length, start formation, target and its tolerance."""
    m = _integer(get["n_agents"], "n_agents", err, minimum=2)
    steps = _integer(get["steps"], "steps", err, minimum=2)
    step_length = _number(get["step_length"], "step_length", err, above=0.0)
    if not has_start and m != len(DIAMOND):
        raise err("start", f"required when n_agents != {len(DIAMOND)} (the default is a diamond)")
    return {
        "n_agents": m,
        "steps": steps,
        "step_length": step_length,
        "start": _points(get["start"], "start", err, rows=m),
        "target": _points([get["target"]], "target", err, rows=1, flat=True)[0],
        "target_tol": _number(get["target_tol"], "target_tol", err, above=0.0),
    }


def _spacing(get: dict[str, Any], err: Any) -> dict[str, Any]:
    """The paper's minTol and maxTol, and how minimum spacing is measured."""
    min_sp = _number(get["min_spacing"], "min_spacing", err, at_least=0.0)
    max_sp = _number(get["max_spacing"], "max_spacing", err, above=0.0)
    if min_sp >= max_sp:
        raise err("min_spacing", f"must be < max_spacing ({min_sp} >= {max_sp})")
    norm = get["spacing_norm"]
    if norm not in SPACING_NORMS:
        raise err("spacing_norm", f"must be one of {', '.join(SPACING_NORMS)}, got {norm!r}")
    return {"min_spacing": min_sp, "max_spacing": max_sp, "spacing_norm": norm}


def _weight_bounds(get: dict[str, Any], err: Any) -> dict[str, Any]:
    """Bounds on every edge weight."""
    wmin = _number(get["weight_min"], "weight_min", err, at_least=0.0)
    wmax = _number(get["weight_max"], "weight_max", err)
    if not 0 < wmax <= 1:
        raise err("weight_max", f"must be in (0, 1], got {wmax}")
    if wmin > wmax:
        raise err("weight_min", f"must be <= weight_max ({wmin} > {wmax})")
    return {"weight_min": wmin, "weight_max": wmax}


def _check_combination(v: dict[str, Any], err: Any) -> None:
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


def _integer(v: Any, key: str, err: Any, *, minimum: int) -> int:
    if isinstance(v, bool) or not isinstance(v, int):
        raise err(key, f"must be an integer, got {type(v).__name__} {v!r}")
    if v < minimum:
        raise err(key, f"must be >= {minimum}, got {v}")
    return v


def _number(
    v: Any,
    key: str,
    err: Any,
    *,
    above: float | None = None,
    at_least: float | None = None,
    within: tuple[float, float] | None = None,
) -> float:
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
        out.append(tuple(_number(c, key, err) for c in p))
    return tuple(out)


def _topology(v: Any, err: Any, m: int) -> str | tuple[tuple[int, ...], ...]:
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
