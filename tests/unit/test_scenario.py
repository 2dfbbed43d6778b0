"""Scenario loading and validation: the packaged arena, analytic geometry, refused files."""

from __future__ import annotations

import copy
import math
from pathlib import Path

import numpy as np
import pytest
import yaml

from mcng.world.scenario import (
    Obstacle,
    Scenario,
    ScenarioError,
    default_scenario_path,
    load_scenario,
    scenario_from_dict,
)

REPO = Path(__file__).resolve().parents[2]


SCENARIOS = REPO / "data" / "scenarios"
# The bad-file cases edit the first arena by its obstacles' indices.
CRAMPED = SCENARIOS / "cramped.yaml"


def raw_cramped() -> dict:
    return yaml.safe_load(CRAMPED.read_text())


def load_modified(tmp_path: Path, edit) -> Scenario:
    raw = copy.deepcopy(raw_cramped())
    edit(raw)
    path = tmp_path / "bad.yaml"
    path.write_text(yaml.safe_dump(raw))
    return load_scenario(path)


def test_packaged_scenarios_are_the_committed_files():
    assert default_scenario_path().read_text() == (SCENARIOS / "paper.yaml").read_text()
    packaged = default_scenario_path().parent
    for name in ("paper.yaml", "cramped.yaml"):
        assert (packaged / name).read_text() == (SCENARIOS / name).read_text()


@pytest.mark.parametrize("path", [SCENARIOS / "paper.yaml", CRAMPED])
def test_scenarios_have_both_runs_and_safe_starts(path):
    sc = load_scenario(path)
    assert sc.name == path.stem
    assert "tuned to a result" in sc.description or "not by looking at" in sc.description
    assert 2 <= len(sc.safe_starts) <= 4
    assert set(sc.starts) == {"left", "right"} == set(sc.goals)
    assert sc.direction("left") == 1 and sc.direction("right") == -1
    assert sc.goal_for("left") > sc.starts["left"][0]
    assert not sc.goal_reached("left", sc.starts["left"][0])
    assert sc.goal_reached("left", sc.goal_for("left") + 1e-9)
    assert sc.goal_reached("right", sc.goal_for("right") - 1e-9)
    assert {ob.shape for ob in sc.obstacles} == {"box", "cylinder"}


def test_straight_runs_from_both_starts_meet_an_obstacle_in_the_cramped_arena():
    """The first arena makes both runs avoid something: driving straight ahead hits an obstacle."""
    sc = load_scenario(CRAMPED)
    for name, (x, y, heading) in sc.starts.items():
        assert math.cos(heading) == pytest.approx(sc.direction(name))  # headed along the run
        first_hit = None
        while first_hit is None and sc.direction(name) * (x - sc.goal_for(name)) < 0:
            gap, what = sc.clearance(x, y)
            if gap < sc.start_clearance:
                first_hit = what
            x += 1e-3 * sc.direction(name)
        assert first_hit is not None and first_hit.startswith("obstacle"), name


def test_box_geometry_is_analytic():
    box = Obstacle("B", "box", (0.5, 0.5), 0.1, size=(0.2, 0.1), angle=0.0)
    assert box.distance_to(0.7, 0.5) == pytest.approx(0.1)
    assert box.distance_to(0.5, 0.5) == pytest.approx(-0.05)
    assert box.distance_to(0.6 + 0.03, 0.55 + 0.04) == pytest.approx(0.05)  # corner: 3-4-5
    turned = Obstacle("B", "box", (0.5, 0.5), 0.1, size=(0.2, 0.1), angle=math.pi / 2)
    xmin, ymin, xmax, ymax = turned.bounds()
    assert (xmax - xmin, ymax - ymin) == (pytest.approx(0.1), pytest.approx(0.2))
    cyl = Obstacle("C", "cylinder", (0.2, 0.3), 0.1, radius=0.05)
    assert cyl.distance_to(0.2, 0.4) == pytest.approx(0.05)


def test_hand_built_scenarios_are_validated_too():
    outside = Obstacle("far", "cylinder", (1.19, 0.4), 0.1, radius=0.05)
    with pytest.raises(ScenarioError, match=r"obstacles\[0\] \(cylinder 'far'\): extends outside"):
        Scenario(1.2, 0.8, 0.08, (outside,), {}, {})


@pytest.mark.parametrize(("edit", "message"), [
    (lambda r: r["obstacles"][2].update(center=[0.62, 0.75]),
     r"obstacles\[2\] \(box 'B2'\): extends outside the arena \[0, 1.2\] x \[0, 0.8\]"),
    (lambda r: r["obstacles"][0].update(shape="sphere"),
     r"obstacles\[0\] \(sphere 'C1'\): unknown shape 'sphere'"),
    (lambda r: r["obstacles"][1].pop("height"),
     r"obstacles\[1\] \(box 'B1'\): missing key 'height'"),
    (lambda r: r["obstacles"][3].update(hieght=0.1),
     r"obstacles\[3\] \(cylinder 'C2'\): unknown key 'hieght'"),
    (lambda r: r["obstacles"][3].update(radius=-0.01),
     r"obstacles\[3\] \(cylinder 'C2'\): radius must be positive"),
    (lambda r: r["starts"]["left"].update(x=0.34, y=0.42),
     r"starts\['left'\]: the robot .* inside or touches obstacle cylinder 'C1'"),
    (lambda r: r["starts"]["right"].update(x=1.19),
     r"starts\['right'\]: .* inside or touches the right wall"),
    (lambda r: r["starts"]["left"].pop("heading"), r"starts\['left'\]: missing key 'heading'"),
    (lambda r: r.pop("goals"), r"scenario: missing key 'goals'"),
    (lambda r: r["goals"].update(middle=0.5), r"goals\['middle'\]: no start of that name"),
    (lambda r: r["goals"].pop("right"), r"starts\['right'\]: no goal line"),
    (lambda r: r["goals"].update(left=1.5), r"goals\['left'\]: goal line x = 1.5 is outside"),
    (lambda r: r["arena"].update(width="wide"), r"arena.width: expected a finite number"),
    # Not a number anywhere: a NaN centre made the obstacle vanish from the collision checks.
    (lambda r: r["obstacles"][3].update(center=[math.nan, 0.36]),
     r"obstacles\[3\] \(cylinder 'C2'\).center: expected a finite number, got nan"),
    (lambda r: r["obstacles"][1].update(angle=math.nan),
     r"obstacles\[1\] \(box 'B1'\).angle: expected a finite number, got nan"),
    (lambda r: r["starts"]["left"].update(x=math.nan),
     r"starts\['left'\].x: expected a finite number, got nan"),
    (lambda r: r["starts"]["right"].update(heading=math.inf),
     r"starts\['right'\].heading: expected a finite number, got inf"),
    (lambda r: r["goals"].update(left=-math.inf), r"goals\['left'\]: expected a finite number"),
    (lambda r: r["obstacles"][4].update(name="C1"),
     r"obstacles\[4\] \(box 'C1'\): duplicate name, also obstacles\[0\]"),
    # The left start faces +x; a goal behind it would end the run at once.
    (lambda r: r["goals"].update(left=0.05),
     r"goals\['left'\]: goal line x = 0.05 is not ahead of its start \(x = 0.1"),
    (lambda r: r["starts"]["right"].update(heading=0.0),
     r"goals\['right'\]: goal line x = 0.14 is not ahead of its start"),
    (lambda r: (r["starts"].pop("left"), r["goals"].pop("left")),
     r"starts: missing 'left' \(the trials run from left, right\)"),
    (lambda r: r.update(safe_starts={"s": {"x": 2.0, "y": 2.0, "heading": 0.0}}),
     r"safe_starts\['s'\]: the robot .* is outside the arena, beyond the top wall"),
    (lambda r: r.update(safe_starts={"s": {"x": 0.88, "y": 0.36, "heading": 0.0}}),
     r"safe_starts\['s'\]: the robot .* inside or touches obstacle cylinder 'C2'"),
    (lambda r: r.update(safe_starts={"s": {"x": 0.5, "y": math.nan, "heading": 0.0}}),
     r"safe_starts\['s'\].y: expected a finite number, got nan"),
    (lambda r: r.update(safe_starts={"s": {"x": 0.5, "y": 0.4}}),
     r"safe_starts\['s'\]: missing key 'heading'"),
])
def test_bad_scenarios_are_refused_naming_the_item(tmp_path, edit, message):
    with pytest.raises(ScenarioError, match=message):
        load_modified(tmp_path, edit)


def add_obstacles(*items):
    return lambda raw: raw["obstacles"].extend(items)


def box(name, center, size, angle=0.0):
    return {"name": name, "shape": "box", "center": list(center), "size": list(size),
            "angle": angle, "height": 0.1}


# Three walls around the cramped arena's left start (0.10, 0.40), open only to the left wall.
POCKET = [box("U_top", (0.095, 0.48), (0.19, 0.02)), box("U_bottom", (0.095, 0.32), (0.19, 0.02)),
          box("U_side", (0.20, 0.40), (0.02, 0.18))]


@pytest.mark.parametrize(("edit", "message"), [
    (add_obstacles({"name": "C9", "shape": "cylinder", "center": [0.34, 0.50], "radius": 0.04,
                    "height": 0.1}),
     r"obstacles\[6\] \(cylinder 'C9'\): overlaps obstacles\[0\] \(cylinder 'C1'\) by "
     r"0.0100 m"),
    (add_obstacles({"name": "C9", "shape": "cylinder", "center": [0.62, 0.51], "radius": 0.04,
                    "height": 0.1}),
     r"obstacles\[6\] \(cylinder 'C9'\): overlaps obstacles\[1\] \(box 'B1'\) by 0.0100 m"),
    # Rotated boxes whose bounding boxes overlap everywhere they are tested: the corners meet.
    (add_obstacles(box("B9", (0.62, 0.48), (0.10, 0.10), angle=math.pi / 4)),
     r"obstacles\[6\] \(box 'B9'\): overlaps obstacles\[1\] \(box 'B1'\) by 0.0107 m"),
])
def test_overlapping_obstacles_are_refused_naming_both(tmp_path, edit, message):
    """Guards the overlap check (each pair of shapes): overlapping obstacles were accepted."""
    with pytest.raises(ScenarioError, match=message):
        load_modified(tmp_path, edit)


def test_obstacles_that_only_touch_are_accepted(tmp_path):
    """Guards the overlap check against refusing flush boxes and tangent cylinders."""
    scenario = load_modified(tmp_path, add_obstacles(
        box("B9", (0.62, 0.49), (0.10, 0.10)),   # flush below B1 (y from 0.54)
        {"name": "C9", "shape": "cylinder", "center": [0.34, 0.53], "radius": 0.06,
         "height": 0.1}))   # tangent to C1 (centre 0.11 away, radii 0.05 + 0.06)
    assert len(scenario.obstacles) == 8


def test_boxes_apart_only_along_the_rotated_ones_axis_are_accepted(tmp_path):
    """Guards the separating-axis test's use of both boxes' edges: a square turned by 45
    degrees off B1's lower left corner overlaps B1 in x and in y, and is clear of it by 15 mm
    along the diagonal (its own edge's normal)."""
    scenario = load_modified(tmp_path, add_obstacles(
        box("B8", (0.538, 0.508), (0.06, 0.06), angle=math.pi / 4)))
    assert len(scenario.obstacles) == 7


def test_a_start_enclosed_by_obstacles_is_refused_naming_them(tmp_path):
    """Guards the reachability check: a start walled in by obstacles (its pose free, but no
    way out) was accepted; the message names the start and the obstacles around it."""
    with pytest.raises(ScenarioError, match=(
            r"starts\['left'\]: the robot \(radius 0.0275 m\) at \(0.1, 0.4\) cannot reach its "
            r"goal line x = 1.06: obstacles\[6\] \(box 'U_top'\), obstacles\[7\] \(box "
            r"'U_bottom'\), obstacles\[8\] \(box 'U_side'\), the left wall enclose its free "
            r"region of 0.01\d+ m² \(the arena's largest is 0.6\d+ m²\)")):
        load_modified(tmp_path, add_obstacles(*POCKET))


def test_a_safe_start_enclosed_by_obstacles_is_refused(tmp_path):
    """Guards the enclosure of starts without a goal line: a safe start in a pocket."""
    def edit(raw):
        raw["obstacles"].extend(box(f"P{k}", (0.50 + dx, 0.40 + dy), size)
                                for k, (dx, dy, size) in enumerate(
                                    [(0, 0.06, (0.14, 0.02)), (0, -0.06, (0.14, 0.02)),
                                     (0.06, 0, (0.02, 0.10)), (-0.06, 0, (0.02, 0.10))]))
        raw["safe_starts"] = {"boxed_in": {"x": 0.50, "y": 0.40, "heading": 0.0}}
    with pytest.raises(ScenarioError, match=r"safe_starts\['boxed_in'\]: the robot .* is "
                       r"enclosed by obstacles: obstacles\[6\] \(box 'P0'\), .*obstacles\[9\] "
                       r"\(box 'P3'\) enclose its free region"):
        load_modified(tmp_path, edit)


def test_a_start_whose_goal_is_cut_off_is_refused(tmp_path):
    """Guards the goal half of the reachability check: a wall of boxes across the arena
    between the left start and its goal line, the start's region still the larger one."""
    wall = [box(f"W{k}", (0.75, 0.05 + 0.1 * k), (0.02, 0.10)) for k in range(8)]
    with pytest.raises(ScenarioError, match=r"starts\['left'\]: .* cannot reach its goal line "
                       r"x = 1.06: obstacles\[0\] \(cylinder 'C1'\), .*obstacles\[6\] \(box "
                       r"'W0'\)"):
        load_modified(tmp_path, add_obstacles(*wall))


def test_a_narrow_passage_the_disc_fits_through_is_not_taken_for_a_wall(tmp_path):
    """Guards the grid's tolerance: a passage 1 mm wider than the robot stays open."""
    gap = 2 * 0.0275 + 0.001
    half = (0.8 - gap) / 2
    wall = [box("W_low", (0.75, half / 2), (0.02, half)),
            box("W_high", (0.75, 0.8 - half / 2), (0.02, half))]
    assert len(load_modified(tmp_path, add_obstacles(*wall)).obstacles) == 8


def test_safe_starts_are_optional_and_kept(tmp_path):
    scenario = load_modified(tmp_path, lambda r: r.update(
        safe_starts={"centre": {"x": 0.5, "y": 0.4, "heading": 1.0}}))
    assert scenario.safe_starts == {"centre": (0.5, 0.4, 1.0)}
    raw = raw_cramped()
    del raw["safe_starts"]
    assert scenario_from_dict(raw).safe_starts == {}


def test_hand_built_scenarios_are_checked_for_finite_numbers_too():
    ghost = Obstacle("G", "cylinder", (math.nan, 0.4), 0.1, radius=0.05)
    with pytest.raises(ScenarioError, match=r"obstacles\[0\] \(cylinder 'G'\): every number"):
        Scenario(1.2, 0.8, 0.08, (ghost,), {}, {})
    with pytest.raises(ScenarioError, match=r"starts\['a'\]: x, y and heading must be finite"):
        Scenario(1.2, 0.8, 0.08, (), {"a": (0.5, 0.4, math.inf)}, {"a": 1.0})


def test_error_names_the_file(tmp_path):
    path = tmp_path / "broken.yaml"
    path.write_text("arena: [1, 2]\n")
    with pytest.raises(ScenarioError, match=r"broken.yaml: scenario: missing key"):
        load_scenario(path)
    with pytest.raises(ScenarioError, match="cannot read"):
        load_scenario(tmp_path / "absent.yaml")


def test_from_dict_matches_file():
    assert scenario_from_dict(raw_cramped(), default_name="cramped") == load_scenario(CRAMPED)


def test_safe_starts_are_clear_for_twenty_straight_steps():
    """The "safe situations" of every packaged scenario: a straight run from each safe start
    does not collide for 20 steps of the Khepera (2.1 cm, radius 2.75 cm)."""
    from mcng.experiment.approach import straight_run

    for sc in (load_scenario(default_scenario_path()), load_scenario(CRAMPED)):
        assert len(sc.safe_starts) >= 3 and not set(sc.safe_starts) & set(sc.starts)
        for name, pose in sc.safe_starts.items():
            run = straight_run(sc, pose, 0.021, 0.0275, 20)
            assert run.steps is None, f"{sc.name} {name}: hits {run.hit} after {run.steps} steps"


def test_nearest_point_of_a_box_and_a_cylinder():
    box = Obstacle("B", "box", (0.0, 0.0), 0.1, size=(0.2, 0.1))
    distance, point = box.nearest_point(0.3, 0.0)
    assert distance == pytest.approx(0.2) and point == pytest.approx((0.1, 0.0))
    cylinder = Obstacle("C", "cylinder", (1.0, 1.0), 0.1, radius=0.1)
    distance, point = cylinder.nearest_point(1.0, 1.5)
    assert distance == pytest.approx(0.4) and point == pytest.approx((1.0, 1.1))


def _numpy_box_nearest(box: Obstacle, x: float, y: float) -> tuple[float, tuple[float, float]]:
    """A box's nearest point as NumPy computes it on the polygon's arrays (the code before the
    edges were kept per obstacle as floats)."""
    corners = box.polygon()
    edges = np.roll(corners, -1, axis=0) - corners
    best = None
    for a, e in zip(corners, edges, strict=True):
        t = float(np.clip(((x - a[0]) * e[0] + (y - a[1]) * e[1]) / float(e @ e), 0.0, 1.0))
        qx, qy = float(a[0] + t * e[0]), float(a[1] + t * e[1])
        candidate = (math.hypot(x - qx, y - qy), (qx, qy))
        best = candidate if best is None or candidate[0] < best[0] else best
    cross = edges[:, 0] * (y - corners[:, 1]) - edges[:, 1] * (x - corners[:, 0])
    return (-best[0] if np.all(cross > 0) else best[0]), best[1]


@pytest.mark.parametrize("path", sorted(SCENARIOS.glob("*.yaml")), ids=lambda p: p.stem)
def test_a_box_s_nearest_point_is_numpy_s_bit_for_bit(path):
    """Random points of the arena and points on, just inside and just outside every edge."""
    boxes = [ob for ob in load_scenario(path).obstacles if ob.shape == "box"]
    assert boxes
    rng = np.random.default_rng(5)
    for box in boxes:
        xmin, ymin, xmax, ymax = box.bounds()
        points = list(rng.uniform((xmin - 0.1, ymin - 0.1), (xmax + 0.1, ymax + 0.1), (500, 2)))
        corners = box.polygon()
        for k in range(4):
            for t in np.linspace(0.0, 1.0, 21):
                p = corners[k] + t * (corners[(k + 1) % 4] - corners[k])
                points += [p, p + 1e-12, p - 1e-12]
        for x, y in points:
            assert box.nearest_point(float(x), float(y)) == _numpy_box_nearest(box, float(x),
                                                                                float(y))
