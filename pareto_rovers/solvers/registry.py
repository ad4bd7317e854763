"""Every method the toolkit runs, in one table: its options, how it runs, what it needs.

A :class:`Method` holds all the solvers know of a method: the class of its options, the
function that computes its front, which other methods' option tables fill its stage options,
and whether a sweep hands it those methods' stored fronts. The sweep, the runner, the
choice rules, the command line and the documentation read :data:`METHODS`; nothing else
switches on a method's name. How figures draw a method (its label, colour and marker) is
the plots' own table, keyed by the same names
(:data:`~pareto_rovers.plots.style.METHOD_STYLES`). Adding a method is one module with its
front function, one entry here and one style there.
"""

from __future__ import annotations

import dataclasses
import functools
import importlib.util
from collections.abc import Callable, Mapping
from typing import Any

from ..front import Front
from .constants import DEFAULT_METHODS, METHOD_NAMES
from .epsilon import epsilon_constraint_front
from .evolutionary import evolve_front
from .fixed_weights import check_fixed_weights, fixed_weights_front
from .hybrid import hybrid_front
from .options import (
    EpsilonOptions,
    EvolutionaryOptions,
    FixedWeightsOptions,
    HybridOptions,
    MethodOptions,
    PayoffOptions,
    WeightedSumOptions,
)
from .weighted_sum import weighted_sum_front

__all__ = ["Method", "METHODS", "METHOD_NAMES", "DEFAULT_METHODS", "method"]


@dataclasses.dataclass(frozen=True)
class Method:
    """One method: what it takes, how it runs, what it needs.

    Attributes
    ----------
    name : str
        The name a sweep file and ``--methods`` use.
    summary : str
        One line: what it does.
    options : type of MethodOptions
        Its options (their declaration is the only place of their defaults).
    front : callable
        ``front(target, *, seed, **kwargs, **options) -> Front``.
    stages : mapping of str to str
        Stage options: option field -> the method whose ``[methods.<name>]`` table fills it.
    reuses_stages : bool
        A sweep hands it the stored fronts of its stage methods (same scenario, seed,
        options and payoff table) instead of letting it compute them.
    payoff : bool
        It computes a payoff table (a sweep's ``[payoff]`` settings apply).
    scalarized : bool
        Each of its points minimizes the weighted sum at some ``a1`` on its run's payoff
        normalization: the ``a1`` choice rule (:mod:`pareto_rovers.analysis.selection`)
        picks among its points.
    rovers_only : bool
        It runs on rover scenarios only.
    robust : bool
        It optimizes a scenario's ``[robust]`` table (the quantile objectives); a method
        without it refuses a robust scenario.
    cost : int
        Rough rank of its cost: a sweep starts the costliest tasks first.
    extra : str or None
        The pip extra it needs beyond the default install.
    requires : tuple of str
        Modules that extra brings: a sweep that names the method without them is refused
        before anything runs (:meth:`missing`).
    check : callable or None
        ``check(problem, options)`` before any task runs: raises
        :class:`~pareto_rovers.solvers.options.OptionError` naming the option that cannot
        run on the problem.
    """

    name: str
    summary: str
    options: type[MethodOptions]
    front: Callable[..., Front]
    stages: Mapping[str, str] = dataclasses.field(default_factory=dict)
    reuses_stages: bool = False
    payoff: bool = False
    scalarized: bool = False
    rovers_only: bool = False
    robust: bool = False
    cost: int = 0
    extra: str | None = None
    requires: tuple[str, ...] = ()
    check: Callable[[Any, MethodOptions], None] | None = None

    def missing(self) -> str | None:
        """Why the method cannot run here (a module of its extra is missing), or ``None``."""
        absent = [m for m in self.requires if importlib.util.find_spec(m) is None]
        if not absent:
            return None
        return f'needs {", ".join(absent)}: pip install "pareto-rovers[{self.extra}]"'

    def run(
        self,
        target: Any,
        options: MethodOptions,
        *,
        seed: int,
        payoff: PayoffOptions | None = None,
        stages: tuple[Front, ...] | None = None,
    ) -> Front:
        """Compute the front with resolved ``options``.

        ``payoff`` holds the payoff table's settings (methods that compute one); ``stages``
        the stored fronts of its stage methods, in the order of :attr:`stages` (methods that
        reuse them; ``None``: it computes them).
        """
        kwargs: dict[str, Any] = {"seed": seed}
        if self.payoff:
            kwargs["payoff_starts"] = (payoff or PayoffOptions()).starts
        if self.reuses_stages:
            kwargs["stages"] = stages
        return self.front(target, **kwargs, **options.to_dict())


def _evolutionary(name: str, summary: str, **kw) -> Method:
    return Method(
        name=name,
        summary=summary,
        options=EvolutionaryOptions,
        front=functools.partial(evolve_front, algorithm=name),
        robust=True,
        **kw,
    )


_ENTRIES = (
    Method(
        name="weighted-sum",
        summary="the paper's method: one weighted sum per weight a1, multistart SLSQP",
        options=WeightedSumOptions,
        front=weighted_sum_front,
        payoff=True,
        scalarized=True,
        cost=1,
    ),
    Method(
        name="epsilon-constraint",
        summary="the best f2 with f1 bounded, bounds over the payoff range, multistart SLSQP",
        options=EpsilonOptions,
        front=epsilon_constraint_front,
        payoff=True,
        cost=2,
    ),
    _evolutionary("nsga2", "pymoo's NSGA-II with the rover repair and path crossover"),
    Method(
        name="hybrid",
        summary="both SLSQP fronts, then one adaptive loop of SLSQP solves and NSGA-II",
        options=HybridOptions,
        front=hybrid_front,
        stages={"weighted_sum": "weighted-sum", "epsilon": "epsilon-constraint"},
        reuses_stages=True,
        payoff=True,
        robust=True,
        cost=3,
    ),
    _evolutionary("nsga3", "pymoo's NSGA-III"),
    _evolutionary("moead", "pymoo's MOEA/D (constraints as a penalty)"),
    _evolutionary("smsemoa", "pymoo's SMS-EMOA"),
    _evolutionary("agemoea2", "pymoo's AGE-MOEA2", extra="agemoea2", requires=("numba",)),
    Method(
        name="fixed-weights",
        summary="the hybrid on the leader's path alone, the weights held at a rule's matrix",
        options=FixedWeightsOptions,
        front=fixed_weights_front,
        stages={"hybrid": "hybrid"},
        payoff=True,
        rovers_only=True,
        robust=True,
        check=check_fixed_weights,
    ),
)

#: Every method, by name, in help order.
METHODS: dict[str, Method] = {m.name: m for m in _ENTRIES}


def method(name: str) -> Method:
    """The registry entry of ``name``.

    Raises
    ------
    KeyError
        An unknown name (the message lists the known ones).
    """
    try:
        return METHODS[name]
    except KeyError:
        raise KeyError(f"unknown method {name!r} (choose from {', '.join(METHODS)})") from None
