"""Behaviour trials from start poses, and the metrics of one trial.

A trial places the robot at a start (the scenario's left or right start, or any pose), then
lets the trained architecture choose every command reactively (anticipation depth ``depth``;
depth 1 is the paper's rule) without learning, until a collision, the goal line at the far
end, or ``max_steps``.  Like the paper's Figure 3 it records the position and the evaluation
signal of every step.

Row ``k`` of a trial frame is the node activated at step ``k``: the ``command`` executed in step
``k`` and the ``assembly`` (situation) it led to, with the pose after the step and the
evaluation signal it earned.  Row 0 is the start: its pose and assembly, no command, no reward.
The command of step ``k + 1`` was chosen in the assembly of row ``k``.  A step's assembly is
``classify(observation, pose)`` (:data:`mcng.learning.sensorimotor.Classify`): a gas's winner
for what the robot saw, or the perfect map's cell of where it stood.
"""

from __future__ import annotations

from collections.abc import Callable, Mapping, Sequence
from typing import TYPE_CHECKING, Any, Protocol

import numpy as np

from mcng.common.progress import ProgressLike
from mcng.common.seeding import stream_rng
from mcng.experiment.trial_path import SENSORY_PREFIX, TrialPath, as_path
from mcng.world.commands import STRAIGHT
from mcng.world.scenario import REQUIRED_STARTS

if TYPE_CHECKING:  # the architecture's module compiles kernels; the metrics need none of it
    import pandas as pd

    from mcng.learning.sensorimotor import Classify, SensorimotorArchitecture
    from mcng.world.scenario import Scenario

TRIAL_COLUMNS = ("step", "x", "y", "heading", "command", "assembly", "reward", "collision",
                 "goal_reached")
# Columns sensor_0, sensor_1, ... after TRIAL_COLUMNS: the sensory vector of the step
# (declared in mcng.pipeline.intermediates.TRIALS_COLUMNS).


class TrialEnv(Protocol):
    """What a trial needs of its environment (:class:`mcng.world.env.KheperaEnv` is one):
    Gymnasium's ``reset`` and ``step`` with ``pose``, ``collision`` and ``goal_reached`` in
    ``info``, and the scenario whose named starts bring their goal lines."""

    scenario: Scenario

    def reset(self, *, seed: int | None = None, options: dict[str, Any] | None = None
              ) -> tuple[np.ndarray, dict[str, Any]]: ...

    def step(self, action: int) -> tuple[np.ndarray, float, bool, bool, dict[str, Any]]: ...


# What chooses a trial's next command: from the situation (assembly) the robot is in and the
# environment's info of the last step or reset (its ``pose``). A learned architecture reads the
# situation (reactive_chooser); a planner with the simulator as its model reads the pose.
CommandChooser = Callable[[int, Mapping[str, Any]], int]


class _TrialColumns:
    """The rows of one or more trials, kept as columns until one frame is built at the end.

    Building a pandas frame per trial cost more than the trial's own simulation; a trial set
    builds one.
    """

    def __init__(self) -> None:
        self.columns: dict[str, list[Any]] = {name: [] for name in TRIAL_COLUMNS}
        self.observations: list[np.ndarray] = []

    def append(self, step: int, pose: Sequence[float], command: int | None, assembly: int,
               reward: float, collision: bool, goal: bool, observation: np.ndarray) -> None:
        x, y, heading = pose
        for name, value in zip(TRIAL_COLUMNS, (step, float(x), float(y), float(heading),
                                               command, int(assembly), reward, collision, goal),
                               strict=True):
            self.columns[name].append(value)
        # What the robot saw: the animation of Figure 3 shows it beside the winning prototype.
        self.observations.append(np.asarray(observation, dtype=float).ravel())

    def arrays(self) -> dict[str, np.ndarray]:
        """The columns as arrays: ``command`` of objects (an int, or None where there was no
        command), the others of their types, then the sensory vector's columns."""
        arrays = {name: np.array(values, dtype=_DTYPES[name])
                  for name, values in self.columns.items()}
        sensed = np.vstack(self.observations)
        for i in range(sensed.shape[1]):
            arrays[f"{SENSORY_PREFIX}{i}"] = sensed[:, i]
        return arrays

    def frame(self) -> pd.DataFrame:
        return trial_frame(self.arrays())


# The types of a trial's columns (mcng.pipeline.intermediates.TRIALS_COLUMNS); command holds None
# for the start row, which has none.
_DTYPES = {"side": object, "start": np.int64, "step": np.int64, "x": float, "y": float,
           "heading": float, "command": object, "assembly": np.int64, "reward": float,
           "collision": bool, "goal_reached": bool}


def trial_frame(columns: Mapping[str, np.ndarray]) -> pd.DataFrame:
    """A trial table's columns (:func:`chosen_trial_columns`) as a pandas frame; ``command`` as
    nullable integers."""
    import pandas as pd  # here: the trials stage writes its tables without pandas

    frame = pd.DataFrame(dict(columns))
    frame["command"] = pd.array(list(columns["command"]), dtype="Int64")
    return frame


def run_trial(
    env: TrialEnv,
    architecture: SensorimotorArchitecture,
    classify: Classify,
    options: Mapping[str, Any],
    max_steps: int,
    depth: int = 1,
    seed: int | None = None,
) -> pd.DataFrame:
    """Run one trial from ``env.reset(seed=seed, options=options)``; one row per step.

    The trial ends at the first step that collides, reaches the goal, or that the environment
    terminates or truncates, or after ``max_steps`` commands -- whichever comes first.
    """
    rows = _TrialColumns()
    _run_trial_into(rows, env, reactive_chooser(architecture, depth), classify, options,
                    max_steps, seed)
    return rows.frame()


def reactive_chooser(architecture: SensorimotorArchitecture, depth: int) -> CommandChooser:
    """The architecture's reactive selection at ``depth``, as a trial's command chooser."""
    return lambda assembly, _info: architecture.select_reactive(assembly, depth)


def _run_trial_into(rows: _TrialColumns, env: TrialEnv, choose: CommandChooser,
                    classify: Classify, options: Mapping[str, Any],
                    max_steps: int, seed: int | None) -> int:
    """Append one trial's rows to ``rows``; return how many rows it has."""
    observation, info = env.reset(seed=seed, options=dict(options))
    start_pose = _start_pose(info, options)
    assembly = classify(observation, np.asarray(start_pose, dtype=float))
    rows.append(0, start_pose, None, assembly, np.nan, False, False, observation)
    for step in range(1, max_steps + 1):
        command = choose(assembly, info)
        observation, reward, terminated, truncated, info = env.step(command)
        assembly = classify(observation, info["pose"])
        collision = bool(info.get("collision", False))
        goal = bool(info.get("goal_reached", False))
        rows.append(step, info["pose"], command, assembly, float(reward), collision, goal,
                    observation)
        if collision or goal or terminated or truncated:
            return step + 1
    return max_steps + 1


def _start_pose(info: Mapping[str, Any], options: Mapping[str, Any]) -> Sequence[float]:
    # The reset info should carry the pose; a pose given in the options is the fallback.
    if "pose" in info:
        return info["pose"]
    return options.get("pose", (np.nan, np.nan, np.nan))


def sensory_columns(frame: pd.DataFrame) -> list[str]:
    """The columns of a trial frame that hold the sensory vector, in field order."""
    columns = [c for c in frame.columns if c.startswith(SENSORY_PREFIX)]
    return sorted(columns, key=lambda c: int(c[len(SENSORY_PREFIX):]))


def jittered_starts(
    scenario_start_pose: Sequence[float],
    n: int,
    position_std: float,
    heading_std_deg: float,
    rng: np.random.Generator,
) -> np.ndarray:
    """``n`` start poses (x, y, heading), shape (n, 3): the nominal pose plus Gaussian noise.

    Position noise has standard deviation ``position_std`` (m) per axis, heading noise
    ``heading_std_deg`` (degrees); headings are wrapped to [-pi, pi).
    """
    nominal = np.asarray(scenario_start_pose, dtype=float)
    if nominal.shape != (3,):
        raise ValueError("scenario_start_pose must be (x, y, heading)")
    noise = rng.normal(size=(n, 3)) * np.array(
        [position_std, position_std, np.deg2rad(heading_std_deg)])
    poses = nominal + noise
    poses[:, 2] = wrap_angles(poses[:, 2])
    return poses


def wrap_angles(angle: np.ndarray) -> np.ndarray:
    """Angles (rad) wrapped to [-pi, pi)."""
    return (np.asarray(angle) + np.pi) % (2 * np.pi) - np.pi


def trial_metrics(trial: TrialPath | pd.DataFrame) -> dict[str, Any]:
    """Summary of one trial (a frame of :func:`run_trial` or its :class:`TrialPath`).

    * ``collided``, ``reached_goal`` -- how it ended;
    * ``steps`` -- commands executed;
    * ``first_turn_step`` -- 1-based step of the first non-straight command, NaN if none
      (``first_avoidance_step`` is the same here; :mod:`mcng.experiment.approach` refines it to the
      first turn away from the obstacle ahead when the scenario is known);
    * ``n_turns`` -- non-straight commands; ``turn_fraction`` -- their share of the commands
      (NaN for an empty trial);
    * ``path_length`` -- metres travelled before any collision (sum of the step displacements);
    * ``curvature`` -- mean absolute heading change per metre travelled before any collision,
      ``sum |wrap(delta heading)| / path_length`` in rad/m over the steps before the colliding
      one (NaN if the robot never moved): a last-moment turn into a wall is not the path;
    * ``cumulative_evaluation`` -- sum of the evaluation signal.
    """
    path = as_path(trial)
    commands = path.command[1:]
    turning = commands != STRAIGHT
    first_turn = path.step[1:][turning]
    collided = bool(path.collision.any())
    # Before any collision: without the colliding row.
    kept = slice(0, len(path) - 1) if collided else slice(None)
    xy = path.xy[kept]
    path_length = float(np.linalg.norm(np.diff(xy, axis=0), axis=1).sum())
    heading_change = float(np.abs(wrap_angles(np.diff(path.heading[kept]))).sum())
    first = float(first_turn[0]) if first_turn.size else np.nan
    return {
        "collided": collided,
        "reached_goal": bool(path.goal_reached.any()),
        "steps": len(path) - 1,
        "first_turn_step": first,
        "first_avoidance_step": first,
        "n_turns": int(turning.sum()),
        "turn_fraction": float(turning.mean()) if turning.size else np.nan,
        "path_length": path_length,
        "curvature": heading_change / path_length if path_length > 0 else np.nan,
        "cumulative_evaluation": float(np.nansum(path.reward[1:])),
    }


# Redraws allowed per jittered start before the jitter is judged impossible in this arena.
_MAX_START_DRAWS = 1000


def trial_starts(
    scenario: Scenario,
    side: str,
    n_jitter: int,
    position_std: float,
    heading_std_deg: float,
    min_clearance: float,
    rng: np.random.Generator,
) -> np.ndarray:
    """The nominal start of ``side`` and ``n_jitter`` jittered ones, shape (1 + n_jitter, 3).

    A jittered pose closer than ``min_clearance`` (the robot's radius) to a wall or obstacle is
    drawn again, so that every start is a valid pose.
    """
    nominal = np.asarray(scenario.starts[side], dtype=float)
    starts = [nominal]
    for index in range(n_jitter):
        for _ in range(_MAX_START_DRAWS):
            pose = jittered_starts(nominal, 1, position_std, heading_std_deg, rng)[0]
            if scenario.clearance(pose[0], pose[1])[0] > min_clearance:
                starts.append(pose)
                break
        else:
            raise ValueError(f"jittered start {index} of {side!r}: no free pose in "
                             f"{_MAX_START_DRAWS} draws (position_std {position_std} m)")
    return np.array(starts)


def seed_trial_starts(
    scenario: Scenario,
    jitter: Mapping[str, Any],
    min_clearance: float,
    seed: int,
) -> dict[str, np.ndarray]:
    """One seed's starts of the trials from each named start (:data:`REQUIRED_STARTS`), by
    side: the nominal start and ``jitter["per_side"]`` jittered ones (:func:`trial_starts`,
    ``jitter`` being the ``trials.jitter`` section of the config), drawn from the seed's own
    stream, so that every net of a seed, and every planner, is tried from the same poses."""
    rng = stream_rng(seed, "trial starts")
    return {side: trial_starts(scenario, side, jitter["per_side"], jitter["position_std"],
                               jitter["heading_std_deg"], min_clearance, rng)
            for side in REQUIRED_STARTS}


def run_trial_set(
    env: TrialEnv,
    architecture: SensorimotorArchitecture,
    classify: Classify,
    starts_by_side: Mapping[str, np.ndarray],
    max_steps: int | Mapping[str, int],
    depth: int = 1,
    seed: int = 0,
    progress: ProgressLike | None = None,
) -> pd.DataFrame:
    """Every trial from every start, in one long frame with ``side`` and ``start`` columns.

    ``start`` 0 is the nominal start of the side (the paper's trial), 1... the jittered ones.
    ``max_steps`` may differ per side (a mapping side -> steps), e.g. for short safe trials.
    Trial ``k`` resets the environment with seed ``seed + k`` so that its sensor noise does not
    depend on how long the trials before it ran.
    """
    return trial_frame(chosen_trial_columns(env, reactive_chooser(architecture, depth), classify,
                                            starts_by_side, max_steps, seed, progress))


def chosen_trial_columns(
    env: TrialEnv,
    choose: CommandChooser,
    classify: Classify,
    starts_by_side: Mapping[str, np.ndarray],
    max_steps: int | Mapping[str, int],
    seed: int = 0,
    progress: ProgressLike | None = None,
) -> dict[str, np.ndarray]:
    """:func:`run_trial_set`'s table as named columns (see :meth:`_TrialColumns.arrays`), in
    the frame's order, each step's command chosen by ``choose`` (an architecture's planner:
    :func:`reactive_chooser`; or any other): for writing it without pandas
    (:func:`mcng.common.io.write_columns_csv`)."""
    rows = _TrialColumns()
    sides: list[str] = []
    start_numbers: list[int] = []
    done = 0
    for side, starts in starts_by_side.items():
        for start, pose in enumerate(starts):
            # A named start brings its goal line; other starts (safe ones) have none.
            options = {"pose": tuple(float(v) for v in pose)}
            if side in env.scenario.starts:
                options["start"] = side
            steps = max_steps[side] if isinstance(max_steps, Mapping) else max_steps
            n_rows = _run_trial_into(rows, env, choose, classify, options, steps,
                                     seed=seed + done)
            sides += [side] * n_rows
            start_numbers += [start] * n_rows
            done += 1
            if progress is not None:
                progress.update(done)
    if progress is not None:
        progress.close()
    trial_columns = rows.arrays()
    return {"side": np.array(sides, dtype=object),
            "start": np.array(start_numbers, dtype=np.int64), **trial_columns}


def trial_outcomes(columns: Mapping[str, np.ndarray]) -> tuple[int, int, int]:
    """Of a trial table's columns: the trials, and how many collided and reached the goal.

    A trial's rows are consecutive, from its step 0.
    """
    collided, reached = trial_endings(columns)
    return collided.size, int(collided.sum()), int(reached.sum())


def trial_endings(columns: Mapping[str, np.ndarray]) -> tuple[np.ndarray, np.ndarray]:
    """Of a trial table's columns: per trial, in order, whether it collided and whether it
    reached the goal (two boolean arrays).  A trial's rows are consecutive, from its step 0."""
    trial = np.cumsum(np.asarray(columns["step"]) == 0) - 1
    n_trials = int(trial[-1]) + 1 if trial.size else 0
    collided = np.zeros(n_trials, dtype=bool)
    reached = np.zeros(n_trials, dtype=bool)
    np.logical_or.at(collided, trial, np.asarray(columns["collision"], dtype=bool))
    np.logical_or.at(reached, trial, np.asarray(columns["goal_reached"], dtype=bool))
    return collided, reached
