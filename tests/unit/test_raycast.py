"""Ray casting against analytic distances, and the numba caster against pymunk's."""

from __future__ import annotations

import math

import numpy as np
import pytest

from mcng.world.raycast import PymunkRayCaster, RayCaster, RayGeometry, _shapes_in_reach, cast_rays
from mcng.world.robot import Robot
from mcng.world.scenario import Obstacle, Scenario, default_scenario_path, load_scenario

W, H, WALL = 1.2, 0.8, 0.08


def arena(*obstacles: Obstacle) -> RayGeometry:
    return RayGeometry.from_scenario(Scenario(W, H, WALL, obstacles, {}, {}))


def test_walls_at_known_distances():
    x, y = 0.3, 0.2
    angles = np.array([0.0, math.pi / 2, math.pi, -math.pi / 2, 0.2, math.atan2(H - y, W - x)])
    dist, height = cast_rays(arena(), x, y, angles)
    expected = [W - x, H - y, x, y, (W - x) / math.cos(0.2), math.hypot(W - x, H - y)]
    np.testing.assert_allclose(dist, expected, rtol=1e-12)
    np.testing.assert_array_equal(height, WALL)


def test_beyond_max_distance_is_no_hit():
    dist, height = cast_rays(arena(), 0.3, 0.4, np.array([0.0, math.pi]), max_distance=0.5)
    assert dist[0] == np.inf and height[0] == 0.0  # wall 0.9 m away
    assert dist[1] == pytest.approx(0.3) and height[1] == WALL


@pytest.mark.parametrize("offset_fraction", [0.0, 0.5, 0.99])
def test_circle_secant(offset_fraction):
    """A ray passing the centre at perpendicular distance p < r hits at D − sqrt(r² − p²)."""
    cx, cy, r, h = 0.8, 0.4, 0.05, 0.12
    p = offset_fraction * r
    geometry = arena(Obstacle("C", "cylinder", (cx, cy), h, radius=r))
    dist, height = cast_rays(geometry, 0.3, cy + p, np.array([0.0]))
    assert dist[0] == pytest.approx((cx - 0.3) - math.sqrt(r * r - p * p), rel=1e-12)
    assert height[0] == h


def test_circle_tangent_hits_and_just_outside_misses():
    cx, cy, r = 0.8, 0.4, 0.05
    geometry = arena(Obstacle("C", "cylinder", (cx, cy), 0.12, radius=r))
    dist, height = cast_rays(geometry, 0.3, cy + r * (1 - 1e-9), np.array([0.0]))
    assert dist[0] == pytest.approx(cx - 0.3, abs=1e-5) and height[0] == 0.12
    dist, height = cast_rays(geometry, 0.3, cy + r * (1 + 1e-6), np.array([0.0]))
    assert dist[0] == pytest.approx(W - 0.3) and height[0] == WALL


def test_nearest_shape_wins_and_reports_its_height():
    near = Obstacle("near", "box", (0.5, 0.4), 0.05, size=(0.1, 0.1), angle=0.0)
    far = Obstacle("far", "cylinder", (0.8, 0.4), 0.2, radius=0.05)
    dist, height = cast_rays(arena(near, far), 0.2, 0.4, np.array([0.0]))
    assert dist[0] == pytest.approx(0.25) and height[0] == 0.05


def test_rotated_box_face():
    """A box turned by 45° shows its corner to a ray along its diagonal."""
    box = Obstacle("B", "box", (0.8, 0.4), 0.1, size=(0.1, 0.1), angle=math.pi / 4)
    dist, _ = cast_rays(arena(box), 0.3, 0.4, np.array([0.0]))
    assert dist[0] == pytest.approx(0.5 - 0.05 * math.sqrt(2))


def test_numba_caster_agrees_with_pymunk():
    sc = load_scenario(default_scenario_path())
    robot = Robot(sc)
    azimuths = np.linspace(-math.pi, math.pi, 90, endpoint=False) + 0.013
    ours = RayCaster(sc, azimuths, max_distance=0.6)
    baseline = PymunkRayCaster(robot.space, robot.shape_heights, azimuths, max_distance=0.6)
    rng = np.random.default_rng(3)
    checked = 0
    while checked < 20:
        pose = (rng.uniform(0.03, W - 0.03), rng.uniform(0.03, H - 0.03), rng.uniform(-3, 3))
        robot.set_pose(pose)
        if robot.colliding():
            continue
        d1, h1 = ours.cast(pose)
        d2, h2 = baseline.cast(pose)
        np.testing.assert_allclose(d1, d2, rtol=1e-9, atol=1e-12)
        np.testing.assert_array_equal(h1, h2)
        checked += 1


def test_only_shapes_within_range_are_tested():
    """From (0.3, 0.2) with a 0.35 m range: the bottom and left walls (0.2 and 0.3 m away) and
    the near cylinder (0.3 m to its edge) are tested; the right and top walls (0.9 and 0.6 m),
    the box (0.4 m to its nearest side) and the far cylinder are not."""
    near = Obstacle("near", "cylinder", (0.65, 0.2), 0.1, radius=0.05)
    box = Obstacle("box", "box", (0.3, 0.68), 0.1, size=(0.2, 0.16), angle=0.0)
    far = Obstacle("far", "cylinder", (1.1, 0.7), 0.1, radius=0.05)
    geometry = arena(near, box, far)
    segments, circles = _shapes_in_reach(0.3, 0.2, geometry.segments, geometry.circles, 0.35)
    assert segments.tolist() == [0, 3]  # walls bottom, right, top, left; then the box's sides
    assert circles.tolist() == [0]
    every_segment, every_circle = _shapes_in_reach(0.3, 0.2, geometry.segments,
                                                   geometry.circles, np.inf)
    assert every_segment.tolist() == list(range(8)) and every_circle.tolist() == [0, 1]


@pytest.mark.parametrize("scenario", ["paper", "cramped"])
def test_a_finite_range_gives_every_ray_the_result_of_testing_every_shape(scenario):
    """Leaving out the shapes beyond range changes no ray by a bit: within range each ray has
    the distance and height of the cast that tests every shape (an infinite range), beyond it
    no hit. Poses all over the arena, also inside obstacles and on walls."""
    sc = load_scenario(default_scenario_path().with_name(f"{scenario}.yaml"))
    geometry = RayGeometry.from_scenario(sc)
    rng = np.random.default_rng(11)
    angles = rng.uniform(-4.0, 4.0, 360)
    in_range = 0
    for _ in range(300):
        x, y = rng.uniform(0.0, sc.width), rng.uniform(0.0, sc.height)
        every_dist, every_height = cast_rays(geometry, x, y, angles)
        for max_distance in (0.6, 0.25):
            dist, height = cast_rays(geometry, x, y, angles, max_distance=max_distance)
            hit = every_dist < max_distance
            np.testing.assert_array_equal(dist[hit], every_dist[hit])
            np.testing.assert_array_equal(height[hit], every_height[hit])
            assert np.all(dist[~hit] == np.inf) and np.all(height[~hit] == 0.0)
            in_range += int(hit.sum())
    assert in_range > 10_000  # the comparison is not vacuous
