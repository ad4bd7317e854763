"""Solution files of ``pareto-rovers solve``: ``solution.parquet`` and ``solution.json``."""

from __future__ import annotations

from collections.abc import Mapping
from pathlib import Path
from typing import Any

import pandas as pd

from .tables import versions, write_json, write_parquet

__all__ = ["SOLUTION_FORMAT", "save_solution"]

#: Format tag of both solution files.
SOLUTION_FORMAT = "pareto_rovers.solution/1"
#: Record keys the parquet file's metadata carries.
_META_KEYS = ("scenario", "scenario_toml", "method", "options", "seed", "seconds")


def save_solution(
    folder: str | Path, row: pd.DataFrame, record: Mapping[str, Any]
) -> tuple[Path, Path]:
    """Write one solve: the one-row table as parquet, the whole record as JSON.

    Parameters
    ----------
    folder : str or pathlib.Path
        Output folder (created if needed).
    row : pandas.DataFrame
        One row: ``scenario, method, seed, a1, f1, f2, feasible`` and the design columns.
    record : Mapping
        Everything about the solve (JSON-ready after :func:`to_jsonable`); the parquet
        metadata carries its provenance keys.

    Returns
    -------
    (pathlib.Path, pathlib.Path)
        The JSON and the parquet file.
    """
    folder = Path(folder)
    full = {"format": SOLUTION_FORMAT, **record, "versions": versions()}
    meta = {"format": SOLUTION_FORMAT, **{k: full[k] for k in _META_KEYS if k in full}}
    meta["versions"] = full["versions"]
    parquet = write_parquet(folder / "solution.parquet", row, meta)
    return write_json(folder / "solution.json", full), parquet
