"""Trials end exactly where they should; metrics and jittered starts are right."""

from __future__ import annotations

import gymnasium as gym
import numpy as np
import pandas as pd
import pytest
from architectures import trap_architecture

from mcng.experiment.trials import jittered_starts, run_trial, trial_metrics
from mcng.learning.sensorimotor import SensorimotorArchitecture
from mcng.world.commands import LEFT, RIGHT, STRAIGHT


class StripEnv(gym.Env):
    """A strip |y| <= half_width; a command turns by 30 degrees (or not) and moves 1 m.

    A move that would leave the strip collides and is undone (the turn stays); crossing
    x >= goal_x reaches the goal.  Rewards as the real environment: 1.0, 0.5, -1.0.
    """

    TURN = np.deg2rad(30.0)

    def __init__(self, half_width=2.5, goal_x=4.5, terminate_on_collision=True):
        self.half_width, self.goal_x = half_width, goal_x
        self.terminate_on_collision = terminate_on_collision
        self.observation_space = gym.spaces.Box(0.0, 1.0, (8,), np.float32)
        self.action_space = gym.spaces.Discrete(3)
        self.pose = np.zeros(3)

    def reset(self, *, seed=None, options=None):
        super().reset(seed=seed)
        options = options or {}
        starts = {"left": (0.0, 0.0, 0.0), "right": (0.0, 1.0, 0.0)}
        pose = options["pose"] if "pose" in options else starts[options.get("start", "left")]
        self.pose = np.array(pose, dtype=float)
        return np.zeros(8, np.float32), {"pose": self.pose.copy()}

    def step(self, action):
        heading = self.pose[2] + (action - 1) * self.TURN
        moved = self.pose[:2] + np.array([np.cos(heading), np.sin(heading)])
        collision = abs(moved[1]) > self.half_width
        self.pose = np.array([*(self.pose[:2] if collision else moved), heading])
        goal = not collision and self.pose[0] >= self.goal_x
        reward = -1.0 if collision else (1.0 if action == STRAIGHT else 0.5)
        terminated = goal or (collision and self.terminate_on_collision)
        info = {"pose": self.pose.copy(), "collision": bool(collision), "goal_reached": bool(goal)}
        return np.zeros(8, np.float32), reward, terminated, False, info


def straight_lover() -> SensorimotorArchitecture:
    """One assembly where straight is known best (1.0) and turns are known (0.5)."""
    arch = SensorimotorArchitecture(1, random_state=0)
    arch.learn_batch([0, 0, 0], [LEFT, STRAIGHT, RIGHT], [0, 0, 0], [0.5, 1.0, 0.5])
    return arch


def always_zero(obs, pose):
    return 0


@pytest.mark.parametrize("terminate_on_collision", [True, False])
def test_trial_ends_exactly_at_the_collision(terminate_on_collision):
    env = StripEnv(terminate_on_collision=terminate_on_collision)
    frame = run_trial(env, straight_lover(), always_zero, {"pose": (0.0, 0.0, np.pi / 2)},
                      max_steps=50)
    assert list(frame["step"]) == [0, 1, 2, 3]
    assert list(frame["collision"]) == [False, False, False, True]
    assert frame["reward"].iloc[-1] == -1.0
    np.testing.assert_allclose(frame["y"], [0.0, 1.0, 2.0, 2.0], atol=1e-12)


def test_trial_ends_exactly_at_the_goal_line():
    frame = run_trial(StripEnv(goal_x=4.5), straight_lover(), always_zero, {"start": "left"},
                      max_steps=50)
    assert len(frame) == 6
    assert list(frame["goal_reached"]) == [False] * 5 + [True]
    assert not frame["collision"].any()
    assert frame["x"].iloc[-1] == pytest.approx(5.0)


def test_trial_ends_at_max_steps_and_row_zero_is_the_start():
    frame = run_trial(StripEnv(half_width=100.0), straight_lover(), always_zero,
                      {"pose": (0.0, 0.0, np.pi / 2)}, max_steps=7)
    assert len(frame) == 8
    start = frame.iloc[0]
    assert pd.isna(start["command"]) and np.isnan(start["reward"])
    assert (start["x"], start["y"], start["heading"]) == (0.0, 0.0, pytest.approx(np.pi / 2))
    assert list(frame["command"].iloc[1:]) == [STRAIGHT] * 7


class TrapEnv(StripEnv):
    """Assemblies as positions: straight from 0 enters 1, where any command collides;
    left from 0 enters free space 2."""

    def reset(self, *, seed=None, options=None):
        self.cell = 0
        return super().reset(seed=seed, options=options)

    def step(self, action):
        _, _, _, _, info = super().step(STRAIGHT)  # the pose only moves the drawing on
        collision = self.cell == 1
        self.cell = {0: {STRAIGHT: 1, LEFT: 2, RIGHT: 2}, 1: {}, 2: {}}[self.cell].get(
            action, self.cell)
        reward = -1.0 if collision else (1.0 if action == STRAIGHT else 0.5)
        info.update(collision=collision, goal_reached=False)
        return np.full(8, self.cell / 3, np.float32), reward, collision, False, info


def test_trial_uses_the_anticipation_depth():
    def classify(obs, pose):
        return round(float(obs[0]) * 3)

    shallow = run_trial(TrapEnv(half_width=100), trap_architecture(), classify,
                        {"start": "left"}, max_steps=5, depth=1)
    deep = run_trial(TrapEnv(half_width=100), trap_architecture(), classify,
                     {"start": "left"}, max_steps=5, depth=3)
    assert shallow["command"].iloc[1] == STRAIGHT and shallow["collision"].iloc[-1]
    assert len(shallow) == 3
    assert deep["command"].iloc[1] == LEFT and not deep["collision"].any()
    assert len(deep) == 6


def test_trial_is_deterministic_with_ties():
    def run(seed):
        arch = SensorimotorArchitecture(1, random_state=seed)  # all untried: every step a tie
        frame = run_trial(StripEnv(half_width=100.0, goal_x=1e9), arch, always_zero,
                          {"start": "left"}, max_steps=30)
        return list(frame["command"].iloc[1:])

    assert run(3) == run(3)
    assert run(3) != run(4)


def hand_made_frame() -> pd.DataFrame:
    # Start at the origin heading +x; straight, straight, left 90 deg, straight, right 90 deg.
    h = np.pi / 2
    rows = [
        (0, 0.0, 0.0, 0.0, pd.NA, np.nan, False, False),
        (1, 1.0, 0.0, 0.0, STRAIGHT, 1.0, False, False),
        (2, 2.0, 0.0, 0.0, STRAIGHT, 1.0, False, False),
        (3, 2.0, 1.0, h, LEFT, 0.5, False, False),
        (4, 2.0, 2.0, h, STRAIGHT, 1.0, False, False),
        (5, 2.0, 2.0, 0.0, RIGHT, -1.0, True, False),
    ]
    frame = pd.DataFrame(rows, columns=["step", "x", "y", "heading", "command", "reward",
                                        "collision", "goal_reached"])
    frame["command"] = frame["command"].astype("Int64")
    frame["assembly"] = 0
    return frame


def test_trial_metrics_on_a_hand_made_trial():
    m = trial_metrics(hand_made_frame())
    assert m["collided"] is True and m["reached_goal"] is False
    assert m["steps"] == 5
    assert m["first_avoidance_step"] == 3.0 and m["first_turn_step"] == 3.0
    assert m["n_turns"] == 2 and m["turn_fraction"] == pytest.approx(0.4)
    assert m["path_length"] == pytest.approx(4.0)
    # One quarter turn over 4 m: the turn of the colliding step 5 is not part of the path.
    assert m["curvature"] == pytest.approx(np.pi / 8.0)
    without_collision = hand_made_frame().assign(collision=False)
    assert trial_metrics(without_collision)["curvature"] == pytest.approx(np.pi / 4.0)
    assert m["cumulative_evaluation"] == pytest.approx(2.5)


def test_trial_metrics_without_turns_and_heading_wrap():
    frame = hand_made_frame().iloc[:3].copy()
    m = trial_metrics(frame)
    assert np.isnan(m["first_avoidance_step"]) and m["n_turns"] == 0 and m["curvature"] == 0.0
    # A heading that crosses +-pi changes by a small angle, not by almost 2 pi.
    frame["heading"] = [np.pi - 0.05, -np.pi + 0.05, -np.pi + 0.05]
    assert trial_metrics(frame)["curvature"] == pytest.approx(0.1 / 2.0)


def test_jittered_starts_statistics_and_determinism():
    nominal = (0.3, -0.2, np.pi - 0.01)
    poses = jittered_starts(nominal, 4000, 0.02, 5.0, np.random.default_rng(1))
    assert poses.shape == (4000, 3)
    np.testing.assert_allclose(poses[:, :2].mean(axis=0), nominal[:2], atol=0.002)
    np.testing.assert_allclose(poses[:, :2].std(axis=0), [0.02, 0.02], rtol=0.05)
    assert np.all((poses[:, 2] >= -np.pi) & (poses[:, 2] < np.pi))
    # The heading noise, measured as wrapped differences from the nominal heading.
    dh = (poses[:, 2] - nominal[2] + np.pi) % (2 * np.pi) - np.pi
    assert np.rad2deg(dh.std()) == pytest.approx(5.0, rel=0.05)
    again = jittered_starts(nominal, 4000, 0.02, 5.0, np.random.default_rng(1))
    np.testing.assert_array_equal(poses, again)



def test_the_stage_writes_a_trial_set_as_pandas_writes_its_frame(tmp_path):
    """The trials stage writes chosen_trial_columns (with the architecture's reactive chooser)
    without pandas: the same bytes as the frame of run_trial_set through pandas, and the same
    outcome counts as a groupby over the trials."""
    from mcng.common.io import write_columns_csv, write_csv
    from mcng.experiment.trials import (
        chosen_trial_columns,
        reactive_chooser,
        run_trial_set,
        trial_outcomes,
        trial_starts,
    )
    from mcng.learning.sensorimotor import SensorimotorArchitecture
    from mcng.world.env import KheperaEnv

    env = KheperaEnv(terminate_on_collision=True)
    rng = np.random.default_rng(4)
    starts = {side: trial_starts(env.scenario, side, 3, 0.02, 5.0, 0.03, rng)
              for side in ("left", "right")}
    starts["safe"] = np.array(list(env.scenario.safe_starts.values()))

    def run(make):
        architecture = SensorimotorArchitecture(4, random_state=0)
        return make(env, architecture, lambda v, pose: int(v[:4].sum() > 0.1) + 2 * int(v[1] > 0.3),
                    starts, {"left": 40, "right": 40, "safe": 5}, depth=3, seed=11)

    def stage_columns(env, architecture, classify, starts, max_steps, depth, seed):
        return chosen_trial_columns(env, reactive_chooser(architecture, depth), classify, starts,
                                    max_steps, seed)

    frame, columns = run(run_trial_set), run(stage_columns)
    write_csv(tmp_path / "frame.csv", frame)
    write_columns_csv(tmp_path / "columns.csv", columns)
    assert (tmp_path / "columns.csv").read_bytes() == (tmp_path / "frame.csv").read_bytes()
    ends = frame.groupby(["side", "start"])[["collision", "goal_reached"]].any()
    assert trial_outcomes(columns) == (len(ends), int(ends["collision"].sum()),
                                       int(ends["goal_reached"].sum()))
    assert 0 < trial_outcomes(columns)[1] < len(ends) or trial_outcomes(columns)[2] > 0


def test_trial_sets_from_safe_starts_have_no_goal_and_their_own_length():
    from mcng.experiment.trials import run_trial_set, sensory_columns
    from mcng.learning.sensorimotor import SensorimotorArchitecture
    from mcng.world.env import KheperaEnv

    env = KheperaEnv(terminate_on_collision=True)
    architecture = SensorimotorArchitecture(4, random_state=0)
    starts = {"left": np.array([env.scenario.starts["left"]]),
              "safe": np.array(list(env.scenario.safe_starts.values()))}
    trials = run_trial_set(env, architecture, lambda v, pose: 0, starts, {"left": 6, "safe": 3})
    ends = trials.groupby(["side", "start"])["step"].max()
    assert ends.loc["safe"].tolist() == [3] * len(env.scenario.safe_starts)
    assert not trials.loc[trials.side == "safe", "goal_reached"].any()
    assert len(sensory_columns(trials)) == 8
    assert trials[sensory_columns(trials)].to_numpy().min() >= 0.0
