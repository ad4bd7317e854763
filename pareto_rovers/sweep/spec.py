"""Sweep specifications: from a sweep or scenario file to a validated list of tasks.

A sweep file::

    [sweep]
    scenarios = ["sim1.toml", "pymoo:zdt1"]   # paths relative to this file, or problems
    methods = ["weighted-sum", "epsilon-constraint", "nsga2", "hybrid"]
    seeds = [0, 1, 2]

    [grid]                      # optional: every combination overrides the scenarios' keys
    min_spacing = [0.1, 0.2]

    [methods.nsga2]             # options per method, validated
    pop_size = 100

    [payoff]                    # optional: the payoff table of every SLSQP-based method
    starts = 8

    [stress]                    # optional: what `pareto-rovers stress` perturbs by default
    heading_noise = 0.02
    trials = 1000

A scenario file is a one-scenario sweep whose methods and seeds come from the command line.
Everything is checked here, before any task runs; problems raise ``InputError``.
"""

from __future__ import annotations

import dataclasses
import itertools
from collections.abc import Mapping, Sequence
from pathlib import Path
from typing import Any

from ..errors import InputError
from ..model.scenario import SCENARIO_KEYS, parse_scenario, read_toml
from ..senses import Senses
from ..solvers.options import MethodOptions, OptionError, PayoffOptions
from ..solvers.registry import DEFAULT_METHODS, METHOD_NAMES, METHODS
from ..solvers.rover_search import RoverSearchModel
from ..solvers.search import PymooSearchModel
from ..solvers.streams import MAX_SEED
from ..storage import to_jsonable
from .problems import expand_grid, resolve

__all__ = [
    "TaskSpec",
    "SweepSpec",
    "load_spec",
    "validate_options",
    "stage_tables",
    "stage_tasks",
]

#: The tables a sweep file may hold.
SWEEP_TABLES = ("sweep", "grid", "methods", "payoff", "stress")


def validate_options(method: str, options: Mapping[str, Any], source: str) -> dict[str, Any]:
    """Check one method's ``[methods.<name>]`` table; return it as a plain dict.

    The checks are the method's own (:mod:`pareto_rovers.solvers.options`); a hybrid's
    stage options come from the stage methods' tables, not from its own.

    Raises
    ------
    InputError
        Unknown method, unknown option, or bad value.
    """
    key = f"methods.{method}"
    if method not in METHODS:
        raise InputError(source, key, f"unknown method (choose from {', '.join(METHOD_NAMES)})")
    return _validate_table(METHODS[method].options, options, source, key)


def _validate_table(
    cls: type[MethodOptions], options: Any, source: str, key: str
) -> dict[str, Any]:
    """Check one table against an options class (its stage options are not set here)."""
    if not isinstance(options, Mapping):
        raise InputError(source, key, "must be a table of options")
    allowed = cls.names(nested=False)
    for name in options:
        if name not in allowed:
            why = f"unknown option (allowed: {', '.join(allowed)})"
            raise InputError(source, f"{key}.{name}", why)
    try:
        cls.from_mapping(options)
    except OptionError as e:
        raise InputError(source, f"{key}.{e.option}", e.reason) from None
    return dict(options)


@dataclasses.dataclass(frozen=True)
class TaskSpec:
    """One task: a problem, a method with its options, a seed. Picklable, self-contained.

    Attributes
    ----------
    task_id : str
        ``<scenario>__<method>__seed<k>``; names the task's files.
    scenario : str
        Scenario or problem label.
    kind : {"rover", "pymoo", "import"}
        How ``ref`` is resolved.
    ref : str
        The scenario's TOML text (rovers), a pymoo problem name, or ``module:attr``.
    method : str
        A name of :data:`~pareto_rovers.solvers.registry.METHODS`.
    seed : int
        Seed of the run.
    options : dict
        The method's options as the spec gives them (defaults left out).
    stage_options : dict
        Its stage options, from its stage methods' tables (:func:`stage_tables`).
    payoff : dict
        The payoff table's settings as the spec gives them (methods that compute one).
    """

    task_id: str
    scenario: str
    kind: str
    ref: str
    method: str
    seed: int
    options: dict = dataclasses.field(default_factory=dict)
    stage_options: dict = dataclasses.field(default_factory=dict)
    payoff: dict = dataclasses.field(default_factory=dict)

    def to_dict(self) -> dict[str, Any]:
        """JSON-ready form (the spec file and the stored metadata)."""
        return to_jsonable(dataclasses.asdict(self))

    @property
    def senses(self) -> Senses:
        """The senses of the task's objectives (known before it runs)."""
        return (RoverSearchModel if self.kind == "rover" else PymooSearchModel).senses

    def method_options(self) -> MethodOptions:
        """The method's resolved options (defaults filled in, stage options included)."""
        return METHODS[self.method].options.from_mapping({**self.options, **self.stage_options})

    def payoff_options(self) -> PayoffOptions:
        """The payoff table's resolved settings."""
        return PayoffOptions.from_mapping(self.payoff)


@dataclasses.dataclass(frozen=True)
class SweepSpec:
    """A validated sweep: its name, source and tasks in canonical order."""

    name: str
    source: str
    tasks: tuple[TaskSpec, ...]
    #: The file's ``[stress]`` table as given (validated; ``pareto-rovers stress`` reads it).
    stress: dict = dataclasses.field(default_factory=dict)

    def to_dict(self) -> dict[str, Any]:
        """JSON-ready form, written as ``sweep.json`` (its tasks compared on ``--resume``)."""
        return {
            "name": self.name,
            "source": self.source,
            "tasks": [t.to_dict() for t in self.tasks],
            "stress": to_jsonable(self.stress),
        }


def load_spec(
    path: str | Path,
    *,
    methods: Sequence[str] | None = None,
    seeds: Sequence[int] | None = None,
    budget: str | int | None = None,
) -> SweepSpec:
    """Read a sweep file or a scenario file and expand it into tasks.

    Parameters
    ----------
    path : str or pathlib.Path
        A TOML file with a ``[sweep]`` table, or a scenario file.
    methods, seeds : sequence, optional
        Override the file's lists (for a scenario file they are the only source; defaults:
        :data:`DEFAULT_METHODS` and ``[0]``).
    budget : str or int, optional
        Every method's ``budget`` (``"30s"``, or evaluations), over the file's.

    Raises
    ------
    InputError
        Anything wrong, naming the file and the key.
    """
    path = Path(path)
    src = str(path)
    data = read_toml(path)
    if "sweep" not in data:
        scenario = parse_scenario(data, source=src)
        problems = [("rover", scenario.name, scenario)]
        grid: dict[str, list] = {}
        method_opts: dict[str, dict] = {}
        payoff: dict[str, Any] = {}
        file_methods, file_seeds, name = None, None, scenario.name
    else:
        problems, grid, method_opts, file_methods, file_seeds = _parse_sweep(data, path)
        payoff = _validate_table(PayoffOptions, data.get("payoff", {}), src, "payoff")
        name = path.stem
    use_methods = list(methods) if methods is not None else (file_methods or DEFAULT_METHODS)
    use_seeds = list(seeds) if seeds is not None else (file_seeds or [0])
    if budget is not None:
        method_opts = {m: {**method_opts.get(m, {}), "budget": budget} for m in METHODS}
    problems = expand_grid(problems, grid, src)
    stress = _stress_table(data, problems, src)
    labels = [label for _, label, _ in problems]
    dup = {x for x in labels if labels.count(x) > 1}
    if dup:
        raise InputError(src, "sweep.scenarios", f"two problems share the name {sorted(dup)[0]!r}")
    tasks = []
    for kind, label, obj in problems:
        for method in use_methods:
            _check_method(method, kind, label, obj, method_opts, src)
        ref = obj.to_toml() if kind == "rover" else obj
        for method, seed in itertools.product(use_methods, use_seeds):
            tasks.append(
                TaskSpec(
                    task_id=f"{label}__{method}__seed{seed}",
                    scenario=label,
                    kind=kind,
                    ref=ref,
                    method=method,
                    seed=int(seed),
                    options=dict(method_opts.get(method, {})),
                    stage_options=stage_tables(method, method_opts),
                    payoff=dict(payoff) if METHODS[method].payoff else {},
                )
            )
    return SweepSpec(name=name, source=src, tasks=tuple(tasks), stress=stress)


def _stress_table(data: dict, problems, src: str) -> dict[str, Any]:
    """The ``[stress]`` table, checked (rover scenarios only)."""
    from ..model.perturbation import PerturbationError
    from ..model.trial_settings import StressSettings

    if "stress" not in data:
        return {}
    table = data["stress"]
    if not isinstance(table, dict):
        raise InputError(src, "stress", "must be a table")
    generic = [label for kind, label, _ in problems if kind != "rover"]
    if generic:
        raise InputError(src, "stress", f"needs rover scenarios; {generic[0]} is a generic problem")
    try:
        StressSettings.from_mapping(table)
    except PerturbationError as e:
        raise InputError(src, f"stress.{e.key}", e.why) from None
    for _, label, scenario in problems:
        try:
            StressSettings.from_mapping(table).perturbation.check(scenario)
        except PerturbationError as e:
            raise InputError(src, f"stress.{e.key}", f"{e.why} ({label})") from None
    return dict(table)


def stage_tables(method: str, tables: Mapping[str, Mapping[str, Any]]) -> dict[str, Any]:
    """A method's stage options from the sweep's ``[methods.<name>]`` tables.

    Each stage field takes its stage method's table, with that method's own stage options
    inside it (the fixed-weights method's hybrid takes the hybrid's table and the hybrid's
    stages).

    Parameters
    ----------
    method : str
        A registered method.
    tables : mapping
        The sweep's method tables, by method name.

    Returns
    -------
    dict
        Stage field -> options (as given, defaults left out); empty without stages.
    """
    return {
        field: {**tables.get(stage, {}), **stage_tables(stage, tables)}
        for field, stage in METHODS[method].stages.items()
    }


def stage_tasks(tasks: Sequence[TaskSpec], task: TaskSpec) -> tuple[TaskSpec, ...] | None:
    """The tasks whose stored fronts ``task`` starts from, or ``None``.

    The one rule of stage reuse: a method that reuses its stages (the hybrid) starts from,
    for each of its stages, the first task of the same scenario, seed and stage method whose
    resolved options are that stage's options and whose payoff settings are its own; when
    any stage has no such task it computes its stages itself (``None``).

    Parameters
    ----------
    tasks : sequence of TaskSpec
        The sweep's tasks, in sweep order.
    task : TaskSpec
        The task whose stages are looked for.

    Returns
    -------
    tuple of TaskSpec or None
        One task per stage, in the order of the method's stages.
    """
    entry = METHODS[task.method]
    if not entry.reuses_stages:
        return None
    opts, payoff = task.method_options(), task.payoff_options()
    if opts.budget is not None:
        return None
    found = []
    for field, stage in entry.stages.items():
        want = getattr(opts, field)
        match = [
            t
            for t in tasks
            if (t.scenario, t.seed, t.method) == (task.scenario, task.seed, stage)
            and t.method_options() == want
            and t.payoff_options() == payoff
        ]
        if not match:
            return None
        found.append(match[0])
    return tuple(found)


def _check_method(method: str, kind: str, label: str, obj: Any, tables: dict, src: str) -> None:
    """A method runs on rover scenarios only if its entry says so, and passes its own check."""
    entry = METHODS[method]
    why = entry.missing()
    if why:
        raise InputError(src, "sweep.methods", f"{method} {why}")
    if entry.rovers_only and kind != "rover":
        raise InputError(src, "sweep.methods", f"{method} needs rover scenarios, not {label}")
    if kind == "rover" and obj.robust is not None and not entry.robust:
        able = ", ".join(m.name for m in METHODS.values() if m.robust)
        why = f"{method} solves the nominal mission; {label} has a [robust] table (use: {able})"
        raise InputError(src, "sweep.methods", why)
    if entry.check is None:
        return
    opts = entry.options.from_mapping({**tables.get(method, {}), **stage_tables(method, tables)})
    try:
        entry.check(obj, opts)
    except OptionError as e:
        raise InputError(src, f"methods.{method}.{e.option}", f"{e.reason} ({label})") from None


def _parse_sweep(data: dict, path: Path):
    src = str(path)
    unknown = [k for k in data if k not in SWEEP_TABLES]
    if unknown:
        raise InputError(src, unknown[0], f"unknown table (allowed: {', '.join(SWEEP_TABLES)})")
    sweep = data["sweep"]
    if not isinstance(sweep, dict):
        raise InputError(src, "sweep", "must be a table")
    bad = [k for k in sweep if k not in ("scenarios", "methods", "seeds")]
    if bad:
        raise InputError(src, f"sweep.{bad[0]}", "unknown key (allowed: scenarios, methods, seeds)")
    if "scenarios" not in sweep:
        raise InputError(src, "sweep.scenarios", "required key is missing")
    refs = _nonempty_list(sweep["scenarios"], src, "sweep.scenarios", str)
    methods = None
    if "methods" in sweep:
        methods = _nonempty_list(sweep["methods"], src, "sweep.methods", str)
        for m in methods:
            if m not in METHODS:
                why = f"unknown method {m!r} (choose from {', '.join(METHOD_NAMES)})"
                raise InputError(src, "sweep.methods", why)
    seeds = None
    if "seeds" in sweep:
        seeds = _nonempty_list(sweep["seeds"], src, "sweep.seeds", int)
        if any(isinstance(s, bool) or not 0 <= s < MAX_SEED for s in seeds):
            raise InputError(src, "sweep.seeds", "seeds must be integers >= 0 and < 2**32")
    for key, lst in (("sweep.methods", methods), ("sweep.seeds", seeds), ("sweep.scenarios", refs)):
        if lst is not None and len(set(lst)) != len(lst):
            raise InputError(src, key, "has repeated entries")
    grid = data.get("grid", {})
    if not isinstance(grid, dict):
        raise InputError(src, "grid", "must be a table of key = [values]")
    for key, values in grid.items():
        if key not in SCENARIO_KEYS:
            why = f"unknown scenario key (allowed: {', '.join(SCENARIO_KEYS)})"
            raise InputError(src, f"grid.{key}", why)
        _nonempty_list(values, src, f"grid.{key}", None)
    method_opts = data.get("methods", {})
    if not isinstance(method_opts, dict):
        raise InputError(src, "methods", "must be a table of [methods.<name>] tables")
    method_opts = {m: validate_options(m, o, src) for m, o in method_opts.items()}
    problems = [resolve(ref, path) for ref in refs]
    return problems, grid, method_opts, methods, seeds


def _nonempty_list(v: Any, src: str, key: str, kind) -> list:
    if not isinstance(v, list) or not v:
        raise InputError(src, key, "must be a non-empty list")
    if kind is not None and not all(isinstance(x, kind) for x in v):
        raise InputError(src, key, f"entries must be {kind.__name__}s")
    return v
