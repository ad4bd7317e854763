"""Method options: one declaration per method, its defaults and its checks.

Each method's options are a frozen dataclass; its fields are the only options the method
takes, their defaults the only defaults, and their checks run whenever one is built. The
solvers build theirs from keyword arguments, the sweep validates a spec's
``[methods.<name>]`` tables against the same classes, and the hybrid's stages and a sweep's
stage reuse compare resolved options, so a stored stage and a recomputed one cannot differ
(like scipy's per-method option tables, which reject anything else).
"""

from __future__ import annotations

import dataclasses
from collections.abc import Callable, Mapping
from typing import Any, TypeVar

from .scalarize import SCALARIZATIONS

__all__ = [
    "ALGORITHMS",
    "PAYOFF_STARTS",
    "REACH_STARTS",
    "OptionError",
    "MethodOptions",
    "WeightedSumOptions",
    "EpsilonOptions",
    "EvolutionaryOptions",
    "HybridOptions",
    "FixedWeightsOptions",
    "FIXED_WEIGHT_RULES",
    "SolveOptions",
    "SOLVE_DEFAULTS",
    "METHOD_OPTIONS",
    "METHODS",
]

#: SLSQP starts per payoff objective of the front methods: the payoff table fixes a front's
#: two ends (and the epsilon bounds' range), and 3 starts left Simulation I's largest area
#: anywhere between 10,983 and 14,220 over seeds 0-4 (8 starts: 13,584-14,220; docs/methods.md).
PAYOFF_STARTS = 8

#: f1-alone solves from the epsilon-constraint front's own designs after its bounds: on
#: Simulation II they extend the front's largest area, for about 1 s per front
#: (docs/methods.md, "The area optimum again").
REACH_STARTS = 4

#: The pymoo algorithms ``evolve_front`` runs.
ALGORITHMS = ("nsga2", "nsga3", "moead", "smsemoa", "agemoea2")

Check = Callable[[Any], "str | None"]
OptionsT = TypeVar("OptionsT", bound="MethodOptions")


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


def _option(default: Any, check: Check) -> Any:
    return dataclasses.field(default=default, metadata={"check": check})


@dataclasses.dataclass(frozen=True)
class MethodOptions:
    """Base of every method's options: checked on construction, built from mappings."""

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

    @classmethod
    def names(cls, *, nested: bool = True) -> tuple[str, ...]:
        """Option names, in declaration order (``nested=False``: without stage options)."""
        return tuple(f.name for f in dataclasses.fields(cls) if nested or "check" in f.metadata)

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


def _stage_class(f: dataclasses.Field) -> type[MethodOptions]:
    """The options class of a stage field (its default factory)."""
    return f.default_factory  # type: ignore[return-value]


@dataclasses.dataclass(frozen=True)
class WeightedSumOptions(MethodOptions):
    """``weighted-sum``: a weighted sum per ``a1`` in ``linspace(0, 1, n_weights)``.

    Attributes
    ----------
    n_weights : int
        Number of weights, ``>= 2``.
    starts : int
        SLSQP starts per weight, ``>= 1``.
    scalarization : {"normalized", "paper"}
        See :mod:`pareto_rovers.solvers.scalarize`.
    payoff_starts : int
        SLSQP starts per payoff objective (the front's two ends), ``>= 1``.
    """

    n_weights: int = _option(21, _int_at_least(2))
    starts: int = _option(4, _int_at_least(1))
    scalarization: str = _option("normalized", _one_of(SCALARIZATIONS))
    payoff_starts: int = _option(PAYOFF_STARTS, _int_at_least(1))


@dataclasses.dataclass(frozen=True)
class EpsilonOptions(MethodOptions):
    """``epsilon-constraint``: best f2 with f1 bounded, ``n_points`` bounds.

    Attributes
    ----------
    n_points : int
        Number of bounds, ``>= 2``.
    starts : int
        SLSQP starts per bound, ``>= 1``.
    payoff_starts : int
        SLSQP starts per payoff objective (the range of the bounds), ``>= 1``.
    reach_starts : int
        After the bounds: SLSQP solves of f1 alone, one from each of up to this many of the
        front's designs in the better half of its f1 range, ``>= 0`` (0: none). Each costs
        a whole SLSQP solve: at 16 rovers and more, seconds each (``configs/swarms.toml``
        sets 0).
    """

    n_points: int = _option(21, _int_at_least(2))
    starts: int = _option(4, _int_at_least(1))
    payoff_starts: int = _option(PAYOFF_STARTS, _int_at_least(1))
    reach_starts: int = _option(REACH_STARTS, _int_at_least(0))


@dataclasses.dataclass(frozen=True)
class EvolutionaryOptions(MethodOptions):
    """Every pymoo algorithm of :data:`ALGORITHMS`.

    Attributes
    ----------
    pop_size : int
        Population size, ``>= 4``.
    n_gen : int
        Generations, ``>= 1``.
    """

    pop_size: int = _option(100, _int_at_least(4))
    n_gen: int = _option(200, _int_at_least(1))


@dataclasses.dataclass(frozen=True)
class HybridOptions(MethodOptions):
    """``hybrid``: NSGA-II seeded with the SLSQP fronts, optionally polished (off by default).

    Attributes
    ----------
    pop_size, n_gen : int
        NSGA-II settings (as :class:`EvolutionaryOptions`).
    n_focus : int
        Generations of the focused NSGA-II run on the largest-area end (population
        ``pop_size // 2``), ``>= 0`` (0: none).
    n_push : int
        Generations of the push beyond the largest area found (population
        ``pop_size // 2``), ``>= 0`` (0: none).
    n_polish : int
        NSGA-II points polished by epsilon SLSQP, ``>= 0``. Off by default: on Simulations
        I-II the polished points never improved the front (docs/methods.md), and the same
        time spent on a larger population and more generations does (200 x 400 instead of
        100 x 200 with 20 polishes).
    weighted_sum : WeightedSumOptions
        Options of its weighted-sum stage (a sweep passes its ``[methods.weighted-sum]``).
    epsilon : EpsilonOptions
        Options of its epsilon-constraint stage.
    """

    pop_size: int = _option(200, _int_at_least(4))
    n_gen: int = _option(400, _int_at_least(1))
    n_focus: int = _option(200, _int_at_least(0))
    n_push: int = _option(150, _int_at_least(0))
    n_polish: int = _option(0, _int_at_least(0))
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
class FixedWeightsOptions(HybridOptions):
    """``fixed-weights``: the hybrid on the leader's path alone, the weights held fixed.

    Attributes
    ----------
    pop_size, n_gen, n_focus, n_push, n_polish, weighted_sum, epsilon
        As :class:`HybridOptions`.
    weights : str or list of list of float
        ``"metropolis"``, ``"uniform"``, ``"paper"`` or an ``(m-1) x m`` matrix.
    """

    weights: Any = _option("metropolis", _weights_rule)


@dataclasses.dataclass(frozen=True)
class SolveOptions(MethodOptions):
    """One weighted-sum solve (``solve_weighted_sum``, ``pareto-rovers solve``).

    Attributes
    ----------
    starts : int
        SLSQP starts (and starts per payoff objective), ``>= 1``.
    scalarization : {"normalized", "paper"}
        See :mod:`pareto_rovers.solvers.scalarize`.
    """

    starts: int = _option(8, _int_at_least(1))
    scalarization: str = _option("normalized", _one_of(SCALARIZATIONS))


#: The defaults of a single solve: the signatures and the CLI read them here.
SOLVE_DEFAULTS = SolveOptions()

#: Every method a sweep can run, and the class of its options.
METHOD_OPTIONS: dict[str, type[MethodOptions]] = {
    "weighted-sum": WeightedSumOptions,
    "epsilon-constraint": EpsilonOptions,
    **{name: EvolutionaryOptions for name in ALGORITHMS},
    "hybrid": HybridOptions,
    "fixed-weights": FixedWeightsOptions,
}
#: Method names, in help order.
METHODS = tuple(METHOD_OPTIONS)
