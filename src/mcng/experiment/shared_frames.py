"""Frames shared between trials that take the same commands from the same start.

A trial's frames follow from its start (the reset's seed and options) and its commands alone:
the simulator is deterministic, and all it carries from one step to the next is the robot's
pose, the state of the noise generator and the start's goal line
(:meth:`mcng.world.env.KheperaEnv.state`).  So the trials of several nets, or of one net at several
anticipation depths, from the same start go through the same frames for as long as they choose
the same commands -- at paper scale a fifth of one seed's trial frames across its five nets,
and nine tenths of a depth-1 or depth-3 variant's given the default's (2026-12-18).

:class:`FrameTree` keeps every frame met, as one tree per start whose edges are commands.
:class:`SharedFrames` is a trial environment (:class:`mcng.experiment.trials.TrialEnv`) over a
:class:`~mcng.world.env.KheperaEnv` that answers a reset or a step from the tree where it can, and
otherwise puts the environment in the state of the branch point and simulates the step.  Its
answers are the environment's, bit for bit (``tests/unit/test_shared_frames.py``).  A tree is
saved with its environment's :meth:`~mcng.world.env.KheperaEnv.world_fingerprint` and refused by an
environment of another world; the reward is not part of it (a step's reward is computed from
its command and collision when the step is answered).
"""

from __future__ import annotations

from collections.abc import Mapping
from dataclasses import dataclass, field
from typing import Any

import numpy as np

from mcng.world.env import EnvState, KheperaEnv, step_info
from mcng.world.scenario import Scenario

# A root's key: the reset's seed, its start (None for none) and its pose (None for the start's).
RootKey = tuple[int, str | None, tuple[float, float, float] | None]
_WORD = (1 << 64) - 1


@dataclass
class FrameTree:
    """The frames of command sequences from trial starts: node 0... in the order they were met.

    A node is a reset (``parent`` −1, ``command`` −1) or a step of ``command`` from ``parent``;
    it holds the frame seen there, the pose, how the step ended and the environment's state
    after it.  ``inherited`` nodes came from a tree this one was loaded from.
    """

    fingerprint: str
    parent: list[int] = field(default_factory=list)
    command: list[int] = field(default_factory=list)
    trial: list[int] = field(default_factory=list)  # the node's root, as an index into roots
    observation: list[np.ndarray] = field(default_factory=list)
    collision: list[bool] = field(default_factory=list)
    goal_reached: list[bool] = field(default_factory=list)
    state: list[EnvState] = field(default_factory=list)
    roots: dict[RootKey, int] = field(default_factory=dict)
    children: dict[tuple[int, int], int] = field(default_factory=dict)
    inherited: int = 0

    def __len__(self) -> int:
        return len(self.parent)

    def add(self, parent: int, command: int, trial: int, observation: np.ndarray,
            collision: bool, goal_reached: bool, state: EnvState) -> int:
        """Append a node; return its index."""
        node = len(self.parent)
        self.parent.append(parent)
        self.command.append(command)
        self.trial.append(trial)
        self.observation.append(np.array(observation, dtype=np.float32))
        self.collision.append(bool(collision))
        self.goal_reached.append(bool(goal_reached))
        self.state.append(state)
        if parent >= 0:
            self.children[(parent, command)] = node
        return node

    # --- persistence (mcng.pipeline.intermediates.TRIAL_FRAMES)
    # ---------------------------------------

    def to_arrays(self) -> dict[str, np.ndarray]:
        """The tree as arrays, for :func:`mcng.common.io.save_npz`."""
        keys = sorted(self.roots, key=self.roots.__getitem__)
        return {
            "fingerprint": np.array(self.fingerprint),
            "inherited": np.array(self.inherited, dtype=np.int64),
            "parent": np.array(self.parent, dtype=np.int64),
            "command": np.array(self.command, dtype=np.int64),
            "trial": np.array(self.trial, dtype=np.int64),
            "observation": np.array(self.observation, dtype=np.float32).reshape(
                len(self), -1),
            "collision": np.array(self.collision, dtype=bool),
            "goal_reached": np.array(self.goal_reached, dtype=bool),
            "pose": np.array([s.pose for s in self.state], dtype=np.float64).reshape(-1, 3),
            "generator": np.array([_generator_words(s.generator_state) for s in self.state],
                                  dtype=np.uint64).reshape(-1, 6),
            "root_node": np.array([self.roots[key] for key in keys], dtype=np.int64),
            "root_seed": np.array([key[0] for key in keys], dtype=np.int64),
            "root_start": np.array([key[1] or "" for key in keys], dtype=str),
            "root_pose": np.array([key[2] or (np.nan,) * 3 for key in keys],
                                  dtype=np.float64).reshape(-1, 3),
        }

    @classmethod
    def from_arrays(cls, arrays: Mapping[str, np.ndarray]) -> FrameTree:
        """A tree from :meth:`to_arrays`; every node counts as inherited."""
        tree = cls(str(arrays["fingerprint"]))
        starts = [str(start) or None for start in arrays["root_start"].tolist()]
        for seed, start, pose, node in zip(arrays["root_seed"].tolist(), starts,
                                           arrays["root_pose"].tolist(),
                                           arrays["root_node"].tolist(), strict=True):
            tree.roots[(seed, start, None if np.isnan(pose).any() else tuple(pose))] = node
        if len(tree.roots) != len(starts):
            raise ValueError("trial frames: two roots have the same start")
        for node, (parent, command, trial, pose, words) in enumerate(zip(
                arrays["parent"].tolist(), arrays["command"].tolist(),
                arrays["trial"].tolist(), arrays["pose"].tolist(),
                arrays["generator"].tolist(), strict=True)):
            tree.add(parent, command, trial, arrays["observation"][node],
                     bool(arrays["collision"][node]), bool(arrays["goal_reached"][node]),
                     EnvState(tuple(pose), _generator_state(words), starts[trial]))
        tree.inherited = len(tree)
        return tree


def _generator_words(state: Mapping[str, Any]) -> tuple[int, ...]:
    """A PCG64 state as six 64-bit words (the 128-bit state and increment, the pending half)."""
    if state.get("bit_generator") != "PCG64":
        raise ValueError(f"shared frames need a PCG64 generator, not {state.get('bit_generator')}")
    inner = state["state"]
    return (inner["state"] >> 64, inner["state"] & _WORD, inner["inc"] >> 64,
            inner["inc"] & _WORD, int(state["has_uint32"]), int(state["uinteger"]))


def _generator_state(words: list[int]) -> dict[str, Any]:
    state_high, state_low, inc_high, inc_low, has_uint32, uinteger = (int(w) for w in words)
    return {"bit_generator": "PCG64",
            "state": {"state": state_high << 64 | state_low, "inc": inc_high << 64 | inc_low},
            "has_uint32": has_uint32, "uinteger": uinteger}


class SharedFrames:
    """A trial environment over ``env`` that takes every frame it can from ``tree``.

    Resets must be seeded: only then do a start's frames follow from its commands.  New frames
    are added to the tree, so trials run one after another share what the earlier ones met.
    """

    def __init__(self, env: KheperaEnv, tree: FrameTree | None = None) -> None:
        fingerprint = env.world_fingerprint()
        if tree is None:
            tree = FrameTree(fingerprint)
        elif tree.fingerprint != fingerprint:
            raise ValueError("trial frames of another world (scenario, robot or camera): "
                             f"fingerprint {tree.fingerprint[:12]}…, this one's "
                             f"{fingerprint[:12]}…")
        self.env = env
        self.tree = tree
        self._node = -1  # where the trial is
        self._env_node = -1  # where the environment is (−1: nowhere in the tree)
        self.answered = 0  # resets and steps asked for
        self.simulated = 0  # of them, simulated rather than taken from the tree

    @property
    def scenario(self) -> Scenario:
        return self.env.scenario

    def reset(self, *, seed: int | None = None, options: dict[str, Any] | None = None
              ) -> tuple[np.ndarray, dict[str, Any]]:
        """The environment's ``reset``, from the tree if this start was met before."""
        if seed is None:
            raise ValueError("SharedFrames: a reset needs a seed (else its frames are not "
                             "determined by its commands)")
        options = dict(options or {})
        pose = options.get("pose")
        key = (int(seed), options.get("start"),
               None if pose is None else tuple(float(v) for v in pose))
        node = self.tree.roots.get(key)
        if node is None:
            observation, info = self.env.reset(seed=seed, options=options)
            node = self._add(-1, -1, len(self.tree.roots), observation, info)
            self.tree.roots[key] = node
        self._node = node
        self.answered += 1
        return self._answer(node)

    def step(self, action: int) -> tuple[np.ndarray, float, bool, bool, dict[str, Any]]:
        """The environment's ``step`` from where the trial is, from the tree if met before."""
        if self._node < 0:
            raise RuntimeError("SharedFrames: step before reset")
        action = int(action)
        node = self.tree.children.get((self._node, action))
        if node is None:
            if self._env_node != self._node:
                self.env.restore(self.tree.state[self._node])
            observation, _, _, truncated, info = self.env.step(action)
            if truncated:  # KheperaEnv never truncates; a frame after a truncation is no step
                raise RuntimeError("SharedFrames: the environment truncated a step")
            node = self._add(self._node, action, self.tree.trial[self._node], observation, info)
        self._node = node
        self.answered += 1
        observation, info = self._answer(node)
        reward, terminated = self.env.outcome(action, info["collision"], info["goal_reached"])
        return observation, reward, terminated, False, info

    def _add(self, parent: int, command: int, trial: int, observation: np.ndarray,
             info: Mapping[str, Any]) -> int:
        node = self.tree.add(parent, command, trial, observation, info["collision"],
                             info["goal_reached"], self.env.state())
        self._env_node = node
        self.simulated += 1
        return node

    def _answer(self, node: int) -> tuple[np.ndarray, dict[str, Any]]:
        tree = self.tree
        pose = np.array(tree.state[node].pose, dtype=np.float64)
        return (tree.observation[node].copy(),
                step_info(pose, tree.collision[node], tree.goal_reached[node]))
