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
    "FORMAT",
    "save_front",
    "load_front",
    "validate_front_table",
    "front_csv_text",
    "atomic_write_bytes",
    "atomic_write_text",
    "write_json",
    "write_parquet",
    "read_parquet_with_meta",
    "versions",
    "to_jsonable",
    "save_figure",
]

META_KEY = b"pareto_rovers"
#: Format tag stored in every front file's metadata.
FORMAT = "pareto_rovers.front/1"


def atomic_write_bytes(path: str | Path, data: bytes) -> Path:
    """Write ``data`` to ``path`` atomically (temp file in the same folder, then rename)."""
    path = Path(path)
    path.parent.mkdir(parents=True, exist_ok=True)
    fd, tmp = tempfile.mkstemp(prefix=f".{path.name}.", suffix=".tmp", dir=path.parent)
    try:
        os.fchmod(fd, 0o666 & ~_umask())  # mkstemp makes 0600; give the usual permissions
        with os.fdopen(fd, "wb") as fh:
            fh.write(data)
            fh.flush()
            os.fsync(fh.fileno())
        os.replace(tmp, path)
    except BaseException:
        Path(tmp).unlink(missing_ok=True)
        raise
    return path


def _umask() -> int:
    """The process umask (read by setting and restoring it)."""
    mask = os.umask(0o022)
    os.umask(mask)
    return mask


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
        raise ValueError(f"{path}: not a readable parquet file ({e})") from None
    raw = (table.schema.metadata or {}).get(META_KEY)
    if raw is None:
        raise ValueError(f"{path}: no pareto_rovers metadata (written by another tool?)")
    try:
        meta = json.loads(raw)
    except json.JSONDecodeError as e:
        raise ValueError(f"{path}: corrupt pareto_rovers metadata ({e})") from None
    return table.to_pandas(), meta


def save_figure(fig, path: str | Path, dpi: int | None = None) -> Path:
    """Save a matplotlib Figure atomically; the format follows the file's extension."""
    import io

    path = Path(path)
    buf = io.BytesIO()
    kwargs = {"dpi": dpi} if dpi else {}
    fig.savefig(buf, format=path.suffix.lstrip(".") or "png", **kwargs)
    return atomic_write_bytes(path, buf.getvalue())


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


def validate_front_table(df: pd.DataFrame, source: str = "<table>") -> None:
    """Check that a table has the front schema; raise ``ValueError`` saying what is wrong.

    The schema: ``scenario`` and ``method`` strings, ``seed`` integer, ``f1`` and ``f2``
    floats, ``feasible`` boolean, in that order, then float design columns.
    """
    from .front import KEY_COLUMNS

    cols = list(df.columns)
    missing = [c for c in KEY_COLUMNS if c not in cols]
    if missing:
        raise ValueError(f"{source}: not a front table: missing column(s) {missing}")
    if cols[: len(KEY_COLUMNS)] != list(KEY_COLUMNS):
        raise ValueError(f"{source}: front columns must start with {list(KEY_COLUMNS)}")
    checks = {
        "scenario": pd.api.types.is_string_dtype,
        "method": pd.api.types.is_string_dtype,
        "seed": pd.api.types.is_integer_dtype,
        "f1": pd.api.types.is_float_dtype,
        "f2": pd.api.types.is_float_dtype,
        "feasible": pd.api.types.is_bool_dtype,
    }
    for col, ok in checks.items():
        if not ok(df[col]):
            raise ValueError(f"{source}: column {col!r} has the wrong type ({df[col].dtype})")
    for col in cols[len(KEY_COLUMNS) :]:
        if not pd.api.types.is_float_dtype(df[col]):
            raise ValueError(f"{source}: design column {col!r} is not float ({df[col].dtype})")


def save_front(path: str | Path, front, meta: Mapping[str, Any] | None = None) -> Path:
    """Write a :class:`~pareto_rovers.front.Front` as parquet with its provenance.

    The metadata holds the front's ``meta`` (options, evaluations, seconds, ...), its
    ``senses``, the package versions and the format tag, plus ``meta`` given here (e.g.
    the scenario's TOML text).
    """
    full = {
        "format": FORMAT,
        "senses": list(front.senses),
        **to_jsonable(front.meta),
        **to_jsonable(dict(meta or {})),
        "versions": versions(),
    }
    return write_parquet(path, front.data, full)


def load_front(path: str | Path):
    """Read a front file written by :func:`save_front`, validating schema and metadata.

    Raises
    ------
    ValueError
        Not parquet, not written by this toolkit, another format version, or a table that
        does not have the front schema; the message says which.
    """
    from .front import Front

    df, meta = read_parquet_with_meta(path)
    if meta.get("format") != FORMAT:
        raise ValueError(f"{path}: not a pareto_rovers front file (format {meta.get('format')!r})")
    validate_front_table(df, str(path))
    senses = tuple(meta.get("senses", ()))
    if senses not in (("max", "min"), ("min", "min")):
        raise ValueError(f"{path}: bad senses {senses!r} in metadata")
    return Front(data=df, senses=senses, meta=meta)


def front_csv_text(df: pd.DataFrame) -> str:
    """CSV text of a front table; floats written so that they read back exactly."""
    return df.to_csv(index=False, float_format="%.17g", lineterminator="\n")
