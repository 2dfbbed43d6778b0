"""The paper's evaluation signal: what a step earns (the ``reward:`` section of the config)."""

from __future__ import annotations

from dataclasses import dataclass
from typing import ClassVar

import numpy as np
import numpy.typing as npt

from mcng.world.commands import STRAIGHT
from mcng.world.config_sections import ConfigSection, coerce_numbers


@dataclass(frozen=True)
class RewardConfig(ConfigSection):
    """The ``reward:`` section of the config: the evaluation signal per step."""

    SECTION: ClassVar[str] = "reward"

    straight: float = 1.0
    turn: float = 0.5
    collision: float = -1.0

    def __post_init__(self) -> None:
        coerce_numbers(self, self.SECTION)

    def __call__(self, action: int, collision: bool) -> float:
        """The reward of one step: ``collision`` for a step that hit something, else
        ``straight`` or ``turn`` by the command."""
        if collision:
            return self.collision
        return self.straight if action == STRAIGHT else self.turn

    def of_steps(self, actions: np.ndarray, collisions: np.ndarray,
                 dtype: npt.DTypeLike = np.float32) -> np.ndarray:
        """The rewards of a sequence of steps: the same values as calling this config once per
        step, as ``dtype`` (float32 by default, as the random walk records them; float64 for the
        online steps, which record the env's Python floats)."""
        actions, collisions = np.asarray(actions), np.asarray(collisions, dtype=bool)
        moved = np.where(actions == STRAIGHT, self.straight, self.turn)
        return np.where(collisions, self.collision, moved).astype(dtype)
