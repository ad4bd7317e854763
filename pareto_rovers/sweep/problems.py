"""A sweep's problems: scenario files, pymoo test problems and imported ones, and grids.

A sweep file's ``scenarios`` entry names a scenario file (relative to the sweep file),
``pymoo:NAME`` (pymoo's ``get_problem``) or ``package.module:attr`` (a pymoo ``Problem``, or a
class built without arguments); every one must have two objectives. A ``[grid]`` table
expands each rover scenario into one per combination of its values. A task carries its
problem as text (``TaskSpec.ref``) and :func:`build_problem` makes it again in the process
that runs it.
"""

from __future__ import annotations

import importlib
import itertools
import tomllib
from pathlib import Path
from typing import Any, Protocol

from ..errors import InputError
from ..model.scenario import Scenario, load_scenario, parse_scenario

__all__ = ["resolve", "expand_grid", "import_problem", "build_problem"]


class _ProblemTask(Protocol):
    """What :func:`build_problem` reads of a task: its id, kind and problem text."""

    task_id: str
    kind: str
    ref: str


def resolve(ref: str, spec_path: Path) -> tuple[str, str, Any]:
    """One ``scenarios`` entry of the sweep file ``spec_path``, resolved and checked.

    Parameters
    ----------
    ref : str
        A scenario path (relative to the sweep file), ``pymoo:NAME`` or ``module:attr``.
    spec_path : pathlib.Path
        The sweep file.

    Returns
    -------
    (kind, label, obj)
        ``("rover", name, Scenario)``, ``("pymoo", name, name)`` or ``("import", label, ref)``.

    Raises
    ------
    InputError
        A missing file, an unknown or unimportable problem, or not two objectives.
    """
    src, key = str(spec_path), "sweep.scenarios"
    if ref.startswith("pymoo:"):
        name = ref.split(":", 1)[1]
        problem = _pymoo_problem(name, src, key)
        _check_two_objectives(problem, ref, src, key)
        return "pymoo", name, name
    if ":" in ref and not ref.endswith(".toml"):
        problem = import_problem(ref, src, key)
        return "import", ref.split(":", 1)[1].lower(), ref
    scenario_path = (spec_path.parent / ref).resolve()
    if not scenario_path.exists():
        raise InputError(src, key, f"scenario file {ref!r} not found (looked in {scenario_path})")
    scenario = load_scenario(scenario_path)
    return "rover", scenario.name, scenario


def _pymoo_problem(name: str, src: str = "<task>", key: str = "scenario"):
    from pymoo.problems import get_problem

    try:
        return get_problem(name)
    except Exception as e:  # pymoo raises a bare Exception for unknown names
        raise InputError(src, key, f"unknown pymoo problem {name!r} ({e})") from None


def import_problem(ref: str, src: str = "<task>", key: str = "scenario"):
    """Resolve ``package.module:attr`` to a pymoo Problem (a class is instantiated)."""
    from pymoo.core.problem import Problem

    module_name, _, attr = ref.partition(":")
    try:
        obj = getattr(importlib.import_module(module_name), attr)
    except (ImportError, AttributeError) as e:
        raise InputError(src, key, f"cannot import {ref!r} ({e})") from None
    if isinstance(obj, type):
        try:
            obj = obj()
        except Exception as e:
            raise InputError(src, key, f"cannot instantiate {ref!r} ({e})") from None
    if not isinstance(obj, Problem):
        raise InputError(src, key, f"{ref!r} is not a pymoo Problem")
    _check_two_objectives(obj, ref, src, key)
    return obj


def _check_two_objectives(problem, ref: str, src: str, key: str) -> None:
    if problem.n_obj != 2:
        raise InputError(src, key, f"{ref!r} has {problem.n_obj} objectives; need 2")


def expand_grid(problems: list[tuple[str, str, Any]], grid: dict[str, list], src: str) -> list:
    """Every rover problem once per combination of the ``[grid]`` values (others as they are).

    Each combination's scenario is named ``<name>-<key>-<value>...`` unless the grid sets
    ``name``; a value the scenario refuses raises ``InputError`` at ``grid.<key>``.
    """
    if not grid:
        return problems
    keys = list(grid)
    out = []
    for kind, label, obj in problems:
        if kind != "rover":
            out.append((kind, label, obj))  # grids override scenario keys only
            continue
        for combo in itertools.product(*(grid[k] for k in keys)):
            suffix = "-".join(f"{k}-{_label_value(v)}" for k, v in zip(keys, combo, strict=True))
            changes = dict(zip(keys, combo, strict=True))
            changes.setdefault("name", f"{obj.name}-{suffix}")
            try:
                out.append(("rover", changes["name"], obj.replace(**changes)))
            except InputError as e:
                raise InputError(
                    src, f"grid.{e.key}", f"{e.reason} (scenario {obj.name})"
                ) from None
    return out


def _label_value(v: Any) -> str:
    text = repr(v) if isinstance(v, float) else str(v)
    return "".join(c if c.isalnum() or c in "._-" else "_" for c in text)


def build_problem(task: _ProblemTask) -> Scenario | Any:
    """The Scenario or pymoo Problem a task runs on.

    Parameters
    ----------
    task : TaskSpec
        The :class:`~pareto_rovers.sweep.spec.TaskSpec` (its ``task_id``, ``kind`` and
        ``ref`` are read).
    """
    if task.kind == "rover":
        return parse_scenario(tomllib.loads(task.ref), source=task.task_id)
    if task.kind == "pymoo":
        return _pymoo_problem(task.ref)
    return import_problem(task.ref)
