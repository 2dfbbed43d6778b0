# The arena of the replication: a white floor with yellow walls and yellow obstacles, modelled
# on the paper's scenario (its Figures 2 and 3): a robot starting at either end meets an
# obstacle straight ahead, a passage between two boxes in the middle, and walls on all sides.
#
# Units: metres and radians. Arena coordinates: origin at the lower-left corner, x to the
# right, y up; headings and box angles counterclockwise, 0 = along +x.
name: obstacles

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
