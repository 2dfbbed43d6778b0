"""KheperaEnv: the Gymnasium contract, starts and goals, rewards, determinism."""

from __future__ import annotations

import math
import warnings

import numpy as np
import pytest
from gymnasium.utils.env_checker import check_env

from mcng.world.commands import LEFT, RIGHT, STRAIGHT
from mcng.world.env import KheperaEnv
from mcng.world.scenario import Scenario, default_scenario_path

REWARD = {"straight": 1.0, "turn": 0.25, "collision": -2.0}


def corridor() -> Scenario:
    """An empty arena with a start at each end, facing the other."""
    return Scenario(1.2, 0.8, 0.08, (), {"left": (0.1, 0.4, 0.0), "right": (1.1, 0.4, math.pi)},
                    {"left": 1.0, "right": 0.2})


def test_check_env_passes():
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")  # "no spec" for render modes: not a failure
        check_env(KheperaEnv(), skip_render_check=True)
        check_env(KheperaEnv(render_mode="rgb_array"))


def test_default_construction_uses_the_packaged_scenario():
    env = KheperaEnv()
    assert env.scenario.name == "paper"
    assert env.action_space.n == 3
    assert env.observation_space.shape == (8,) and env.observation_space.dtype == np.float32
    assert KheperaEnv(scenario=default_scenario_path()).scenario == env.scenario


@pytest.mark.parametrize("action", [True, False, np.True_, 3, -1, 1.0, "1"])
def test_a_step_refuses_what_is_not_one_of_the_three_commands(action):
    """Guards step's action check: a bool (an int to Python and to Discrete.contains) used to
    be taken as a command (True as straight ahead)."""
    env = KheperaEnv(corridor())
    env.reset(seed=0, options={"start": "left"})
    with pytest.raises(ValueError, match=rf"invalid action {action!r}: expected 0 \(left\)"):
        env.step(action)
    for command in (LEFT, STRAIGHT, RIGHT, np.int64(STRAIGHT)):
        env.step(command)


@pytest.mark.parametrize("section", ["robot", "camera", "reward"])
def test_unknown_keys_are_named(section):
    with pytest.raises(ValueError, match=f"{section}: unknown key 'bogus'"):
        KheperaEnv(**{section: {"bogus": 1}})


def test_start_sets_pose_and_goal_and_ends_at_the_goal_line():
    env = KheperaEnv(corridor(), reward=REWARD)
    obs, info = env.reset(seed=0, options={"start": "left"})
    np.testing.assert_allclose(info["pose"], (0.1, 0.4, 0.0))
    assert env.observation_space.contains(obs)
    steps_needed = math.ceil((1.0 - 0.1) / env.robot_config.step_length - 1e-9)
    for step in range(1, steps_needed + 1):
        obs, reward, terminated, truncated, info = env.step(STRAIGHT)
        assert reward == 1.0 and not truncated and not info["collision"]
        assert terminated == info["goal_reached"] == (step == steps_needed)


def test_pose_option_keeps_the_start_goal():
    env = KheperaEnv(corridor())
    _, info = env.reset(seed=0, options={"start": "right", "pose": (0.21, 0.4, math.pi)})
    assert not info["goal_reached"]
    *_, info = env.step(STRAIGHT)
    assert info["goal_reached"]
    _, info = env.reset(options={"pose": (0.5, 0.5, 1.0)})  # no start: no goal
    np.testing.assert_allclose(info["pose"], (0.5, 0.5, 1.0))
    with pytest.raises(ValueError, match="overlaps"):
        env.reset(options={"pose": (0.01, 0.4, 0.0)})
    with pytest.raises(ValueError, match="unknown start 'middle'"):
        env.reset(options={"start": "middle"})


def test_rewards_and_collision_termination():
    env = KheperaEnv(corridor(), reward=REWARD)
    env.reset(seed=1, options={"pose": (0.6, 0.4, 0.0)})
    assert env.step(LEFT)[1] == 0.25 and env.step(RIGHT)[1] == 0.25
    near_wall = (1.2 - env.robot_config.radius - 0.005, 0.4, 0.0)
    env.reset(options={"pose": near_wall})
    _, reward, terminated, _, info = env.step(STRAIGHT)
    assert (reward, terminated, info["collision"]) == (-2.0, True, True)

    lenient = KheperaEnv(corridor(), reward=REWARD, terminate_on_collision=False)
    lenient.reset(options={"pose": near_wall})
    _, reward, terminated, _, info = lenient.step(STRAIGHT)
    assert (reward, terminated, info["collision"]) == (-2.0, False, True)
    np.testing.assert_allclose(info["pose"], near_wall)


def test_random_reset_is_free_and_seeded():
    env = KheperaEnv()
    poses = []
    for seed in range(10):
        _, info = env.reset(seed=seed)
        assert not env.robot.colliding()
        assert info["pose"].dtype == np.float64 and info["pose"].shape == (3,)
        poses.append(info["pose"])
    _, info = env.reset(seed=3)
    np.testing.assert_array_equal(info["pose"], poses[3])
    assert len({tuple(p) for p in poses}) == 10


def rollout(seed: int, n: int = 30) -> bytes:
    env = KheperaEnv(terminate_on_collision=False)
    obs, _ = env.reset(seed=seed)
    chunks = [obs.tobytes()]
    actions = np.random.default_rng(99).integers(0, 3, n)
    for a in actions:
        obs, reward, _, _, info = env.step(int(a))
        chunks += [obs.tobytes(), np.float64(reward).tobytes(), info["pose"].tobytes()]
    return b"".join(chunks)


def test_same_seed_same_observations_byte_for_byte():
    assert rollout(7) == rollout(7)
    assert rollout(7) != rollout(8)


def test_render_rgb_array():
    env = KheperaEnv(render_mode="rgb_array")
    env.reset(seed=0)
    frame = env.render()
    assert frame.dtype == np.uint8 and frame.shape == (96, 96, 3)
    assert KheperaEnv().render() is None


@pytest.mark.parametrize(("action", "turn_deg"), [(LEFT, 12.0), (STRAIGHT, 0.0), (RIGHT, -12.0)])
def test_step_left_turns_the_heading_counterclockwise(action, turn_deg):
    """Through the environment, not only the robot: action 0 is the paper's left."""
    env = KheperaEnv(corridor())
    env.reset(seed=0, options={"pose": (0.6, 0.4, 0.5)})
    *_, info = env.step(action)
    heading = 0.5 + math.radians(turn_deg)
    assert info["pose"][2] == pytest.approx(heading)
    step = env.robot_config.step_length
    np.testing.assert_allclose(info["pose"][:2], (0.6 + step * math.cos(heading),
                                                  0.4 + step * math.sin(heading)))


@pytest.mark.parametrize(("pose", "reason"), [
    ((2, 2, 0), r"reset: pose \(2, 2, 0\) refused: pose \(2.0, 2.0\) is outside the arena"),
    ((-5, -5, 0), r"reset: pose \(-5, -5, 0\) refused: pose \(-5.0, -5.0\) is outside"),
    ((1.19, 0.4, 0.0), r"refused: the robot's disc .* overlaps the right wall"),
    ((0.5, 0.4, math.inf), r"refused: pose must be three finite numbers"),
])
def test_reset_refuses_poses_outside_the_arena_or_overlapping(pose, reason):
    with pytest.raises(ValueError, match=reason):
        KheperaEnv(corridor()).reset(options={"pose": pose})


@pytest.mark.parametrize(("reward", "key"), [
    ({"collision": "x"}, "reward.collision"),
    ({"turn": math.nan}, "reward.turn"),
    ({"straight": -math.inf}, "reward.straight"),
])
def test_reward_settings_must_be_finite_numbers(reward, key):
    with pytest.raises(ValueError, match=rf"{key}: expected a finite number"):
        KheperaEnv(corridor(), reward=reward)


def test_the_registered_id_makes_the_environment_and_passes_check_env():
    import gymnasium

    env = gymnasium.make("mcng/Khepera-v0", render_mode="rgb_array", max_episode_steps=5)
    assert isinstance(env.unwrapped, KheperaEnv)
    assert env.unwrapped.scenario.name == "paper"
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        check_env(env.unwrapped)
    env.reset(seed=0, options={"start": "right"})
    steps = 0
    truncated = terminated = False
    while not (terminated or truncated):
        _, _, terminated, truncated, _ = env.step(2)
        steps += 1
    assert steps <= 5  # the time limit given to make() ends the episode
