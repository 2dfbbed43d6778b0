"""The perfect-model planner: its branch and bound is exactly the full 3^d enumeration, and the
robot's look-ahead is exactly its step."""

from __future__ import annotations

import math

import numpy as np
import pytest

from mcng.world.commands import LEFT, RIGHT, STRAIGHT
from mcng.world.perfect_planner import PerfectPlanner, can_avoid_collision
from mcng.world.reward import RewardConfig
from mcng.world.robot import Robot
from mcng.world.scenario import default_scenario_path, load_scenario

SCENARIO = load_scenario(default_scenario_path())
# Evaluation signals and discounts that stress the bound: the default, a large penalty, a
# turn worth more than straight, a collision worth more than either (the bound must take the
# largest reward, whichever it is), penalties only (two settings: in the second, colliding
# early ends the penalties and can be a sequence's best), no discount and no future at all.
SETTINGS = [
    (RewardConfig(), 0.9),
    (RewardConfig(collision=-5.0), 0.9),
    (RewardConfig(straight=0.5, turn=0.8, collision=-1.0), 1.0),
    (RewardConfig(straight=1.0, turn=0.5, collision=2.0), 0.9),
    (RewardConfig(straight=-1.0, turn=-0.5, collision=-2.0), 0.5),
    (RewardConfig(straight=-0.1, turn=-0.2, collision=-0.3), 0.9),
    (RewardConfig(), 0.0),
]
# The tie rule, written out here rather than imported: straight, then left, then right.
ORDER = (STRAIGHT, LEFT, RIGHT)


def enumerated_q(robot: Robot, pose: tuple, action: int, depth: int, reward: RewardConfig,
                 discount: float) -> float:
    """Q_depth(pose, action) over every sequence, no pruning: r + gamma (1 - collided) V."""
    robot.set_pose(pose)
    collided = robot.step(action)
    r = reward(action, collided)
    if collided:
        return r
    after = tuple(robot.pose.tolist())
    value = 0.0 if depth == 1 else max(
        enumerated_q(robot, after, a, depth - 1, reward, discount) for a in ORDER)
    return r + discount * value


def near_poses(n: int, seed: int) -> list[tuple[float, float, float]]:
    """Free poses within 12 cm of a wall or obstacle, where the tree is far from trivial."""
    rng = np.random.default_rng(seed)
    robot = Robot(SCENARIO)
    poses = []
    while len(poses) < n:
        pose = (rng.uniform(0, SCENARIO.width), rng.uniform(0, SCENARIO.height),
                rng.uniform(-math.pi, math.pi))
        if (robot.placement_problem(pose) is None
                and SCENARIO.clearance(pose[0], pose[1])[0] < robot.config.radius + 0.12):
            poses.append(pose)
    return poses


@pytest.mark.parametrize(("reward", "discount"), SETTINGS)
def test_branch_and_bound_chooses_what_the_full_enumeration_chooses(reward, discount):
    """Pruning, thresholds and the early stop give exactly the unpruned argmax with the tie rule
    (the first of the commands within 1e-12 of the best, in the order straight, left, right),
    and every value the planner reports is the enumeration's, to the bit.  A bound that is not
    one (e.g. ignoring a collision reward above the others), a threshold off by a rounding
    step, or another tie order fails here."""
    robot = Robot(SCENARIO)
    for depth in range(1, 6):
        planner = PerfectPlanner(SCENARIO, reward=reward, discount=discount, depth=depth)
        for pose in near_poses(20, seed=depth):
            q = {a: enumerated_q(robot, pose, a, depth, reward, discount) for a in ORDER}
            good_enough = max(q.values()) - 1e-12
            expected = next(a for a in ORDER if q[a] >= good_enough)
            values = planner.action_values(pose)
            assert planner.select(pose) == expected, (pose, depth, q)
            assert expected in values
            assert all(values[a] == q[a] for a in values), (pose, depth, q, values)


def test_ties_go_to_straight_then_left():
    """Facing a wall closely every command collides (a three-way tie: straight); at depth 1 with
    straight blocked but both turns free, left and right tie (left)."""
    planner = PerfectPlanner(SCENARIO, depth=1)
    radius = planner.robot.config.radius
    assert planner.select((SCENARIO.width - radius - 0.001, 0.7, 0.0)) == STRAIGHT
    # Straight needs 2.1 cm, a 12-degree turn 2.1 cos 12 = 2.05 cm of the gap ahead.
    assert planner.select((SCENARIO.width - radius - 0.0208, 0.7, 0.0)) == LEFT


def test_the_look_ahead_is_the_robots_step():
    """Robot.transition, which the planner queries, gives the pose and collision flag that
    step gives from the same pose, bit for bit, and does not move the robot."""
    robot, other = Robot(SCENARIO), Robot(SCENARIO)
    for pose in near_poses(40, seed=11):
        for action in ORDER:
            other.set_pose(pose)
            before = tuple(robot.pose.tolist())
            after, collided = robot.transition(pose, action)
            assert other.step(action) == collided
            assert after == tuple(other.pose.tolist())
            assert tuple(robot.pose.tolist()) == before


def test_a_start_facing_a_cylinder_closely_is_lost():
    """A disc a few millimetres from a cylinder, facing it, collides whatever it does; the same
    disc facing away can drive on."""
    robot = Robot(SCENARIO)
    (cx, cy), r = SCENARIO.obstacles[0].center, SCENARIO.obstacles[0].radius
    gap = robot.config.radius + r + 0.003
    facing = (cx - gap, cy, 0.0)
    assert not can_avoid_collision(robot, facing, 12)
    assert can_avoid_collision(robot, (cx - gap, cy, math.pi), 12)
