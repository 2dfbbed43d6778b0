"""Atomic, deterministic writers."""

import hashlib

import numpy as np
import pandas as pd
import pytest

from mcng.common.io import (
    atomic_open,
    load_npz,
    save_npz,
    write_columns_csv,
    write_csv,
    write_json,
)


def digest(path):
    return hashlib.sha256(path.read_bytes()).hexdigest()


def test_npz_round_trip_and_identical_bytes(tmp_path):
    arrays = {"b": np.arange(5, dtype=np.int8), "a": np.linspace(0, 1, 7).reshape(7, 1),
              "scalar": np.float64(0.9), "strided": np.arange(12).reshape(3, 4)[:, ::2]}
    save_npz(tmp_path / "one.npz", arrays)
    save_npz(tmp_path / "two.npz", dict(reversed(list(arrays.items()))))
    loaded = load_npz(tmp_path / "one.npz")
    assert set(loaded) == set(arrays)
    for name, array in arrays.items():
        np.testing.assert_array_equal(loaded[name], array)
        assert loaded[name].shape == np.shape(array)
    assert loaded["b"].dtype == np.int8
    assert digest(tmp_path / "one.npz") == digest(tmp_path / "two.npz")


def test_failed_write_leaves_previous_file_and_no_temporary(tmp_path):
    target = tmp_path / "table.csv"
    target.write_text("old\n")
    with pytest.raises(RuntimeError), atomic_open(target) as handle:
        handle.write("half a ta")
        raise RuntimeError("interrupted")
    assert target.read_text() == "old\n"
    assert [p.name for p in tmp_path.iterdir()] == ["table.csv"]


def test_csv_and_json_are_deterministic(tmp_path):
    frame = pd.DataFrame({"x": [1.0 / 3.0, 2.0], "name": ["a", "b"]})
    write_csv(tmp_path / "t.csv", frame)
    assert (tmp_path / "t.csv").read_text() == "x,name\n0.333333,a\n2,b\n"
    write_json(tmp_path / "d.json", {"b": np.float64(1.5), "a": np.arange(2)})
    assert (tmp_path / "d.json").read_text() == '{\n  "a": [\n    0,\n    1\n  ],\n  "b": 1.5\n}\n'



def test_columns_are_written_as_pandas_writes_their_frame(tmp_path):
    """Every kind of value a trials table holds, and the edge cases of the float format: the
    trials stage writes its tables without pandas and must write pandas' bytes."""
    rng = np.random.default_rng(0)
    n = 3000
    floats = rng.normal(size=n) * 10.0 ** rng.integers(-12, 12, n)
    floats[::17] = np.nan
    floats[1:9] = [-0.0, 0.0, np.inf, -np.inf, 1.0, 123456.5, 1234567.0, 0.1 + 0.2]
    commands = [None if k % 13 == 0 else int(rng.integers(3)) for k in range(n)]
    columns = {
        "side": np.array([["left", "right", "sa,fe", 'q"t', ""][k % 5] for k in range(n)],
                         dtype=object),
        "start": rng.integers(-10**12, 10**12, n),
        "x": floats,
        "command": np.array(commands, dtype=object),
        "collision": rng.random(n) < 0.5,
        "sensor_0": rng.random(n).astype(np.float32).astype(float),
    }
    frame = pd.DataFrame(columns)
    frame["command"] = pd.array(commands, dtype="Int64")
    write_csv(tmp_path / "pandas.csv", frame)
    write_columns_csv(tmp_path / "columns.csv", columns)
    assert (tmp_path / "columns.csv").read_bytes() == (tmp_path / "pandas.csv").read_bytes()
    assert pd.read_csv(tmp_path / "columns.csv").shape == (n, len(columns))


def test_written_files_get_the_usual_permissions(tmp_path):
    import os

    write_json(tmp_path / "d.json", {})
    mask = os.umask(0)
    os.umask(mask)
    assert (tmp_path / "d.json").stat().st_mode & 0o777 == 0o666 & ~mask
