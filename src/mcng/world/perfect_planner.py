"""A planner whose model is the simulator itself: the learned planner's recursion, exact.

The learned planner (:mod:`mcng.learning.sensorimotor`) anticipates over the transitions a
net's situations have shown.  This one anticipates over the real :class:`~mcng.world.robot.Robot`
from the true pose, so its model has no error: what it plans is what a perfect map would let
the architecture plan.  It is the same finite-horizon recursion::

    V_0(s)    = 0
    Q_d(s, a) = r(s, a) + gamma * (1 - collided(s, a)) * V_{d-1}(s')
    V_d(s)    = max_a Q_d(s, a)

with ``r`` the run's evaluation signal (:class:`~mcng.world.reward.RewardConfig`), ``s'`` the pose
after the command and ``collided`` whether the command's move hit something (a hypothetical
sequence ends there, as a trial does).  The command is ``argmax_a Q_D(s, a)``.  The look-ahead
is :meth:`Robot.transition <mcng.world.robot.Robot.transition>`, the arithmetic and collision
query of :meth:`Robot.step <mcng.world.robot.Robot.step>` without moving the robot, so a trial's
step from a pose lands exactly where the planner's look-ahead put it.

Ties.  The learned planner takes every command within :data:`TIE_TOLERANCE` of the best and
breaks the tie by a seeded draw.  A fixed model has no seed to draw from, so this planner
takes the same set and the first of it in :data:`PREFERENCE` (straight, then left, then
right): straight first because it is the command the evaluation signal favours, left before
right by the commands' numbering.  The choice is a function of the pose alone.

Branch and bound, and why it is exact.  The tree has ``3^D`` leaves; the search walks it depth
first (straight first) and skips a branch that cannot beat what is already found.  Let ``m =
max(straight, turn, collision)``, ``U_0 = 0`` and ``U_d = m + gamma * max(U_{d-1}, 0)``.  Every
value computed here is built from the rewards by ``x + y`` and ``gamma * x`` (``gamma >= 0``),
and IEEE rounding is monotone: ``a <= b`` gives ``fl(a + c) <= fl(b + c)`` and ``fl(gamma * a)
<= fl(gamma * b)``.  So by induction over the depth, the computed ``V_d`` of every pose is at
most the computed ``U_d``, and ``Q_d(s, a) <= fl(r + gamma * U_{d-1})`` once the move's reward
``r`` is known; no rounding margin is needed.  A node is searched with a threshold ``alpha``
and returns its exact ``V`` when ``V > alpha``, something ``<= alpha`` otherwise.  A command is
skipped when its bound is ``<= max(best so far, alpha)``: it cannot raise the maximum above
that.  A child is searched with a threshold ``alpha_c`` for which ``fl(r + gamma * alpha_c) <=
max(best, alpha)`` (the quotient, stepped down by ``nextafter`` until it holds), so a child
that fails its threshold gives a ``Q`` that cannot count either.  The first command that
reaches the maximum is therefore always searched in full, with exact children, and its ``Q`` is
the very floating-point number the full ``3^D`` enumeration computes (same operations, same
order); skipped commands only ever had values ``<=`` it.  At the root the tie set needs more
than the maximum: a command is searched with the threshold ``nextafter(best - TIE_TOLERANCE,
-inf)``, so a command whose search fails it lies strictly below every tie threshold the final
maximum can give, and the search stops early only once the current choice is within the
tolerance of ``U_D``, which no later command can exceed.  The command chosen is exactly the
unpruned argmax with the tie rule above (``tests/unit/test_perfect_planner.py`` checks it
against the enumeration).
"""

from __future__ import annotations

import math
from collections.abc import Mapping, Sequence
from typing import Any

import numpy as np

from mcng.world.commands import COMMANDS, LEFT, RIGHT, STRAIGHT, TIE_TOLERANCE
from mcng.world.config_sections import config_from_dict
from mcng.world.reward import RewardConfig
from mcng.world.robot import Robot, RobotConfig, wrap_angle
from mcng.world.scenario import Scenario

# The order in which the tied commands are preferred, and in which the search tries them.
PREFERENCE = (STRAIGHT, LEFT, RIGHT)


class PerfectPlanner:
    """Anticipation to ``depth`` steps with the simulator as the model (module docstring).

    Parameters
    ----------
    scenario:
        The arena the robot plans in (its own copy of the physics, queried without moving it:
        planning never moves the robot of an environment).
    robot, reward:
        The ``robot:`` and ``reward:`` sections of the config (or their dataclasses).
    discount:
        ``gamma``, the weight of each later step of a hypothetical sequence, in [0, 1].
    depth:
        ``D``, the number of steps of each hypothetical sequence (at least 1).
    """

    def __init__(
        self,
        scenario: Scenario,
        robot: RobotConfig | Mapping[str, Any] | None = None,
        reward: RewardConfig | Mapping[str, Any] | None = None,
        discount: float = 0.9,
        depth: int = 1,
    ) -> None:
        if isinstance(depth, bool) or not isinstance(depth, int) or depth < 1:
            raise ValueError(f"depth must be a positive integer, got {depth!r}")
        if not 0.0 <= discount <= 1.0:
            raise ValueError(f"discount must lie in [0, 1], got {discount!r}")
        self.robot = Robot(scenario, robot)
        self.reward = config_from_dict(RewardConfig, reward, "reward")
        self.discount = float(discount)
        self.depth = depth
        self._move_reward = {a: self.reward(a, False) for a in COMMANDS}
        best_step = max(self.reward.straight, self.reward.turn, self.reward.collision)
        bounds = [0.0]
        for _ in range(depth):
            bounds.append(best_step + self.discount * max(bounds[-1], 0.0))
        # U_d: no pose's V_d exceeds it (see the module docstring).
        self._bounds = tuple(bounds)


    def select(self, pose: Sequence[float] | np.ndarray) -> int:
        """The command the planner takes at ``pose`` (x, y, heading)."""
        return self._root(pose)[0]

    def action_values(self, pose: Sequence[float] | np.ndarray) -> dict[int, float]:
        """``Q_D(pose, a)`` of the commands the choice had to resolve exactly (the chosen one
        among them); a command missing here was shown unable to be among the tied best."""
        return self._root(pose)[1]

    # ------------------------------------------------------------------ the search

    def _root(self, pose: Sequence[float] | np.ndarray) -> tuple[int, dict[int, float]]:
        start = _as_pose(pose)
        depth = self.depth
        stop_at = self._bounds[depth] - TIE_TOLERANCE
        exact: dict[int, float] = {}
        best = -math.inf
        chosen = PREFERENCE[0]
        for action in PREFERENCE:
            threshold = (-math.inf if best == -math.inf
                         else math.nextafter(best - TIE_TOLERANCE, -math.inf))
            q = self._command_value(start, action, depth, threshold)
            if q is None or q <= threshold:
                continue
            exact[action] = q
            best = max(best, q)
            good_enough = best - TIE_TOLERANCE
            chosen = next(a for a in PREFERENCE if a in exact and exact[a] >= good_enough)
            # No later command can exceed U_D, so the choice, that close to it, stays tied best.
            if exact[chosen] >= stop_at:
                break
        return chosen, exact

    def _command_value(self, pose: tuple[float, float, float], action: int, depth: int,
                       threshold: float) -> float | None:
        """``Q_depth(pose, action)``, exact if it exceeds ``threshold``; otherwise a value
        ``<= threshold``, or None where the bound alone showed it."""
        after, collided = self.robot.transition(pose, action)
        if collided:
            return self.reward.collision
        r = self._move_reward[action]
        if depth == 1 or self.discount == 0.0:
            # V_0 = 0; with gamma = 0 the rest of the sequence never counts.
            return r + self.discount * 0.0
        if r + self.discount * self._bounds[depth - 1] <= threshold:
            return None
        value = self._value(after, depth - 1, self._child_threshold(threshold, r))
        return r + self.discount * value

    def _value(self, pose: tuple[float, float, float], depth: int, alpha: float) -> float:
        """``V_depth(pose)`` if it exceeds ``alpha``, else a value ``<= alpha``."""
        bound = self._bounds[depth]
        best = -math.inf
        for action in PREFERENCE:
            threshold = best if best > alpha else alpha
            if bound <= threshold:
                break
            q = self._command_value(pose, action, depth, threshold)
            if q is not None and q > best:
                best = q
        return best if best > alpha else alpha

    def _child_threshold(self, threshold: float, r: float) -> float:
        """The largest float ``c`` (or one below it) with ``fl(r + gamma * c) <= threshold``:
        a child whose value is at most ``c`` cannot lift its parent's ``Q`` above ``threshold``."""
        if threshold == -math.inf:
            return -math.inf
        c = (threshold - r) / self.discount
        while r + self.discount * c > threshold:
            c = math.nextafter(c, -math.inf)
        return c


def can_avoid_collision(robot: Robot, pose: Sequence[float] | np.ndarray, steps: int) -> bool:
    """Whether some sequence of ``steps`` commands from ``pose`` collides nowhere: from a start
    where none does, every controller collides within ``steps`` steps.  Depth first, straight
    first, stopping at the first free sequence; the robot is not moved."""
    return _free_sequence_exists(robot, _as_pose(pose), steps)


def _free_sequence_exists(robot: Robot, pose: tuple[float, float, float], steps: int) -> bool:
    for action in PREFERENCE:
        after, collided = robot.transition(pose, action)
        if not collided and (steps == 1 or _free_sequence_exists(robot, after, steps - 1)):
            return True
    return False


def _as_pose(pose: Sequence[float] | np.ndarray) -> tuple[float, float, float]:
    """A pose as the robot keeps it: three Python floats, the heading wrapped."""
    x, y, heading = (float(v) for v in pose)
    return x, y, wrap_angle(heading)
