"""Gymnasium finds ``mcng/Khepera-v0`` the way its users expect (after ``import mcng``, or by
Gymnasium's ``module:id`` form), and registering loads neither the simulator nor numba."""

from __future__ import annotations

import os
import subprocess
import sys
import textwrap

import gymnasium
import numpy as np
import pytest

import mcng


def _python(code: str) -> subprocess.CompletedProcess[str]:
    """Run ``code`` in a fresh interpreter with this one's path."""
    return subprocess.run([sys.executable, "-c", textwrap.dedent(code)], capture_output=True,
                          text=True, timeout=120,
                          env={**os.environ, "PYTHONPATH": os.pathsep.join(filter(None, sys.path))})


def test_import_mcng_registers_without_the_simulator() -> None:
    result = _python("""
        import sys
        import mcng
        import gymnasium as gym
        spec = gym.spec("mcng/Khepera-v0")
        loaded = sorted(name for name in sys.modules
                        if name.split(".")[0] in ("numba", "pymunk", "cv2")
                        or name.startswith("mcng.world"))
        print(spec.entry_point, loaded)
    """)
    assert result.returncode == 0, result.stderr
    assert result.stdout.strip() == "mcng.world.env:KheperaEnv []"


def test_gymnasium_then_mcng_registers_without_the_simulator() -> None:
    result = _python("""
        import sys
        import gymnasium as gym
        import mcng
        spec = gym.spec("mcng/Khepera-v0")
        print(spec.entry_point, "mcng.world.env" in sys.modules, "numba" in sys.modules)
    """)
    assert result.returncode == 0, result.stderr
    assert result.stdout.split() == ["mcng.world.env:KheperaEnv", "False", "False"]


def test_module_form_of_the_id_needs_no_import_of_mcng() -> None:
    # gymnasium.make("module:id") imports the module first: the one line a user can type.
    result = _python("""
        import gymnasium as gym
        env = gym.make("mcng:mcng/Khepera-v0")
        observation, info = env.reset(seed=0)
        print(env.spec.id, observation.shape)
    """)
    assert result.returncode == 0, result.stderr
    assert result.stdout.split() == ["mcng/Khepera-v0", "(8,)"]


@pytest.fixture()
def unregistered() -> None:
    """The registry without mcng's id, for the test; restored after it."""
    saved = gymnasium.registry.pop(mcng.ENV_ID, None)
    yield
    gymnasium.registry.pop(mcng.ENV_ID, None)
    if saved is not None:
        gymnasium.registry[mcng.ENV_ID] = saved


@pytest.mark.usefixtures("unregistered")
def test_register_envs_registers_a_working_env() -> None:
    assert mcng.ENV_ID not in gymnasium.registry
    mcng.register_envs()
    mcng.register_envs()  # again: no second registration (Gymnasium would warn)
    assert gymnasium.spec(mcng.ENV_ID).entry_point == mcng.ENTRY_POINT
    env = gymnasium.make(mcng.ENV_ID, max_episode_steps=3)
    observation, info = env.reset(seed=0)
    assert observation.shape == (8,) and observation.dtype == np.float32
    again, _ = env.reset(seed=0)
    np.testing.assert_array_equal(observation, again)
    observation, _, _, truncated, info = env.step(1)
    assert not truncated  # 1 of max_episode_steps=3
    assert env.observation_space.contains(observation)
    assert set(info) >= {"pose", "collision", "goal_reached"}
    env.close()


def test_the_entry_point_names_the_environment_class() -> None:
    from mcng.world.env import KheperaEnv

    module, _, name = mcng.ENTRY_POINT.partition(":")
    assert getattr(sys.modules[module], name) is KheperaEnv
