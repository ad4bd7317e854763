"""The rules that choose one stored point (``--by``), as values: parsed, printed, compared.

What each rule chooses is :mod:`pareto_rovers.analysis.selection`'s; this module needs the
standard library only, so that the command line checks a ``--by`` value without loading
pandas or pymoo.
"""

from __future__ import annotations

import dataclasses
import math

__all__ = ["Rule", "RULE_FORMS", "DEFAULT_CHOICE"]

#: The forms ``--by`` takes.
RULE_FORMS = ("knee", "a1=A", "ref=F1,F2", "point=N")
#: What is chosen when no rule is given (``Rule()``), in the words every help text and page
#: uses.
DEFAULT_CHOICE = "the weighted-sum choice at the scenario's a1"


@dataclasses.dataclass(frozen=True)
class Rule:
    """How a point is chosen; see :mod:`pareto_rovers.analysis.selection`.

    Attributes
    ----------
    kind : {"a1", "knee", "ref", "point"}
    a1 : float or None
        For ``"a1"``: the weight of f1 (``None``: the scenario's).
    ref : (float, float) or None
        For ``"ref"``: the reference point, natural units.
    point : int or None
        For ``"point"``: the index on the pooled front.
    """

    kind: str = "a1"
    a1: float | None = None
    ref: tuple[float, float] | None = None
    point: int | None = None

    @classmethod
    def parse(cls, text: str) -> Rule:
        """Read ``knee``, ``a1=0.3``, ``ref=25000,3`` or ``point=4``.

        Raises
        ------
        ValueError
            Anything else, with the reason.
        """
        key, sep, value = str(text).strip().partition("=")
        forms = ", ".join(RULE_FORMS)
        if key == "knee" and not sep:
            return cls("knee")
        if not sep or key not in ("a1", "ref", "point"):
            raise ValueError(f"{text!r} is not a rule (use one of {forms})")
        try:
            if key == "a1":
                a1 = float(value)
                if not 0.0 <= a1 <= 1.0:
                    raise ValueError
                return cls("a1", a1=a1)
            if key == "ref":
                f1, f2 = (float(v) for v in value.split(","))
                if not (math.isfinite(f1) and math.isfinite(f2)):
                    raise ValueError
                return cls("ref", ref=(f1, f2))
            point = int(value)
            if point < 0:
                raise ValueError
            return cls("point", point=point)
        except ValueError:
            want = {"a1": "a number in [0, 1]", "ref": "two finite numbers F1,F2",
                    "point": "an integer >= 0"}[key]  # fmt: skip
            raise ValueError(f"{text!r}: {key} needs {want}") from None

    def __str__(self) -> str:
        if self.kind == "knee":
            return "knee"
        if self.kind == "ref":
            return f"ref={self.ref[0]:g},{self.ref[1]:g}"
        if self.kind == "point":
            return f"point={self.point}"
        return "a1" if self.a1 is None else f"a1={self.a1:g}"
