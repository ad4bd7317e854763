"""Command line: ``pareto-rovers <command> ...``. Parse, call, print, return an exit code.

Every bad input (a flag, a scenario file, a spec, an output folder that cannot be written)
ends the same way: one line on stderr naming the source, the key and the reason, exit code 2,
nothing written. Ctrl-C ends any command with one line and exit code 130 (a sweep keeps every
finished task).
"""

from __future__ import annotations

import argparse
import sys
from collections.abc import Sequence

from .commands import (
    animate,
    check,
    compare,
    explore,
    export,
    pick,
    plot,
    report,
    solve,
    sweep,
)
from .errors import EXIT_BAD_INPUT, EXIT_INTERRUPTED, InputError

__all__ = ["main", "build_parser", "EXIT_BAD_INPUT", "EXIT_INTERRUPTED"]


#: The subcommands, in help order.
COMMANDS = (check, solve, sweep, compare, pick, export, explore, plot, animate, report)


class _Parser(argparse.ArgumentParser):
    """ArgumentParser whose errors are one line and exit code 2."""

    def error(self, message: str) -> None:  # noqa: D102 - argparse hook
        raise InputError(self.prog, None, message)


def build_parser() -> argparse.ArgumentParser:
    """The argument parser with every subcommand."""
    parser = _Parser(prog="pareto-rovers", description=__doc__.splitlines()[0])
    sub = parser.add_subparsers(dest="command", required=True, parser_class=_Parser)
    for cmd in COMMANDS:
        p = sub.add_parser(cmd.NAME, help=cmd.HELP, description=cmd.HELP)
        cmd.add_arguments(p)
        p.set_defaults(run=cmd.run)
    return parser


def main(argv: Sequence[str] | None = None) -> int:
    """Run the CLI; returns the exit code (the console script exits with it).

    Parameters
    ----------
    argv : sequence of str, optional
        Arguments without the program name; defaults to ``sys.argv[1:]``.
    """
    try:
        args = build_parser().parse_args(argv)
        return args.run(args)
    except InputError as e:
        print(f"error: {e}", file=sys.stderr)
        return EXIT_BAD_INPUT
    except KeyboardInterrupt:
        print("interrupted", file=sys.stderr)
        return EXIT_INTERRUPTED


if __name__ == "__main__":  # pragma: no cover
    sys.exit(main())
