"""The arena: walls, yellow obstacles, named start poses and goal lines.

A scenario is a rectangle ``[0, width] x [0, height]`` (metres, origin at the lower-left
corner, x to the right, y up) enclosed by yellow walls of ``wall_height``, with yellow boxes
and cylinders standing on a white floor.  Headings and box angles are radians,
counterclockwise, 0 along +x.  Each named start pose (``left``, ``right``) has a goal line
``x = goals[start]`` at the far end: a run from that start is done when the robot crosses it.
An optional ``safe_starts`` mapping holds further named poses (x, y, heading), checked like
the starts.

Scenarios are loaded from YAML (see ``data/scenarios/paper.yaml``) and validated on
construction, so a hand-built :class:`Scenario` in a test is checked as strictly as a file:
every number finite, obstacle names unique, each obstacle inside the arena and clear of the
others (touching allowed), each start (and safe start) a free pose in the arena's largest
free region (not enclosed by obstacles), each goal line inside the arena, ahead of its start
(the start's heading points towards it) and reachable from it.  A file must also name the
starts the pipeline runs from (:data:`REQUIRED_STARTS`); a hand-built scenario may have any.
Every error names the offending item, e.g. ``obstacles[2] (box 'B3'): extends outside the
arena ...``.
"""

from __future__ import annotations

import math
from collections.abc import Mapping
from dataclasses import dataclass, field
from functools import cached_property
from importlib.resources import files
from pathlib import Path
from typing import Any

import numpy as np
import yaml

from mcng.common.yaml_files import load_yaml

SHAPES = ("box", "cylinder")
# The starts the trials and the paper's claims use: every scenario file must define them.
REQUIRED_STARTS = ("left", "right")

# Half the Khepera's 55 mm body: the disc that must be free at every start pose.
DEFAULT_START_CLEARANCE = 0.0275


class ScenarioError(ValueError):
    """A scenario file or object that cannot describe a valid arena."""


@dataclass(frozen=True)
class Obstacle:
    """A yellow box or cylinder standing on the floor.

    ``size`` is (length along the box's own x axis, width) and ``angle`` the box's rotation;
    ``radius`` is the cylinder's.  ``height`` matters to the camera only: the robot collides
    with the footprint whatever the height.
    """

    name: str
    shape: str
    center: tuple[float, float]
    height: float
    size: tuple[float, float] | None = None
    angle: float = 0.0
    radius: float | None = None

    @property
    def label(self) -> str:
        """How error messages and figures refer to the obstacle: ``box 'B3'``."""
        return f"{self.shape} {self.name!r}"

    def polygon(self) -> np.ndarray:
        """Corners (4, 2) of a box, counterclockwise."""
        if self.shape != "box" or self.size is None:
            raise ScenarioError(f"{self.label}: only a box has a polygon")
        half_l, half_w = self.size[0] / 2.0, self.size[1] / 2.0
        local = np.array([[-half_l, -half_w], [half_l, -half_w], [half_l, half_w],
                          [-half_l, half_w]])
        c, s = math.cos(self.angle), math.sin(self.angle)
        return local @ np.array([[c, s], [-s, c]]) + np.asarray(self.center)

    def bounds(self) -> tuple[float, float, float, float]:
        """Axis-aligned footprint (xmin, ymin, xmax, ymax)."""
        if self.shape == "box":
            corners = self.polygon()
            (xmin, ymin), (xmax, ymax) = corners.min(axis=0), corners.max(axis=0)
            return float(xmin), float(ymin), float(xmax), float(ymax)
        cx, cy = self.center
        r = float(self.radius)
        return cx - r, cy - r, cx + r, cy + r

    def distance_to(self, x: float, y: float) -> float:
        """Distance from a point to the footprint; negative inside (depth for a cylinder)."""
        return self.nearest_point(x, y)[0]

    def nearest_point(self, x: float, y: float) -> tuple[float, tuple[float, float]]:
        """Distance to the footprint (negative inside) and the nearest point of its outline."""
        if self.shape == "cylinder":
            cx, cy = self.center
            r, gap = float(self.radius), math.hypot(x - cx, y - cy)
            if gap == 0.0:
                return -r, (cx + r, cy)
            return gap - r, (cx + (x - cx) * r / gap, cy + (y - cy) * r / gap)
        edges = self._edges
        gap, point = min((_point_segment_nearest(x, y, edge) for edge in edges),
                         key=lambda item: item[0])
        # Counterclockwise polygon: inside means left of every edge.
        inside = all(ex * (y - ay) - ey * (x - ax) > 0 for ax, ay, ex, ey, _ in edges)
        return (-gap if inside else gap), point

    @cached_property
    def _edges(self) -> tuple[tuple[float, float, float, float, float], ...]:
        """A box's edges, counterclockwise: start (x, y), vector (x, y), squared length.

        Once per obstacle and as Python floats: the behaviour tables ask for the nearest
        obstacle at every step of every trial's straight run, and NumPy's per-call overhead on
        these 2-vectors was nearly all of the 560 us a call took.  The arithmetic is the same
        IEEE operations on the same values, so the results are those of NumPy's, bit for bit.
        """
        corners = self.polygon()
        vectors = np.roll(corners, -1, axis=0) - corners
        return tuple((float(a[0]), float(a[1]), float(e[0]), float(e[1]), float(e @ e))
                     for a, e in zip(corners, vectors, strict=True))


def _point_segment_nearest(x: float, y: float, edge: tuple[float, float, float, float, float]
                           ) -> tuple[float, tuple[float, float]]:
    ax, ay, ex, ey, squared_length = edge
    # min/max, not np.clip: the same value for every number, NaN included.
    t = min(max(((x - ax) * ex + (y - ay) * ey) / squared_length, 0.0), 1.0)
    qx, qy = ax + t * ex, ay + t * ey
    return math.hypot(x - qx, y - qy), (qx, qy)


@dataclass(frozen=True)
class Scenario:
    """An arena with its obstacles, named start poses (x, y, heading) and goal lines (x)."""

    width: float
    height: float
    wall_height: float
    obstacles: tuple[Obstacle, ...]
    starts: dict[str, tuple[float, float, float]]
    goals: dict[str, float]
    name: str = "scenario"
    description: str = field(default="", compare=False)
    start_clearance: float = field(default=DEFAULT_START_CLEARANCE, compare=False)
    # Starts in free space or between obstacles, without a goal: "safe situations".
    safe_starts: dict[str, tuple[float, float, float]] = field(default_factory=dict)

    def __post_init__(self) -> None:
        object.__setattr__(self, "obstacles", tuple(self.obstacles))
        for key in ("starts", "safe_starts"):
            object.__setattr__(self, key, {k: tuple(float(v) for v in pose)
                                           for k, pose in getattr(self, key).items()})
        object.__setattr__(self, "goals", {k: float(v) for k, v in self.goals.items()})
        _validate(self)

    def goal_for(self, start: str) -> float:
        """The goal line (x) of the run from ``start``."""
        if start not in self.goals:
            raise KeyError(f"no goal for start {start!r}; starts: {sorted(self.starts)}")
        return self.goals[start]

    def direction(self, start: str) -> int:
        """Direction of travel along x of the run from ``start``: +1 or -1."""
        return 1 if self.goal_for(start) > self.starts[start][0] else -1

    def goal_reached(self, start: str, x: float) -> bool:
        """Whether a robot at ``x`` has crossed the goal line of the run from ``start``."""
        return self.direction(start) * (x - self.goal_for(start)) >= 0.0

    def wall_segments(self) -> np.ndarray:
        """The four walls as segments (4, 4): x0, y0, x1, y1, counterclockwise."""
        w, h = self.width, self.height
        return np.array([[0, 0, w, 0], [w, 0, w, h], [w, h, 0, h], [0, h, 0, 0]], dtype=float)

    def clearance(self, x: float, y: float) -> tuple[float, str]:
        """Distance from a point to the nearest wall or obstacle footprint, and what it is."""
        distance, what, _ = self.nearest(x, y)
        return distance, what

    def nearest(self, x: float, y: float) -> tuple[float, str, tuple[float, float]]:
        """The nearest wall or obstacle: distance, what it is, and its point nearest (x, y)."""
        items = [(x, "the left wall", (0.0, y)),
                 (self.width - x, "the right wall", (self.width, y)),
                 (y, "the bottom wall", (x, 0.0)),
                 (self.height - y, "the top wall", (x, self.height))]
        for ob in self.obstacles:
            distance, point = ob.nearest_point(x, y)
            items.append((distance, f"obstacle {ob.label}", point))
        return min(items, key=lambda item: (item[0], item[1]))


def _validate(sc: Scenario) -> None:
    for key in ("width", "height", "wall_height"):
        if not (getattr(sc, key) > 0 and math.isfinite(getattr(sc, key))):
            raise ScenarioError(f"arena: {key} must be a positive number, got {getattr(sc, key)}")
    seen: dict[str, int] = {}
    for i, ob in enumerate(sc.obstacles):
        if ob.name in seen:
            raise ScenarioError(f"obstacles[{i}] ({ob.label}): duplicate name, also "
                                f"obstacles[{seen[ob.name]}]")
        seen[ob.name] = i
        _validate_obstacle(sc, i, ob)
    _validate_overlaps(sc)
    for key in ("starts", "safe_starts"):
        for name, pose in getattr(sc, key).items():
            _validate_pose(sc, f"{key}[{name!r}]", pose)
    clash = sorted(set(sc.starts) & set(sc.safe_starts))
    if clash:
        raise ScenarioError(f"safe_starts[{clash[0]!r}]: a start of that name exists already")
    for name, x in sc.goals.items():
        if name not in sc.starts:
            raise ScenarioError(f"goals[{name!r}]: no start of that name; starts: "
                                f"{sorted(sc.starts)}")
        if not 0.0 < x < sc.width:
            raise ScenarioError(f"goals[{name!r}]: goal line x = {x} is outside the arena "
                                f"(0, {sc.width})")
        start_x, _, heading = sc.starts[name]
        if (x - start_x) * math.cos(heading) <= 0:
            raise ScenarioError(
                f"goals[{name!r}]: goal line x = {x} is not ahead of its start (x = {start_x}, "
                f"heading {heading:.3f} rad); a run from it would cross the line at once or "
                "never")
    for name in sc.starts:
        if name not in sc.goals:
            raise ScenarioError(f"starts[{name!r}]: no goal line; add goals: {{{name}: x}}")
    _validate_reachable(sc)


# Two footprints may touch (boxes flush with each other), not overlap by more than this.
_OVERLAP_TOLERANCE = 1e-9


def _validate_overlaps(sc: Scenario) -> None:
    """Refuse two obstacles whose footprints overlap: one solid drawn as two is a scenario
    error (the camera sees a seam, the nearest-obstacle metrics an edge inside a solid)."""
    for j, second in enumerate(sc.obstacles):
        for i, first in enumerate(sc.obstacles[:j]):
            depth = _overlap_depth(first, second)
            if depth > _OVERLAP_TOLERANCE:
                raise ScenarioError(
                    f"obstacles[{j}] ({second.label}): overlaps obstacles[{i}] ({first.label}) "
                    f"by {depth:.4f} m; make them one obstacle or move them apart")


def _overlap_depth(a: Obstacle, b: Obstacle) -> float:
    """How far two footprints overlap (the least push that separates them); <= 0 if they do
    not."""
    if a.shape == "cylinder" and b.shape == "cylinder":
        gap = math.hypot(a.center[0] - b.center[0], a.center[1] - b.center[1])
        return float(a.radius) + float(b.radius) - gap
    if a.shape == "cylinder" or b.shape == "cylinder":
        box, cylinder = (b, a) if a.shape == "cylinder" else (a, b)
        return float(cylinder.radius) - box.distance_to(*cylinder.center)
    # Two convex polygons: the separating axis theorem over both boxes' edge normals.
    corners_a, corners_b = a.polygon(), b.polygon()
    depth = math.inf
    for corners in (corners_a, corners_b):
        for edge in np.roll(corners, -1, axis=0) - corners:
            normal = np.array([-edge[1], edge[0]]) / math.hypot(*edge)
            pa, pb = corners_a @ normal, corners_b @ normal
            depth = min(depth, float(min(pa.max(), pb.max()) - max(pa.min(), pb.min())))
    return depth


# The grid on which the free space of a start's disc is traced: cells of 5 mm, at most about
# 250 000 of them (coarser in a larger arena).
_REACH_CELL = 0.005
_REACH_MAX_CELLS = 250_000


def _validate_reachable(sc: Scenario) -> None:
    """Refuse a start (or safe start) enclosed by obstacles, and a start cut off from its goal.

    The centres at which the start's disc (radius ``start_clearance``) is free are traced on a
    grid, and their connected regions labelled.  A start's region must cross its goal line,
    and every start must lie in the arena's largest free region (else the obstacles around it
    enclose it).
    A cell counts as free up to one cell's width of overlap, so that no passage the disc fits
    through is closed by the grid: a pocket sealed by gaps narrower than a cell is missed,
    never a valid scenario refused.
    """
    poses = {**{f"starts[{k!r}]": v for k, v in sc.starts.items()},
             **{f"safe_starts[{k!r}]": v for k, v in sc.safe_starts.items()}}
    if not poses:
        return
    from scipy import ndimage

    cell = max(_REACH_CELL, math.sqrt(sc.width * sc.height / _REACH_MAX_CELLS))
    xs = np.arange(cell / 2, sc.width, cell)
    ys = np.arange(cell / 2, sc.height, cell)
    gx, gy = np.meshgrid(xs, ys, indexing="ij")
    clearance = _clearance_grid(sc, gx, gy)
    labels, n_regions = ndimage.label(clearance >= sc.start_clearance - cell)
    sizes = np.bincount(labels.ravel(), minlength=n_regions + 1)
    sizes[0] = 0
    largest = int(np.argmax(sizes))

    def region_of(x: float, y: float) -> int:
        return int(labels[min(int(x / cell), len(xs) - 1), min(int(y / cell), len(ys) - 1)])

    def described(region: int) -> str:
        return (f"{_bordering(sc, labels == region, gx, gy, cell)} enclose its free region of "
                f"{sizes[region] * cell ** 2:.4f} m² (the arena's largest is "
                f"{sizes[largest] * cell ** 2:.4f} m²)")

    for name, goal in sc.goals.items():
        x, y, _ = sc.starts[name]
        region = region_of(x, y)
        beyond = (gx >= goal) if goal > x else (gx <= goal)
        if not (beyond & (labels == region)).any():
            raise ScenarioError(
                f"starts[{name!r}]: the robot (radius {sc.start_clearance} m) at ({x}, {y}) "
                f"cannot reach its goal line x = {goal}: {described(region)}")
    for where, (x, y, _) in poses.items():
        region = region_of(x, y)
        if region != largest:
            raise ScenarioError(
                f"{where}: the robot (radius {sc.start_clearance} m) at ({x}, {y}) is enclosed "
                f"by obstacles: {described(region)}")


def _clearance_grid(sc: Scenario, gx: np.ndarray, gy: np.ndarray) -> np.ndarray:
    """Distance from each grid point to the nearest wall or obstacle (negative inside one)."""
    out = np.minimum(np.minimum(gx, sc.width - gx), np.minimum(gy, sc.height - gy))
    for ob in sc.obstacles:
        out = np.minimum(out, _obstacle_distance(ob, gx, gy))
    return out


def _obstacle_distance(ob: Obstacle, gx: np.ndarray, gy: np.ndarray) -> np.ndarray:
    """Signed distance from grid points to a footprint (negative inside)."""
    dx, dy = gx - ob.center[0], gy - ob.center[1]
    if ob.shape == "cylinder":
        return np.hypot(dx, dy) - float(ob.radius)
    c, s = math.cos(ob.angle), math.sin(ob.angle)
    # In the box's own frame: beyond each half-size, outside; the larger shortfall, inside.
    ox = np.abs(c * dx + s * dy) - ob.size[0] / 2.0
    oy = np.abs(-s * dx + c * dy) - ob.size[1] / 2.0
    outside = np.hypot(np.maximum(ox, 0.0), np.maximum(oy, 0.0))
    return outside + np.minimum(np.maximum(ox, oy), 0.0)


def _bordering(sc: Scenario, region: np.ndarray, gx: np.ndarray, gy: np.ndarray,
               cell: float) -> str:
    """The obstacles (and walls) along a free region's edge, for a message."""
    reach = sc.start_clearance + 2 * cell
    px, py = gx[region], gy[region]
    names = [f"obstacles[{i}] ({ob.label})" for i, ob in enumerate(sc.obstacles)
             if np.min(_obstacle_distance(ob, px, py)) < reach]
    walls = {"the left wall": px, "the right wall": sc.width - px, "the bottom wall": py,
             "the top wall": sc.height - py}
    names += [wall for wall, gap in walls.items() if np.min(gap) < reach]
    return ", ".join(names) if names else "obstacles"


def _validate_pose(sc: Scenario, where: str, pose: tuple[float, ...]) -> None:
    if len(pose) != 3:
        raise ScenarioError(f"{where}: expected x, y, heading, got {pose}")
    if not all(math.isfinite(v) for v in pose):
        raise ScenarioError(f"{where}: x, y and heading must be finite numbers, got {pose}")
    gap, what = sc.clearance(pose[0], pose[1])
    if gap < sc.start_clearance:
        place = (f"is outside the arena, beyond {what}" if gap < 0 and what.endswith("wall")
                 else f"is inside or touches {what}")
        raise ScenarioError(f"{where}: the robot (radius {sc.start_clearance} m) at "
                            f"({pose[0]}, {pose[1]}) {place} (clearance {gap:.4f} m)")


def _validate_obstacle(sc: Scenario, i: int, ob: Obstacle) -> None:
    where = f"obstacles[{i}] ({ob.label})"
    if ob.shape not in SHAPES:
        raise ScenarioError(f"{where}: unknown shape {ob.shape!r} (expected one of {SHAPES})")
    numbers = [*ob.center, ob.height, ob.angle, *(ob.size or ()),
               *(() if ob.radius is None else (ob.radius,))]
    if not all(math.isfinite(v) for v in numbers):
        raise ScenarioError(f"{where}: every number (center, size, angle, radius, height) must "
                            f"be finite, got center {ob.center}, size {ob.size}, angle "
                            f"{ob.angle}, radius {ob.radius}, height {ob.height}")
    if not ob.height > 0:
        raise ScenarioError(f"{where}: height must be positive, got {ob.height}")
    if ob.shape == "box" and (ob.size is None or len(ob.size) != 2 or min(ob.size) <= 0):
        raise ScenarioError(f"{where}: size must be two positive numbers, got {ob.size}")
    if ob.shape == "cylinder" and (ob.radius is None or not ob.radius > 0):
        raise ScenarioError(f"{where}: radius must be positive, got {ob.radius}")
    xmin, ymin, xmax, ymax = ob.bounds()
    tol = 1e-9  # boxes flush with a wall must not be refused for rounding in the rotation
    if xmin < -tol or ymin < -tol or xmax > sc.width + tol or ymax > sc.height + tol:
        raise ScenarioError(
            f"{where}: extends outside the arena [0, {sc.width}] x [0, {sc.height}] "
            f"(footprint x {xmin:.3f}..{xmax:.3f}, y {ymin:.3f}..{ymax:.3f})")


# --- loading -------------------------------------------------------------------------------

_OBSTACLE_KEYS = {"box": {"name", "shape", "center", "size", "angle", "height"},
                  "cylinder": {"name", "shape", "center", "radius", "height"}}
_OPTIONAL_KEYS = {"angle"}


def default_scenario_path() -> Path:
    """The packaged default arena of the replication (``data/scenarios/paper.yaml``)."""
    return Path(str(files("mcng.world") / "scenarios" / "paper.yaml"))


def load_scenario(path: str | Path) -> Scenario:
    """Read and validate a scenario YAML file; raise :class:`ScenarioError` naming the problem."""
    path = Path(path)
    try:
        raw = load_yaml(path.read_text())
    except (OSError, yaml.YAMLError) as exc:
        raise ScenarioError(f"{path}: cannot read scenario: {exc}") from exc
    try:
        return scenario_from_dict(raw, default_name=path.stem)
    except ScenarioError as exc:
        raise ScenarioError(f"{path}: {exc}") from None


def scenario_from_dict(raw: Any, default_name: str = "scenario") -> Scenario:
    """Build a :class:`Scenario` from the parsed YAML structure."""
    top = _mapping(raw, "scenario")
    _check_keys(top, "scenario", required={"arena", "obstacles", "starts", "goals"},
                allowed={"name", "description", "safe_starts"})
    arena = _mapping(top["arena"], "arena")
    _check_keys(arena, "arena", required={"width", "height", "wall_height"})
    if not isinstance(top["obstacles"], list):
        raise ScenarioError("obstacles: expected a list")
    starts = _mapping(top["starts"], "starts")
    missing = [name for name in REQUIRED_STARTS if name not in starts]
    if missing:
        raise ScenarioError(f"starts: missing {missing[0]!r} (the trials run from "
                            f"{', '.join(REQUIRED_STARTS)})")
    return Scenario(
        width=_number(arena["width"], "arena.width"),
        height=_number(arena["height"], "arena.height"),
        wall_height=_number(arena["wall_height"], "arena.wall_height"),
        obstacles=tuple(_obstacle(item, i) for i, item in enumerate(top["obstacles"])),
        starts={str(k): _start(v, f"starts[{k!r}]") for k, v in starts.items()},
        safe_starts={str(k): _start(v, f"safe_starts[{k!r}]")
                     for k, v in _mapping(top.get("safe_starts", {}), "safe_starts").items()},
        goals={str(k): _number(v, f"goals[{k!r}]")
               for k, v in _mapping(top["goals"], "goals").items()},
        name=str(top.get("name", default_name)),
        description=" ".join(str(top.get("description", "")).split()),
    )


def _obstacle(item: Any, i: int) -> Obstacle:
    item = _mapping(item, f"obstacles[{i}]")
    shape, name = item.get("shape"), item.get("name", f"#{i}")
    where = f"obstacles[{i}] ({shape} {name!r})"
    if shape not in SHAPES:
        raise ScenarioError(f"{where}: unknown shape {shape!r} (expected one of {SHAPES})")
    keys = _OBSTACLE_KEYS[shape]
    _check_keys(item, where, required=keys - _OPTIONAL_KEYS, allowed=keys)
    center = _pair(item["center"], f"{where}.center")
    height = _number(item["height"], f"{where}.height")
    if shape == "box":
        return Obstacle(str(name), shape, center, height, size=_pair(item["size"], f"{where}.size"),
                        angle=_number(item.get("angle", 0.0), f"{where}.angle"))
    return Obstacle(str(name), shape, center, height,
                    radius=_number(item["radius"], f"{where}.radius"))


def _start(value: Any, where: str) -> tuple[float, float, float]:
    value = _mapping(value, where)
    _check_keys(value, where, required={"x", "y", "heading"})
    return tuple(_number(value[k], f"{where}.{k}") for k in ("x", "y", "heading"))


def _mapping(value: Any, where: str) -> Mapping:
    if not isinstance(value, Mapping):
        raise ScenarioError(f"{where}: expected a mapping, got {type(value).__name__}")
    return value


def _check_keys(value: Mapping, where: str, required: set[str],
                allowed: set[str] | None = None) -> None:
    missing = sorted(required - set(value))
    if missing:
        raise ScenarioError(f"{where}: missing key {missing[0]!r}")
    unknown = sorted(set(value) - required - (allowed or set()))
    if unknown:
        raise ScenarioError(f"{where}: unknown key {unknown[0]!r}")


def _number(value: Any, where: str) -> float:
    if isinstance(value, bool) or not isinstance(value, int | float) or not math.isfinite(value):
        raise ScenarioError(f"{where}: expected a finite number, got {value!r}")
    return float(value)


def _pair(value: Any, where: str) -> tuple[float, float]:
    if not isinstance(value, list | tuple) or len(value) != 2:
        raise ScenarioError(f"{where}: expected two numbers [a, b], got {value!r}")
    return _number(value[0], where), _number(value[1], where)
