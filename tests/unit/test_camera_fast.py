"""The optimised camera against the straightforward one kept in ``camera_reference.py``."""

from __future__ import annotations

import numpy as np
import pytest
from camera_reference import reference_image, reference_observe

from mcng.world.camera import OmniCamera, uniform_uint16
from mcng.world.env import KheperaEnv
from mcng.world.robot import Robot


def poses_in_the_arena(n: int, seed: int) -> list[np.ndarray]:
    """Random free poses, and as many touching a wall or obstacle (the last free pose of a
    straight run into it), so that near, tall, clipped views are covered too."""
    env = KheperaEnv(terminate_on_collision=False)
    robot: Robot = env.robot
    rng = np.random.default_rng(seed)
    poses = []
    for _ in range(n):
        env.reset(seed=int(rng.integers(2 ** 31)))
        poses.append(env.pose)
        while not robot.step(1):  # drive straight until the step would collide
            pass
        poses.append(env.pose)
    return poses


def test_unread_pixels_do_not_reach_the_panorama():
    cam = OmniCamera(KheperaEnv().scenario)
    rng = np.random.default_rng(0)
    unread = np.ones(cam.config.image_size ** 2, dtype=bool)
    unread[cam._unwrapped_pixels] = False
    assert 0 < unread.sum() < unread.size
    for _ in range(20):
        image = rng.integers(0, 256, (cam.config.image_size,) * 2 + (3,), dtype=np.uint8)
        changed = image.copy().reshape(-1, 3)
        changed[unread] = rng.integers(0, 256, (int(unread.sum()), 3), dtype=np.uint8)
        np.testing.assert_array_equal(cam.unwrap(image),
                                      cam.unwrap(changed.reshape(image.shape)))


@pytest.mark.parametrize("camera", [{}, {"noise_std": 0.0, "lighting_jitter": 0.0},
                                    {"image_size": 64, "n_azimuth": 90, "n_radius": 16}])
def test_observations_equal_the_straightforward_camera(camera):
    env = KheperaEnv(camera=camera)
    cam = env.camera
    poses = poses_in_the_arena(25, seed=1)
    for i, pose in enumerate(poses):
        ours, theirs = np.random.default_rng(i), np.random.default_rng(i)
        fast = cam.observe(pose, ours)
        np.testing.assert_array_equal(fast, reference_observe(cam, pose, theirs))
        assert ours.random() == theirs.random()  # the same draws, in the same order
        full, images = cam.observe(pose, np.random.default_rng(i), return_images=True)
        np.testing.assert_array_equal(full, fast)
        np.testing.assert_array_equal(images["omni"],
                                      reference_image(cam, pose, np.random.default_rng(i)))


def test_env_steps_equal_the_straightforward_camera():
    """A whole episode with collisions: the env's observations are the reference's."""
    env = KheperaEnv(terminate_on_collision=False)
    obs, _ = env.reset(seed=7)
    actions = np.random.default_rng(7).integers(0, 3, 400)
    shadow = np.random.default_rng()
    collisions = 0
    for a in actions:
        shadow.bit_generator.state = env.np_random.bit_generator.state
        obs, _, _, _, info = env.step(int(a))
        collisions += info["collision"]
        np.testing.assert_array_equal(obs, reference_observe(env.camera, env.pose, shadow))
    assert collisions > 10


def test_env_jobs_import_no_statistics_or_plotting():
    """The simulator's jobs start without scipy.stats, pandas or matplotlib.  (numba's first
    kernel imports scipy.linalg, to check for BLAS, and with it SciPy's array-API layer; so the
    camera's noise table takes ``scipy.special.ndtri`` for little more.)"""
    import subprocess
    import sys

    code = ("import sys\nfrom mcng.world.env import KheperaEnv\n"
            "from mcng.learning.sensorimotor import train_online\n"
            "from mcng.learning.gas import NeuralGas\nKheperaEnv().reset(seed=0)\n"
            # The trials stage's modules too: it writes its tables without pandas.
            "from mcng.experiment.trials import chosen_trial_columns\n"
            "from mcng.experiment.approach import safe_trial_steps\n"
            "from mcng.common.io import write_columns_csv\n"
            "from mcng.pipeline.intermediates import load_intermediate\n"
            "print(sorted(m for m in ('scipy.stats', 'pandas', 'matplotlib')\n"
            "              if m in sys.modules))")
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True,
                         check=True)
    assert out.stdout.strip() == "[]"


def test_the_noise_is_the_generators_own_public_draws():
    """A frame's noise indexes the noise table with the values ``rng.integers(0, 2**16,
    3 * pixels, dtype=uint16)`` draws right after the lighting gain, and leaves the generator
    where that call leaves it: the stream is NumPy's public one.  With the table replaced by
    the low or the high byte of its index, the pixels outside the mirror (black at any gain)
    show the draws themselves."""
    env = KheperaEnv()
    env.reset(seed=3)
    cam = env.camera
    outside = cam._az_idx < 0
    assert outside.sum() > 1000
    draws_of = {"low": lambda d: d & 0xFF, "high": lambda d: d >> 8}
    for seed, (name, part) in enumerate(draws_of.items()):
        cam._noise_table[:] = part(np.arange(2 ** 16))  # in place: the kernels read this array
        rng, copy = np.random.default_rng(seed), np.random.default_rng(seed)
        image = cam.render(env.pose, rng).reshape(-1, 3)
        copy.random()  # the lighting gain
        draws = copy.integers(0, 2 ** 16, size=image.size, dtype=np.uint16).reshape(-1, 3)
        np.testing.assert_array_equal(image[outside], part(draws[outside]), err_msg=name)
        assert_same_stream(rng, copy)
        cam.observe(env.pose, rng)  # the fast path draws the same
        copy.random()
        copy.integers(0, 2 ** 16, size=image.size, dtype=np.uint16)
        assert_same_stream(rng, copy)


def assert_same_stream(rng: np.random.Generator, other: np.random.Generator) -> None:
    """The two generators are in the same state, and so draw the same from here on.  The half
    of a 64-bit output kept for a 32-bit draw counts only while one is pending
    (``has_uint32``): NumPy never reads it otherwise."""
    state, other_state = rng.bit_generator.state, other.bit_generator.state
    assert state["has_uint32"] == other_state["has_uint32"]
    if not state["has_uint32"]:
        state, other_state = ({k: v for k, v in s.items() if k != "uinteger"}
                              for s in (state, other_state))
    assert state == other_state
    np.testing.assert_array_equal(copy_of(rng).integers(0, 2 ** 32, 64, dtype=np.uint32),
                                  copy_of(other).integers(0, 2 ** 32, 64, dtype=np.uint32))


def copy_of(rng: np.random.Generator) -> np.random.Generator:
    """A generator in ``rng``'s state, drawing without moving ``rng`` on."""
    twin = np.random.Generator(type(rng.bit_generator)())
    twin.bit_generator.state = rng.bit_generator.state
    return twin


@pytest.mark.parametrize("n", [4, 7, 8, 27_648])
def test_the_raw_draws_are_numpys_uint16_draws(n: int) -> None:
    """uniform_uint16 gives the values, and leaves the state, of rng.integers' 16-bit draws,
    call after call, for a count whose 32-bit halves fill whole 64-bit outputs."""
    ours, numpys = np.random.default_rng(11), np.random.default_rng(11)
    for _ in range(3):
        np.testing.assert_array_equal(uniform_uint16(ours, n),
                                      numpys.integers(0, 2 ** 16, n, dtype=np.uint16))
        assert_same_stream(ours, numpys)
