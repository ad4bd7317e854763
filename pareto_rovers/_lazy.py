"""Public names of a package loaded on first use (PEP 562), so that importing it is cheap.

``import pareto_rovers`` (and ``pareto_rovers.solvers``, ``.storage``, ``.sweep``) loads none
of numpy, pandas, pymoo or matplotlib: the command line starts in a fraction of a second and
answers ``--help`` or a bad flag without them. A public name is imported from its module the
first time it is asked for (``from pareto_rovers import RoverProblem``,
``pareto_rovers.solvers.METHODS``) and kept on the package from then on.
"""

from __future__ import annotations

import importlib
import sys
from collections.abc import Callable, Mapping, Sequence

__all__ = ["lazy_exports"]


def lazy_exports(
    package: str, exports: Mapping[str, Sequence[str]]
) -> tuple[Callable[[str], object], Callable[[], list[str]]]:
    """A package's ``__getattr__`` and ``__dir__`` for names that load on first use.

    Parameters
    ----------
    package : str
        The package's ``__name__``.
    exports : mapping of str to sequence of str
        Module (relative to the package, ``".model.problem"``) -> the public names it gives.

    Returns
    -------
    (callable, callable)
        ``__getattr__(name)`` imports ``name`` from its module, keeps it on the package and
        returns it (an unknown name raises :class:`AttributeError`); ``__dir__()`` lists
        the package's names, the ones not loaded yet included.
    """
    where = {name: module for module, names in exports.items() for name in names}

    def __getattr__(name: str) -> object:
        try:
            module = where[name]
        except KeyError:
            raise AttributeError(f"module {package!r} has no attribute {name!r}") from None
        value = getattr(importlib.import_module(module, package), name)
        setattr(sys.modules[package], name, value)
        return value

    def __dir__() -> list[str]:
        return sorted({*vars(sys.modules[package]), *where})

    return __getattr__, __dir__
