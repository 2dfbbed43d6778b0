"""Random-walk collection: shapes, dtypes, ranges, consistency and determinism."""

from __future__ import annotations

import numpy as np
import pytest

from mcng.world.collect import collect_random_walk
from mcng.world.commands import STRAIGHT
from mcng.world.reward import RewardConfig as RewardConfig
from mcng.world.robot import RobotConfig

DTYPES = {
    "observations": (np.float32, (8,)), "next_observations": (np.float32, (8,)),
    "actions": (np.int8, ()), "collisions": (np.bool_, ()),
    "poses": (np.float64, (3,)), "next_poses": (np.float64, (3,)),
}
REWARD = {"straight": 1.0, "turn": 0.5, "collision": -1.0}
N = 300


@pytest.fixture(scope="module")
def walk() -> dict[str, np.ndarray]:
    return collect_random_walk(N, seed=4)


def test_keys_shapes_dtypes(walk):
    assert set(walk) == set(DTYPES)
    for key, (dtype, tail) in DTYPES.items():
        assert walk[key].dtype == dtype, key
        assert walk[key].shape == (N, *tail), key


def test_ranges(walk):
    for key in ("observations", "next_observations"):
        assert np.all((walk[key] >= 0) & (walk[key] <= 1))
    assert set(np.unique(walk["actions"])) == {0, 1, 2}
    assert np.all(np.abs(walk["poses"][:, 2]) <= np.pi)


def test_transitions_are_consistent(walk):
    """Each transition continues the last; the motion matches the command."""
    np.testing.assert_array_equal(walk["poses"][1:], walk["next_poses"][:-1])
    np.testing.assert_array_equal(walk["observations"][1:], walk["next_observations"][:-1])
    hit = walk["collisions"]
    assert 0 < hit.sum() < N  # the walk meets walls and moves freely
    moved = np.hypot(*(walk["next_poses"][:, :2] - walk["poses"][:, :2]).T)
    np.testing.assert_allclose(moved[~hit], RobotConfig().step_length, rtol=1e-9)
    np.testing.assert_array_equal(moved[hit], 0.0)


def test_same_seed_same_bytes(walk):
    again = collect_random_walk(N, seed=4)
    for key in DTYPES:
        assert walk[key].tobytes() == again[key].tobytes(), key
    other = collect_random_walk(50, seed=5)
    assert other["observations"].tobytes() != walk["observations"][:50].tobytes()


def test_respawn_after_consecutive_collisions():
    """After k collisions in a row the next transition starts elsewhere; otherwise it continues."""
    k = 2
    data = collect_random_walk(400, seed=1, respawn_after=k)
    streak, respawns = 0, 0
    for t in range(399):
        streak = streak + 1 if data["collisions"][t] else 0
        continues = np.array_equal(data["poses"][t + 1], data["next_poses"][t])
        assert continues != (streak == k), t
        if streak == k:
            streak, respawns = 0, respawns + 1
    assert respawns > 0


class RecordingProgress:
    def __init__(self) -> None:
        self.updates: list[int] = []
        self.closed = False

    def update(self, done: int) -> None:
        self.updates.append(done)

    def close(self) -> None:
        self.closed = True


def test_progress_is_reported():
    progress = RecordingProgress()
    collect_random_walk(20, seed=0, progress=progress)
    assert progress.updates[-1] == 20 and progress.closed


def test_the_walk_records_no_rewards_and_its_evaluation_follows_from_it(walk):
    """Why a reward edit does not collect the walks again (the collect stage takes no reward):
    train_sensorimotor evaluates the walk's commands and collisions under its own reward, the
    numbers the environment would have given each step."""
    assert "rewards" not in walk
    hit = walk["collisions"]
    expected = np.where(hit, -1.0, np.where(walk["actions"] == STRAIGHT, 1.0, 0.5))
    evaluated = RewardConfig.from_dict(REWARD).of_steps(walk["actions"], hit,
                                                          dtype=np.float64)
    np.testing.assert_array_equal(evaluated, expected)
    other = RewardConfig.from_dict({"turn": 0.8, "collision": -5.0}).of_steps(
        walk["actions"], hit, dtype=np.float64)
    np.testing.assert_array_equal(
        other, np.where(hit, -5.0, np.where(walk["actions"] == STRAIGHT, 1.0, 0.8)))
