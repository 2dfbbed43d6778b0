"""``KheperaEnv``: the Khepera in its arena as a Gymnasium environment.

Observations are the camera's receptive-field values (8 floats in [0, 1]); actions the
paper's three commands (0 left, 1 straight, 2 right; see :mod:`mcng.world.robot` for the sign
convention).  The reward is the paper's evaluation signal: ``straight`` for a straight step,
``turn`` for a turn, ``collision`` for a step that hit something (instead of the other two).

An episode started with ``options={"start": name}`` has the goal line of that start and
terminates when the robot crosses it; any episode terminates at a collision when
``terminate_on_collision`` is set.  There is no time limit here (``truncated`` is always
False): wrap the environment in ``gymnasium.wrappers.TimeLimit`` for one.

All randomness (random start poses, pixel noise, lighting) comes from ``self.np_random``,
so ``reset(seed=s)`` followed by the same actions gives the same observations, byte for byte.
"""

from __future__ import annotations

import hashlib
from collections.abc import Mapping
from dataclasses import dataclass
from pathlib import Path
from typing import Any, ClassVar

import gymnasium as gym
import numpy as np
from gymnasium import spaces

from mcng import register_envs
from mcng.world.camera import CameraConfig, OmniCamera
from mcng.world.commands import N_COMMANDS
from mcng.world.config_sections import config_from_dict
from mcng.world.reward import RewardConfig
from mcng.world.robot import Robot, RobotConfig
from mcng.world.scenario import Scenario, default_scenario_path, load_scenario

_MAX_POSE_DRAWS = 10_000


@dataclass(frozen=True)
class EnvState:
    """What a :class:`KheperaEnv`'s next step depends on besides its command: the robot's pose,
    the state of the generator of the pixel noise and lighting, and the start (its goal line)."""

    pose: tuple[float, float, float]
    generator_state: Mapping[str, Any]
    start: str | None


def step_info(pose: np.ndarray, collision: bool, goal_reached: bool) -> dict[str, Any]:
    """The ``info`` of a reset or a step."""
    return {"pose": pose, "collision": bool(collision), "goal_reached": bool(goal_reached)}


def resolve_scenario(scenario: Scenario | str | Path | None) -> Scenario:
    """A scenario object from an object, a path, or None (the packaged default)."""
    if isinstance(scenario, Scenario):
        return scenario
    return load_scenario(default_scenario_path() if scenario is None else scenario)


class KheperaEnv(gym.Env):
    """A Khepera I with an omnidirectional camera among yellow obstacles.

    Registered as ``mcng/Khepera-v0`` (:func:`mcng.register_envs`): after ``import gymnasium``
    and ``import mcng``, ``gymnasium.make("mcng/Khepera-v0", scenario=...,
    render_mode="rgb_array")`` builds one
    (keyword arguments as below; ``max_episode_steps=`` adds gymnasium's time limit).

    **Action space** ``Discrete(3)``: the paper's motor commands, each a turn on the spot
    followed by a move of ``robot.step_length`` (2.1 cm): 0 turns left (the heading
    increases by ``robot.turn_deg``, 12°, counterclockwise; the paper's φ = −12°),
    1 goes straight, 2 turns right.

    **Observation space** ``Box(0, 1, (n_fields,), float32)``: the mean yellowness of each
    receptive field of the camera's blue–yellow map (8 by default: 4 of 15° in front,
    4 of 75° at the sides and back; 1 means yellow fills the field at nominal lighting).
    The image behind it is rendered, unwrapped with OpenCV and colour-transformed every
    step (:mod:`mcng.world.camera`), with per-frame lighting gain and pixel noise.

    **Rewards**: the paper's evaluation signal, ``reward.straight`` (1.0) for a straight step,
    ``reward.turn`` (0.5) for a turn, ``reward.collision`` (−1.0) instead of either when the
    move hit a wall or an obstacle (the move is then undone; the turn is kept).

    **Start state**: ``reset(options={"start": name})`` places the robot at a named start of
    the scenario (``left``, ``right``, or a safe start) with that start's goal line;
    ``options={"pose": (x, y, heading)}`` at a given pose (refused, naming the reason, unless
    the robot's disc is inside the arena and clear of every obstacle); with neither, at a
    pose drawn uniformly among free poses from the seeded generator, without a goal.

    **Episode end**: ``terminated`` when the robot crosses the start's goal line, or at a
    collision if ``terminate_on_collision`` (default True); ``truncated`` is always False
    here (no time limit of its own).

    ``info`` holds ``pose`` (x, y, heading), ``collision`` and ``goal_reached``.

    **Blind** (``blind=True``): no camera; every observation is empty (zero fields) and
    ``render`` returns None.  The same episodes, for a controller that reads the pose.
    """

    metadata: ClassVar[dict[str, Any]] = {"render_modes": ["rgb_array"], "render_fps": 10}

    def __init__(
        self,
        scenario: Scenario | str | Path | None = None,
        robot: Mapping[str, Any] | None = None,
        camera: Mapping[str, Any] | None = None,
        reward: Mapping[str, Any] | None = None,
        terminate_on_collision: bool = True,
        render_mode: str | None = None,
        blind: bool = False,
    ) -> None:
        if render_mode is not None and render_mode not in self.metadata["render_modes"]:
            raise ValueError(f"render_mode must be one of {self.metadata['render_modes']} "
                             f"or None, got {render_mode!r}")
        self.scenario = resolve_scenario(scenario)
        self.robot_config = config_from_dict(RobotConfig, robot, "robot")
        self.camera_config = config_from_dict(CameraConfig, camera, "camera")
        self.reward_config = config_from_dict(RewardConfig, reward, "reward")
        self.terminate_on_collision = bool(terminate_on_collision)
        self.render_mode = render_mode
        self.robot = Robot(self.scenario, self.robot_config)
        # Blind: no camera, empty observations. For a controller that reads the pose, not the
        # view (mcng.world.perfect_planner): rendering is most of a step's cost.
        self.camera = None if blind else OmniCamera(self.scenario, self.camera_config)
        n_fields = 0 if blind else len(self.camera_config.receptive_fields)
        self.action_space = spaces.Discrete(N_COMMANDS)
        self.observation_space = spaces.Box(0.0, 1.0, (n_fields,), dtype=np.float32)
        self.start: str | None = None

    # --- gymnasium API -----------------------------------------------------------------------

    def reset(self, *, seed: int | None = None, options: dict[str, Any] | None = None
              ) -> tuple[np.ndarray, dict[str, Any]]:
        """Place the robot and return the first observation.

        ``options`` may hold ``start`` (a start name: its pose, and the goal line at the far
        end) and/or ``pose`` ((x, y, heading), m and rad: overrides the start's pose but keeps
        its goal, e.g. for jittered starts).  With neither, the pose is drawn uniformly among
        collision-free poses from the seeded generator, and there is no goal.
        """
        super().reset(seed=seed)
        options = dict(options or {})
        unknown = sorted(set(options) - {"start", "pose"})
        if unknown:
            raise ValueError(f"reset: unknown option {unknown[0]!r} (expected 'start', 'pose')")
        self.start = options.get("start")
        if self.start is not None and self.start not in self.scenario.starts:
            raise ValueError(f"reset: unknown start {self.start!r}; "
                             f"scenario has {sorted(self.scenario.starts)}")
        if "pose" in options:
            self._place(options["pose"])
        elif self.start is not None:
            self._place(self.scenario.starts[self.start])
        else:
            self._place_randomly()
        return self._observe(), self._info(collision=False)

    def step(self, action: int) -> tuple[np.ndarray, float, bool, bool, dict[str, Any]]:
        """Execute a motor command; ``(obs, reward, terminated, truncated, info)``."""
        # The plain-int test first: Discrete.contains costs as much as the robot's move.  A bool
        # is an int to Python and to Discrete.contains, but no command: True would go straight.
        if isinstance(action, bool | np.bool_) or (
                not (type(action) is int and 0 <= action < 3)
                and not self.action_space.contains(action)):
            raise ValueError(f"invalid action {action!r}: expected 0 (left), 1 (straight) "
                             "or 2 (right)")
        action = int(action)
        collision = self.robot.step(action)
        info = self._info(collision)
        reward, terminated = self.outcome(action, collision, info["goal_reached"])
        return self._observe_at(info["pose"]), reward, terminated, False, info

    def outcome(self, action: int, collision: bool, goal_reached: bool) -> tuple[float, bool]:
        """The reward and ``terminated`` of a step of ``action`` that ended as given."""
        terminated = goal_reached or (collision and self.terminate_on_collision)
        return self.reward_config(action, collision), bool(terminated)

    def state(self) -> EnvState:
        """Everything the next step depends on besides its command (see :meth:`restore`)."""
        return EnvState(tuple(self.robot.pose.tolist()), self.np_random.bit_generator.state,
                        self.start)

    def restore(self, state: EnvState) -> None:
        """Put the environment back in ``state`` (from :meth:`state`): the steps from there
        give what they gave from there before, bit for bit."""
        self.robot.set_pose(state.pose)
        self.np_random.bit_generator.state = state.generator_state
        self.start = state.start

    def world_fingerprint(self) -> str:
        """A digest of everything a frame depends on besides the pose, the generator's state
        and the command: the scenario, the robot and the camera (not the reward)."""
        world = repr((self.scenario, self.robot_config, self.camera_config))
        return hashlib.sha256(world.encode()).hexdigest()

    def render(self) -> np.ndarray | None:
        """The current omnidirectional RGB image (``rgb_array`` mode), noise-free."""
        if self.render_mode != "rgb_array" or self.camera is None:
            return None
        return self.camera.render(self.robot.pose).copy()

    # --- helpers -----------------------------------------------------------------------------

    @property
    def pose(self) -> np.ndarray:
        """The robot's pose (x, y, heading)."""
        return self.robot.pose

    def _observe(self) -> np.ndarray:
        return self._observe_at(self.robot.pose)

    def _observe_at(self, pose: np.ndarray) -> np.ndarray:
        if self.camera is None:
            return np.zeros(0, dtype=np.float32)
        return self.camera.observe(pose, self.np_random)

    def _info(self, collision: bool) -> dict[str, Any]:
        pose = self.robot.pose
        goal = self.start is not None and self.scenario.goal_reached(self.start, pose[0])
        return step_info(pose, collision, goal)

    def _place(self, pose: Any) -> None:
        problem = self.robot.placement_problem(pose)
        if problem is not None:
            raise ValueError(f"reset: pose {pose!r} refused: {problem}")
        self.robot.set_pose(pose)

    def _place_randomly(self) -> None:
        r, sc = self.robot_config.radius, self.scenario
        for _ in range(_MAX_POSE_DRAWS):
            x, y = self.np_random.uniform((r, r), (sc.width - r, sc.height - r))
            heading = self.np_random.uniform(-np.pi, np.pi)
            self.robot.set_pose((x, y, heading))
            if not self.robot.colliding():
                return
        raise RuntimeError(f"no collision-free pose found in {_MAX_POSE_DRAWS} draws")


# Whoever imports the environment can make it by its id (mcng.register_envs: its docstring).
register_envs()
