"""The Khepera's commands and pymunk collision detection, at analytic distances."""

from __future__ import annotations

import math
from pathlib import Path

import numpy as np
import pytest
import yaml

from mcng.robot import LEFT, RIGHT, STRAIGHT, Robot, RobotConfig, wrap_angle
from mcng.scenario import Obstacle, Scenario

REPO = Path(__file__).resolve().parents[2]
W, H = 1.2, 0.8
CFG = RobotConfig()
R, STEP = CFG.radius, CFG.step_length
EPS = 1e-6


def arena(*obstacles: Obstacle) -> Scenario:
    return Scenario(W, H, 0.08, obstacles, {}, {})


def test_defaults_equal_the_config_file():
    config = yaml.safe_load((REPO / "config" / "config.yaml").read_text())
    assert RobotConfig().to_dict() == config["robot"]
    assert RobotConfig.from_dict(config["robot"]) == RobotConfig()


def test_unknown_config_key_is_named():
    with pytest.raises(ValueError, match="robot: unknown key 'turn_degs'"):
        RobotConfig.from_dict({"turn_degs": 10})
    with pytest.raises(ValueError, match=r"robot\.step_length"):
        RobotConfig.from_dict({"step_length": -1})


@pytest.mark.parametrize(("action", "turn_deg"), [(LEFT, 12.0), (STRAIGHT, 0.0), (RIGHT, -12.0)])
def test_commands_turn_then_move(action, turn_deg):
    """Left is counterclockwise (the paper's φ = −12°), then 2.1 cm along the new heading."""
    robot = Robot(arena())
    robot.set_pose((0.6, 0.4, 0.3))
    assert robot.step(action) is False
    x, y, heading = robot.pose
    new_heading = 0.3 + math.radians(turn_deg)
    assert heading == pytest.approx(new_heading)
    assert (x, y) == (pytest.approx(0.6 + STEP * math.cos(new_heading)),
                      pytest.approx(0.4 + STEP * math.sin(new_heading)))


def test_turning_wheels_run_opposite_ways():
    left_wheel, right_wheel = CFG.wheel_travel(LEFT)
    assert right_wheel == pytest.approx(-left_wheel) == pytest.approx(
        math.radians(12.0) * CFG.wheel_base / 2)
    assert CFG.wheel_travel(STRAIGHT) == (0.0, 0.0)


@pytest.mark.parametrize(("obstacle", "contact_x"), [
    (None, W - R),                                                      # right wall
    (Obstacle("C", "cylinder", (0.8, 0.4), 0.1, radius=0.05), 0.8 - 0.05 - R),
    (Obstacle("B", "box", (0.8, 0.4), 0.1, size=(0.1, 0.3)), 0.8 - 0.05 - R),
])
def test_collision_at_contact_and_not_before(obstacle, contact_x):
    """A step ending EPS short of contact is free; one ending EPS beyond it collides."""
    robot = Robot(arena(*([obstacle] if obstacle else [])))
    robot.set_pose((contact_x - STEP - EPS, 0.4, 0.0))
    assert robot.step(STRAIGHT) is False
    assert robot.pose[0] == pytest.approx(contact_x - EPS, abs=1e-12)

    start = (contact_x - STEP + EPS, 0.4, 0.0)
    robot.set_pose(start)
    assert robot.step(STRAIGHT) is True
    np.testing.assert_allclose(robot.pose, start)  # the translation is undone


def test_collision_keeps_the_turn():
    robot = Robot(arena())
    start = (W - R - 0.001, 0.4, 0.0)
    robot.set_pose(start)
    assert robot.step(LEFT) is True
    x, y, heading = robot.pose
    assert (x, y) == (pytest.approx(start[0]), pytest.approx(start[1]))
    assert heading == pytest.approx(math.radians(12.0))


def test_oblique_contact_with_a_corner():
    """The box's corner is hit exactly when the disc reaches it along the diagonal."""
    box = Obstacle("B", "box", (0.5, 0.5), 0.1, size=(0.2, 0.2))  # corner at (0.4, 0.4)
    robot = Robot(arena(box))
    diagonal = math.radians(45.0)
    for gap, collides in ((EPS, False), (-EPS, True)):
        reach = R + gap + STEP  # start this far from the corner, heading at it
        robot.set_pose((0.4 - reach * math.cos(diagonal), 0.4 - reach * math.sin(diagonal),
                        diagonal))
        assert robot.step(STRAIGHT) is collides


def test_colliding_reports_overlap_only():
    robot = Robot(arena())
    robot.set_pose((R + EPS, 0.4, 0.0))
    assert not robot.colliding()
    robot.set_pose((R - EPS, 0.4, 0.0))
    assert robot.colliding()


def test_invalid_action_is_refused():
    with pytest.raises(ValueError, match="action must be"):
        Robot(arena()).step(3)


def test_heading_stays_wrapped():
    assert wrap_angle(3 * math.pi) == pytest.approx(math.pi)
    assert wrap_angle(-math.pi) == pytest.approx(math.pi)
    robot = Robot(arena())
    robot.set_pose((0.6, 0.4, math.pi - 0.01))
    robot.step(LEFT)
    assert -math.pi < robot.pose[2] <= math.pi
