"""Shared trial frames answer every reset and step exactly as the simulator does."""

from __future__ import annotations

import numpy as np
import pandas as pd
import pytest

from mcng.common.io import save_npz
from mcng.experiment.shared_frames import FrameTree, SharedFrames
from mcng.experiment.trials import run_trial_set
from mcng.learning.sensorimotor import SensorimotorArchitecture
from mcng.pipeline.intermediates import TRIAL_FRAMES, load_intermediate
from mcng.world.commands import LEFT, RIGHT, STRAIGHT
from mcng.world.env import KheperaEnv

# Command sequences from two starts: shared prefixes, branches at the start and late, a start
# visited again after the other (so the environment must be put back at the branch point), and
# runs into the first obstacle (collisions end nothing here: terminate_on_collision is off).
S, L, R = STRAIGHT, LEFT, RIGHT
RUNS = [
    ("left", 3, [S] * 12),
    ("left", 3, [S] * 6 + [L, L, S]),
    ("right", 5, [S, S, R, S]),
    ("left", 3, [S] * 6 + [L, R, S, S]),
    ("left", 3, [R, R, S]),
    ("right", 5, [S, S, R, S, L]),
    ("left", 3, [S] * 20),
    ("left", 4, [S, S]),  # another seed: another root
]


def plain_env(**kwargs) -> KheperaEnv:
    return KheperaEnv(terminate_on_collision=False, **kwargs)


def run(env, start: str, seed: int, commands: list[int]) -> list[tuple]:
    """Every answer of a reset and its commands, as comparable tuples."""
    observation, info = env.reset(seed=seed, options={"start": start})
    answers = [(observation, info)]
    for command in commands:
        answers.append(env.step(command))
    return answers


def assert_same(got: list[tuple], want: list[tuple]) -> None:
    assert len(got) == len(want)
    for answer, expected in zip(got, want, strict=True):
        assert len(answer) == len(expected)
        for value, wanted in zip(answer, expected, strict=True):
            if isinstance(wanted, dict):
                assert value.keys() == wanted.keys()
                np.testing.assert_array_equal(value["pose"], wanted["pose"], strict=True)
                assert {k: v for k, v in value.items() if k != "pose"} == {
                    k: v for k, v in wanted.items() if k != "pose"}
            elif isinstance(wanted, np.ndarray):
                np.testing.assert_array_equal(value, wanted, strict=True)
            else:
                assert type(value) is type(wanted) and value == wanted


def distinct_frames(runs) -> int:
    prefixes = {(start, seed, tuple(commands[:k]))
                for start, seed, commands in runs for k in range(len(commands) + 1)}
    return len(prefixes)


def test_shared_frames_answer_every_reset_and_step_as_the_environment_does():
    shared = SharedFrames(plain_env())
    for start, seed, commands in RUNS:
        assert_same(run(shared, start, seed, commands), run(plain_env(), start, seed, commands))
    assert shared.answered == sum(len(commands) + 1 for _, _, commands in RUNS)
    assert shared.simulated == len(shared.tree) == distinct_frames(RUNS)
    assert shared.simulated < shared.answered


def test_a_saved_tree_answers_in_a_new_process_as_the_one_that_met_the_frames(tmp_path):
    first = SharedFrames(plain_env())
    for start, seed, commands in RUNS[:4]:
        run(first, start, seed, commands)
    path = tmp_path / "trial_frames.npz"
    save_npz(path, first.tree.to_arrays())
    tree = FrameTree.from_arrays(load_intermediate(path, TRIAL_FRAMES))
    assert tree.inherited == len(tree) == len(first.tree)

    later = SharedFrames(plain_env(), tree)  # an environment never reset: all state restored
    for start, seed, commands in RUNS:
        assert_same(run(later, start, seed, commands), run(plain_env(), start, seed, commands))
    assert later.simulated == distinct_frames(RUNS) - distinct_frames(RUNS[:4])
    np.testing.assert_array_equal(FrameTree.from_arrays(later.tree.to_arrays()).to_arrays()[
        "observation"], later.tree.to_arrays()["observation"])


def test_a_tree_answers_under_another_reward_with_that_reward():
    other = {"straight": 1.0, "turn": 0.8, "collision": -5.0}
    first = SharedFrames(plain_env())
    for start, seed, commands in RUNS:
        run(first, start, seed, commands)
    shared = SharedFrames(plain_env(reward=other), first.tree)
    for start, seed, commands in RUNS:
        assert_same(run(shared, start, seed, commands),
                    run(plain_env(reward=other), start, seed, commands))
    assert shared.simulated == 0


def test_a_tree_of_another_world_is_refused():
    tree = SharedFrames(plain_env()).tree
    with pytest.raises(ValueError, match="another world"):
        SharedFrames(plain_env(camera={"noise_std": 2.0}), tree)
    with pytest.raises(ValueError, match="another world"):
        SharedFrames(plain_env(robot={"step_length": 0.02}), tree)


def test_a_reset_without_a_seed_and_a_step_before_any_reset_are_refused():
    shared = SharedFrames(plain_env())
    with pytest.raises(RuntimeError, match="before reset"):
        shared.step(STRAIGHT)
    with pytest.raises(ValueError, match="needs a seed"):
        shared.reset(options={"start": "left"})


def random_architecture(seed: int) -> SensorimotorArchitecture:
    rng = np.random.default_rng(seed)
    architecture = SensorimotorArchitecture(4, random_state=seed)
    n = 200
    architecture.learn_batch(rng.integers(0, 4, n), rng.integers(0, 3, n), rng.integers(0, 4, n),
                             rng.choice([1.0, 0.5, -1.0], n), rng.random(n) < 0.1)
    return architecture


def classify(observation: np.ndarray) -> int:
    # Four situations by how much yellow is ahead: nets' paths part where their choices do.
    return min(int(observation[1:3].mean() * 8), 3)


def test_trial_sets_of_several_nets_through_shared_frames_are_the_simulators():
    starts = {"left": np.array([[0.2, 0.6, 0.0], [0.21, 0.62, 0.1]]),
              "right": np.array([[0.2, 0.95, 0.0]])}
    shared = SharedFrames(KheperaEnv())
    for depth, seed in ((1, 1), (3, 1), (3, 2)):
        got = run_trial_set(shared, random_architecture(seed), classify, starts, 25,
                            depth=depth, seed=7)
        want = run_trial_set(KheperaEnv(), random_architecture(seed), classify, starts, 25,
                             depth=depth, seed=7)
        pd.testing.assert_frame_equal(got, want, check_exact=True)
    assert shared.simulated < shared.answered
