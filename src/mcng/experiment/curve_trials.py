"""The learning curve's trials: every net of one seed tried at each checkpoint of its life.

The paper's complaint about the closed-set nets is about time: behaviour "may be generated
only after a great number of learning steps".  The measure is the collision rate against the
environment steps the robot has lived before its map and weights are frozen for the trials.

* A **closed-set net** at ``n`` steps lived has seen the first ``n`` steps of its seed's random
  walk, as long as ``n`` is within the walk: its gas is trained on those frames alone (the
  net's own settings and random stream, and the full walk's d_GP, which favours the closed
  set), and its weights learn those transitions.  Past the walk's end its map is the trained
  gas and its weights have learned the whole walk and the first ``n - T`` online steps, which
  are replayed from the net's own record (:func:`mcng.learning.sensorimotor.replay_online`).
  At the whole life it is the default run's net.
* An **acting net** at ``n`` steps lived is its copy at ``n``
  (:class:`mcng.learning.acting.Snapshot`).

Each is tried from the left and the right nominal and jittered starts, with the trials stage's
starts, noise seeds and tie-breaking streams, so the whole life's point is the trials
stage's result for those starts.
"""

from __future__ import annotations

import math
from collections.abc import Mapping, Sequence
from dataclasses import dataclass
from typing import Any

import numpy as np

from mcng.common.seeding import stream_int
from mcng.experiment.trials import chosen_trial_columns, reactive_chooser, trial_endings
from mcng.learning.entropy import winner_entropy
from mcng.learning.gas import NeuralGas
from mcng.learning.kinds import has_gas
from mcng.learning.nets import build_gas, build_situation_map, fit_inputs, needs_dimension
from mcng.learning.sensorimotor import (
    GasMap,
    SensorimotorArchitecture,
    SituationMap,
    learn_random_walk,
    replay_online,
)


@dataclass(frozen=True)
class LifeState:
    """A net's map and weights at ``steps`` steps lived, and the collisions on the way."""

    steps: int
    situation_map: SituationMap
    architecture: dict[str, np.ndarray]
    lived_collisions: int


def walk_prefix(walk: Mapping[str, np.ndarray], steps: int) -> dict[str, np.ndarray]:
    """The random walk's first ``steps`` transitions (every array cut alike)."""
    return {key: np.asarray(values)[:steps] for key, values in walk.items()}


def closed_set_state(
    net: str,
    settings: Mapping[str, Any],
    steps: int,
    walk: Mapping[str, np.ndarray],
    trained: np.ndarray | None,
    online: Mapping[str, np.ndarray],
    seed: int,
    d_gp: float | None,
    world: Mapping[str, Any],
    discount: float,
    scenario: Any,
) -> LifeState:
    """A closed-set net of ``seed`` at ``steps`` steps lived (the module docstring).

    ``trained`` is its gas's prototypes on the whole walk (None for a perfect map), ``online``
    its record of online steps, ``world`` the stage's ``robot``, ``camera`` and ``reward``.
    """
    from mcng.world.reward import RewardConfig  # here: the workflow imports this module

    length = len(walk["actions"])
    if not 0 < steps <= length + len(online["command"]):
        raise ValueError(f"{net}: {steps} steps lived; its life is 1 … "
                         f"{length + len(online['command'])}")
    seen = walk_prefix(walk, min(steps, length))
    if has_gas(settings) and steps < length:
        # The net's own random stream: the one the gas stage draws for its size.
        gas = build_gas(settings, d_gp if needs_dimension(settings) else None,
                        stream_int(seed, "gas", f"{settings['n_units']} units"))
        gas.fit(seen["observations"], **fit_inputs(settings, seen))
        situation_map: SituationMap = GasMap(gas)
    else:
        situation_map = build_situation_map(settings, trained, scenario, world["robot"])
    reward = RewardConfig.from_dict(world["reward"])
    architecture = SensorimotorArchitecture(situation_map.n_situations, discount=discount,
                                            random_state=stream_int(seed, "sensorimotor", net))
    learn_random_walk(architecture, seen, situation_map, reward)
    replayed = max(steps - length, 0)
    if replayed:
        replay_online(architecture, walk_prefix(online, replayed), reward)
    collisions = int(np.sum(seen["collisions"])) + int(np.sum(online["collision"][:replayed]))
    return LifeState(steps, situation_map, architecture.to_arrays(), collisions)


def acting_state(prototypes: np.ndarray, architecture: Mapping[str, np.ndarray], steps: int,
                 online: Mapping[str, np.ndarray]) -> LifeState:
    """An acting net at ``steps`` steps lived, from its copy then and its online record."""
    return LifeState(steps, GasMap(NeuralGas.from_prototypes(prototypes)), dict(architecture),
                     int(np.sum(online["collision"][:steps])))


def map_entropy(situation_map: SituationMap, walk: Mapping[str, np.ndarray]) -> float:
    """The winner entropy (nats) of a gas's map on the walk's views; NaN for a map that is no
    gas (its cells are not a quantisation of the views)."""
    if not isinstance(situation_map, GasMap):
        return math.nan
    return float(winner_entropy(situation_map.situations(walk["observations"], walk["poses"]),
                                situation_map.n_situations, "labels"))


def tried(
    env: Any,
    state: LifeState,
    net: str,
    seed: int,
    starts: Mapping[str, np.ndarray],
    max_steps: int,
    depth: int,
) -> dict[str, tuple[int, int]]:
    """Per side of ``starts``: (trials, collided) of the state's net, tried as the trials stage
    tries it (the same noise seeds and tie-breaking stream)."""
    architecture = SensorimotorArchitecture.from_arrays(
        state.architecture, random_state=stream_int(seed, "choices", net))
    columns = chosen_trial_columns(env, reactive_chooser(architecture, depth),
                                   state.situation_map.classify, starts, max_steps,
                                   seed=stream_int(seed, "trials"))
    collided, _ = trial_endings(columns)
    sides = np.repeat(list(starts), [len(poses) for poses in starts.values()])
    return {side: (int(np.sum(sides == side)), int(np.sum(collided[sides == side])))
            for side in starts}


def curve_rows(
    env: Any,
    states: Sequence[LifeState],
    net: str,
    learning: str,
    seed: int,
    walk: Mapping[str, np.ndarray],
    starts: Mapping[str, np.ndarray],
    max_steps: int,
    depth: int,
) -> list[dict[str, Any]]:
    """The curve's rows (:data:`~mcng.experiment.curve_rows.PER_SEED_COLUMNS`) of one net: per
    state and side, its trials' collisions, its map's entropy and the collisions it lived
    through."""
    rows = []
    for state in states:
        entropy = map_entropy(state.situation_map, walk)
        for side, (trials, collisions) in tried(env, state, net, seed, starts, max_steps,
                                                depth).items():
            rows.append({"seed": seed, "net": net, "learning": learning, "steps": state.steps,
                         "side": side, "trials": trials, "collisions": collisions,
                         "entropy": entropy, "lived_collisions": state.lived_collisions})
    return rows
