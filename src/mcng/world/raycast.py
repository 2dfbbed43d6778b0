"""Horizontal ray casting from the robot's centre over the arena's walls and obstacles.

The camera needs, per azimuth, the distance to the first wall or obstacle and that shape's
height.  :class:`RayCaster` intersects all rays with all shapes in one numba kernel (walls
and box sides as segments, cylinders as circles); :class:`PymunkRayCaster` asks pymunk one
``segment_query_first`` per ray.  Both see the same shapes; the second is the baseline of
``benchmarks/bench_frames.py`` and a cross-check in the tests.

A ray that hits nothing within ``max_distance`` has distance ``inf`` and height 0.
"""

from __future__ import annotations

from typing import NamedTuple

import numpy as np
import pymunk
from numba import njit

from mcng.world.robot import ROBOT_GROUP
from mcng.world.scenario import Scenario


class RayGeometry(NamedTuple):
    """The arena as arrays: segments (M, 4) x0 y0 x1 y1 and circles (K, 3) cx cy r, with heights.

    A named tuple, so that the kernels take it as one argument.
    """

    segments: np.ndarray
    segment_heights: np.ndarray
    circles: np.ndarray
    circle_heights: np.ndarray

    @classmethod
    def from_scenario(cls, scenario: Scenario) -> RayGeometry:
        """Walls and box sides as segments, cylinders as circles."""
        segments = [scenario.wall_segments()]
        seg_heights = [np.full(4, scenario.wall_height)]
        circles, circle_heights = [], []
        for ob in scenario.obstacles:
            if ob.shape == "box":
                corners = ob.polygon()
                segments.append(np.hstack([corners, np.roll(corners, -1, axis=0)]))
                seg_heights.append(np.full(4, ob.height))
            else:
                circles.append((*ob.center, ob.radius))
                circle_heights.append(ob.height)
        return cls(
            segments=np.ascontiguousarray(np.vstack(segments), dtype=np.float64),
            segment_heights=np.concatenate(seg_heights).astype(np.float64),
            circles=np.array(circles, dtype=np.float64).reshape(-1, 3),
            circle_heights=np.array(circle_heights, dtype=np.float64),
        )


# How much farther than ``max_distance`` a shape may be and still be tested: a generous bound on
# the rounding of a computed hit distance, so that no shape left out could have given a hit.
_REACH_MARGIN = 1e-6


@njit(cache=True)
def _point_segment_distance(px, py, x0, y0, x1, y1):  # pragma: no cover - compiled
    ex = x1 - x0
    ey = y1 - y0
    length2 = ex * ex + ey * ey
    s = 0.0
    if length2 > 0.0:
        s = min(max(((px - x0) * ex + (py - y0) * ey) / length2, 0.0), 1.0)
    dx = x0 + s * ex - px
    dy = y0 + s * ey - py
    return np.sqrt(dx * dx + dy * dy)


@njit(cache=True)
def _shapes_in_reach(ox, oy, segments, circles, max_distance):  # pragma: no cover - compiled
    """The indices, in order, of the segments and of the circles that come within
    ``max_distance`` (and a margin) of (ox, oy): no ray can hit another within range."""
    reach = max_distance * (1.0 + _REACH_MARGIN) + _REACH_MARGIN
    near_segments = np.empty(segments.shape[0], dtype=np.int64)
    n_segments = 0
    for k in range(segments.shape[0]):
        if _point_segment_distance(ox, oy, segments[k, 0], segments[k, 1], segments[k, 2],
                                   segments[k, 3]) <= reach:
            near_segments[n_segments] = k
            n_segments += 1
    near_circles = np.empty(circles.shape[0], dtype=np.int64)
    n_circles = 0
    for k in range(circles.shape[0]):
        cx = circles[k, 0] - ox
        cy = circles[k, 1] - oy
        if np.sqrt(cx * cx + cy * cy) - circles[k, 2] <= reach:
            near_circles[n_circles] = k
            n_circles += 1
    return near_segments[:n_segments], near_circles[:n_circles]


@njit(cache=True)
def _cast(ox, oy, angles, geometry, max_distance, dist_out, height_out
          ):  # pragma: no cover - compiled
    # Only the shapes within range are tested, in their order, so a tie between two shapes
    # goes to the same one as over all shapes: the result is that of testing every shape, bit
    # for bit (the walls and most obstacles are beyond the camera's range from most poses).
    segments, seg_heights, circles, circle_heights = geometry
    near_segments, near_circles = _shapes_in_reach(ox, oy, segments, circles, max_distance)
    for i in range(angles.size):
        dx = np.cos(angles[i])
        dy = np.sin(angles[i])
        best = max_distance
        best_h = 0.0
        for k in near_segments:
            # Solve o + t d = a + u (b - a) for t >= 0, u in [0, 1] (Cramer's rule).
            ax = segments[k, 0]
            ay = segments[k, 1]
            ex = segments[k, 2] - ax
            ey = segments[k, 3] - ay
            denom = dx * ey - dy * ex
            if denom == 0.0:
                continue  # parallel: a grazing ray meets the adjacent sides instead
            wx = ax - ox
            wy = ay - oy
            t = (wx * ey - wy * ex) / denom
            u = (wx * dy - wy * dx) / denom
            if 0.0 <= t < best and 0.0 <= u <= 1.0:
                best = t
                best_h = seg_heights[k]
        for k in near_circles:
            # |o + t d - c|^2 = r^2  ->  t^2 - 2 b t + q = 0 with b = d.(c - o).
            cx = circles[k, 0] - ox
            cy = circles[k, 1] - oy
            b = dx * cx + dy * cy
            q = cx * cx + cy * cy - circles[k, 2] * circles[k, 2]
            disc = b * b - q
            if disc < 0.0:
                continue
            root = np.sqrt(disc)
            t = b - root if q > 0.0 else 0.0  # from inside the circle the wall is at 0
            if 0.0 <= t < best:
                best = t
                best_h = circle_heights[k]
        if best >= max_distance:
            dist_out[i] = np.inf
            height_out[i] = 0.0
        else:
            dist_out[i] = best
            height_out[i] = best_h


class RayFan(NamedTuple):
    """A fan of rays at fixed azimuths relative to the heading, and the arrays it casts into:
    ``angles`` (the world angles, scratch), then per ray the distance and the hit height."""

    relative_azimuths: np.ndarray
    max_distance: float
    angles: np.ndarray
    dist: np.ndarray
    height: np.ndarray


@njit(cache=True)
def _cast_fan(ox, oy, heading, geometry, fan):  # pragma: no cover - compiled
    """:func:`_cast` of ``fan`` (a :class:`RayFan`) from (ox, oy) at ``heading``, into its
    ``dist`` and ``height``.  Callable from other kernels, so that the camera casts and renders
    in one compiled call."""
    for i in range(fan.relative_azimuths.size):
        fan.angles[i] = fan.relative_azimuths[i] + heading
    _cast(ox, oy, fan.angles, geometry, fan.max_distance, fan.dist, fan.height)


def cast_rays(geometry: RayGeometry, x: float, y: float, angles: np.ndarray,
              max_distance: float = np.inf) -> tuple[np.ndarray, np.ndarray]:
    """Distance and hit height of rays from (x, y) at world angles ``angles`` (radians)."""
    angles = np.ascontiguousarray(angles, dtype=np.float64)
    dist = np.empty_like(angles)
    height = np.empty_like(angles)
    _cast(float(x), float(y), angles, geometry, float(max_distance), dist, height)
    return dist, height


class RayCaster:
    """Casts a fixed fan of rays (azimuths relative to the heading) from a robot pose."""

    def __init__(self, scenario: Scenario, relative_azimuths: np.ndarray,
                 max_distance: float = np.inf):
        self.geometry = RayGeometry.from_scenario(scenario)
        azimuths = np.ascontiguousarray(relative_azimuths, dtype=np.float64)
        self.fan = RayFan(azimuths, float(max_distance), np.empty_like(azimuths),
                          np.empty_like(azimuths), np.empty_like(azimuths))

    @property
    def relative_azimuths(self) -> np.ndarray:
        """The rays' azimuths relative to the heading (radians)."""
        return self.fan.relative_azimuths

    @property
    def max_distance(self) -> float:
        """How far a ray sees; beyond it, no hit."""
        return self.fan.max_distance

    def cast(self, pose: np.ndarray | tuple[float, float, float]) -> tuple[np.ndarray, np.ndarray]:
        """Distances and hit heights of the fan at ``pose``; the arrays are reused per call."""
        x, y, heading = pose
        _cast_fan(float(x), float(y), float(heading), self.geometry, self.fan)
        return self.fan.dist, self.fan.height


class PymunkRayCaster:
    """The baseline: one ``space.segment_query_first`` per ray, over a robot's pymunk space."""

    def __init__(self, space: pymunk.Space, shape_heights: dict[pymunk.Shape, float],
                 relative_azimuths: np.ndarray, max_distance: float = np.inf):
        self.space = space
        self.shape_heights = shape_heights
        self.relative_azimuths = np.asarray(relative_azimuths, dtype=np.float64)
        self.max_distance = float(max_distance)
        # An infinite ray is cast as one longer than any arena.
        bb = [s.bb for s in shape_heights]
        span = max(max(b.right for b in bb) - min(b.left for b in bb),
                   max(b.top for b in bb) - min(b.bottom for b in bb)) if bb else 1.0
        self._length = min(self.max_distance, 4.0 * span)
        self._filter = pymunk.ShapeFilter(group=ROBOT_GROUP)

    def cast(self, pose: np.ndarray | tuple[float, float, float]) -> tuple[np.ndarray, np.ndarray]:
        """Distances and hit heights of the fan at ``pose``."""
        x, y, heading = (float(v) for v in pose)
        angles = self.relative_azimuths + heading
        dist = np.full(angles.size, np.inf)
        height = np.zeros(angles.size)
        ends_x = x + self._length * np.cos(angles)
        ends_y = y + self._length * np.sin(angles)
        for i in range(angles.size):
            hit = self.space.segment_query_first((x, y), (ends_x[i], ends_y[i]), 0.0,
                                                 self._filter)
            if hit is not None:
                d = hit.alpha * self._length
                if d < self.max_distance:
                    dist[i] = d
                    height[i] = self.shape_heights[hit.shape]
        return dist, height
