"""Value maps: what each grid cell is worth to explore (craters, outposts, sunlight).

With a value map, f1 = bounding-box area x the summed value of the distinct cells visited
(instead of their number). A map is a grid of the scenario's cells with an origin on the
scenario's grid; cells outside it are worth ``default``.

File format (CSV, ``value_map = "maps/NAME.csv"`` in a scenario, relative to the scenario
file)::

    # pareto_rovers value map
    # origin = -10.0, -5.0     lower-left corner (X, Y) of the map, on the cell grid
    # cell_size = 1.0          must equal the scenario's cell_size
    # default = 0.0            the value of every cell outside the map (optional, 0)
    0, 0, 1, 2
    0, 3, 3, 1

Header lines start with ``#``; the others are rows of values, all of the same length,
**north first**: like a picture, the first row is the top (largest Y) of the map and the
first column its left (smallest X) edge. Values are finite and ``>= 0``. In a scenario's TOML
(how sweeps store it) the same map is an inline table ``{origin = [x, y], cell_size = c,
default = d, values = [[...], ...]}`` with the rows in the same order.
"""

from __future__ import annotations

import dataclasses
import math
from collections.abc import Mapping
from functools import cached_property
from pathlib import Path
from typing import Any

import numpy as np

__all__ = ["ValueMap", "read_value_map", "value_map_from_table"]

_HEADER_KEYS = ("origin", "cell_size", "default")


@dataclasses.dataclass(frozen=True)
class ValueMap:
    """A grid of cell values.

    Attributes
    ----------
    origin : (float, float)
        Lower-left corner of the map.
    cell_size : float
        Side of a cell.
    default : float
        Value of a cell outside the map.
    values : tuple of tuple of float
        Rows north first (the first row is the top of the map), columns west to east.
    """

    origin: tuple[float, float]
    cell_size: float
    default: float
    values: tuple[tuple[float, ...], ...]

    @cached_property
    def grid(self) -> np.ndarray:
        """Read-only ``(columns, rows)`` array indexed ``[cx - cx0, cy - cy0]`` (south up)."""
        g = np.array(self.values, dtype=float)[::-1].T.copy()
        g.setflags(write=False)
        return g

    @property
    def first_cell(self) -> tuple[int, int]:
        """Grid cell ``(cx0, cy0)`` of the map's lower-left cell."""
        return (
            int(round(self.origin[0] / self.cell_size)),
            int(round(self.origin[1] / self.cell_size)),
        )

    def lookup(self, cx: np.ndarray, cy: np.ndarray) -> np.ndarray:
        """Values of grid cells ``(cx, cy)`` (float arrays of integers); ``default`` outside."""
        cx0, cy0 = self.first_cell
        nx, ny = self.grid.shape
        i = np.asarray(cx) - cx0
        j = np.asarray(cy) - cy0
        inside = (i >= 0) & (i < nx) & (j >= 0) & (j < ny)
        ii = np.where(inside, i, 0).astype(np.int64)
        jj = np.where(inside, j, 0).astype(np.int64)
        return np.where(inside, self.grid[ii, jj], self.default)

    def to_table(self) -> dict[str, Any]:
        """The inline-table form a scenario's TOML holds."""
        return {
            "origin": list(self.origin),
            "cell_size": self.cell_size,
            "default": self.default,
            "values": [list(r) for r in self.values],
        }


def value_map_from_table(table: Mapping[str, Any], cell_size: float) -> ValueMap:
    """Build and validate a map from its table form (a TOML inline table or a parsed CSV).

    Raises
    ------
    ValueError
        A missing or unknown key, a bad value, ragged rows, or a grid that does not match
        the scenario's (``cell_size``).
    """
    unknown = [k for k in table if k not in (*_HEADER_KEYS, "values")]
    if unknown:
        raise ValueError(
            f"unknown key {unknown[0]!r} (allowed: origin, cell_size, default, values)"
        )
    for key in ("origin", "cell_size", "values"):
        if key not in table:
            raise ValueError(f"{key} is missing")
    origin = table["origin"]
    if not isinstance(origin, list | tuple) or len(origin) != 2:
        raise ValueError("origin must be [x, y]")
    ox, oy = (_finite(v, "origin") for v in origin)
    size = _finite(table["cell_size"], "cell_size")
    if size != cell_size:
        raise ValueError(f"cell_size {size:g} differs from the scenario's cell_size {cell_size:g}")
    for name, v in (("origin x", ox), ("origin y", oy)):
        if not math.isclose(v / size, round(v / size), abs_tol=1e-9):
            raise ValueError(f"{name} {v:g} is not on the cell grid (a multiple of {size:g})")
    default = _finite(table.get("default", 0.0), "default")
    rows = table["values"]
    if not isinstance(rows, list | tuple) or not rows:
        raise ValueError("values must be a non-empty list of rows")
    width = None
    out = []
    for r in rows:
        if not isinstance(r, list | tuple) or not r:
            raise ValueError("every row of values must be a non-empty list")
        if width is not None and len(r) != width:
            raise ValueError(f"rows have different lengths ({width} and {len(r)})")
        width = len(r)
        out.append(tuple(_finite(v, "values") for v in r))
    if default < 0 or any(v < 0 for r in out for v in r):
        raise ValueError("cell values must be >= 0")
    return ValueMap(origin=(ox, oy), cell_size=size, default=default, values=tuple(out))


def read_value_map(path: str | Path, cell_size: float) -> ValueMap:
    """Read a value-map CSV file (see the module docstring) and validate it.

    Raises
    ------
    ValueError
        An unreadable file or anything :func:`value_map_from_table` refuses, with the line.
    """
    path = Path(path)
    try:
        text = path.read_text(encoding="utf-8")
    except (OSError, UnicodeDecodeError) as e:
        raise ValueError(f"cannot read {path} ({e})") from None
    table: dict[str, Any] = {}
    rows = []
    for n, line in enumerate(text.splitlines(), 1):
        line = line.strip()
        if not line:
            continue
        if line.startswith("#"):
            body = line[1:].split("  ")[0].strip()
            key, sep, value = body.partition("=")
            key = key.strip()
            if sep and key in _HEADER_KEYS:
                try:
                    parts = [float(p) for p in value.split(",")]
                except ValueError:
                    raise ValueError(
                        f"{path}:{n}: {key} must be numbers, got {value.strip()!r}"
                    ) from None
                table[key] = parts if key == "origin" else parts[0]
            continue
        try:
            rows.append([float(p) for p in line.split(",")])
        except ValueError:
            raise ValueError(
                f"{path}:{n}: a row of values must be numbers separated by commas"
            ) from None
    table["values"] = rows
    try:
        return value_map_from_table(table, cell_size)
    except ValueError as e:
        raise ValueError(f"{path}: {e}") from None


def _finite(v: Any, key: str) -> float:
    if isinstance(v, bool) or not isinstance(v, int | float) or not math.isfinite(v):
        raise ValueError(f"{key} must be finite numbers, got {v!r}")
    return float(v)
