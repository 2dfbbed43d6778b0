"""Intermediate files: declared layouts checked on load; damage named with the file and a fix."""

from __future__ import annotations

import json
import zipfile

import numpy as np
import pytest

from mcng.common.io import save_npz
from mcng.learning.gas import NeuralGas
from mcng.learning.sensorimotor import SensorimotorArchitecture
from mcng.pipeline.intermediates import (
    DIMENSION,
    GAS,
    RANDOM_WALK,
    SENSORIMOTOR,
    IntermediateError,
    layout_problem,
    load_intermediate,
    load_trials,
)
from mcng.pipeline.stagelog import read_resources, stage_log
from mcng.world.collect import collect_random_walk

T = 40


def walk() -> dict[str, np.ndarray]:
    rng = np.random.default_rng(0)
    return {
        "observations": rng.random((T, 8), dtype=np.float32),
        "next_observations": rng.random((T, 8), dtype=np.float32),
        "actions": rng.integers(0, 3, T).astype(np.int8),
        "collisions": np.zeros(T, bool),
        "poses": rng.random((T, 3)),
        "next_poses": rng.random((T, 3)),
    }


def remedy(path) -> str:
    return rf"{path}: damaged random walk \(.*\); delete {path} and run the workflow again: " \
        "the collect stage will recompute it"


def test_a_good_file_loads(tmp_path):
    path = tmp_path / "random_walk.npz"
    save_npz(path, walk())
    loaded = load_intermediate(path, RANDOM_WALK)
    np.testing.assert_array_equal(loaded["observations"], walk()["observations"])


def test_the_layouts_match_what_the_library_writes():
    assert layout_problem(collect_random_walk(30, seed=1), RANDOM_WALK, {"F": 8}) is None
    arch = SensorimotorArchitecture(5, random_state=0)
    arch.learn(0, 1, 2, 1.0)
    online = {"situation": np.zeros(4, np.int64), "command": np.ones(4, np.int64),
              "next_situation": np.zeros(4, np.int64), "reward": np.ones(4),
              "collision": np.zeros(4, bool), "goal_reached": np.zeros(4, bool),
              "episode_end": np.zeros(4, bool), "pose": np.zeros((4, 3))}
    arrays = {**arch.to_arrays(), **{f"online_{k}": v for k, v in online.items()}}
    assert layout_problem(arrays, SENSORIMOTOR, {"A": 3, "N": 5}) is None


def _truncate(path):
    path.write_bytes(path.read_bytes()[: path.stat().st_size // 2])


def _empty(path):
    path.write_bytes(b"")


def _flip(path):
    data = bytearray(path.read_bytes())
    with zipfile.ZipFile(path) as archive:
        info = archive.getinfo("observations.npy")
    # A byte in the middle of the member's compressed data (past its local header).
    data[info.header_offset + 30 + len(info.filename) + info.compress_size // 2] ^= 0xFF
    path.write_bytes(bytes(data))


@pytest.mark.parametrize("damage", [_truncate, _empty, _flip], ids=["truncated", "empty", "flip"])
def test_unreadable_files_name_the_file_and_what_to_do(tmp_path, damage):
    path = tmp_path / "random_walk.npz"
    save_npz(path, walk())
    damage(path)
    with pytest.raises(IntermediateError, match=remedy(path)):
        load_intermediate(path, RANDOM_WALK)


@pytest.mark.parametrize(("edit", "problem"), [
    (lambda w: w.pop("collisions"), "missing 'collisions'"),
    (lambda w: w.update(observations=w["observations"][:, :7]),
     r"'observations' has shape \(40, 7\), expected \(T, F\) with F = 8"),
    (lambda w: w.update(actions=w["actions"].astype(float)),
     "'actions' has dtype float64, expected int8"),
    (lambda w: w.update(collisions=w["collisions"][:-1]),
     r"'collisions' has shape \(39,\), expected \(T,\) with T = 40"),
    (lambda w: w.update(poses=w["poses"][:, None]), r"'poses' has shape \(40, 1, 3\)"),
    (lambda w: w["poses"].__setitem__((0, 0), np.inf), "'poses' holds infinite values"),
    # Well-formed but for a NaN: it used to pass and fail later without naming the file.
    (lambda w: w["observations"].__setitem__((3, 5), np.nan),
     r"'observations' holds NaN at index \(3, 5\), where the layout expects finite values"),
    (lambda w: w["poses"].__setitem__((slice(None), 2), np.nan),
     r"'poses' holds NaN at index \(0, 2\) and 39 more"),
])
def test_arrays_of_the_wrong_layout_are_refused(tmp_path, edit, problem):
    arrays = walk()
    edit(arrays)
    path = tmp_path / "random_walk.npz"
    save_npz(path, arrays)
    with pytest.raises(IntermediateError, match=problem) as raised:
        load_intermediate(path, RANDOM_WALK)
    assert str(path) in str(raised.value) and "delete" in str(raised.value)


def gas_arrays(control: str) -> dict[str, np.ndarray]:
    """A trained gas's file as the train_gas stage writes it."""
    gas = NeuralGas(n_units=5, steps=200, control=control, random_state=0,
                    **({} if control == "none" else {"m": 0.5, "d_eff": 2.0}))
    gas.fit(np.random.default_rng(0).random((50, 8)))
    return {"prototypes": gas.prototypes_, "winner_counts": gas.winner_counts_,
            "entropy_trace": gas.entropy_trace_, "m": np.float64(gas.m),
            "d_eff": np.float64(np.nan if gas.d_eff is None else gas.d_eff),
            "n_units": np.int64(gas.n_units), "steps": np.int64(gas.steps),
            "lambda_final": np.float64(gas.lambda_final),
            "capped_fraction": np.float64(gas.capped_fraction_),
            "rate_ratio": np.float64(gas.rate_ratio_),
            "eps0_scale": np.float64(gas.eps0_scale_)}


@pytest.mark.parametrize("control", ["none", "literal", "smoothed"])
def test_nan_is_refused_in_a_gas_file_except_where_a_value_does_not_apply(tmp_path, control):
    """Guards the layout check's NaN refusal on the gas file, and the two scalars that are NaN
    by design (d_eff of a plain net, eps0_scale off the literal rule): these must still load."""
    path = tmp_path / "gas_ng.npz"
    arrays = gas_arrays(control)
    save_npz(path, arrays)
    assert load_intermediate(path, GAS, N=5)["n_units"] == 5
    arrays["prototypes"][2, 1] = np.nan
    save_npz(path, arrays)
    with pytest.raises(IntermediateError, match=rf"{path}: damaged trained gas \('prototypes' "
                       r"holds NaN at index \(2, 1\), where the layout expects finite"):
        load_intermediate(path, GAS, N=5)


def test_a_missing_file_says_which_stage_writes_it(tmp_path):
    with pytest.raises(IntermediateError, match=r"random walk missing; .* collect stage"):
        load_intermediate(tmp_path / "nope.npz", RANDOM_WALK)


def test_sizes_fixed_by_the_caller_must_match(tmp_path):
    arch = SensorimotorArchitecture(5, random_state=0)
    arrays = arch.to_arrays()
    arrays.update({f"online_{k}": np.zeros(0, dtype) for k, dtype in (
        ("situation", np.int64), ("command", np.int64), ("next_situation", np.int64),
        ("reward", float), ("collision", bool), ("goal_reached", bool),
        ("episode_end", bool))})
    arrays["online_pose"] = np.zeros((0, 3))
    path = tmp_path / "sensorimotor.npz"
    save_npz(path, arrays)
    assert load_intermediate(path, SENSORIMOTOR, N=5)["visits"].shape == (5, 3)
    with pytest.raises(IntermediateError, match="with N = 30"):
        load_intermediate(path, SENSORIMOTOR, N=30)


def dimension_result() -> dict:
    return {"dimension": 4, "fit_intercept": -1.5, "n_points": 100, "n_pairs": 4950,
            "theiler_window": 10, "radii": [0.1, 0.2], "correlation_sums": [0.01, 0.04],
            "local_slopes": [2.0, 2.0], "fit_range": [0.1, 0.2]}


def test_json_intermediates_are_checked_too(tmp_path):
    path = tmp_path / "dimension.json"
    path.write_text(json.dumps(dimension_result()))
    assert load_intermediate(path, DIMENSION)["dimension"] == 4  # a whole float written as 4
    path.write_text(json.dumps({**dimension_result(), "dimension": "four"}))
    with pytest.raises(IntermediateError, match="'dimension' has dtype <U4, expected float64"):
        load_intermediate(path, DIMENSION)
    broken = {k: v for k, v in dimension_result().items() if k != "radii"}
    path.write_text(json.dumps(broken))
    with pytest.raises(IntermediateError, match=r"missing 'radii'.*dimension stage"):
        load_intermediate(path, DIMENSION)
    path.write_text(json.dumps(dimension_result())[:30])
    with pytest.raises(IntermediateError, match="unreadable: JSONDecodeError"):
        load_intermediate(path, DIMENSION)


def test_trial_records_need_their_columns(tmp_path):
    path = tmp_path / "trials_ng.csv"
    path.write_text("side,start,step\nleft,0,0\n")
    with pytest.raises(IntermediateError, match=r"missing columns \['x', 'y'.*trials stage"):
        load_trials(path)
    path.write_text("")
    with pytest.raises(IntermediateError, match="unreadable: EmptyDataError"):
        load_trials(path)


def test_stage_log_records_the_traceback_of_a_failure(tmp_path):
    log_path = tmp_path / "stage.log"
    with pytest.raises(IntermediateError), stage_log(log_path) as log:
        log.write("started\n")
        load_intermediate(tmp_path / "absent.npz", RANDOM_WALK)
    text = log_path.read_text()
    assert text.startswith("started\n")
    assert "Traceback" in text and "IntermediateError" in text and "absent.npz" in text
    assert read_resources(log_path) is None  # a failed stage reports no resources
    with stage_log(log_path) as log:
        log.write("fine\n")
    lines = log_path.read_text().splitlines()
    # Between them, where this process's kernel calls went, if it made any (this one may have).
    assert lines[0] == "fine"
    assert all(line.startswith("kernels: ") for line in lines[1:-1])
    assert lines[-1].startswith("stage done: ")
