"""The Scenario: one mission's settings, read from TOML and validated before any work.

A scenario file holds the keys of :data:`SCENARIO_KEYS`; every key but ``name``, ``steps``,
``target``, ``min_spacing`` and ``max_spacing`` has a default. Anything wrong raises
:class:`~pareto_rovers.errors.InputError` naming the file, the key and the reason.
"""

from __future__ import annotations

import dataclasses
import math
import tomllib
from collections.abc import Mapping
from functools import cached_property
from pathlib import Path
from typing import Any

import numpy as np

from ..errors import InputError
from .perturbation import PerturbationError
from .scenario_rules import (
    DIAMOND,
    check_combination,
    design_space,
    motion,
    name_rule,
    number,
    robust_rule,
    spacing,
    topology_rule,
    value_map_rule,
    weight_bounds,
)
from .topology import neighbour_matrix, neighbour_slots
from .trial_settings import RobustSettings
from .value_map import ValueMap

__all__ = [
    "SCENARIO_KEYS",
    "REQUIRED_KEYS",
    "OPTIONAL_KEYS",
    "Scenario",
    "load_scenario",
    "parse_scenario",
]

#: Every key a scenario file may hold, in file order, with its default (``None``: required,
#: or, for :data:`OPTIONAL_KEYS`, absent).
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
    "path": "free",
    "period": None,
    "symmetric_weights": False,
    "fixed_weights": None,
    "value_map": None,
    "robust": None,
}
#: Keys that may be absent (their default ``None`` means: not used).
OPTIONAL_KEYS = ("period", "fixed_weights", "value_map", "robust")
REQUIRED_KEYS = tuple(k for k, v in SCENARIO_KEYS.items() if v is None and k not in OPTIONAL_KEYS)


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
    path : {"free", "periodic"}
        ``"periodic"``: the leader's headings are a ``period``-step pattern repeated.
    period : int or None
        The pattern's length (divides ``steps``); ``None`` for a free path.
    symmetric_weights : bool
        ``w_ij = w_ji`` among followers; each pair is one variable, diagonals derived.
    fixed_weights : tuple of tuple of float or None
        An ``(m-1) x m`` weight matrix held fixed (only the leader's path is designed).
    value_map : ValueMap or None
        Cell values for f1 (see :mod:`pareto_rovers.model.value_map`); ``None``: count cells.
    robust : RobustSettings or None
        The perturbed mission the evolutionary methods and the hybrid optimize for (the
        ``[robust]`` table; :class:`~pareto_rovers.model.robust.RobustRoverProblem`);
        ``None``: the nominal mission.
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
    path: str = "free"
    period: int | None = None
    symmetric_weights: bool = False
    fixed_weights: tuple[tuple[float, ...], ...] | None = None
    value_map: ValueMap | None = None
    robust: RobustSettings | None = None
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

    @cached_property
    def slots(self) -> tuple[np.ndarray, np.ndarray]:
        """Read-only :func:`~pareto_rovers.model.topology.neighbour_slots` of the followers.

        ``(D, m-1)`` int64 agent indices and bools, C-contiguous (the compiled kernel's input).
        """
        idx, used = neighbour_slots(self.neighbours, self.n_followers)
        idx = np.ascontiguousarray(idx, dtype=np.int64)
        used = np.ascontiguousarray(used, dtype=np.bool_)
        idx.setflags(write=False)
        used.setflags(write=False)
        return idx, used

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
        """Return the scenario as plain TOML-ready values, keys in file order.

        Optional keys that are not used are left out; a value map is inlined as a table, so
        the dict (and :meth:`to_toml`) describes the scenario without any other file.
        """
        out: dict[str, Any] = {}
        for key in SCENARIO_KEYS:
            v = getattr(self, key)
            if v is None and key in OPTIONAL_KEYS:
                continue
            if key in ("start", "fixed_weights") or (key == "topology" and not isinstance(v, str)):
                v = [list(p) for p in v]
            elif key == "target":
                v = list(v)
            elif key in ("value_map", "robust"):
                v = v.to_table()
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
    if isinstance(v, dict):
        return "{" + ", ".join(f"{k} = {_toml_value(x)}" for k, x in v.items()) + "}"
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
    values = {
        "name": name_rule(get["name"], err),
        **motion(get, "start" in data, err),
        **spacing(get, err),
        **weight_bounds(get, err),
        "cell_size": number(get["cell_size"], "cell_size", err, above=0.0),
        "a1": number(get["a1"], "a1", err, within=(0.0, 1.0)),
    }
    values["topology"] = topology_rule(get["topology"], err, values["n_agents"])
    check_combination(values, err)
    values.update(design_space(get, values, err))
    values["value_map"] = value_map_rule(get["value_map"], values["cell_size"], source, err)
    values["robust"] = robust_rule(get["robust"], err)
    scenario = Scenario(**values, source=source)
    if scenario.robust is not None:
        try:
            scenario.robust.perturbation.check(scenario)
        except PerturbationError as e:
            raise err(f"robust.{e.key}", e.why) from None
    return scenario
