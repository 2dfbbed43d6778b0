"""Hand-built sensorimotor architectures shared by the unit tests."""

from __future__ import annotations

from mcng.learning.sensorimotor import SensorimotorArchitecture
from mcng.world.commands import LEFT, RIGHT, STRAIGHT


def trap_architecture() -> SensorimotorArchitecture:
    """Straight from 0 earns 1.0 but enters 1, where every command collides (into 3, terminal);
    left earns 0.5 and enters 2, free space where straight keeps earning 1.0.

    State 3 is learned too (every command stays there and earns 0.5): only the terminal flag
    stops a sequence from cumulating it after the collision, which
    ``test_terminal_flag_stops_cumulation_after_a_collision`` relies on.  With the flag it is
    never reached by planning, so trials over situations 0–2 do not see it.
    """
    arch = SensorimotorArchitecture(4, discount=0.9, random_state=0)
    arch.learn(0, STRAIGHT, 1, 1.0)
    arch.learn(0, LEFT, 2, 0.5)
    arch.learn(0, RIGHT, 2, 0.4)
    for a in (LEFT, STRAIGHT, RIGHT):
        arch.learn(1, a, 3, -1.0, terminal=True)
        arch.learn(2, a, 2, 1.0 if a == STRAIGHT else 0.5)
        arch.learn(3, a, 3, 0.5)
    return arch
