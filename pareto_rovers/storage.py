"""Files: atomic writes, parquet with key-value metadata, JSON. Nothing else touches disk.

Every file is written to a temporary sibling, flushed and fsynced, then renamed over the
target, so a killed run leaves either the old file or the new one, never half of one.
"""

from __future__ import annotations

import json
import os
import tempfile
from collections.abc import Mapping
from pathlib import Path
from typing import Any

import numpy as np
import pandas as pd
import pyarrow as pa
import pyarrow.parquet as pq

__all__ = [
    "atomic_write_bytes",
    "atomic_write_text",
    "write_json",
    "write_parquet",
    "read_parquet_with_meta",
    "versions",
    "to_jsonable",
]

META_KEY = b"pareto_rovers"


def atomic_write_bytes(path: str | Path, data: bytes) -> Path:
    """Write ``data`` to ``path`` atomically (temp file in the same folder, then rename)."""
    path = Path(path)
    path.parent.mkdir(parents=True, exist_ok=True)
    fd, tmp = tempfile.mkstemp(prefix=f".{path.name}.", suffix=".tmp", dir=path.parent)
    try:
        with os.fdopen(fd, "wb") as fh:
            fh.write(data)
            fh.flush()
            os.fsync(fh.fileno())
        os.replace(tmp, path)
    except BaseException:
        Path(tmp).unlink(missing_ok=True)
        raise
    return path


def atomic_write_text(path: str | Path, text: str) -> Path:
    """Write UTF-8 text atomically."""
    return atomic_write_bytes(path, text.encode("utf-8"))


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
        raise ValueError(f"not a readable parquet file ({e})") from None
    raw = (table.schema.metadata or {}).get(META_KEY)
    if raw is None:
        raise ValueError("parquet file has no pareto_rovers metadata (written by another tool?)")
    try:
        meta = json.loads(raw)
    except json.JSONDecodeError as e:
        raise ValueError(f"corrupt pareto_rovers metadata ({e})") from None
    return table.to_pandas(), meta


def versions() -> dict[str, str]:
    """Versions of the packages that decide the numbers."""
    import pymoo
    import scipy

    from . import __version__

    return {
        "pareto_rovers": __version__,
        "pymoo": pymoo.__version__,
        "numpy": np.__version__,
        "scipy": scipy.__version__,
        "pandas": pd.__version__,
        "pyarrow": pa.__version__,
    }
