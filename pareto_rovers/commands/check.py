"""``pareto-rovers check FILE...``: validate scenarios and print what they resolve to."""

from __future__ import annotations

import argparse

from ..constraints import constraint_names
from ..design import DesignLayout
from ..scenario import Scenario, load_scenario

NAME = "check"
HELP = "validate scenario files and print what they resolve to"


def add_arguments(p: argparse.ArgumentParser) -> None:
    """Add the command's arguments."""
    p.add_argument("scenarios", nargs="+", metavar="FILE", help="scenario TOML file(s)")


def run(args: argparse.Namespace) -> int:
    """Validate every file first, then print each summary."""
    scenarios = [load_scenario(p) for p in args.scenarios]
    for s in scenarios:
        print(describe(s))
    return 0


def describe(s: Scenario) -> str:
    """Human-readable summary of what a scenario resolved to."""
    layout = DesignLayout(s)
    g_names = constraint_names(s)
    topo = s.topology if isinstance(s.topology, str) else "custom matrix"
    n_min = sum(n.startswith("min_spacing") for n in g_names)
    n_max = sum(n.startswith("max_spacing") for n in g_names)
    reach = s.steps * s.step_length
    lines = [
        f"{s.name} ({s.source}): OK",
        f"  agents:       {s.n_agents} (followers 0..{s.n_agents - 2}, leader {s.leader}), "
        f"topology {topo}",
    ]
    for i in range(s.n_followers):
        lines.append(f"  agent {i} hears: {[int(j) for j in s.neighbours[i].nonzero()[0]]}")
    lines += [
        f"  steps:        {s.steps} x step_length {s.step_length:g}, cell_size {s.cell_size:g}",
        f"  variables:    {layout.n_var} ({layout.n_weights} weights "
        f"{layout.weight_names[0]}..{layout.weight_names[-1]} in [{s.weight_min:g}, "
        f"{s.weight_max:g}], {s.steps} headings heading_1..heading_{s.steps} in [-pi, pi])",
        f"  constraints:  {len(g_names)} inequalities (2 target within {s.target_tol:g}, "
        f"{n_min} min spacing >= {s.min_spacing:g} {s.spacing_norm}, {n_max} max spacing "
        f"<= {s.max_spacing:g} per axis), {s.n_followers} equalities (weight rows sum to 1)",
        f"  target:       ({s.target[0]:g}, {s.target[1]:g}) at distance "
        f"{reach - s.reach_margin:.4g} of {reach:g} reachable: reachability margin "
        f"{s.reach_margin:.4g}",
        f"  weighted sum: a1 = {s.a1:g} (area), a2 = {s.a2:g} (consensus)",
    ]
    return "\n".join(lines)
