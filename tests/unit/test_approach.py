"""The approached obstacle, the first turn away from it, what a collision hit."""

from __future__ import annotations

import math

import numpy as np
import pandas as pd
import pytest

from mcng.experiment.approach import (
    StraightRun,
    collision_hit,
    first_approach,
    first_avoidance_step,
    near_steps,
    straight_run,
)
from mcng.world.commands import LEFT, RIGHT, STRAIGHT
from mcng.world.scenario import Obstacle, Scenario

STEP, RADIUS = 0.021, 0.0275


def arena() -> Scenario:
    # A cylinder 0.3 m ahead of a robot at (0.2, 0.4) heading +x.
    return Scenario(width=1.2, height=0.8, wall_height=0.08,
                    obstacles=(Obstacle("C", "cylinder", (0.55, 0.40), 0.1, radius=0.05),),
                    starts={"s": (0.2, 0.4, 0.0)}, goals={"s": 1.0})


def trial(commands, start=(0.2, 0.4, 0.0), turn_deg=12.0, collide_last=False):
    """A kinematic trial: each command turns by +-turn_deg, then moves STEP."""
    x, y, heading = start
    rows = [{"step": 0, "x": x, "y": y, "heading": heading, "command": pd.NA, "assembly": 0,
             "collision": False}]
    for k, command in enumerate(commands, start=1):
        heading += math.radians(turn_deg) * (1 - command)
        last = collide_last and k == len(commands)
        if not last:
            x, y = x + STEP * math.cos(heading), y + STEP * math.sin(heading)
        rows.append({"step": k, "x": x, "y": y, "heading": heading, "command": command,
                     "assembly": k, "collision": last})
    frame = pd.DataFrame(rows)
    frame["command"] = frame["command"].astype("Int64")
    return frame


def test_straight_run_finds_the_obstacle_ahead():
    run = straight_run(arena(), (0.2, 0.4, 0.0), STEP, RADIUS, 100)
    # The disc touches the cylinder once its centre is within 0.05 + 0.0275 of (0.55, 0.40):
    # x > 0.4725, i.e. after ceil(0.2725 / 0.021) = 13 steps.
    assert run.steps == 13 and run.hit == "obstacle cylinder 'C'"
    assert run.point == pytest.approx((0.50, 0.40))
    up = straight_run(arena(), (0.2, 0.4, math.pi / 2), STEP, RADIUS, 100)
    assert up.hit == "the top wall" and up.point == pytest.approx((0.2, 0.8))
    assert straight_run(arena(), (0.2, 0.4, 0.0), STEP, RADIUS, 5) == StraightRun(None, "", None)


def test_first_avoidance_is_the_first_turn_away_on_the_first_approach():
    # The hit point is ahead and on the robot's left (bearing 18-20 degrees): away is a right
    # turn, and after one left turn of 12 degrees the point is still on the left.
    below = (0.2, 0.30, 0.0)
    run = StraightRun(13, "obstacle cylinder 'C'", (0.5, 0.40))
    frame = trial([STRAIGHT, LEFT, STRAIGHT, RIGHT, STRAIGHT], start=below)
    assert first_avoidance_step(frame, run) == 4.0  # the left turn at step 2 is towards it
    assert np.isnan(first_avoidance_step(trial([STRAIGHT] * 5, start=below), run))
    # Above the obstacle's point, away is left.
    above = trial([STRAIGHT, RIGHT, LEFT], start=(0.2, 0.50, 0.0))
    assert first_avoidance_step(above, run) == 3.0


def test_the_first_approach_ends_level_with_the_hit_point():
    run = StraightRun(5, "x", (0.25, 0.40))
    frame = trial([STRAIGHT] * 6)
    approach = first_approach(frame, run)
    # x = 0.2, 0.221, 0.242 are before 0.25; from 0.263 on the robot is level or past it.
    assert approach.tolist() == [True, True, True, False, False, False, False]
    # A turn after passing does not count as the first avoidance.
    assert np.isnan(first_avoidance_step(trial([STRAIGHT] * 4 + [LEFT]), run))
    near = near_steps(frame, run, 0.02)
    assert near.tolist() == [False, False, True, False, False, False, False]


def test_collision_hit_names_what_the_colliding_move_reached():
    sc = arena()
    frame = trial([STRAIGHT] * 13, collide_last=True)
    assert collision_hit(sc, frame, STEP) == "obstacle cylinder 'C'"
    assert collision_hit(sc, trial([STRAIGHT] * 3), STEP) == ""
