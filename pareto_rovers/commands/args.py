"""The arguments the commands share, declared once, and types that refuse bad values.

Every command that takes a sweep folder, ``--scenario``, ``--out`` or a point choice declares
it here (:func:`add_dir_argument`, :func:`add_scenario_argument`, :func:`add_out_argument`,
:func:`add_choice_arguments`), so that each flag has one spelling and one meaning everywhere.
A type refuses a bad value with a reason (argparse turns it into an error naming the flag).
Only the standard library and the package's light modules are imported: ``--help`` and a bad
flag are answered without loading numpy, pandas, pymoo or matplotlib.
"""

from __future__ import annotations

import argparse
import math
from collections.abc import Callable, Sequence
from pathlib import Path

from ..analysis.rules import DEFAULT_CHOICE, Rule
from ..solvers.constants import MAX_SEED
from ..solvers.options import Budget

__all__ = [
    "FILE_SUFFIXES",
    "add_dir_argument",
    "add_scenario_argument",
    "add_out_argument",
    "add_choice_arguments",
    "refuse_flag",
    "out_folder",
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
]

#: Suffixes of the files commands write (and of a few more): an ``--out`` ending in one is
#: refused, ``--out`` being a folder.
FILE_SUFFIXES = (
    ".html", ".htm", ".gif", ".png", ".pdf", ".svg", ".jpg", ".jpeg", ".csv", ".json",
    ".parquet", ".md", ".txt", ".toml", ".yaml", ".yml",
)  # fmt: skip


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


def out_folder(writes: str | None = None) -> Callable[[str], Path]:
    """A type accepting an output folder: a path that does not end in a file's suffix.

    Parameters
    ----------
    writes : str, optional
        The file the command writes in the folder, for the refusal (``"explore.html"``).
    """

    def parse(text: str) -> Path:
        path = Path(text)
        if path.suffix.lower() in FILE_SUFFIXES:
            inside = f" ({writes} is written in it)" if writes else ""
            raise argparse.ArgumentTypeError(f"is a folder{inside}, not a file: got {text!r}")
        return path

    parse.__name__ = "folder"
    return parse


def add_dir_argument(p: argparse.ArgumentParser) -> None:
    """The positional ``DIR``: a sweep's output folder, read (and written in where said)."""
    p.add_argument("dir", type=Path, metavar="DIR", help="a sweep's output folder")


def add_scenario_argument(p: argparse.ArgumentParser) -> None:
    """``--scenario NAME``: only this scenario of ``DIR``.

    Optional everywhere. A command that works on one scenario takes the sweep's only one
    when it has one, and refuses otherwise (:func:`~pareto_rovers.commands.common.one_scenario`).
    """
    p.add_argument(
        "--scenario",
        metavar="NAME",
        help="only this scenario of DIR (without it: every scenario, or DIR's only one where "
        "the command needs one)",
    )


def add_out_argument(p: argparse.ArgumentParser, default: str, writes: str | None = None) -> None:
    """``--out FOLDER``: the output folder, never a file.

    Parameters
    ----------
    p : argparse.ArgumentParser
        The command's parser.
    default : str
        Where the command writes without ``--out`` (for the help).
    writes : str, optional
        The file the command writes in the folder (for the help and the refusal).
    """
    what = f", where {writes} is written" if writes else ""
    p.add_argument(
        "--out",
        type=out_folder(writes),
        metavar="FOLDER",
        help=f"output folder{what} (default {default})",
    )


def add_choice_arguments(p: argparse.ArgumentParser) -> None:
    """``--by RULE`` and its shorthand ``--point N`` (one or the other)."""
    g = p.add_mutually_exclusive_group()
    g.add_argument(
        "--by",
        type=rule,
        metavar="RULE",
        help=f"how the point is chosen: knee, a1=A, ref=F1,F2 or point=N (default: "
        f"{DEFAULT_CHOICE})",
    )
    g.add_argument(
        "--point",
        type=nonnegative_int,
        metavar="N",
        help="point N of the pooled front (by f1): --by point=N",
    )


class _Refused(argparse.Action):
    """A flag that is refused with a reason (an argparse error naming it)."""

    def __init__(self, option_strings, dest, why: str, **kwargs) -> None:
        super().__init__(option_strings, dest, nargs="?", help=argparse.SUPPRESS, **kwargs)
        self.why = why

    def __call__(self, parser, namespace, values, option_string=None) -> None:
        raise argparse.ArgumentError(self, self.why)


def refuse_flag(p: argparse.ArgumentParser, flag: str, why: str) -> None:
    """Refuse ``flag`` (with or without a value) in one line saying ``why``; not in the help."""
    p.add_argument(flag, action=_Refused, why=why, dest=f"refused_{flag.lstrip('-')}")
