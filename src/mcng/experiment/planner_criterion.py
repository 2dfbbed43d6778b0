"""The planner's depth, fixed by a rule on the scene alone, before any net is judged.

The learned planner's anticipation depth decides much of what the trials show, so it must not
be chosen by looking at them.  The rule: with a perfect model (the simulator itself,
:class:`mcng.world.perfect_planner.PerfectPlanner`, under the run's reward and discount), run
the trials from the starts the trials stage uses -- both nominal starts and every configured
seed's jittered starts (:func:`mcng.experiment.trials.seed_trial_starts`) -- with at most
``trials.max_steps`` steps each, for depth 1, 2, ... up to :data:`MAX_DEPTH`.  A trial passes
when it does not collide, i.e. when it ends at its goal line or at ``max_steps`` (the planner
does not know the goal, so reaching it is reported, not required).  The chosen depth is the
smallest at which every trial passes that any controller could pass: the shortest horizon at
which the architecture's planning, given a map without error, gets the robot through the
scene.  None when no depth up to :data:`MAX_DEPTH` passes.

A jittered start can be lost before any planning: placed a few millimetres from a cylinder
and facing it, every command collides (the jitter only keeps the disc itself clear).  A start
from which every sequence of :data:`MAX_DEPTH` commands collides
(:func:`mcng.world.perfect_planner.can_avoid_collision`) collides whatever any controller
does, so the rule counts such *lost* starts apart and judges the others; the table keeps both.

The rule reads the scenario, the robot, the reward, the discount, the trials' settings and the
seeds, and nothing a net learned, so no result of a net can move it.  The search stops at the
chosen depth (deeper horizons cannot change the smallest passing one).  The planner's commands
depend on the pose alone, so the nominal start, the same for every seed, is tried once per
side.
"""

from __future__ import annotations

from collections import defaultdict
from collections.abc import Iterable, Mapping, Sequence
from dataclasses import dataclass
from typing import TYPE_CHECKING, Any

import numpy as np

from mcng.experiment.trials import chosen_trial_columns, seed_trial_starts, trial_endings
from mcng.world.scenario import REQUIRED_STARTS, Scenario

if TYPE_CHECKING:  # the simulator; the report reads the table (chosen_depth) without it
    from mcng.world.env import KheperaEnv
    from mcng.world.perfect_planner import PerfectPlanner
    from mcng.world.reward import RewardConfig
    from mcng.world.robot import Robot, RobotConfig

# The deepest horizon the rule tries: a 3^12-leaf tree, still searched within the stage's
# budget by branch and bound.
MAX_DEPTH = 12
# The columns of reports/tables/planner_criterion.csv, one row per depth and start side:
# the trials, the lost starts among them, the trials that collided (lost ones included), those
# of them from starts that were not lost, the trials that reached the goal line, and whether
# the nominal start's trial collided.
CRITERION_COLUMNS = ("depth", "side", "trials", "lost_starts", "collisions",
                     "avoidable_collisions", "goals_reached", "nominal_collided")
# The trials' situation column, where no net classifies the view.
_NO_SITUATION = -1


@dataclass(frozen=True)
class CriterionResult:
    """The rule's table (rows of :data:`CRITERION_COLUMNS`) and the depth it chose."""

    rows: tuple[dict[str, Any], ...]
    depth: int | None


def criterion_starts(
    scenario: Scenario, jitter: Mapping[str, Any], min_clearance: float, seeds: Sequence[int]
) -> dict[str, np.ndarray]:
    """Per side: the nominal start, then every seed's jittered starts, in seed order."""
    per_seed = [seed_trial_starts(scenario, jitter, min_clearance, int(seed)) for seed in seeds]
    return {side: np.vstack([np.asarray(scenario.starts[side], dtype=float)[None, :]]
                            + [starts[side][1:] for starts in per_seed])
            for side in REQUIRED_STARTS}


def lost_starts(robot: Robot, starts: Mapping[str, np.ndarray]) -> dict[str, np.ndarray]:
    """Per side, per start: whether every sequence of :data:`MAX_DEPTH` commands from it
    collides (the start is lost whatever a controller does)."""
    from mcng.world.perfect_planner import can_avoid_collision

    return {side: np.array([not can_avoid_collision(robot, pose, MAX_DEPTH) for pose in poses],
                           dtype=bool)
            for side, poses in starts.items()}


def depth_rows(
    env: KheperaEnv,
    planner: PerfectPlanner,
    starts: Mapping[str, np.ndarray],
    lost: Mapping[str, np.ndarray],
    max_steps: int,
) -> list[dict[str, Any]]:
    """One row per side of the trials of ``planner`` from ``starts`` (nominal start first),
    ``lost`` marking the starts that no controller could pass (:func:`lost_starts`)."""
    rows = []
    for side, poses in starts.items():
        columns = chosen_trial_columns(env, lambda _situation, info: planner.select(info["pose"]),
                                       lambda _view, _pose: _NO_SITUATION, {side: poses}, max_steps)
        collided, reached = trial_endings(columns)
        rows.append({"depth": planner.depth, "side": side, "trials": int(collided.size),
                     "lost_starts": int(lost[side].sum()), "collisions": int(collided.sum()),
                     "avoidable_collisions": int((collided & ~lost[side]).sum()),
                     "goals_reached": int(reached.sum()), "nominal_collided": bool(collided[0])})
    return rows


def planner_criterion(
    scenario: Scenario,
    robot: RobotConfig | Mapping[str, Any],
    reward: RewardConfig | Mapping[str, Any],
    discount: float,
    trials: Mapping[str, Any],
    seeds: Sequence[int],
    max_depth: int = MAX_DEPTH,
) -> CriterionResult:
    """The rule of the module docstring: the table of depths 1 up to the chosen one (or to
    ``max_depth`` when none passes), and the chosen depth.

    ``trials`` is the config's ``trials:`` section (its ``max_steps`` and ``jitter``).
    """
    from mcng.world.env import KheperaEnv
    from mcng.world.perfect_planner import PerfectPlanner
    from mcng.world.robot import Robot

    env = KheperaEnv(scenario, robot=robot, reward=reward, terminate_on_collision=True,
                     blind=True)
    starts = criterion_starts(env.scenario, trials["jitter"], env.robot_config.radius, seeds)
    lost = lost_starts(Robot(env.scenario, env.robot_config), starts)
    rows: list[dict[str, Any]] = []
    for depth in range(1, max_depth + 1):
        planner = PerfectPlanner(env.scenario, env.robot_config, env.reward_config, discount,
                                 depth)
        rows += depth_rows(env, planner, starts, lost, int(trials["max_steps"]))
        if chosen_depth(rows) is not None:
            break
    return CriterionResult(tuple(rows), chosen_depth(rows))


def chosen_depth(rows: Iterable[Mapping[str, Any]]) -> int | None:
    """The smallest depth of the table (rows of :data:`CRITERION_COLUMNS`) at which no trial
    from a start that was not lost collided, on every side; None if there is none."""
    avoidable_collisions: dict[int, int] = defaultdict(int)
    for row in rows:
        avoidable_collisions[int(row["depth"])] += int(row["avoidable_collisions"])
    passed = [depth for depth, collisions in avoidable_collisions.items() if collisions == 0]
    return min(passed, default=None)


def criterion_columns(result: CriterionResult) -> dict[str, list[Any]]:
    """The rule's table as named columns, for :func:`mcng.common.io.write_columns_csv`."""
    return {name: [row[name] for row in result.rows] for name in CRITERION_COLUMNS}
