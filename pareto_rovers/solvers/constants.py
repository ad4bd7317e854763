"""The solvers' names and the seed bound, in the standard library only.

The command line builds its parsers from these, and a sweep file's checks read them, without
loading pymoo, scipy or numpy. The modules that give the names their meaning import them from
here: :data:`~pareto_rovers.solvers.registry.METHODS` has one entry per name of
:data:`METHOD_NAMES`, in that order (a test holds the two together),
:mod:`~pareto_rovers.solvers.scalarize` implements :data:`SCALARIZATIONS` and
:mod:`~pareto_rovers.solvers.streams` derives its entropy under :data:`MAX_SEED`.
"""

from __future__ import annotations

__all__ = ["METHOD_NAMES", "DEFAULT_METHODS", "SCALARIZATIONS", "MAX_SEED"]

#: Method names, in help order (the keys of the registry's ``METHODS``).
METHOD_NAMES = (
    "weighted-sum",
    "epsilon-constraint",
    "nsga2",
    "hybrid",
    "nsga3",
    "moead",
    "smsemoa",
    "agemoea2",
    "fixed-weights",
)
#: What a sweep runs when it names no methods.
DEFAULT_METHODS = ("weighted-sum", "epsilon-constraint", "nsga2", "hybrid")
#: The weighted sum's scalarizations (``pareto_rovers.solvers.scalarize``).
SCALARIZATIONS = ("normalized", "paper")
#: Seeds are below this: a larger one would take two entropy words and could meet another
#: seed's stream.
MAX_SEED = 2**32
