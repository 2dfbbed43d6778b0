"""The obstacle a trial approaches, and what the robot did on the way to it.

The paper's "first avoidance motion" is a turn *away from the obstacle ahead*, not any turn.
Which obstacle is ahead follows from the kinematics alone: a robot that only drove straight
from the start would hit it (:func:`straight_run`).  On the first approach -- until the robot
has come level with the point where the straight run would have hit -- the first command
that turns away from that point is the first avoidance (:func:`first_avoidance_step`).  A
single turn is not yet a motion away from the obstacle: an isolated 12-degree twitch, corrected
or not, shifts the path by millimetres.  :func:`heading_onset_step` is the heading-based onset:
the step by which the heading has turned ``turns`` turns further from the obstacle's face (the
direction into it where the straight run would hit) than it was at the start.
:func:`safe_trial_steps` is the length of the trials from the scenario's safe starts: long
enough that a robot which only drove straight collides from every one of them.
:func:`collision_hit` names what a collision hit: the wall or obstacle nearest the position
the colliding move tried to reach (the robot undoes a colliding translation).
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import TYPE_CHECKING, Any

import numpy as np

from mcng.experiment.trial_path import TrialPath, as_path
from mcng.experiment.trials import wrap_angles
from mcng.world.commands import LEFT, RIGHT, STRAIGHT

if TYPE_CHECKING:  # frames are read through their columns: the trials stage imports no pandas
    import pandas as pd


@dataclass(frozen=True)
class StraightRun:
    """Where a straight run from a pose ends: after ``steps`` commands it hits ``hit`` at
    ``point`` (the nearest point of the thing hit); ``steps`` is None if nothing is hit.
    ``face`` is the direction (rad) from the robot's centre at the hit to ``point``: into the
    obstacle, the heading the robot would face it head-on with."""

    steps: int | None
    hit: str
    point: tuple[float, float] | None
    face: float | None = None


def straight_run(scenario: Any, pose: tuple[float, float, float], step_length: float,
                 radius: float, max_steps: int) -> StraightRun:
    """The first of ``max_steps`` straight moves from ``pose`` whose disc overlaps something."""
    x, y, heading = (float(v) for v in pose)
    dx, dy = step_length * math.cos(heading), step_length * math.sin(heading)
    for step in range(1, max_steps + 1):
        centre = (x + step * dx, y + step * dy)
        distance, what, point = scenario.nearest(*centre)
        if distance < radius:
            face = math.atan2(point[1] - centre[1], point[0] - centre[0])
            return StraightRun(step, what, point, face)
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


def heading_onset_step(trial: TrialPath | pd.DataFrame, run: StraightRun, turns: int,
                       turn: float) -> float:
    """1-based step by which the robot, on the first approach, has turned ``turns`` turns of
    ``turn`` (rad) away from the face of the obstacle ahead; NaN if it never has.

    Away is measured on the heading: the angle between the heading and ``run.face`` (the
    direction into the obstacle where the straight run hits it) has grown by ``turns * turn``
    over its value at the start.  A turn back towards the face undoes a turn away; with the face
    dead ahead either direction is away.
    """
    if turns < 1:
        raise ValueError(f"turns must be at least 1, got {turns}")
    path = as_path(trial)
    if run.face is None:
        return np.nan
    off_face = np.abs(wrap_angles(path.heading - run.face))
    # The tolerance absorbs the rounding of headings summed over many turns.
    turned_away = off_face >= off_face[0] + turns * turn - 1e-9
    # Row k's heading comes from the command chosen at the pose of row k - 1.
    chosen_on_approach = np.r_[False, first_approach(path, run)[:-1]]
    reached = np.flatnonzero(turned_away & chosen_on_approach)
    return float(path.step[reached[0]]) if reached.size else np.nan


def near_steps(trial: TrialPath | pd.DataFrame, run: StraightRun, near: float) -> np.ndarray:
    """Rows on the first approach with the robot's centre within ``near`` (m) of the hit point."""
    path = as_path(trial)
    approach = first_approach(path, run)
    if run.point is None:
        return approach
    return approach & (np.linalg.norm(path.xy - np.asarray(run.point), axis=1) < near)


def safe_trial_steps(scenario: Any, step_length: float, radius: float, margin: int) -> int:
    """Steps of a trial from the scenario's safe starts: the most steps a straight run from any
    of them takes to collide, plus ``margin``.

    So a robot that only drives straight collides within every safe trial, and the claim that
    no net collides in safe situations can fail.  Refused for a scenario without safe starts,
    or one from which a straight run never collides (an arena without walls).
    """
    if not scenario.safe_starts:
        raise ValueError("the scenario has no safe_starts")
    # Farther than the arena's diagonal a straight run has left the walls behind.
    limit = math.ceil(math.hypot(scenario.width, scenario.height) / step_length) + 1
    steps = {}
    for name, pose in scenario.safe_starts.items():
        run = straight_run(scenario, pose, step_length, radius, limit)
        if run.steps is None:
            raise ValueError(f"safe_starts[{name!r}]: a straight run never collides")
        steps[name] = run.steps
    return max(steps.values()) + int(margin)
