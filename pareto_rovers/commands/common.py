"""What several commands share: picking scenarios and chosen points of a stored sweep."""

from __future__ import annotations

import argparse

from ..analysis.selection import Chosen, NoSuchPoint, Rule, choose_points
from ..errors import InputError
from ..storage.sweep_results import SweepData

__all__ = ["resolve_scenarios", "one_scenario", "chosen_points", "choice_rule", "one_rule"]


def choice_rule(args: argparse.Namespace) -> Rule | None:
    """The rule ``--point N`` or ``--by RULE`` asked for, or ``None`` (the default)."""
    return Rule("point", point=args.point) if args.point is not None else args.by


def one_rule(args: argparse.Namespace, data: SweepData, scenario: str) -> Rule:
    """The rule asked for, else the default choice with the scenario's ``a1`` written out."""
    asked = choice_rule(args)
    if asked is not None:
        return asked
    return Rule(a1=data.scenario(scenario).a1) if data.is_rover(scenario) else Rule()


def resolve_scenarios(data: SweepData, name: str | None) -> list[str]:
    """All scenarios, or the one ``--scenario`` names (refused if unknown)."""
    if name is None:
        return data.scenarios
    if name not in data.scenarios:
        have = ", ".join(data.scenarios)
        raise InputError("--scenario", None, f"{name!r} is not in {data.path} (has {have})")
    return [name]


def one_scenario(data: SweepData, name: str | None, *, rover: bool = False, other: str = "") -> str:
    """The one scenario a command works on: the one ``--scenario`` names, else the only one.

    Parameters
    ----------
    data : SweepData
        The sweep.
    name : str or None
        ``--scenario``.
    rover : bool
        The command needs a rover scenario (a generic problem is refused).
    other : str
        Another way the command has to run on several (``"--all"``), for the refusal.

    Raises
    ------
    InputError
        Naming ``--scenario``: an unknown name, no name while the sweep has several
        scenarios (they are listed), or a generic problem where a rover scenario is needed.
    """
    if name is None and len(data.scenarios) != 1:
        have = ", ".join(data.scenarios)
        alt = f" (or {other})" if other else ""
        why = f"{data.path} has {len(data.scenarios)} scenarios ({have}): name one{alt}"
        raise InputError("--scenario", None, why)
    [scenario] = resolve_scenarios(data, name) if name is not None else data.scenarios
    if rover and not data.is_rover(scenario):
        raise InputError("--scenario", None, f"{scenario!r} is not a rover scenario")
    return scenario


def chosen_points(
    data: SweepData, scenarios: list[str], point: int | None, rule: Rule | None = None
) -> dict[str, Chosen | None]:
    """Each scenario's chosen solution, before anything is drawn; a bad choice refused."""
    try:
        return choose_points(data, scenarios, point, rule)
    except NoSuchPoint as e:
        flag = "--point" if point is not None else "--by"
        raise InputError(flag, None, str(e)) from None
