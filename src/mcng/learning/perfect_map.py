"""The perfect map: the situation read from the true geometry at the robot's true pose.

A control for the sensorimotor architecture (:mod:`mcng.learning.sensorimotor`): it takes the
place of a gas's winner, learns through the same rules and plans with the same anticipation,
but its situations are faithful by construction, so what the planner does with it is what the
planner can do when the map is not the limit.

The rule.  For each of a few directions relative to the heading, ``turns[k] * robot.turn_deg``
(counterclockwise, as the heading; +1 is where the ``left`` command moves, -1 ``right``), the
free run along it is measured in the planner's steps: how many of the bin edges
``edges_steps`` (in units of ``robot.step_length``) a straight run of the robot's disc along
that direction clears.  The run is the simulator's own collision test
(:meth:`mcng.world.robot.Robot.path_blocked`: the disc swept along the segment), so no second
geometry is involved.  Each direction's count is a bin ``0 .. len(edges_steps)``; the cell is
the bins read as the digits of a number in base ``len(edges_steps) + 1``, the first direction
the least significant: ``cell = sum_k bin_k * B**k``.

Why it is faithful.  A command turns on the spot (which cannot collide) and then moves one step
straight along the new heading, so with an edge at 1 step and the directions +1, 0 and -1 turn
among ``turns``, the cell decides for every command whether its next step collides: exactly
the simulator's answer.  An edge at the planner's depth D and directions as far as the heading
can turn within the horizon say, further, along which headings a straight run stays clear for
the whole horizon.  Everything else a gas's winner would carry (brightness, noise, the look of
far obstacles) is left out; what is left is a deterministic function of the pose.
"""

from __future__ import annotations

import itertools
import math
from collections.abc import Mapping, Sequence
from typing import Any

import numpy as np

from mcng.world.robot import Robot
from mcng.world.scenario import Scenario


class PerfectMap:
    """Cells of the true free runs along ``turns`` (see the module docstring).

    Parameters
    ----------
    scenario:
        The arena whose geometry is read.
    robot:
        The robot section (``body_diameter``, ``turn_deg``, ``step_length``, ...).
    turns:
        Directions relative to the heading, in turns of ``robot.turn_deg`` (counterclockwise).
    edges_steps:
        Increasing bin edges of a free run, in steps of ``robot.step_length``.
    """

    def __init__(self, scenario: Scenario, robot: Mapping[str, Any] | None,
                 turns: Sequence[int], edges_steps: Sequence[float]) -> None:
        edges = [float(edge) for edge in edges_steps]
        if not turns or len(set(turns)) != len(turns):
            raise ValueError(f"turns must be distinct and at least one, got {list(turns)}")
        if not edges or edges[0] <= 0 or any(b <= a for a, b in itertools.pairwise(edges)):
            raise ValueError(f"edges_steps must be positive and increase, got {edges}")
        self._robot = Robot(scenario, robot)
        config = self._robot.config
        self.turns = tuple(int(turn) for turn in turns)
        self.edges_steps = tuple(edges)
        self._directions = tuple(math.radians(config.turn_deg) * turn for turn in self.turns)
        self._lengths = tuple(config.step_length * edge for edge in edges)
        self.n_bins = len(edges) + 1
        self.n_situations = self.n_bins ** len(self.turns)

    def bins(self, pose: Sequence[float] | np.ndarray) -> np.ndarray:
        """Per direction, how many bin edges a straight run from ``pose`` along it clears."""
        x, y, heading = (float(value) for value in pose)
        counts = np.zeros(len(self.turns), dtype=np.int64)
        for k, direction in enumerate(self._directions):
            cos, sin = math.cos(heading + direction), math.sin(heading + direction)
            for length in self._lengths:
                # Runs are nested: one that is blocked within an edge is blocked beyond it.
                if self._robot.path_blocked((x, y), (x + length * cos, y + length * sin)):
                    break
                counts[k] += 1
        return counts

    def cell(self, pose: Sequence[float] | np.ndarray) -> int:
        """The cell of ``pose``: its :meth:`bins` as digits in base ``n_bins``."""
        return int(np.dot(self.bins(pose), self.n_bins ** np.arange(len(self.turns))))

    def cell_bins(self, cells: np.ndarray | int) -> np.ndarray:
        """The bins of each cell (the inverse of :meth:`cell`), shape (..., len(turns))."""
        cells = np.asarray(cells, dtype=np.int64)
        return (cells[..., None] // self.n_bins ** np.arange(len(self.turns))) % self.n_bins

    # The situation-map interface (mcng.learning.sensorimotor.SituationMap): the observation
    # is not read.

    def classify(self, observation: np.ndarray, pose: Sequence[float] | np.ndarray) -> int:
        """The situation of a step: the cell of its pose."""
        return self.cell(pose)

    def situations(self, observations: np.ndarray, poses: np.ndarray) -> np.ndarray:
        """The cells of a sequence of poses, shape (T,)."""
        return np.array([self.cell(pose) for pose in np.asarray(poses, dtype=float)],
                        dtype=np.int64).reshape(-1)
