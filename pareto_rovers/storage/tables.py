"""Tables and records on disk: parquet with JSON key-value metadata, JSON, CSV text."""

from __future__ import annotations

import importlib.metadata
import json
from collections.abc import Mapping
from pathlib import Path
from typing import Any

import numpy as np
import pandas as pd
import pyarrow as pa
import pyarrow.parquet as pq

from .files import atomic_write_bytes, atomic_write_text

__all__ = [
    "META_KEY",
    "to_jsonable",
    "write_json",
    "read_json",
    "write_parquet",
    "read_parquet_with_meta",
    "csv_text",
    "versions",
]

#: The parquet key-value metadata key that holds the toolkit's JSON metadata.
META_KEY = b"pareto_rovers"


def to_jsonable(obj: Any) -> Any:
    """Numpy scalars and arrays, tuples and paths to plain JSON values (recursively)."""
    if isinstance(obj, Mapping):
        return {str(k): to_jsonable(v) for k, v in obj.items()}
    if isinstance(obj, list | tuple):
        return [to_jsonable(v) for v in obj]
    if isinstance(obj, np.ndarray):
        return to_jsonable(obj.tolist())
    if isinstance(obj, np.bool_):
        return bool(obj)
    if isinstance(obj, np.integer):
        return int(obj)
    if isinstance(obj, np.floating):
        return float(obj)
    if isinstance(obj, Path):
        return str(obj)
    return obj


def write_json(path: str | Path, obj: Any) -> Path:
    """Write ``obj`` as indented JSON atomically (floats round-trip exactly)."""
    text = json.dumps(to_jsonable(obj), indent=2, allow_nan=True) + "\n"
    return atomic_write_text(path, text)


def read_json(path: str | Path) -> Any:
    """Read a JSON file; ``ValueError`` naming the file when it is unreadable or malformed."""
    try:
        return json.loads(Path(path).read_text(encoding="utf-8"))
    except (OSError, UnicodeDecodeError, json.JSONDecodeError) as e:
        raise ValueError(f"{path}: unreadable ({e})") from None


def write_parquet(path: str | Path, df: pd.DataFrame, meta: Mapping[str, Any]) -> Path:
    """Write a DataFrame as parquet (pyarrow) with ``meta`` as JSON key-value metadata.

    Parameters
    ----------
    path : str or pathlib.Path
        Target file.
    df : pandas.DataFrame
        The table; its index is not stored.
    meta : Mapping
        JSON-ready provenance, stored under the ``pareto_rovers`` key.
    """
    table = pa.Table.from_pandas(df, preserve_index=False)
    kv = dict(table.schema.metadata or {})
    kv[META_KEY] = json.dumps(to_jsonable(meta)).encode("utf-8")
    table = table.replace_schema_metadata(kv)
    sink = pa.BufferOutputStream()
    pq.write_table(table, sink)
    return atomic_write_bytes(path, sink.getvalue().to_pybytes())


def read_parquet_with_meta(path: str | Path) -> tuple[pd.DataFrame, dict[str, Any]]:
    """Read a parquet file written by :func:`write_parquet`: the table and its metadata.

    Raises
    ------
    ValueError
        If the file is not parquet or carries no pareto_rovers metadata.
    """
    try:
        table = pq.read_table(path)
    except (pa.ArrowInvalid, OSError) as e:
        raise ValueError(f"{path}: not a readable parquet file ({e})") from None
    raw = (table.schema.metadata or {}).get(META_KEY)
    if raw is None:
        raise ValueError(f"{path}: no pareto_rovers metadata (written by another tool?)")
    try:
        meta = json.loads(raw)
    except json.JSONDecodeError as e:
        raise ValueError(f"{path}: corrupt pareto_rovers metadata ({e})") from None
    return table.to_pandas(), meta


def csv_text(df: pd.DataFrame) -> str:
    """CSV text of a table; floats written so that they read back exactly."""
    return df.to_csv(index=False, float_format="%.17g", lineterminator="\n")


def versions() -> dict[str, str]:
    """Versions of the packages that decide the numbers."""
    import pymoo
    import scipy

    from .. import __version__

    return {
        "pareto_rovers": __version__,
        "pymoo": pymoo.__version__,
        "numpy": np.__version__,
        "scipy": scipy.__version__,
        "pandas": pd.__version__,
        "pyarrow": pa.__version__,
        "numba": importlib.metadata.version("numba"),  # compiles the model's kernel
    }
