"""The Khepera's commands and pymunk collision detection, at analytic distances."""

from __future__ import annotations

import dataclasses
import math
import re

import numpy as np
import pytest

from mcng.world.commands import LEFT, RIGHT, STRAIGHT
from mcng.world.robot import Robot, RobotConfig, wrap_angle
from mcng.world.scenario import Obstacle, Scenario

W, H = 1.2, 0.8
CFG = RobotConfig()
R, STEP = CFG.radius, CFG.step_length
EPS = 1e-6


def arena(*obstacles: Obstacle) -> Scenario:
    return Scenario(W, H, 0.08, obstacles, {}, {})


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


# --------------------------------------------------------------- the swept path of a move


def _disc_overlaps_at(robot: Robot, pose: tuple[float, float, float]) -> bool:
    robot.set_pose(pose)
    return robot.colliding()


@pytest.mark.parametrize(("config", "obstacle", "start"), [
    # A step longer than the body jumps the zero-thickness right wall.
    ({"step_length": 0.06}, None, (W - R - 0.001, 0.4, 0.0)),
    # A thin body with the default step jumps it too.
    ({"body_diameter": 0.02}, None, (W - 0.0105, 0.4, 0.0)),
    # A 0.2 m step passes over a 10 cm box and a 9 cm cylinder.
    ({"step_length": 0.2}, Obstacle("B", "box", (0.8, 0.4), 0.1, size=(0.1, 0.26)),
     (0.8 - 0.05 - R - 0.01, 0.4, 0.0)),
    ({"step_length": 0.2}, Obstacle("C", "cylinder", (0.8, 0.4), 0.1, radius=0.045),
     (0.8 - 0.045 - R - 0.01, 0.4, 0.0)),
])
def test_a_move_cannot_tunnel_through_a_wall_or_an_obstacle(config, obstacle, start):
    robot = Robot(arena(*([obstacle] if obstacle else [])), config)
    step = robot.config.step_length
    end = (start[0] + step, start[1], start[2])
    # Both end poses are free: only the path between them crosses the shape.
    assert not _disc_overlaps_at(robot, start) and not _disc_overlaps_at(robot, end)
    robot.set_pose(start)
    assert robot.step(STRAIGHT) is True
    np.testing.assert_allclose(robot.pose, start)


def test_a_move_that_clips_a_corner_between_its_end_poses_collides():
    """A diamond's lowest vertex dips 1 mm into the path; both end discs stay clear of it."""
    vertex = (0.75, 0.35)
    diamond = Obstacle("D", "box", (vertex[0], vertex[1] + 0.05 * math.sqrt(2)), 0.1,
                       size=(0.1, 0.1), angle=math.radians(45.0))
    robot = Robot(arena(diamond))
    y = vertex[1] - R + 0.001
    start, end = (vertex[0] - STEP / 2, y, 0.0), (vertex[0] + STEP / 2, y, 0.0)
    assert not _disc_overlaps_at(robot, start) and not _disc_overlaps_at(robot, end)
    robot.set_pose(start)
    assert robot.step(STRAIGHT) is True
    # 2 mm lower the path is clear: the check is not simply stricter everywhere.
    robot.set_pose((start[0], y - 0.002, 0.0))
    assert robot.step(STRAIGHT) is False


def test_a_robot_touching_a_wall_can_move_away_along_it():
    robot = Robot(arena())
    robot.set_pose((W - R, 0.4, math.pi / 2))
    assert robot.step(STRAIGHT) is False
    assert robot.pose[1] == pytest.approx(0.4 + STEP)


# ---------------------------------------------------------------- placement and settings


@pytest.mark.parametrize(("pose", "reason"), [
    ((2.0, 2.0, 0.0), r"pose \(2.0, 2.0\) is outside the arena \[0, 1.2\] x \[0, 0.8\]"),
    ((-5.0, -5.0, 0.0), r"pose \(-5.0, -5.0\) is outside the arena"),
    ((R / 2, 0.4, 0.0), r"overlaps the left wall \(clearance 0.0138 m\)"),
    ((0.8, 0.4, 0.0), r"overlaps obstacle cylinder 'C'"),
    ((0.5, math.nan, 0.0), r"three finite numbers"),
])
def test_placement_problem_names_the_pose_and_the_reason(pose, reason):
    robot = Robot(arena(Obstacle("C", "cylinder", (0.8, 0.4), 0.1, radius=0.05)))
    assert re.search(reason, robot.placement_problem(pose))


@pytest.mark.parametrize("pose", [(0.6, 0.4), (0.6, 0.4, 0.0, 0.0), [(0.6, 0.4, 0.0)]])
def test_a_pose_is_exactly_three_numbers(pose):
    """Guards the shape check of ``placement_problem``: two numbers (no heading), four, or a
    nested triple are refused, although their first two numbers are a free place."""
    assert "three finite numbers" in Robot(arena()).placement_problem(pose)


@pytest.mark.parametrize(("pose", "reason"), [
    # The arena is the closed rectangle [0, W] x [0, H]: a centre on a wall line is inside it,
    # and its disc overlaps that wall by the whole radius (clearance 0).
    ((0.0, 0.4, 0.0), r"at \(0.0, 0.4\) overlaps the left wall \(clearance 0.0000 m\)"),
    ((W, 0.4, 0.0), r"at \(1.2, 0.4\) overlaps the right wall \(clearance 0.0000 m\)"),
    ((0.6, 0.0, 0.0), r"at \(0.6, 0.0\) overlaps the bottom wall \(clearance 0.0000 m\)"),
    ((0.6, H, 0.0), r"at \(0.6, 0.8\) overlaps the top wall \(clearance 0.0000 m\)"),
    # A centre beyond one wall is outside, whatever the other coordinate (here inside).
    ((-0.5, 0.4, 0.0), r"^pose \(-0.5, 0.4\) is outside the arena"),
    ((0.6, -0.5, 0.0), r"^pose \(0.6, -0.5\) is outside the arena"),
    ((W + 0.5, 0.4, 0.0), r"^pose \(1.7, 0.4\) is outside the arena"),
    ((0.6, H + 0.5, 0.0), r"^pose \(0.6, 1.3\) is outside the arena"),
])
def test_placement_on_and_beyond_a_wall_names_the_right_reason(pose, reason):
    """Guards the arena test of ``placement_problem`` at its borders: both bounds of both
    coordinates are inclusive (a pose on a wall line is not "outside the arena [0, W]", which
    would contradict the message's own interval), and either coordinate alone out of range
    makes the pose outside."""
    assert re.search(reason, Robot(arena()).placement_problem(pose))


def test_a_robot_in_a_scenario_without_starts_stands_at_the_centre_facing_x():
    """Guards the pose a new robot takes when the scenario names no start: the middle of the
    arena (half its width, half its height), heading 0 (along +x), a free pose inside the
    walls; a robot that steps before any ``set_pose`` starts from there."""
    robot = Robot(arena())
    np.testing.assert_array_equal(robot.pose, (W / 2, H / 2, 0.0))
    assert robot.placement_problem(robot.pose) is None


def test_placement_allows_touching():
    robot = Robot(arena())
    assert robot.placement_problem((R, 0.4, 0.0)) is None
    assert robot.placement_problem((0.6, 0.4, 7.0)) is None


@pytest.mark.parametrize(("values", "key"), [
    ({"turn_deg": math.nan}, "robot.turn_deg"),
    ({"turn_deg": math.inf}, "robot.turn_deg"),
    ({"step_length": "far"}, "robot.step_length"),
    ({"wheel_base": True}, "robot.wheel_base"),
])
def test_robot_settings_must_be_positive_finite_numbers(values, key):
    with pytest.raises(ValueError, match=rf"{re.escape(key)}: expected a positive finite"):
        RobotConfig.from_dict(values)


def test_a_body_larger_than_the_arena_is_refused_naming_the_key():
    with pytest.raises(ValueError, match=r"robot.body_diameter: 1.0 m does not fit"):
        Robot(arena(), {"body_diameter": 1.0})


def test_a_body_exactly_as_wide_as_the_arena_is_refused():
    """Guards the border of the fit check: a disc as wide as the arena's narrow side could
    stand only on its centre line (a free region of zero area, where no random pose can be
    drawn), so it does not fit; a disc 1 mm narrower does."""
    with pytest.raises(ValueError, match=r"robot.body_diameter: 0.8 m does not fit"):
        Robot(arena(), {"body_diameter": H})
    assert Robot(arena(), {"body_diameter": H - 0.001}).placement_problem((W / 2, H / 2, 0.0)) \
        is None


def test_the_robot_settings_cannot_change_after_construction():
    """Guards that a ``RobotConfig`` is frozen: the robot keeps its turn and swept radius
    from the settings it was built with, so a setting changed afterwards would act in some
    places (the step length, ``heading_change``) and not in others (the turn of ``step``)."""
    robot = Robot(arena())
    with pytest.raises(dataclasses.FrozenInstanceError):
        robot.config.turn_deg = 30.0  # type: ignore[misc]
    assert robot.config.heading_change(LEFT) == pytest.approx(math.radians(12.0))


@pytest.mark.parametrize(("overlap", "collides"), [(0.5e-9, False), (1.5e-9, True)])
@pytest.mark.parametrize("heading", [0.0, math.pi / 2])
def test_the_contact_tolerance_is_one_nanometre(overlap, collides, heading):
    """Guards CONTACT_TOLERANCE (1 nm): a step whose end pose overlaps the right wall by half
    a nanometre is free, one that overlaps it by one and a half nanometres collides, both
    head-on and sliding along the wall.  A tolerance of 0, 0.1 nm or 10 nm fails one of them."""
    robot = Robot(arena())
    x = W - R + overlap
    start = (x - STEP, 0.4, 0.0) if heading == 0.0 else (x, 0.4, heading)
    robot.set_pose(start)
    assert robot.step(STRAIGHT) is collides
