# The default arena, built from the paper's words (Villmann & Heinze, sections 2 and 5).
#
# - "white background and yellow obstacles must be distinguished": a white floor and room,
#   yellow obstacles. The boundary is a yellow wall too, but low (6 cm, one centimetre above
#   the camera): the blue-yellow map is the only thing the sensory vector sees, so a wall the
#   camera is to notice ("a situation in front of a wall", Figure 2; "the approaching wall on
#   the right", Figure 3) must be yellow; low, it shows as a thin band when far and fills the
#   lower half of the view only when near.
# - Rare critical situations (section 6): a 2.0 m x 1.4 m arena (the Khepera is 5.5 cm across)
#   with seven obstacles, so that free space is the common view. Measured on the default
#   run's random walks (5 seeds x 19 535 steps): 25 % of frames within 5 cm of anything
#   (the old arena, cramped.yaml: 51 %), 55 % more than 10 cm from everything (13 %),
#   10 % of random steps collide (21 %). The arena size and obstacle count were chosen for
#   these fractions (fewer than a third of frames near anything), not for any result.
#
# Figure 3 from the right start, checked by kinematics (tests/unit/test_paper_scene.py): the
# robot starts heading up-left (120 deg) between the cylinders G1 and G2, passes between them
# during the first five steps, then approaches the top wall on its right, 60 deg off its
# heading. Driving straight collides with the wall at step 12. Turning away (left, five turns
# to run parallel to the wall, then straight) from step 7 clears the wall by 6 cm and reaches
# the goal line; starting the turn at step 10 is the last that clears (by 7 mm); starting at
# step 11 collides at step 13, even turning at every step: 12 deg per step is the steering
# restriction. The paper: NG's first avoidance at step 11 and a collision in front of the
# wall, mcNG1's at step 7 and no collision.
#
# From the left start, the cylinder C1 is straight ahead: a straight run collides at step 11.
# Three left turns starting at any step up to 7, ten steps straight, three right turns and
# straight on pass above C1 and reach the goal line; starting the turns at step 8 collides at
# step 12. A net that reacts in time gets through, one that keeps straight does not.
#
# Units: metres and radians. Arena coordinates: origin at the lower-left corner, x to the
# right, y up; headings and box angles counterclockwise, 0 = along +x.
name: paper
description: >
  The paper's world: yellow obstacles on a white floor in an open 2.0 m x 1.4 m arena with a
  low yellow wall, and the Figure 3 scene from the right start. Calibration: the arena's size
  and obstacle count were chosen for the share of near frames on a random walk (fewer than a
  third within 5 cm), not by looking at an entropy or a behaviour; every result is out of
  sample with respect to the world.

arena:
  width: 2.0
  height: 1.4
  wall_height: 0.06

obstacles:
  # Straight ahead of the left start, 30 cm away.
  - {name: C1, shape: cylinder, center: [0.50, 0.50], radius: 0.06, height: 0.10}
  # The pair the right start passes between, 9.75 cm either side of its line at step 3-4.
  - {name: G1, shape: cylinder, center: [1.848, 1.273], radius: 0.04, height: 0.10}
  - {name: G2, shape: cylinder, center: [1.679, 1.175], radius: 0.04, height: 0.10}
  # Scattered in the open, clear of both starts' escape routes.
  - {name: B1, shape: box, center: [1.05, 0.95], size: [0.14, 0.30], angle: 0.0, height: 0.10}
  - {name: C3, shape: cylinder, center: [0.70, 1.05], radius: 0.05, height: 0.10}
  - {name: B2, shape: box, center: [1.40, 0.35], size: [0.20, 0.08], angle: 0.5, height: 0.10}
  - {name: C4, shape: cylinder, center: [0.35, 0.20], radius: 0.05, height: 0.10}

# Named start poses: x, y (m), heading (rad, counterclockwise from +x).
starts:
  left: {x: 0.20, y: 0.50, heading: 0.0}
  right: {x: 1.80, y: 1.16, heading: 2.0943951023931953}   # 120 deg: up and to the left

# Goal line (x, m) of the run from each start: the run ends when the robot crosses it.
goals:
  left: 1.80
  right: 0.20

# Starts in free space and between obstacles ("all systems are able to navigate without
# collisions in safe situations such as between obstacles or free space"). Checked by
# kinematics (tests/unit/test_paper_scene.py): a straight run from each collides only after
# the step given (all beyond 20 steps).
safe_starts:
  open_floor: {x: 1.00, y: 0.35, heading: 3.141592653589793}      # straight: 47 steps
  between_B1_C3: {x: 0.86, y: 0.95, heading: -1.5707963267948966}  # straight: 44 steps
  open_right: {x: 1.55, y: 0.75, heading: 1.5707963267948966}     # straight: 30 steps
