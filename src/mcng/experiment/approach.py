"""The obstacle a trial approaches, and what the robot did on the way to it.

The paper's "first avoidance motion" is a turn *away from the obstacle ahead*, not any turn.
Which obstacle is ahead follows from the kinematics alone: a robot that only drove straight
from the start would hit it (:func:`straight_run`).  On the first approach -- until the robot
has come level with the point where the straight run would have hit -- the first command
that turns away from that point is the first avoidance (:func:`first_avoidance_step`).
:func:`collision_hit` names what a collision hit: the wall or obstacle nearest the position
the colliding move tried to reach (the robot undoes a colliding translation).
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import Any

import numpy as np
import pandas as pd

from mcng.experiment.trial_path import TrialPath, as_path
from mcng.world.commands import LEFT, RIGHT, STRAIGHT


@dataclass(frozen=True)
class StraightRun:
    """Where a straight run from a pose ends: after ``steps`` commands it hits ``hit`` at
    ``point`` (the nearest point of the thing hit); ``steps`` is None if nothing is hit."""

    steps: int | None
    hit: str
    point: tuple[float, float] | None


def straight_run(scenario: Any, pose: tuple[float, float, float], step_length: float,
                 radius: float, max_steps: int) -> StraightRun:
    """The first of ``max_steps`` straight moves from ``pose`` whose disc overlaps something."""
    x, y, heading = (float(v) for v in pose)
    dx, dy = step_length * math.cos(heading), step_length * math.sin(heading)
    for step in range(1, max_steps + 1):
        distance, what, point = scenario.nearest(x + step * dx, y + step * dy)
        if distance < radius:
            return StraightRun(step, what, point)
    return StraightRun(None, "", None)


def collision_hit(scenario: Any, trial: TrialPath | pd.DataFrame, step_length: float) -> str:
    """What the trial's collision hit ('' if it ended without one)."""
    path = as_path(trial)
    if not bool(path.collision[-1]):
        return ""
    # The pose after a colliding step has the turn but not the translation.
    heading = float(path.heading[-1])
    return scenario.nearest(float(path.x[-1]) + step_length * math.cos(heading),
                            float(path.y[-1]) + step_length * math.sin(heading))[1]


def first_approach(trial: TrialPath | pd.DataFrame, run: StraightRun) -> np.ndarray:
    """Rows of ``trial`` on the first approach: before the robot came level with ``run.point``
    along the start heading (all False if the straight run hits nothing)."""
    path = as_path(trial)
    if run.point is None:
        return np.zeros(len(path), dtype=bool)
    xy = path.xy
    heading = float(path.heading[0])
    ahead = np.array([math.cos(heading), math.sin(heading)])
    progress = (xy - xy[0]) @ ahead
    level = (np.asarray(run.point) - xy[0]) @ ahead
    before = progress < level
    # Only the first stretch: once level with the point, a later return is a new approach.
    return np.cumprod(before).astype(bool)


def first_avoidance_step(trial: TrialPath | pd.DataFrame, run: StraightRun) -> float:
    """1-based step of the first command on the first approach that turns away from the
    straight run's hit point; NaN if there is none."""
    path = as_path(trial)
    approach = first_approach(path, run)
    xy, headings, commands = path.xy, path.heading, path.command
    for k in range(1, len(path)):
        if not approach[k - 1]:
            break
        if commands[k] == STRAIGHT:
            continue
        # The command of step k was chosen at the pose of row k - 1.
        to_point = np.asarray(run.point) - xy[k - 1]
        side = math.cos(headings[k - 1]) * to_point[1] - math.sin(headings[k - 1]) * to_point[0]
        away = RIGHT if side > 0 else LEFT if side < 0 else commands[k]
        if commands[k] == away:
            return float(path.step[k])
    return np.nan


def near_steps(trial: TrialPath | pd.DataFrame, run: StraightRun, near: float) -> np.ndarray:
    """Rows on the first approach with the robot's centre within ``near`` (m) of the hit point."""
    path = as_path(trial)
    approach = first_approach(path, run)
    if run.point is None:
        return approach
    return approach & (np.linalg.norm(path.xy - np.asarray(run.point), axis=1) < near)
