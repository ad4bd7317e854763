"""Command line: ``pareto-rovers <command> ...``. Parse, call, print, return an exit code.

Every bad input (a flag, a scenario file, a spec, an output folder that cannot be written)
ends the same way: one line on stderr naming the source, the key and the reason, exit code 2,
nothing written. Every other way a command can end early also ends in one line, from one
place (:func:`main`): Ctrl-C (exit code 130), SIGTERM or SIGHUP (128 + the signal: what a
batch system, systemd or ``docker stop`` send), a lost Dask scheduler or a write that failed,
a full disk say (exit code 1). A sweep keeps every finished task and says how many there
are; no command leaves a partial file under a final name or a temporary file behind.
"""

from __future__ import annotations

import argparse
import contextlib
import signal
import sys
import threading
from collections.abc import Iterator, Sequence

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
    stress,
    sweep,
)
from .errors import (
    EXIT_BAD_INPUT,
    EXIT_INTERRUPTED,
    STOP_SIGNALS,
    ExecutorLost,
    InputError,
    SweepInterrupted,
    Terminated,
    describe,
    exit_code,
)

__all__ = ["main", "build_parser", "EXIT_BAD_INPUT", "EXIT_INTERRUPTED"]


#: The subcommands, in help order.
COMMANDS = (check, solve, sweep, compare, pick, export, stress, explore, plot, animate, report)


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
    with _stop_signals_raise():
        try:
            args = build_parser().parse_args(argv)
            return args.run(args)
        except SweepInterrupted as e:
            _say(f"{e}; run again with --resume")
            return exit_code(e.cause)
        except (InputError, KeyboardInterrupt, Terminated, ExecutorLost, OSError) as e:
            _say(describe(e))
            return exit_code(e)


def _say(line: str) -> None:
    """The one line on stderr (gone with the terminal after a hangup: the exit code stays)."""
    with contextlib.suppress(OSError):
        print(line, file=sys.stderr)


@contextlib.contextmanager
def _stop_signals_raise() -> Iterator[None]:
    """While the block runs, a stop signal raises where the program is.

    Ctrl-C raises :class:`KeyboardInterrupt`, SIGTERM and SIGHUP :class:`Terminated`. The
    first such signal raises; later ones, of any kind, are ignored, so that the clean-up it
    starts (stopping worker processes, removing temporary files) runs to its end. A signal
    the process was started ignoring stays ignored (``nohup`` ignores SIGHUP, a shell's
    background job Ctrl-C). The handlers in place before are restored afterwards. Off the
    main thread (where Python cannot set handlers) the block runs as it is.
    """
    if threading.current_thread() is not threading.main_thread():
        yield
        return
    default = (signal.SIG_DFL, signal.default_int_handler)
    watched = [s for s in STOP_SIGNALS if signal.getsignal(s) in default]

    def stop(signum: int, frame: object) -> None:
        for s in watched:
            signal.signal(s, signal.SIG_IGN)
        if signum == signal.SIGINT:
            raise KeyboardInterrupt
        raise Terminated(signum)

    before = {s: signal.signal(s, stop) for s in watched}
    try:
        yield
    finally:
        for s, handler in before.items():
            signal.signal(s, handler)


if __name__ == "__main__":  # pragma: no cover
    sys.exit(main())
