"""Argument types that refuse bad values with a reason (argparse turns them into errors).

Only the standard library and the package's light modules are imported: ``--help`` and a bad
flag are answered without loading numpy, pandas, pymoo or matplotlib.
"""

from __future__ import annotations

import argparse
import math
from collections.abc import Sequence

from ..analysis.rules import Rule
from ..solvers.constants import MAX_SEED
from ..solvers.options import Budget

__all__ = [
    "unit_interval",
    "open_unit_interval",
    "nonnegative_float",
    "positive_float",
    "positive_int",
    "nonnegative_int",
    "seed",
    "seed_list",
    "name_list",
    "rule",
    "budget_arg",
    "add_choice_arguments",
]


def _float(text: str) -> float:
    try:
        v = float(text)
    except ValueError:
        raise argparse.ArgumentTypeError(f"must be a number, got {text!r}") from None
    if not math.isfinite(v):
        raise argparse.ArgumentTypeError(f"must be finite, got {text!r}")
    return v


def _int(text: str) -> int:
    try:
        return int(text)
    except ValueError:
        raise argparse.ArgumentTypeError(f"must be an integer, got {text!r}") from None


def budget_arg(text: str) -> Budget:
    """A budget: seconds (``"90s"``, ``"2min"``) or evaluations (an integer)."""
    value: str | int = text
    if text.strip().isdigit():
        value = int(text)
    try:
        return Budget.parse(value)
    except ValueError as e:
        raise argparse.ArgumentTypeError(str(e)) from None


def unit_interval(text: str) -> float:
    """A finite number in ``[0, 1]``."""
    v = _float(text)
    if not 0.0 <= v <= 1.0:
        raise argparse.ArgumentTypeError(f"must be in [0, 1], got {text}")
    return v


def open_unit_interval(text: str) -> float:
    """A finite number in ``(0, 1)``."""
    v = _float(text)
    if not 0.0 < v < 1.0:
        raise argparse.ArgumentTypeError(f"must be in (0, 1), got {text}")
    return v


def nonnegative_float(text: str) -> float:
    """A finite number ``>= 0``."""
    v = _float(text)
    if v < 0:
        raise argparse.ArgumentTypeError(f"must be >= 0, got {text}")
    return v


def positive_float(text: str) -> float:
    """A finite number ``> 0``."""
    v = _float(text)
    if v <= 0:
        raise argparse.ArgumentTypeError(f"must be > 0, got {text}")
    return v


def positive_int(text: str) -> int:
    """An integer ``>= 1``."""
    v = _int(text)
    if v < 1:
        raise argparse.ArgumentTypeError(f"must be >= 1, got {text}")
    return v


def nonnegative_int(text: str) -> int:
    """An integer ``>= 0``."""
    v = _int(text)
    if v < 0:
        raise argparse.ArgumentTypeError(f"must be >= 0, got {text}")
    return v


def _comma_list(text: str, item) -> list:
    """Comma-separated items parsed by ``item``: at least one, none empty, no repeats."""
    parts = [t.strip() for t in text.split(",")]
    if any(not t for t in parts):
        raise argparse.ArgumentTypeError(f"must be a comma-separated list, got {text!r}")
    values = [item(t) for t in parts]
    if len(set(values)) != len(values):
        raise argparse.ArgumentTypeError(f"has repeated values: {text!r}")
    return values


def seed(text: str) -> int:
    """A seed: an integer in ``[0, 2**32)`` (see :mod:`pareto_rovers.solvers.streams`)."""
    v = nonnegative_int(text)
    if v >= MAX_SEED:
        raise argparse.ArgumentTypeError(f"must be < 2**32, got {text}")
    return v


def seed_list(text: str) -> list[int]:
    """Comma-separated seeds, at least one, no repeats."""
    return _comma_list(text, seed)


def name_list(options: Sequence[str]):
    """A type accepting comma-separated names from ``options``, at least one, no repeats.

    (argparse's ``choices`` checks a whole value; this checks every item of a list.)
    """

    def one(text: str) -> str:
        if text not in options:
            choose = ", ".join(options)
            raise argparse.ArgumentTypeError(f"unknown value {text!r} (choose from {choose})")
        return text

    def parse(text: str) -> list[str]:
        return _comma_list(text, one)

    parse.__name__ = "list"
    return parse


def rule(text: str) -> Rule:
    """A selection rule (``knee``, ``a1=A``, ``ref=F1,F2``, ``point=N``)."""
    try:
        return Rule.parse(text)
    except ValueError as e:
        raise argparse.ArgumentTypeError(str(e)) from None


def add_choice_arguments(p: argparse.ArgumentParser) -> None:
    """``--by RULE`` and its shorthand ``--point N`` (one or the other)."""
    g = p.add_mutually_exclusive_group()
    g.add_argument(
        "--by",
        type=rule,
        metavar="RULE",
        help="how the shown solution is chosen: knee, a1=A, ref=F1,F2 or point=N "
        "(default: a1 = the scenario's)",
    )
    g.add_argument("--point", type=nonnegative_int, help="point N of the pooled front (by f1)")
