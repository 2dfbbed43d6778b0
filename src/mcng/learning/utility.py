"""The utility of the action in each random-walk frame: how near the walk's next collision is.

The paper's second open problem (its section 6): "A clustering according to the utility of
the action in addition to the input data seems sensible and necessary."  A frame's utility is
what the robot stands to lose there: a frame from which the walk collides within a few steps
is one where the choice of command matters.  With k_t the number of steps from frame t to the
walk's next collision on the same stretch (0 when frame t's command collides; none when the
robot is moved to a fresh pose, or the walk ends, first), the frame's weight is

    u_t = 1 + gain · discount^k_t      (u_t = 1 when no collision follows on the stretch)

the discounted collision the planner would see ahead of it (``discount`` plays the part of
the planner's weight of later steps).  Only what the robot records enters: its commands'
collisions and the poses that say where a stretch was broken off, no geometry.  The gas
normalises the weights to mean 1 (:func:`mcng.learning.gas.normalised_weights`), so with
``gain = 0`` the utility net is the plain NG.
"""

from __future__ import annotations

from collections.abc import Mapping

import numpy as np


def steps_to_collision(collisions: np.ndarray, continues: np.ndarray) -> np.ndarray:
    """Per frame the steps to the next colliding command on its stretch (-1: none follows).

    ``collisions[t]``: frame t's command collided; ``continues[t]`` (one shorter): frame t+1
    follows from frame t (no fresh pose in between).
    """
    collisions = np.asarray(collisions, dtype=bool)
    continues = np.asarray(continues, dtype=bool)
    if continues.shape != (max(collisions.size - 1, 0),):
        raise ValueError(f"continues must have one entry fewer than collisions "
                         f"({collisions.size}), got shape {continues.shape}")
    out = np.full(collisions.size, -1, dtype=np.int64)
    ahead = -1
    for t in range(collisions.size - 1, -1, -1):
        if collisions[t]:
            ahead = 0
        elif t + 1 < collisions.size and continues[t] and ahead >= 0:
            ahead += 1
        else:
            ahead = -1
        out[t] = ahead
    return out


def collision_utility(walk: Mapping[str, np.ndarray], gain: float,
                      discount: float) -> np.ndarray:
    """u_t = 1 + gain · discount^k_t of every frame of a random walk (see the module
    docstring); the walk's ``collisions``, ``poses`` and ``next_poses``."""
    if not (gain >= 0 and 0 < discount <= 1):
        raise ValueError(f"gain must be >= 0 and discount in (0, 1], got {gain}, {discount}")
    poses, next_poses = np.asarray(walk["poses"]), np.asarray(walk["next_poses"])
    continues = np.all(poses[1:] == next_poses[:-1], axis=1)
    ahead = steps_to_collision(walk["collisions"], continues)
    nearness = np.where(ahead >= 0, float(discount) ** np.maximum(ahead, 0), 0.0)
    return 1.0 + float(gain) * nearness
