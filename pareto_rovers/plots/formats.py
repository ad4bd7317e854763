"""The file formats figures are written in, in the standard library only.

The command line checks ``plot --format`` against :data:`FORMATS` without loading
matplotlib; :func:`~pareto_rovers.plots.figures.render_figures` writes them.
"""

from __future__ import annotations

__all__ = ["FORMATS"]

#: Figure file formats (matplotlib's names, which are the files' suffixes).
FORMATS = ("png", "pdf", "svg")
