"""Front files: parquet round trip with provenance, refusals of bad files, exact CSV."""

from __future__ import annotations

import io
import json
import os
import stat

import numpy as np
import pandas as pd
import pyarrow as pa
import pyarrow.parquet as pq
import pytest
from conftest import CONFIGS_DIR

import pareto_rovers
from pareto_rovers.front import KEY_COLUMNS, KEY_DTYPES, MIN_SENSES, ROVER_SENSES, Front
from pareto_rovers.solvers.evolutionary import evolve_front
from pareto_rovers.storage import (
    FORMAT,
    csv_text,
    load_front,
    save_front,
    write_parquet,
)

#: Floats whose shortest decimal form is long or unusual: every one must survive exactly.
AWKWARD = np.array(
    [
        0.1 + 0.2,
        1.0 / 3.0,
        np.pi,
        5e-324,  # smallest subnormal
        2.2250738585072014e-308,  # smallest normal
        1.7976931348623157e308,  # largest finite
        np.nextafter(1.0, 2.0),
        -np.nextafter(0.0, 1.0),
        123456789.12345679,
        -0.0,
    ]
)


def bits(a) -> np.ndarray:
    return np.ascontiguousarray(np.asarray(a, dtype=np.float64)).view(np.uint64)


@pytest.fixture(scope="module")
def real_front(sim1):
    """A small real NSGA-II front of Simulation I (natural senses max, min)."""
    front = evolve_front(sim1, algorithm="nsga2", pop_size=16, n_gen=6, seed=3)
    assert len(front) >= 2
    return front


@pytest.fixture
def awkward_front():
    """A generic (min, min) front whose objectives and designs are awkward floats."""
    n = 6
    rng = np.random.default_rng(7)
    X = rng.standard_normal((n, 3)) * 10.0 ** rng.integers(-300, 300, size=(n, 3))
    X[:, 0] = AWKWARD[:n]
    X[:, 1] = AWKWARD[4:10]  # the last one is -0.0
    f1 = np.array([1e-300, 0.1, 1.0 / 3.0, 0.5 + 2**-52, np.pi, 1e300])
    f2 = np.array([1e300, np.e, 0.3, 0.1 + 0.2 - 0.3, 2**-1074, 0.0])
    front = Front.from_points(
        X, f1, f2, np.ones(n, bool), names=["x_0", "x_1", "x_2"], scenario="awk",
        method="nsga2", seed=2**40, senses=MIN_SENSES, meta={"evaluations": 6},
    )  # fmt: skip
    assert len(front) == n  # all non-dominated: f1 ascending, f2 descending
    return front


def assert_bit_identical(a: pd.DataFrame, b: pd.DataFrame) -> None:
    assert list(a.columns) == list(b.columns)
    assert len(a) == len(b)
    for col in a.columns:
        assert a[col].dtype == b[col].dtype, col
        if pd.api.types.is_float_dtype(a[col]):
            np.testing.assert_array_equal(bits(a[col]), bits(b[col]), err_msg=col)
        else:
            assert a[col].tolist() == b[col].tolist(), col


# ---------------------------------------------------------------------------------------
# round trip
# ---------------------------------------------------------------------------------------


def test_round_trip_keeps_data_bits_and_dtypes(tmp_path, real_front, sim1):
    path = save_front(tmp_path / "f.parquet", real_front, {"scenario_toml": sim1.to_toml()})
    back = load_front(path)
    assert_bit_identical(real_front.data, back.data)
    dtypes = back.data.dtypes
    for col, dtype in KEY_DTYPES.items():
        assert str(dtypes[col]) == dtype, col
    assert list(back.data.columns[: len(KEY_COLUMNS)]) == list(KEY_COLUMNS)
    design = back.design_columns
    assert design[:2] == ["w_0_0", "w_0_1"] and design[-1] == "heading_20"
    assert len(design) == 32  # 12 weights + 20 headings (docs/model.md)
    assert all(dtypes[c] == np.float64 for c in design)
    np.testing.assert_array_equal(bits(back.X), bits(real_front.X))
    assert back.senses == ROVER_SENSES


def test_round_trip_metadata(tmp_path, real_front, sim1):
    import pymoo

    toml_text = (CONFIGS_DIR / "sim1.toml").read_text(encoding="utf-8")
    path = save_front(tmp_path / "f.parquet", real_front, {"scenario_toml": toml_text})
    meta = load_front(path).meta
    assert meta["format"] == FORMAT == "pareto_rovers.front/1"
    assert meta["senses"] == ["max", "min"]
    assert meta["options"] == {"algorithm": "nsga2", "budget": None, "pop_size": 16, "n_gen": 6}
    assert meta["evaluations"] == real_front.meta["evaluations"] == 16 * 6
    assert meta["seconds"] == real_front.meta["seconds"]  # the float, exactly
    assert meta["message"] == real_front.meta["message"]
    assert meta["scenario_toml"] == toml_text  # comments and all, verbatim
    assert meta["versions"]["pymoo"] == pymoo.__version__
    assert meta["versions"]["numpy"] == np.__version__
    assert meta["versions"]["pareto_rovers"] == pareto_rovers.__version__
    # the metadata is plain JSON under one key of the parquet schema
    raw = pq.read_schema(path).metadata[b"pareto_rovers"]
    assert json.loads(raw) == meta


def test_round_trip_awkward_floats_and_big_seed(tmp_path, awkward_front):
    back = load_front(save_front(tmp_path / "awk.parquet", awkward_front))
    assert_bit_identical(awkward_front.data, back.data)
    assert back.senses == MIN_SENSES
    assert back.data["seed"].tolist() == [2**40] * 6
    # -0.0 keeps its sign bit
    assert np.signbit(back.data["x_1"].to_numpy()).sum() >= 1
    assert (
        np.signbit(back.data["x_1"].to_numpy()).tolist()
        == np.signbit(awkward_front.data["x_1"].to_numpy()).tolist()
    )


def test_round_trip_empty_front(tmp_path):
    empty = Front.from_points(
        np.zeros((2, 2)), np.array([1.0, 2.0]), np.array([1.0, 2.0]), np.zeros(2, bool),
        names=["x_0", "x_1"], scenario="none", method="nsga2", seed=0, senses=MIN_SENSES,
        meta={"message": "no feasible point found in 2 evaluations"},
    )  # fmt: skip
    assert len(empty) == 0
    back = load_front(save_front(tmp_path / "e.parquet", empty))
    assert len(back) == 0
    assert list(back.data.columns) == [*KEY_COLUMNS, "x_0", "x_1"]
    assert back.message == "no feasible point found in 2 evaluations"


def test_save_is_atomic_no_temp_files_left(tmp_path, real_front):
    save_front(tmp_path / "f.parquet", real_front)
    save_front(tmp_path / "f.parquet", real_front)  # overwrite in place
    assert sorted(p.name for p in tmp_path.iterdir()) == ["f.parquet"]


def test_saved_files_get_the_usual_permissions(tmp_path, real_front):
    """Atomic writes must not leave results readable by their owner only (mkstemp's 0600)."""
    umask = os.umask(0o022)
    os.umask(umask)
    path = save_front(tmp_path / "f.parquet", real_front)
    assert stat.S_IMODE(path.stat().st_mode) == 0o666 & ~umask


@pytest.mark.parametrize("umask", [0o022, 0o077, 0o002])
def test_atomic_writes_apply_the_umask_without_touching_it(tmp_path, monkeypatch, umask):
    """The writer never sets the process umask (another thread may be creating files)."""
    from pareto_rovers.storage import atomic_write_bytes

    old = os.umask(umask)
    try:

        def refuse(_mask):
            raise AssertionError("os.umask called by a writer")

        monkeypatch.setattr(os, "umask", refuse)
        path = atomic_write_bytes(tmp_path / "x.gif", b"GIF89a")
        assert stat.S_IMODE(path.stat().st_mode) == 0o666 & ~umask
        assert sorted(p.name for p in tmp_path.iterdir()) == ["x.gif"]
    finally:
        monkeypatch.undo()
        os.umask(old)


# ---------------------------------------------------------------------------------------
# bad files
# ---------------------------------------------------------------------------------------


def _write_front_like(path, df: pd.DataFrame, **meta_changes):
    meta = {"format": FORMAT, "senses": ["max", "min"], "evaluations": 1, **meta_changes}
    write_parquet(path, df, meta)
    return path


def _expect_refusal(path, *fragments: str) -> str:
    with pytest.raises(ValueError) as info:
        load_front(path)
    msg = str(info.value)
    assert str(path) in msg, msg
    for frag in fragments:
        assert frag in msg, msg
    assert "\n" not in msg
    return msg


def test_refuses_a_file_that_is_not_parquet(tmp_path):
    path = tmp_path / "notes.parquet"
    path.write_text("scenario,method\nsim1,nsga2\n", encoding="utf-8")
    _expect_refusal(path, "not a readable parquet file")


def test_refuses_an_empty_file(tmp_path):
    path = tmp_path / "empty.parquet"
    path.write_bytes(b"")
    _expect_refusal(path, "not a readable parquet file")


def test_refuses_a_missing_file(tmp_path):
    path = tmp_path / "nope.parquet"
    _expect_refusal(path, "not a readable parquet file")


def test_refuses_a_parquet_written_by_plain_pandas(tmp_path, real_front):
    path = tmp_path / "plain.parquet"
    real_front.data.to_parquet(path, index=False)  # the same table, no provenance
    _expect_refusal(path, "no pareto_rovers metadata")


def test_refuses_another_format_tag(tmp_path, real_front):
    path = _write_front_like(tmp_path / "other.parquet", real_front.data, format="other/9")
    _expect_refusal(path, "not a pareto_rovers front file", "other/9")


def test_refuses_corrupt_metadata(tmp_path, real_front):
    table = pa.Table.from_pandas(real_front.data, preserve_index=False)
    table = table.replace_schema_metadata({b"pareto_rovers": b"{not json"})
    path = tmp_path / "corrupt.parquet"
    pq.write_table(table, path)
    _expect_refusal(path, "corrupt pareto_rovers metadata")


@pytest.mark.parametrize("col", ["scenario", "seed", "f2", "feasible"])
def test_refuses_a_missing_column(tmp_path, real_front, col):
    path = _write_front_like(tmp_path / "m.parquet", real_front.data.drop(columns=[col]))
    _expect_refusal(path, "missing column", repr(col))


def test_refuses_a_renamed_column(tmp_path, real_front):
    df = real_front.data.rename(columns={"f1": "area"})
    path = _write_front_like(tmp_path / "r.parquet", df)
    _expect_refusal(path, "missing column", "'f1'")


def test_refuses_reordered_key_columns(tmp_path, real_front):
    cols = list(real_front.data.columns)
    cols[3], cols[4] = cols[4], cols[3]  # f2 before f1
    path = _write_front_like(tmp_path / "o.parquet", real_front.data[cols])
    _expect_refusal(path, "must start with")


@pytest.mark.parametrize(
    ("col", "convert", "fragment"),
    [
        ("seed", lambda s: s.astype("float64"), "column 'seed' has the wrong type"),
        ("f1", lambda s: s.astype("string"), "column 'f1' has the wrong type"),
        ("f2", lambda s: s.round().astype("int64"), "column 'f2' has the wrong type"),
        ("feasible", lambda s: s.astype("int64"), "column 'feasible' has the wrong type"),
        ("scenario", lambda s: pd.Series(np.arange(len(s))), "column 'scenario' has the wrong"),
        ("w_0_0", lambda s: s.astype("string"), "design column 'w_0_0' is not float"),
        ("heading_3", lambda s: s.round().astype("int64"), "design column 'heading_3' is not"),
    ],
)
def test_refuses_a_column_of_the_wrong_dtype(tmp_path, real_front, col, convert, fragment):
    df = real_front.data.copy()
    df[col] = convert(df[col])
    path = _write_front_like(tmp_path / "t.parquet", df)
    _expect_refusal(path, fragment)


def test_refuses_bad_senses(tmp_path, real_front):
    path = _write_front_like(tmp_path / "s.parquet", real_front.data, senses=["max", "max"])
    _expect_refusal(path, "bad senses")


# ---------------------------------------------------------------------------------------
# CSV
# ---------------------------------------------------------------------------------------


def test_csv_text_round_trips_floats_exactly(awkward_front, real_front):
    for front in (awkward_front, real_front):
        text = csv_text(front.data)
        assert text.splitlines()[0] == ",".join(front.data.columns)
        assert "\r" not in text and text.endswith("\n")
        back = pd.read_csv(io.StringIO(text))
        assert list(back.columns) == list(front.data.columns)
        for col in ["f1", "f2", *front.design_columns]:
            np.testing.assert_array_equal(
                bits(back[col]), bits(front.data[col]), err_msg=f"{col}: not exact"
            )
        assert back["seed"].tolist() == front.data["seed"].tolist()
        assert back["feasible"].tolist() == [True] * len(front)
        assert back["scenario"].tolist() == front.data["scenario"].tolist()


def test_csv_text_pinned_formatting():
    df = pd.DataFrame(
        {"scenario": pd.Series(["a"], dtype="string"), "method": pd.Series(["m"], dtype="string"),
         "seed": np.array([1], np.int64), "f1": [0.1], "f2": [1.0 / 3.0], "feasible": [True],
         "x_0": [2.0]}
    )  # fmt: skip
    assert csv_text(df) == (
        "scenario,method,seed,f1,f2,feasible,x_0\n"
        "a,m,1,0.10000000000000001,0.33333333333333331,True,2\n"
    )
