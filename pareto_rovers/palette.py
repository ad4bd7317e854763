"""The Okabe-Ito palette: colours safe for the common colour-vision deficiencies.

The figures' colours (of the methods and of the rovers, :mod:`pareto_rovers.plots.style`)
come from here.
"""

from __future__ import annotations

__all__ = ["OKABE_ITO"]

#: The eight Okabe-Ito colours and a grey, by name.
OKABE_ITO = {
    "black": "#000000",
    "orange": "#E69F00",
    "sky": "#56B4E9",
    "green": "#009E73",
    "yellow": "#F0E442",
    "blue": "#0072B2",
    "vermillion": "#D55E00",
    "purple": "#CC79A7",
    "grey": "#999999",
}
