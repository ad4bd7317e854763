"""Front files: the schema, the metadata every front file carries, validated reading."""

from __future__ import annotations

from collections.abc import Mapping
from pathlib import Path
from typing import Any

import pandas as pd

from ..front import KEY_COLUMNS, Front
from ..senses import Senses
from .tables import read_parquet_with_meta, to_jsonable, versions, write_parquet

__all__ = ["FORMAT", "front_metadata", "save_front", "load_front", "validate_front_table"]

#: Format tag stored in every front file's metadata.
FORMAT = "pareto_rovers.front/1"


def validate_front_table(df: pd.DataFrame, source: str = "<table>") -> None:
    """Check that a table has the front schema; raise ``ValueError`` saying what is wrong.

    The schema: ``scenario`` and ``method`` strings, ``seed`` integer, ``f1`` and ``f2``
    floats, ``feasible`` boolean, in that order, then float design columns.
    """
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


def front_metadata(front: Front, extra: Mapping[str, Any] | None = None) -> dict[str, Any]:
    """The metadata of a front file: format tag, senses, the front's meta, ``extra``, versions.

    ``extra`` (e.g. a sweep task's spec, status and timing) overrides the front's own keys.
    """
    return {
        "format": FORMAT,
        "senses": list(front.senses),
        **to_jsonable(front.meta),
        **to_jsonable(dict(extra or {})),
        "versions": versions(),
    }


def save_front(path: str | Path, front: Front, meta: Mapping[str, Any] | None = None) -> Path:
    """Write a :class:`~pareto_rovers.front.Front` as parquet with its provenance.

    The metadata is :func:`front_metadata`: the front's ``meta`` (options, evaluations,
    seconds, ...), its ``senses``, the package versions and the format tag, plus ``meta``
    given here (e.g. the scenario's TOML text).
    """
    return write_parquet(path, front.data, front_metadata(front, meta))


def load_front(
    path: str | Path, *, trace: pd.DataFrame | None = None, progress: pd.DataFrame | None = None
) -> Front:
    """Read a front file written by :func:`save_front`, validating schema and metadata.

    ``trace`` and ``progress``: the run's per-generation trace and progress, read alongside,
    to build the front with.

    Raises
    ------
    ValueError
        Not parquet, not written by this toolkit, another format version, or a table that
        does not have the front schema; the message says which.
    """
    df, meta = read_parquet_with_meta(path)
    if meta.get("format") != FORMAT:
        raise ValueError(f"{path}: not a pareto_rovers front file (format {meta.get('format')!r})")
    validate_front_table(df, str(path))
    try:
        senses = Senses.parse(meta.get("senses", ()))
    except ValueError as e:
        raise ValueError(f"{path}: {e} in metadata") from None
    return Front(data=df, senses=senses, meta=meta, trace=trace, progress=progress)
