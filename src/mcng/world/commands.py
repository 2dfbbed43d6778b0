"""The paper's three motor commands: their numbers and names, the one vocabulary of actions.

An action is the command's number everywhere (the environment's ``Discrete(3)`` space, the
random walk's ``actions``, the sensorimotor nodes per assembly, a trial's ``command`` column).
How the robot executes a command (turn on the spot, then move) is :mod:`mcng.world.robot`'s; the
sign convention of the turns is in its docstring.
"""

from __future__ import annotations

LEFT, STRAIGHT, RIGHT = 0, 1, 2
COMMANDS = (LEFT, STRAIGHT, RIGHT)
COMMAND_NAMES = ("left", "straight", "right")
N_COMMANDS = len(COMMANDS)
# Commands whose anticipated values differ by less than this are equally good: a planner
# chooses among them by its tie rule (a seeded draw when learned, a fixed order when perfect).
TIE_TOLERANCE = 1e-12
