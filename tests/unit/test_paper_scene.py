"""The default arena means what the paper says: scripted command sequences, safe starts, and a
random walk on which free space is the common view (the numbers are in paper.yaml's comments)."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest

from mcng.experiment.situations import clearance
from mcng.world.collect import collect_random_walk
from mcng.world.commands import LEFT, RIGHT, STRAIGHT
from mcng.world.robot import Robot
from mcng.world.scenario import Scenario, default_scenario_path, load_scenario

SCENARIOS = Path(__file__).resolve().parents[2] / "data" / "scenarios"
MAX_STEPS = 150
# Turning away from the wall of the right start: five left turns bring the heading from
# 120 deg to 180 deg, parallel to the top wall.
TURNS_TO_PARALLEL = 5


@pytest.fixture(scope="module")
def paper() -> Scenario:
    return load_scenario(default_scenario_path())


def drive(scenario: Scenario, start: str, commands: list[int]) -> tuple[int | None, bool, str]:
    """Execute ``commands`` from a named start: (collision step or None, goal reached, what
    was hit).  Stops at the first collision or when the goal line is crossed."""
    robot = Robot(scenario)
    robot.set_pose(scenario.starts[start])
    for step, command in enumerate(commands, start=1):
        if robot.step(command):
            x, y, _ = robot.pose
            return step, False, scenario.clearance(x, y)[1]
        if scenario.goal_reached(start, robot.pose[0]):
            return None, True, ""
    return None, False, ""


def turn_away_from(step: int, turns: int | None = TURNS_TO_PARALLEL) -> list[int]:
    """Straight until ``step``, then ``turns`` left turns (None: turn at every step), then
    straight."""
    n_turns = MAX_STEPS if turns is None else turns
    head = [STRAIGHT] * (step - 1) + [LEFT] * n_turns
    return (head + [STRAIGHT] * MAX_STEPS)[:MAX_STEPS]


def test_right_start_passes_between_two_obstacles_for_five_steps(paper):
    robot = Robot(paper)
    robot.set_pose(paper.starts["right"])
    gate = [ob for ob in paper.obstacles if ob.name in ("G1", "G2")]
    sides = []
    for _ in range(5):
        robot.step(STRAIGHT)
        x, y, heading = robot.pose
        # Each gate cylinder within 10 cm of the robot's edge, one on either side.
        sides.append(sorted(np.sign(np.cos(heading) * (ob.center[1] - y)
                                    - np.sin(heading) * (ob.center[0] - x)) for ob in gate))
        assert max(ob.distance_to(x, y) for ob in gate) - 0.0275 < 0.10
    assert all(s == [-1.0, 1.0] for s in sides)


def test_right_start_straight_collides_with_the_wall_on_the_right(paper):
    step, goal, what = drive(paper, "right", [STRAIGHT] * MAX_STEPS)
    assert (step, goal, what) == (12, False, "the top wall")


@pytest.mark.parametrize("first_turn", [7, 8, 9, 10])
def test_right_start_turning_away_by_step_10_clears_the_wall(paper, first_turn):
    step, goal, _ = drive(paper, "right", turn_away_from(first_turn))
    assert step is None and goal


@pytest.mark.parametrize("turns", [TURNS_TO_PARALLEL, 8, None])
def test_right_start_turning_away_at_step_11_is_too_late(paper, turns):
    """The steering restriction: 12 deg per step cannot turn the robot off the wall in time,
    however long it keeps turning."""
    step, goal, what = drive(paper, "right", turn_away_from(11, turns))
    assert (step, goal, what) == (13, False, "the top wall")


def left_route(first_turn: int) -> list[int]:
    head = [STRAIGHT] * (first_turn - 1) + [LEFT] * 3 + [STRAIGHT] * 10 + [RIGHT] * 3
    return (head + [STRAIGHT] * MAX_STEPS)[:MAX_STEPS]


def test_left_start_straight_collides_with_the_obstacle_ahead(paper):
    step, goal, what = drive(paper, "left", [STRAIGHT] * MAX_STEPS)
    assert (step, goal, what) == (11, False, "obstacle cylinder 'C1'")


@pytest.mark.parametrize("first_turn", [1, 4, 7])
def test_left_start_has_a_route_for_a_net_that_reacts_in_time(paper, first_turn):
    step, goal, _ = drive(paper, "left", left_route(first_turn))
    assert step is None and goal


def test_left_start_route_is_too_late_from_step_8(paper):
    step, goal, what = drive(paper, "left", left_route(8))
    assert (step, goal, what) == (12, False, "obstacle cylinder 'C1'")


@pytest.mark.parametrize("path", [SCENARIOS / "paper.yaml", SCENARIOS / "cramped.yaml"])
def test_straight_runs_from_safe_starts_do_not_collide_for_20_steps(path):
    scenario = load_scenario(path)
    for name, pose in scenario.safe_starts.items():
        robot = Robot(scenario)
        robot.set_pose(pose)
        assert not any(robot.step(STRAIGHT) for _ in range(20)), name


def test_free_space_is_the_common_view_of_a_random_walk(paper):
    """Fewer than a third of the frames of a random walk are within 5 cm of anything (the
    first arena: about half)."""
    radius = 0.0275
    fractions = {}
    for path in (SCENARIOS / "paper.yaml", SCENARIOS / "cramped.yaml"):
        walk = collect_random_walk(1500, seed=1, scenario=path, respawn_after=3)
        fractions[path.stem] = float(np.mean(clearance(load_scenario(path), walk["poses"],
                                                       radius) < 0.05))
    assert fractions["paper"] < 1 / 3
    assert fractions["cramped"] > 0.4
