"""Method options: one declaration per method, its defaults and its checks.

Each method's options are a frozen dataclass; its fields are the only options the method
takes, their defaults the only defaults, and their checks run whenever one is built. The
solvers build theirs from keyword arguments, the sweep validates a spec's
``[methods.<name>]`` tables against the same classes, and a sweep's stage reuse compares
resolved options, so a stored stage and a recomputed one cannot differ (like scipy's
per-method option tables, which reject anything else). The documentation's option tables
are generated from these declarations (:func:`option_rows`).

A :class:`Budget`, the value of every method's ``budget`` option, is declared here too. The
module needs the standard library only, so that the command line reads its defaults without
loading the solvers.
"""

from __future__ import annotations

import dataclasses
import math
import re
from collections.abc import Callable, Mapping
from typing import Any, TypeVar

from .constants import SCALARIZATIONS

__all__ = [
    "Budget",
    "check_budget",
    "OptionError",
    "OptionTable",
    "MethodOptions",
    "PayoffOptions",
    "WeightedSumOptions",
    "EpsilonOptions",
    "EvolutionaryOptions",
    "HybridOptions",
    "FixedWeightsOptions",
    "FIXED_WEIGHT_RULES",
    "SolveOptions",
    "SOLVE_DEFAULTS",
    "option_rows",
]

Check = Callable[[Any], "str | None"]
OptionsT = TypeVar("OptionsT", bound="OptionTable")

_UNITS = {"s": 1.0, "sec": 1.0, "min": 60.0, "m": 60.0, "h": 3600.0}
_TIME = re.compile(r"^\s*(\d+(?:\.\d*)?|\.\d+)\s*(s|sec|min|m|h)\s*$")


@dataclasses.dataclass(frozen=True)
class Budget:
    """Seconds of wall time or a number of evaluations (exactly one of them).

    Attributes
    ----------
    seconds : float or None
        Wall time.
    evaluations : int or None
        Designs simulated.
    """

    seconds: float | None = None
    evaluations: int | None = None

    @classmethod
    def parse(cls, value: Any) -> Budget | None:
        """A budget from an option value: ``"90s"``, ``"2min"``, ``"1.5h"``, ``200000``.

        ``None`` stays ``None`` (no budget).

        Raises
        ------
        ValueError
            Anything else (the message says what is accepted).
        """
        if value is None or isinstance(value, Budget):
            return value
        if isinstance(value, int) and not isinstance(value, bool):
            if value < 1:
                raise ValueError(f"must be at least 1 evaluation, got {value}")
            return cls(evaluations=int(value))
        if isinstance(value, str):
            m = _TIME.match(value)
            if m:
                seconds = float(m.group(1)) * _UNITS[m.group(2)]
                if seconds > 0 and math.isfinite(seconds):
                    return cls(seconds=seconds)
        raise ValueError(
            'must be seconds ("90s", "2min", "1.5h") or a number of evaluations '
            f"(an integer), got {value!r}"
        )

    @property
    def unit(self) -> str:
        """``"seconds"`` or ``"evaluations"``."""
        return "seconds" if self.seconds is not None else "evaluations"

    @property
    def amount(self) -> float:
        """The budget in its unit."""
        return float(self.seconds if self.seconds is not None else self.evaluations)

    def canonical(self) -> str | int:
        """The option value that means this budget: ``"90s"`` or ``200000``."""
        if self.seconds is not None:
            return f"{self.seconds:g}s"
        return int(self.evaluations)

    def __str__(self) -> str:
        if self.seconds is not None:
            return f"{self.seconds:g} s"
        return f"{self.evaluations} evaluations"


def check_budget(value: Any) -> str | None:
    """Why ``value`` is not a budget option (``None``: it is one, or no budget)."""
    try:
        Budget.parse(value)
    except ValueError as e:
        return str(e)
    return None


class OptionError(ValueError):
    """An unknown option or a bad value; ``option`` names it (dotted for nested options)."""

    def __init__(self, option: str, reason: str) -> None:
        self.option = option
        self.reason = reason
        super().__init__(f"{option} {reason}")


def _int_at_least(lo: int) -> Check:
    def check(v: Any) -> str | None:
        if isinstance(v, bool) or not isinstance(v, int):
            return f"must be an integer, got {type(v).__name__} {v!r}"
        return None if v >= lo else f"must be >= {lo}, got {v}"

    return check


def _one_of(choices: tuple[str, ...]) -> Check:
    def check(v: Any) -> str | None:
        return None if v in choices else f"must be one of {', '.join(choices)}, got {v!r}"

    return check


def _option(default: Any, check: Check, doc: str, normalize=None) -> Any:
    meta = {"check": check, "doc": doc}
    if normalize is not None:
        meta["normalize"] = normalize
    return dataclasses.field(default=default, metadata=meta)


def _canonical_budget(v: Any) -> Any:
    budget = Budget.parse(v)
    return None if budget is None else budget.canonical()


@dataclasses.dataclass(frozen=True)
class OptionTable:
    """Base of every option table: checked on construction, built from mappings."""

    def __post_init__(self) -> None:
        for f in dataclasses.fields(self):
            value = getattr(self, f.name)
            check = f.metadata.get("check")
            if check is None:  # a stage's options: resolve a mapping by the stage's class
                object.__setattr__(self, f.name, _stage_class(f).from_mapping(value))
                continue
            why = check(value)
            if why:
                raise OptionError(f.name, why)
            if "normalize" in f.metadata:
                object.__setattr__(self, f.name, f.metadata["normalize"](value))

    @classmethod
    def names(cls, *, nested: bool = True) -> tuple[str, ...]:
        """Option names, in declaration order (``nested=False``: without stage options)."""
        return tuple(f.name for f in _fields(cls) if nested or "check" in f.metadata)

    @classmethod
    def from_mapping(
        cls: type[OptionsT], options: Mapping[str, Any] | OptionsT | None = None
    ) -> OptionsT:
        """Resolve options given as a mapping (or already resolved): defaults filled in.

        Raises
        ------
        OptionError
            An unknown option or a bad value (nested ones named ``stage.option``).
        """
        if isinstance(options, cls):
            return options
        options = dict(options or {})
        allowed = cls.names()
        for name in options:
            if name not in allowed:
                raise OptionError(name, f"unknown option (allowed: {', '.join(allowed)})")
        kwargs = {}
        for f in dataclasses.fields(cls):
            if f.name not in options:
                continue
            value = options[f.name]
            if "check" not in f.metadata:  # a stage's options, resolved by its own class
                try:
                    value = _stage_class(f).from_mapping(value)
                except OptionError as e:
                    raise OptionError(f"{f.name}.{e.option}", e.reason) from None
            kwargs[f.name] = value
        return cls(**kwargs)

    def to_dict(self) -> dict[str, Any]:
        """Plain JSON-ready values (stage options as nested dicts)."""
        return dataclasses.asdict(self)


def _fields(cls: type[OptionTable]) -> list[dataclasses.Field]:
    """A table's fields, its own first and then those it inherits (``budget`` last)."""
    fields = dataclasses.fields(cls)
    owner = {f.name: next(k for k, c in enumerate(cls.__mro__) if f.name in vars(c).get(
        "__annotations__", {})) for f in fields}  # fmt: skip
    return sorted(fields, key=lambda f: owner[f.name])


def _stage_class(f: dataclasses.Field) -> type[OptionTable]:
    """The options class of a stage field (its default factory)."""
    return f.default_factory  # type: ignore[return-value]


@dataclasses.dataclass(frozen=True, kw_only=True)
class MethodOptions(OptionTable):
    """Base of every method's options: the budget every method takes.

    Attributes
    ----------
    budget : str, int or None
        Seconds (``"90s"``, ``"2min"``) or evaluations (an integer) the run may spend
        (:mod:`pareto_rovers.solvers.budget`); ``None``: the run goes as its other options
        say.
    """

    budget: Any = _option(
        None,
        check_budget,
        'seconds ("90s", "2min") or evaluations (an integer) the run may spend',
        normalize=_canonical_budget,
    )

    @property
    def spend(self) -> Budget | None:
        """The budget, parsed."""
        return Budget.parse(self.budget)


@dataclasses.dataclass(frozen=True)
class PayoffOptions(OptionTable):
    """The payoff table every SLSQP-based method starts from (a sweep's ``[payoff]`` table).

    The payoff table optimizes each objective alone; it fixes a front's two ends, the
    weighted sum's normalization and the range of the epsilon bounds. A sweep computes it
    with the same settings for every method of a scenario and seed, so a hybrid and the
    SLSQP fronts it starts from share it.

    Attributes
    ----------
    starts : int
        SLSQP starts per objective.
    """

    starts: int = _option(8, _int_at_least(1), "SLSQP starts per objective optimized alone")


@dataclasses.dataclass(frozen=True)
class WeightedSumOptions(MethodOptions):
    """``weighted-sum``: one weighted sum per ``a1`` in ``linspace(0, 1, n_weights)``.

    Attributes
    ----------
    budget : str, int or None
        Seconds or evaluations the run may spend (:class:`MethodOptions`).
    n_weights : int
        Number of weights.
    starts : int
        SLSQP starts per weight.
    """

    n_weights: int = _option(21, _int_at_least(2), "weights a1 spread evenly over [0, 1]")
    starts: int = _option(4, _int_at_least(1), "SLSQP starts per weight")


@dataclasses.dataclass(frozen=True)
class EpsilonOptions(MethodOptions):
    """``epsilon-constraint``: the best f2 with f1 bounded, ``n_points`` bounds.

    Attributes
    ----------
    budget : str, int or None
        Seconds or evaluations the run may spend (:class:`MethodOptions`).
    n_points : int
        Number of bounds.
    starts : int
        SLSQP starts per bound.
    """

    n_points: int = _option(21, _int_at_least(2), "bounds on f1 spread over its payoff range")
    starts: int = _option(4, _int_at_least(1), "SLSQP starts per bound")


@dataclasses.dataclass(frozen=True)
class EvolutionaryOptions(MethodOptions):
    """Every pymoo algorithm ``evolve_front`` runs (NSGA-II and the others of the registry).

    Attributes
    ----------
    budget : str, int or None
        Seconds or evaluations the run may spend (:class:`MethodOptions`).
    pop_size : int
        Population size.
    n_gen : int
        Generations (without a budget; with one, the run goes until it is spent).
    """

    pop_size: int = _option(100, _int_at_least(4), "population size")
    n_gen: int = _option(200, _int_at_least(1), "generations (without a budget)")


@dataclasses.dataclass(frozen=True)
class HybridOptions(MethodOptions):
    """``hybrid``: the SLSQP fronts, then one search loop over SLSQP solves and NSGA-II.

    Attributes
    ----------
    budget : str, int or None
        Seconds or evaluations the run may spend (:class:`MethodOptions`); with one, the
        loop alone runs until it is spent (:mod:`~pareto_rovers.solvers.hybrid`).
    pop_size : int
        Population of its main NSGA-II population (the side ones hold half).
    evaluations : int
        Without a budget: the loop's evaluations after the SLSQP fronts.
    weighted_sum : WeightedSumOptions
        Options of its weighted-sum stage (a sweep passes its ``[methods.weighted-sum]``).
    epsilon : EpsilonOptions
        Options of its epsilon-constraint stage (a sweep passes its
        ``[methods.epsilon-constraint]``).
    """

    pop_size: int = _option(200, _int_at_least(4), "population of its main NSGA-II population")
    evaluations: int = _option(
        115_000, _int_at_least(1), "without a budget: the loop's evaluations after the SLSQP fronts"
    )
    weighted_sum: WeightedSumOptions = dataclasses.field(default_factory=WeightedSumOptions)
    epsilon: EpsilonOptions = dataclasses.field(default_factory=EpsilonOptions)


#: Named rules of the ``fixed-weights`` method (see ``solvers.fixed_weights``).
FIXED_WEIGHT_RULES = ("metropolis", "uniform", "paper")


def _weights_rule(v: Any) -> str | None:
    if isinstance(v, str):
        return (
            None
            if v in FIXED_WEIGHT_RULES
            else (f"must be one of {', '.join(FIXED_WEIGHT_RULES)} or a matrix, got {v!r}")
        )
    ok = (
        isinstance(v, list | tuple)
        and v
        and all(
            isinstance(r, list | tuple)
            and r
            and all(isinstance(x, int | float) and not isinstance(x, bool) for x in r)
            for r in v
        )
    )
    return None if ok else f"must be one of {', '.join(FIXED_WEIGHT_RULES)} or a matrix of numbers"


@dataclasses.dataclass(frozen=True)
class FixedWeightsOptions(MethodOptions):
    """``fixed-weights``: the hybrid on the leader's path alone, the weights held fixed.

    Attributes
    ----------
    budget : str, int or None
        Seconds or evaluations the run may spend (:class:`MethodOptions`).
    weights : str or list of list of float
        ``"metropolis"``, ``"uniform"``, ``"paper"`` or an ``(m-1) x m`` matrix.
    hybrid : HybridOptions
        The hybrid it runs (a sweep passes its ``[methods.hybrid]``, so that both spend the
        same budget).
    """

    weights: Any = _option(
        "metropolis", _weights_rule, '"metropolis", "uniform", "paper" or an (m-1) x m matrix'
    )
    hybrid: HybridOptions = dataclasses.field(default_factory=HybridOptions)


@dataclasses.dataclass(frozen=True)
class SolveOptions(MethodOptions):
    """One weighted-sum solve (``solve_weighted_sum``, ``pareto-rovers solve``).

    Attributes
    ----------
    budget : str, int or None
        Seconds or evaluations the run may spend (:class:`MethodOptions`).
    starts : int
        SLSQP starts (and starts per objective of its payoff table).
    scalarization : {"normalized", "paper"}
        See :mod:`pareto_rovers.solvers.scalarize`; ``"paper"`` reproduces the paper's.
    """

    starts: int = _option(8, _int_at_least(1), "SLSQP starts")
    scalarization: str = _option(
        "normalized", _one_of(SCALARIZATIONS), "normalized, or the paper's"
    )


#: The defaults of a single solve: the signatures and the CLI read them here.
SOLVE_DEFAULTS = SolveOptions()


def option_rows(cls: type[OptionTable]) -> list[tuple[str, Any, str]]:
    """``(name, default, meaning)`` of every option a user sets, stage options left out.

    The documentation's option tables are made from these rows, so a default is written in
    one place only.

    Parameters
    ----------
    cls : type of MethodOptions
        An options class.

    Returns
    -------
    list of (str, object, str)
        In declaration order.
    """
    return [(f.name, f.default, f.metadata["doc"]) for f in _fields(cls) if "check" in f.metadata]
