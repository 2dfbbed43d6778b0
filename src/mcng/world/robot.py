"""The Khepera I robot in a pymunk space: three motor commands and collision detection.

The robot is a kinematic pymunk body with a circle shape (55 mm across); the arena's walls
(segments) and obstacles (polygons, circles) are static shapes of the same space.

Sign convention.  The paper writes its commands as steering angles φ = −12° ("go left
ahead"), 0°, +12° ("go right ahead"): φ is measured clockwise, as a driver steers.  Poses
here are mathematical (counterclockwise heading), so a command changes the heading by −φ:

=======  ==========  ======================  ==============================
action   name        paper's φ               heading change
=======  ==========  ======================  ==============================
0        ``left``    −12°                    +12° (counterclockwise)
1        straight    0°                      0
2        ``right``   +12°                    −12° (clockwise)
=======  ==========  ======================  ==============================

Each command turns on the spot (the wheels, ``wheel_base`` apart, run in opposite
directions; a disc turning about its centre sweeps no new area, so the turn cannot collide)
and then drives ``step_length`` straight ahead.

Collisions.  Kinematic bodies pass through static ones, so contacts are detected, not
resolved.  A move is checked along its whole path, not only at its end: the disc swept from
the old to the new position is a capsule (the segment between the two centres, thickened by
the body radius), and ``space.segment_query_first`` with that radius reports the first wall or
obstacle the capsule meets.  That is exact for any step length: a step longer than the body
cannot jump a zero-thickness wall or a thin obstacle, and a move that clips a corner only
between its end poses counts too.  On a hit the robot does not move, the turn is kept, and the
step reports a collision.  Keeping the robot where it was (facing a new direction) lets a
random walk carry on from a free pose; a real Khepera would have stalled against the obstacle,
which is what "stay" approximates.

The swept radius is the body radius less ``CONTACT_TOLERANCE`` (1 nm): pymunk counts a capsule
that merely touches a shape as a hit, and :meth:`Robot.colliding` does not ("touching is not
a hit"), so without it a robot placed exactly tangent to a wall could never move away.

Placing the robot (:meth:`Robot.placement_problem`) requires its disc inside the arena and
clear of every obstacle; a pose outside the walls overlaps no shape, so a shape query alone
would accept it and the robot would then drive freely outside the arena.
"""

from __future__ import annotations

import math
from collections.abc import Mapping
from dataclasses import dataclass
from typing import Any, ClassVar

import numpy as np
import pymunk

from mcng.world.commands import LEFT, RIGHT, STRAIGHT
from mcng.world.config_sections import ConfigSection, coerce_numbers, config_from_dict
from mcng.world.scenario import Scenario

# Shapes in this group do not see each other: the robot's own shape in queries and rays.
ROBOT_GROUP = 1
# Metres by which the swept disc is shrunk so that touching is not a hit (see the docstring).
CONTACT_TOLERANCE = 1e-9


@dataclass(frozen=True)
class RobotConfig(ConfigSection):
    """The ``robot:`` section of the config: Khepera I body and the paper's commands."""

    SECTION: ClassVar[str] = "robot"

    body_diameter: float = 0.055
    wheel_base: float = 0.053
    turn_deg: float = 12.0
    step_length: float = 0.021

    def __post_init__(self) -> None:
        coerce_numbers(self, self.SECTION, positive=True)

    @property
    def radius(self) -> float:
        """Body radius (m)."""
        return self.body_diameter / 2.0

    def heading_change(self, action: int) -> float:
        """Counterclockwise heading change (radians) of a command: left +, right −."""
        return math.radians(self.turn_deg) * (1 - int(action))

    def wheel_travel(self, action: int) -> tuple[float, float]:
        """Distance (m) the left and right wheels roll during the turn of a command."""
        arc = self.heading_change(action) * self.wheel_base / 2.0
        return -arc, arc


def build_space(scenario: Scenario) -> tuple[pymunk.Space, dict[pymunk.Shape, float]]:
    """A pymunk space holding the scenario's walls and obstacles as static shapes.

    Returns the space and each static shape's height (for the camera's ray caster).
    """
    space = pymunk.Space()
    heights: dict[pymunk.Shape, float] = {}
    body = space.static_body
    for x0, y0, x1, y1 in scenario.wall_segments():
        heights[pymunk.Segment(body, (x0, y0), (x1, y1), 0.0)] = scenario.wall_height
    for ob in scenario.obstacles:
        if ob.shape == "box":
            shape: pymunk.Shape = pymunk.Poly(body, [tuple(map(float, v)) for v in ob.polygon()])
        else:
            shape = pymunk.Circle(body, float(ob.radius), offset=ob.center)
        heights[shape] = ob.height
    space.add(*heights)
    return space, heights


class Robot:
    """A Khepera I in a scenario: a pose, three motor commands and pymunk collision checks.

    A new robot stands at the scenario's first start pose or, if it names none, at the
    arena's centre facing +x, so that it is inside the walls before any :meth:`set_pose`.
    """

    def __init__(self, scenario: Scenario, config: RobotConfig | Mapping[str, Any] | None = None):
        self.scenario = scenario
        self.config = config_from_dict(RobotConfig, config, "robot")
        if self.config.body_diameter >= min(scenario.width, scenario.height):
            raise ValueError(f"robot.body_diameter: {self.config.body_diameter} m does not fit "
                             f"in the {scenario.width} x {scenario.height} m arena")
        self.space, self.shape_heights = build_space(scenario)
        self.body = pymunk.Body(body_type=pymunk.Body.KINEMATIC)
        self.shape = pymunk.Circle(self.body, self.config.radius)
        # Kept beside the shape: reading ``shape.filter`` builds a new object every time.
        self._filter = self.shape.filter = pymunk.ShapeFilter(group=ROBOT_GROUP)
        self._swept_radius = self.config.radius - CONTACT_TOLERANCE
        self._turn = math.radians(self.config.turn_deg)
        self.space.add(self.body, self.shape)
        # The pose as Python floats (the body's position, read back, is the same doubles):
        # reading ``body.position`` builds a Vec2d every time, and the step reads it often.
        self._x = self._y = self._heading = 0.0
        first_start = next(iter(scenario.starts.values()), None)
        self.set_pose(first_start or (scenario.width / 2, scenario.height / 2, 0.0))

    @property
    def pose(self) -> np.ndarray:
        """(x, y, heading) in metres and radians, heading in (−π, π]."""
        return np.array((self._x, self._y, self._heading), dtype=np.float64)

    def set_pose(self, pose: tuple[float, float, float] | np.ndarray) -> None:
        """Place the robot (no collision check; see :meth:`colliding`)."""
        x, y, heading = (float(v) for v in pose)
        self._move_to(x, y)
        self._heading = wrap_angle(heading)

    def colliding(self) -> bool:
        """Whether the robot's disc overlaps a wall or an obstacle (touching is not a hit)."""
        return bool(self.space.shape_query(self.shape))

    def placement_problem(self, pose: tuple[float, float, float] | np.ndarray) -> str | None:
        """Why the robot cannot stand at ``pose``, or None if its disc is inside and free.

        The disc must lie inside the arena and clear of every obstacle (touching is allowed,
        as in :meth:`colliding`); the pose must be three finite numbers.
        """
        values = np.asarray(pose, dtype=np.float64)
        if values.shape != (3,) or not np.all(np.isfinite(values)):
            return f"pose must be three finite numbers (x, y, heading), got {pose!r}"
        x, y = float(values[0]), float(values[1])
        sc, r = self.scenario, self.config.radius
        if not (0.0 <= x <= sc.width and 0.0 <= y <= sc.height):
            return (f"pose ({x}, {y}) is outside the arena [0, {sc.width}] x "
                    f"[0, {sc.height}]")
        gap, what = sc.clearance(x, y)
        if gap < r:
            return (f"the robot's disc (radius {r} m) at ({x}, {y}) overlaps {what} "
                    f"(clearance {gap:.4f} m)")
        return None

    def step(self, action: int) -> bool:
        """Execute a motor command (0 left, 1 straight, 2 right); return whether it collided."""
        if action not in (LEFT, STRAIGHT, RIGHT):
            raise ValueError(f"action must be 0 (left), 1 (straight) or 2 (right), got {action!r}")
        (x, y, self._heading), collided = self.transition(
            (self._x, self._y, self._heading), action)
        if not collided:
            self._move_to(x, y)
        return collided

    def transition(self, pose: tuple[float, float, float], action: int
                   ) -> tuple[tuple[float, float, float], bool]:
        """Where a command (0, 1 or 2, unchecked) would take the robot from ``pose`` (Python
        floats, heading in (−π, π]), and whether it would collide, without moving it: the very
        arithmetic and query of :meth:`step`, for a planner that looks ahead in the simulator."""
        x, y, heading = pose
        # The same product as RobotConfig.heading_change, without its call per step.
        heading = wrap_angle(heading + self._turn * (1 - action))
        step = self.config.step_length
        end = (x + step * math.cos(heading), y + step * math.sin(heading))
        if self.path_blocked((x, y), end):
            return (x, y, heading), True
        return (end[0], end[1], heading), False

    def path_blocked(self, start: tuple[float, float], end: tuple[float, float]) -> bool:
        """Whether the disc, swept from ``start`` to ``end``, meets a wall or an obstacle."""
        return self.space.segment_query_first(start, end, self._swept_radius,
                                              self._filter) is not None

    def _move_to(self, x: float, y: float) -> None:
        self._x, self._y = x, y
        self.body.position = (x, y)
        # Kinematic bodies are not re-indexed until a space step; queries need the new place.
        self.space.reindex_shapes_for_body(self.body)


def wrap_angle(angle: float) -> float:
    """The same angle in (−π, π]."""
    wrapped = math.remainder(angle, math.tau)
    return math.pi if wrapped == -math.pi else wrapped
