# The first arena with three boxes walling in its left start: tests/bad_configs.py.
name: enclosed_left_start
arena:
  width: 1.2
  height: 0.8
  wall_height: 0.08
obstacles:
- name: C1
  shape: cylinder
  center:
  - 0.34
  - 0.42
  radius: 0.05
  height: 0.1
- name: B1
  shape: box
  center:
  - 0.62
  - 0.67
  size:
  - 0.1
  - 0.26
  angle: 0.0
  height: 0.1
- name: B2
  shape: box
  center:
  - 0.62
  - 0.12
  size:
  - 0.1
  - 0.24
  angle: 0.0
  height: 0.1
- name: C2
  shape: cylinder
  center:
  - 0.88
  - 0.36
  radius: 0.045
  height: 0.12
- name: B3
  shape: box
  center:
  - 0.28
  - 0.13
  size:
  - 0.14
  - 0.06
  angle: 0.4
  height: 0.08
- name: B4
  shape: box
  center:
  - 0.96
  - 0.67
  size:
  - 0.12
  - 0.08
  angle: -0.3
  height: 0.09
- name: U_top
  shape: box
  center:
  - 0.095
  - 0.48
  size:
  - 0.19
  - 0.02
  angle: 0.0
  height: 0.1
- name: U_bottom
  shape: box
  center:
  - 0.095
  - 0.32
  size:
  - 0.19
  - 0.02
  angle: 0.0
  height: 0.1
- name: U_side
  shape: box
  center:
  - 0.2
  - 0.4
  size:
  - 0.02
  - 0.18
  angle: 0.0
  height: 0.1
starts:
  left:
    x: 0.1
    y: 0.4
    heading: 0.0
  right:
    x: 1.1
    y: 0.42
    heading: 3.141592653589793
goals:
  left: 1.06
  right: 0.14
safe_starts:
  passage_up:
    x: 0.5
    y: 0.4
    heading: 0.35
  passage_down:
    x: 0.5
    y: 0.4
    heading: -0.35
  open_left:
    x: 0.15
    y: 0.28
    heading: 1.5707963267948966
  open_right:
    x: 1.1
    y: 0.2
    heading: 1.5707963267948966
