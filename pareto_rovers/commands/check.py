"""``pareto-rovers check FILE...``: validate scenarios and print what they resolve to."""

from __future__ import annotations

import argparse
from typing import TYPE_CHECKING

if TYPE_CHECKING:
    from ..model.design import DesignLayout
    from ..model.scenario import Scenario

NAME = "check"
HELP = "validate scenario files and print what they resolve to"


def add_arguments(p: argparse.ArgumentParser) -> None:
    """Add the command's arguments."""
    p.add_argument("scenarios", nargs="+", metavar="FILE", help="scenario TOML file(s)")


def run(args: argparse.Namespace) -> int:
    """Validate every file first, then print each summary."""
    from ..model.scenario import load_scenario

    scenarios = [load_scenario(p) for p in args.scenarios]
    for s in scenarios:
        print(describe(s))
    return 0


def describe(s: Scenario) -> str:
    """Human-readable summary of what a scenario resolved to."""
    from ..model.constraints import constraint_names
    from ..model.design import DesignLayout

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
        f"  variables:    {layout.n_var} ({_weights_text(s, layout)}, {_headings_text(s, layout)})",
        f"  constraints:  {len(g_names)} inequalities (2 target within {s.target_tol:g}, "
        f"{n_min} min spacing >= {s.min_spacing:g} {s.spacing_norm}, {n_max} max spacing "
        f"<= {s.max_spacing:g} per axis{_diagonal_text(g_names)}), {_rows_text(s, layout)}",
        f"  target:       ({s.target[0]:g}, {s.target[1]:g}) at distance "
        f"{reach - s.reach_margin:.4g} of {reach:g} reachable: reachability margin "
        f"{s.reach_margin:.4g}",
        f"  f1:           bounding-box area x {_cells_text(s)}",
        f"  weighted sum: a1 = {s.a1:g} (area), a2 = {s.a2:g} (consensus)",
    ]
    if s.robust is not None:
        lines.append(f"  robust:       {_robust_text(s)}")
    return "\n".join(lines)


def _robust_text(s: Scenario) -> str:
    r = s.robust
    q1, q2 = r.percents
    tol = s.target_tol if r.target_tol is None else r.target_tol
    fails = " (the leader among them)" if r.leader_can_fail else ""
    return (
        f"f1 at its {q1:g}% quantile, f2 at its {q2:g}%, over {r.trials} trials of seed "
        f"{r.seed}: heading noise {r.heading_noise:g} rad, link loss {r.link_loss:g}, "
        f"{r.rover_loss} lost rover(s){fails}; feasible: nominal constraints and every "
        f"constraint in >= {100 * r.min_share:g}% of trials, target within {tol:g}"
    )


def _weights_text(s: Scenario, layout: DesignLayout) -> str:
    if s.fixed_weights is not None:
        return "no weights: fixed_weights held"
    kind = (
        "symmetric weights (one per pair; diagonals derived)" if s.symmetric_weights else "weights"
    )
    names = layout.weight_names
    return (
        f"{layout.n_weights} {kind} {names[0]}..{names[-1]} in [{s.weight_min:g}, {s.weight_max:g}]"
    )


def _headings_text(s: Scenario, layout: DesignLayout) -> str:
    k = layout.n_headings
    periodic = f", a pattern repeated {s.steps // k} times" if s.path == "periodic" else ""
    return f"{k} headings heading_1..heading_{k} in [-pi, pi]{periodic}"


def _diagonal_text(g_names: tuple[str, ...]) -> str:
    n = sum(g.startswith("diagonal_") for g in g_names)
    return f", {n} diagonal weights within the bounds" if n else ""


def _rows_text(s: Scenario, layout: DesignLayout) -> str:
    if layout.rows_by_construction:
        return "weight rows sum to 1 by construction"
    return f"{s.n_followers} equalities (weight rows sum to 1)"


def _cells_text(s: Scenario) -> str:
    if s.value_map is None:
        return "cells visited"
    vm = s.value_map
    rows, cols = len(vm.values), len(vm.values[0])
    return (
        f"value of the cells visited (a {cols} x {rows} map from ({vm.origin[0]:g}, "
        f"{vm.origin[1]:g}), {vm.default:g} outside)"
    )
