"""Random-command data collection: the paper's random sensorimotor transitions.

The robot starts from a random collision-free pose and executes uniformly random commands.
A collision does not end the walk: the step is undone (see :mod:`mcng.world.robot`), recorded as
a collision, and the walk goes on from where the robot stood, facing the new way.  The walk
records no rewards: its path does not depend on them, and a learner evaluates the recorded
commands and collisions under its own reward (:meth:`mcng.world.reward.RewardConfig.of_steps`),
so that a reward edit need not collect the walk again.

Measured consequence in the default arena: a robot that has run into a wall needs many random
±12° turns before a step no longer hits it, so about 85-90 % of the transitions of a long walk
are collisions (runs of ~50 on average).  ``respawn_after`` bounds such runs by restarting from
a fresh random free pose.
"""

from __future__ import annotations

from collections.abc import Mapping
from pathlib import Path
from typing import Any

import numpy as np

from mcng.common.progress import ProgressLike
from mcng.world.commands import N_COMMANDS
from mcng.world.env import KheperaEnv
from mcng.world.scenario import Scenario

_PROGRESS_EVERY = 1000


def collect_random_walk(
    n_transitions: int,
    seed: int,
    scenario: Scenario | str | Path | None = None,
    robot: Mapping[str, Any] | None = None,
    camera: Mapping[str, Any] | None = None,
    progress: ProgressLike | None = None,
    *,
    respawn_after: int | None = None,
) -> dict[str, np.ndarray]:
    """``n_transitions`` random transitions; arrays indexed by step ``t``.

    With ``respawn_after=k`` the robot is moved to a fresh random free pose after ``k``
    consecutive collisions (an experimenter lifting it off a wall).  The default, None, never
    moves it: a uniformly random heading walk then spends most steps against walls, because
    turning away from one takes many random ±12° turns (see the module docstring).

    Keys: ``observations`` (T, n_fields) float32 and ``next_observations`` (the one after the
    command), ``actions`` (T,) int8, ``collisions`` (T,) bool,
    ``poses`` and ``next_poses`` (T, 3) float64.  The same seed gives the same arrays.
    """
    n = int(n_transitions)
    if n < 0:
        raise ValueError(f"n_transitions must be >= 0, got {n_transitions}")
    if respawn_after is not None and respawn_after < 1:
        raise ValueError(f"respawn_after must be None or >= 1, got {respawn_after}")
    env = KheperaEnv(scenario, robot, camera, terminate_on_collision=False)
    # Commands and the environment (pose, pixel noise) get independent streams of one seed.
    env_seq, action_seq = np.random.SeedSequence(seed).spawn(2)
    actions = np.random.default_rng(action_seq).integers(0, N_COMMANDS, size=n).astype(np.int8)
    obs, info = env.reset(seed=int(env_seq.generate_state(1)[0]))
    n_fields = env.observation_space.shape[0]
    out = {
        "observations": np.empty((n, n_fields), dtype=np.float32),
        "next_observations": np.empty((n, n_fields), dtype=np.float32),
        "actions": actions,
        "collisions": np.empty(n, dtype=bool),
        "poses": np.empty((n, 3), dtype=np.float64),
        "next_poses": np.empty((n, 3), dtype=np.float64),
    }
    streak = 0
    for t in range(n):
        out["observations"][t] = obs
        out["poses"][t] = info["pose"]
        obs, _, terminated, _, info = env.step(int(actions[t]))
        out["next_observations"][t] = obs
        out["next_poses"][t] = info["pose"]
        out["collisions"][t] = info["collision"]
        streak = streak + 1 if info["collision"] else 0
        # Without a goal `terminated` cannot be set; the check keeps the walk from stalling.
        if terminated or (respawn_after is not None and streak >= respawn_after):
            obs, info = env.reset()
            streak = 0
        if progress is not None and (t + 1) % _PROGRESS_EVERY == 0:
            progress.update(t + 1)
    if progress is not None:
        progress.update(n)
        progress.close()
    return out
