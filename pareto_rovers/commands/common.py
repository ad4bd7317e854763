"""What several commands share: picking scenarios and chosen points of a stored sweep."""

from __future__ import annotations

from ..analysis.selection import Chosen, NoSuchPoint, Rule, choose_points
from ..errors import InputError
from ..sweep.results import SweepData

__all__ = ["resolve_scenarios", "chosen_points", "choice_rule"]


def choice_rule(args) -> Rule | None:
    """The rule ``--point N`` or ``--by RULE`` asked for, or ``None`` (the default)."""
    return Rule("point", point=args.point) if args.point is not None else args.by


def resolve_scenarios(data: SweepData, name: str | None) -> list[str]:
    """All scenarios, or the one ``--scenario`` names (refused if unknown)."""
    if name is None:
        return data.scenarios
    if name not in data.scenarios:
        have = ", ".join(data.scenarios)
        raise InputError("--scenario", None, f"{name!r} is not in {data.path} (has {have})")
    return [name]


def chosen_points(
    data: SweepData, scenarios: list[str], point: int | None, rule: Rule | None = None
) -> dict[str, Chosen | None]:
    """Each scenario's chosen solution, before anything is drawn; a bad choice refused."""
    try:
        return choose_points(data, scenarios, point, rule)
    except NoSuchPoint as e:
        flag = "--point" if point is not None else "--by"
        raise InputError(flag, None, str(e)) from None
