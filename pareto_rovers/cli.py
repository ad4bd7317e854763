"""Command line: ``pareto-rovers <command> ...``. Parse, call, print, return an exit code.

Every bad input (a flag, a scenario file, a spec) ends the same way: one line on stderr
naming the source, the key and the reason, exit code 2, nothing written.
"""

from __future__ import annotations

import argparse
import sys
from collections.abc import Callable, Sequence

from .errors import InputError

__all__ = ["main", "EXIT_OK", "EXIT_BAD_INPUT"]

EXIT_OK = 0
EXIT_BAD_INPUT = 2


class _Parser(argparse.ArgumentParser):
    """ArgumentParser whose errors are one line and exit code 2."""

    def error(self, message: str) -> None:  # noqa: D102 - argparse hook
        raise InputError(self.prog, None, message)


def _cmd_check(args: argparse.Namespace) -> int:
    from .constraints import constraint_names
    from .design import DesignLayout
    from .scenario import load_scenario

    scenarios = [load_scenario(p) for p in args.scenarios]  # validate all before printing
    for s in scenarios:
        print(describe_scenario(s, DesignLayout(s), constraint_names(s)))
    return EXIT_OK


def describe_scenario(scenario, layout, g_names) -> str:
    """Human-readable summary of what a scenario resolved to (used by ``check``)."""
    s = scenario
    nb = s.neighbours
    topo = s.topology if isinstance(s.topology, str) else "custom matrix"
    n_min = sum(n.startswith("min_spacing") for n in g_names)
    n_max = sum(n.startswith("max_spacing") for n in g_names)
    lines = [
        f"{s.name} ({s.source}): OK",
        f"  agents:       {s.n_agents} (followers 0..{s.n_agents - 2}, leader {s.leader}), "
        f"topology {topo}",
    ]
    for i in range(s.n_followers):
        lines.append(f"  agent {i} hears: {[int(j) for j in nb[i].nonzero()[0]]}")
    lines += [
        f"  steps:        {s.steps} x step_length {s.step_length:g}, cell_size {s.cell_size:g}",
        f"  variables:    {layout.n_var} ({layout.n_weights} weights "
        f"{layout.weight_names[0]}..{layout.weight_names[-1]} in [{s.weight_min:g}, "
        f"{s.weight_max:g}], {s.steps} headings heading_1..heading_{s.steps} in [-pi, pi])",
        f"  constraints:  {len(g_names)} inequalities (2 target within {s.target_tol:g}, "
        f"{n_min} min spacing >= {s.min_spacing:g} {s.spacing_norm}, {n_max} max spacing "
        f"<= {s.max_spacing:g} per axis), {s.n_followers} equalities (weight rows sum to 1)",
        f"  target:       ({s.target[0]:g}, {s.target[1]:g}) at distance "
        f"{s.steps * s.step_length - s.reach_margin:.4g} of {s.steps * s.step_length:g} "
        f"reachable: reachability margin {s.reach_margin:.4g}",
        f"  weighted sum: a1 = {s.a1:g} (area), a2 = {s.a2:g} (consensus)",
    ]
    return "\n".join(lines)


Command = tuple[str, Callable[[argparse.ArgumentParser], None], Callable[..., int]]


def _add_check(p: argparse.ArgumentParser) -> None:
    p.add_argument("scenarios", nargs="+", metavar="FILE", help="scenario TOML file(s)")


COMMANDS: tuple[Command, ...] = (("check", _add_check, _cmd_check),)
_HELP = {
    "check": "validate scenario files and print what they resolve to",
}


def build_parser() -> argparse.ArgumentParser:
    """The argument parser with every subcommand."""
    parser = _Parser(prog="pareto-rovers", description=__doc__.splitlines()[0])
    sub = parser.add_subparsers(dest="command", required=True, parser_class=_Parser)
    for name, add, run in COMMANDS:
        p = sub.add_parser(name, help=_HELP[name], description=_HELP[name])
        add(p)
        p.set_defaults(run=run)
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


if __name__ == "__main__":  # pragma: no cover
    sys.exit(main())
