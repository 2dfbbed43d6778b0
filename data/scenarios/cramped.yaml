# The first arena of the replication, kept for comparison (config/cramped.yaml selects it;
# the default is paper.yaml): a white floor with yellow walls and yellow obstacles, modelled
# on the paper's scenario (its Figures 2 and 3): a robot starting at either end meets an
# obstacle straight ahead, a passage between two boxes in the middle, and walls on all sides.
#
# Units: metres and radians. Arena coordinates: origin at the lower-left corner, x to the
# right, y up; headings and box angles counterclockwise, 0 = along +x.
name: cramped
description: >
  The first arena of the replication: 1.2 m x 0.8 m with yellow walls 8 cm high and six
  obstacles, small and crowded, so that near-obstacle views are the bulk of a random walk.
  Kept to show what the world does to every result; no parameter of it was tuned to a result.

arena:
  width: 1.2
  height: 0.8
  wall_height: 0.08          # the walls are yellow too

obstacles:
  # Straight ahead of the left start, 24 cm away: the first avoidance.
  - {name: C1, shape: cylinder, center: [0.34, 0.42], radius: 0.05, height: 0.10}
  # Two boxes leaving a 30 cm passage in the middle ("between two obstacles").
  - {name: B1, shape: box, center: [0.62, 0.67], size: [0.10, 0.26], angle: 0.0, height: 0.10}
  - {name: B2, shape: box, center: [0.62, 0.12], size: [0.10, 0.24], angle: 0.0, height: 0.10}
  # Slightly off the line of the right start: the robot grazes it unless it turns.
  - {name: C2, shape: cylinder, center: [0.88, 0.36], radius: 0.045, height: 0.12}
  # Tilted boxes near the corners, so that turning away leads towards a wall or a box.
  - {name: B3, shape: box, center: [0.28, 0.13], size: [0.14, 0.06], angle: 0.4, height: 0.08}
  - {name: B4, shape: box, center: [0.96, 0.67], size: [0.12, 0.08], angle: -0.3, height: 0.09}

# Named start poses: x, y (m), heading (rad, counterclockwise from +x).
starts:
  left: {x: 0.10, y: 0.40, heading: 0.0}
  right: {x: 1.10, y: 0.42, heading: 3.141592653589793}

# Goal line (x, m) of the run from each start: the run ends when the robot crosses it.
goals:
  left: 1.06
  right: 0.14

# Starts in free space and between obstacles, for the claim that every net navigates safe
# situations without collisions. Checked by kinematics (tests/unit/test_paper_scene.py): a
# straight run from each collides only after the step given (all beyond 20 steps).
safe_starts:
  passage_up: {x: 0.50, y: 0.40, heading: 0.35}                  # straight: 35 steps
  passage_down: {x: 0.50, y: 0.40, heading: -0.35}               # straight: 35 steps
  open_left: {x: 0.15, y: 0.28, heading: 1.5707963267948966}     # straight: 24 steps
  open_right: {x: 1.10, y: 0.20, heading: 1.5707963267948966}    # straight: 28 steps
