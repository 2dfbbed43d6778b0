"""Learning the map while acting: a Neural Gas trained from the robot's own stream of views.

The paper's first open problem (its section 6): the magnification-controlled NG depends "on
closed input data sets preventing a simultaneous learning of the structure of the sensory
space along with the training of the competence and evaluation weights", so "behavior may be
generated only after a great number of learning steps".  Here there is no closed set: every
view the robot sees is learned once, as it is seen, by :class:`GasStream`, and its winner is
the situation the sensorimotor weights learn from in the same step
(:func:`learn_while_acting`, :func:`mcng.learning.sensorimotor.train_online`'s loop).

The choices a stream forces (``docs/method.md``, *Learning while acting*):

* **The code book** is the first ``n_units`` views (a closed-set gas starts from ``n_units``
  frames of its walk): the k-th view becomes unit k and is its own situation.
* **The schedules** λ(t) and ε(t) are NG's exponential ones over ``steps`` views and then hold
  their final values: a stream has no last step to end them at, and a map that keeps a small
  rate keeps following what the robot sees.
* **The control's estimates** need d_GP (for m = 2/d_GP and d_eff) and, for eq. 4.9 as
  written, the scale B₀ of its bracket.  Both come from the stream: its first
  ``calibration_steps`` views are kept, the map learns them as plain NG, and then d_GP is
  estimated from them (:func:`mcng.learning.dimension.correlation_dimension`, the dimension
  stage's settings) and B₀ against the prototypes of that moment
  (:func:`mcng.learning.gas.literal_reference_bracket`), the views are dropped and the control
  is on from the next view.  Δt_s (steps since unit s last won) and ‖v − w_s‖ are per view in
  any case.
* **The weights while the units move** are moving averages
  (:class:`~mcng.learning.sensorimotor.SensorimotorArchitecture`'s ``eta_min`` > 0): a
  transition learned when its units coded other views is forgotten at rate ``eta_min`` per
  later visit of the same command in the same situation, instead of counting for ever as an
  exact sample average would.
"""

from __future__ import annotations

import math
from collections.abc import Mapping, Sequence
from dataclasses import dataclass
from typing import Any

import numpy as np

from mcng.common.progress import ProgressLike
from mcng.learning.dimension import correlation_dimension
from mcng.learning.entropy import winner_entropy
from mcng.learning.gas import (
    CONTROL_MODES,
    CONTROLS,
    ControlRule,
    ControlState,
    Schedule,
    information_optimal_exponent,
    literal_reference_bracket,
    train_segment,
    winners,
)
from mcng.learning.sensorimotor import SensorimotorArchitecture, train_online

# The rules a stream can learn under: the utility rule's weights come from a closed walk.
STREAM_CONTROLS = tuple(control for control in CONTROLS if control != "utility")


class GasStream:
    """A Neural Gas that learns one view at a time from a stream of no fixed length.

    ``classify(observation, pose)`` learns the view and returns its winner: the
    :data:`~mcng.learning.sensorimotor.Classify` of a loop that learns while it acts.  The
    schedules, the code book and the control's calibration are the module docstring's.

    Parameters: ``n_units``; ``steps``, the views over which λ and ε decay; ``control`` (one of
    :data:`STREAM_CONTROLS`); the schedule's ends; ``eps_max``, ``eps0`` and ``smoothing`` as
    in :class:`~mcng.learning.gas.NeuralGas`; ``m``, the control exponent (None: 2 / d_GP);
    ``calibration_steps``, the views the control's estimates are calibrated on (controlled
    rules only, more than ``n_units``); ``dimension``, the keyword arguments of
    :func:`~mcng.learning.dimension.correlation_dimension` (``max_points``, ``n_radii``,
    ``theiler_window``); ``random_state`` for that estimate's subsample.
    """

    def __init__(
        self,
        n_units: int,
        *,
        steps: int,
        control: str = "none",
        lambda_initial: float = 15.0,
        lambda_final: float = 0.01,
        eps_initial: float = 0.5,
        eps_final: float = 0.005,
        eps_max: float | None = 0.9,
        eps0: float = 1.0,
        smoothing: float = 0.05,
        m: float | None = None,
        calibration_steps: int = 0,
        dimension: Mapping[str, int] | None = None,
        random_state: int | None = None,
    ) -> None:
        if control not in STREAM_CONTROLS:
            raise ValueError(f"control {control!r}: a stream learns under one of "
                             f"{STREAM_CONTROLS}")
        if n_units < 1 or steps < 1:
            raise ValueError(f"n_units ({n_units}) and steps ({steps}) must be positive")
        self.controlled = control != "none"
        if self.controlled and calibration_steps <= n_units:
            raise ValueError(f"calibration_steps ({calibration_steps}) must exceed n_units "
                             f"({n_units}) under control {control!r}: d_GP is estimated on "
                             "the views after the code book")
        if not self.controlled and (calibration_steps or m is not None):
            raise ValueError("calibration_steps and m are for a controlled stream only")
        self.n_units = int(n_units)
        self.steps = int(steps)
        self.control = control
        self.eps0 = float(eps0)
        self.m = m
        self.calibration_steps = int(calibration_steps)
        self.dimension = dict(dimension or {})
        self.random_state = random_state
        self.eps_max = math.inf if eps_max is None else float(eps_max)
        self.smoothing = float(smoothing)
        self._decaying = Schedule(float(max(self.steps - 1, 1)), float(lambda_initial),
                                  float(lambda_final), float(eps_initial), float(eps_final))
        self._held = Schedule(self._decaying.t_last, float(lambda_final), float(lambda_final),
                              float(eps_final), float(eps_final))
        self._rule = ControlRule(CONTROL_MODES["none"], 0.0, 0.0, self.eps_max, self.smoothing,
                                 0.0)
        self._state = ControlState.start(self.n_units)
        self._prototypes: list[np.ndarray] = []
        self.prototypes_ = np.empty((0, 0))
        self._calibration: list[np.ndarray] = []
        self._row = np.empty((1, 0))
        # The kernel reads step t's input at X[sample_idx[t]]: the one row, for every t.
        self._zeros = np.zeros(1024, dtype=np.int64)
        self.views_ = 0
        self.trained_steps_ = 0
        self.capped_steps_ = 0
        self._sum_log_ratio = 0.0
        self.d_gp_ = math.nan
        self.m_ = 0.0
        self.eps0_scale_ = math.nan

    # -- learning ---------------------------------------------------------------------------

    def classify(self, observation: np.ndarray, pose: np.ndarray | None = None) -> int:
        """Learn ``observation`` (one view; the pose is not read) and return its winner."""
        view = np.asarray(observation, dtype=np.float64).reshape(-1)
        if not np.all(np.isfinite(view)):
            raise ValueError(f"view {self.views_}: contains NaN or inf")
        self.views_ += 1
        if len(self._prototypes) < self.n_units:
            self._prototypes.append(view.copy())
            if len(self._prototypes) == self.n_units:
                self.prototypes_ = np.array(self._prototypes)
                self._row = np.empty((1, view.size))
            self._keep_for_calibration(view)
            return len(self._prototypes) - 1
        self._learn(view)
        self._keep_for_calibration(view)
        return int(winners(self._row, self.prototypes_)[0])

    def _learn(self, view: np.ndarray) -> None:
        t = self.trained_steps_
        if t >= self._zeros.size:
            self._zeros = np.zeros(2 * self._zeros.size, dtype=np.int64)
        self._row[0] = view
        schedule = self._decaying if t <= self._decaying.t_last else self._held
        capped, log_ratio = train_segment(self._row, self._zeros, self.prototypes_, t, t + 1,
                                          schedule, self._rule, self._state)
        self.capped_steps_ += capped
        self._sum_log_ratio += log_ratio
        self.trained_steps_ += 1

    def _keep_for_calibration(self, view: np.ndarray) -> None:
        if not self.controlled or self._rule.mode != CONTROL_MODES["none"]:
            return
        self._calibration.append(view.copy())
        if len(self._calibration) == self.calibration_steps:
            self._calibrate(np.array(self._calibration))
            self._calibration = []

    def _calibrate(self, views: np.ndarray) -> None:
        """d_GP, m and (literal rule) ε₀'s scale from the calibration views; control on."""
        self.d_gp_ = correlation_dimension(views, random_state=self.random_state,
                                           **self.dimension).dimension
        self.m_ = information_optimal_exponent(self.d_gp_) if self.m is None else float(self.m)
        log_eps0_scale = 0.0
        if self.control == "literal":
            log_eps0_scale = (math.log(self.eps0)
                              - self.m_ * literal_reference_bracket(views, self.prototypes_,
                                                                    self.d_gp_))
            self.eps0_scale_ = math.exp(log_eps0_scale)
            # A unit's first interval counts from N views back, as at a closed gas's start.
            self._state.last_win[:] = self.trained_steps_ - self.n_units
        self._rule = ControlRule(CONTROL_MODES[self.control], self.m_, self.d_gp_, self.eps_max,
                                 self.smoothing, log_eps0_scale)

    # -- what it has learned ----------------------------------------------------------------

    @property
    def calibrated(self) -> bool:
        """Whether the control is on (always False for a plain stream)."""
        return self._rule.mode != CONTROL_MODES["none"]

    @property
    def capped_fraction_(self) -> float:
        """The fraction of trained steps whose local rate hit ``eps_max``."""
        return self.capped_steps_ / self.trained_steps_ if self.trained_steps_ else 0.0

    @property
    def rate_ratio_(self) -> float:
        """The geometric mean over the trained steps of ε_s(t) / ε(t)."""
        return (math.exp(self._sum_log_ratio / self.trained_steps_) if self.trained_steps_
                else 1.0)

    def winners(self, views: np.ndarray) -> np.ndarray:
        """The winners of ``views`` (rows) in the map as it is, without learning them."""
        if self.prototypes_.shape[0] < self.n_units:
            raise RuntimeError(f"the code book has {len(self._prototypes)} of its "
                               f"{self.n_units} views yet")
        return winners(np.ascontiguousarray(views, dtype=np.float64), self.prototypes_)


@dataclass(frozen=True)
class Snapshot:
    """The map and the weights after ``steps`` views lived, as a trial would use them."""

    steps: int
    prototypes: np.ndarray
    architecture: dict[str, np.ndarray]
    entropy: float


def learn_while_acting(
    gas: GasStream,
    architecture: SensorimotorArchitecture,
    env: Any,
    steps: int,
    policy: str,
    seed: int,
    checkpoints: Sequence[int],
    evaluation: np.ndarray,
    progress: ProgressLike | None = None,
) -> tuple[dict[str, np.ndarray], list[Snapshot]]:
    """Live ``steps`` steps in ``env``, the map learning each view and the weights each step.

    The loop is :func:`~mcng.learning.sensorimotor.train_online`'s with ``gas.classify`` as the
    situation: no closed set is read.  After each step in ``checkpoints`` the map and the
    weights are copied (:class:`Snapshot`, with the map's winner entropy on ``evaluation``, an
    evaluation set only: the seed's random walk).  Returns the online record and the
    snapshots in order.
    """
    marks = sorted({int(step) for step in checkpoints})
    if marks and (marks[0] < gas.n_units or marks[-1] > steps):
        raise ValueError(f"checkpoints {marks}: each must lie in {gas.n_units} … {steps} (the "
                         "code book's views to the steps lived)")
    snapshots: list[Snapshot] = []
    wanted = set(marks)

    def snapshot(done: int) -> None:
        if done in wanted:
            entropy = winner_entropy(gas.winners(evaluation), gas.n_units, "labels")
            snapshots.append(Snapshot(done, gas.prototypes_.copy(), architecture.to_arrays(),
                                      float(entropy)))

    record = train_online(architecture, env, gas.classify, steps, policy, seed=seed,
                          progress=progress, after_step=snapshot)
    return record, snapshots


# A net's settings that are not the stream's: where it learns, what it is compared with, its
# weights' floor (the architecture's), and the closed-set gas's entropy trace.
_NOT_STREAM = ("map", "learning", "closed", "eta_min", "entropy_checkpoints")
# The weights' arrays of a copy (SensorimotorArchitecture.to_arrays: these per copy, the
# scalars shared).
_WEIGHTS = ("competence", "evaluation", "termination", "transition_counts", "visits")
_SCALARS = ("discount", "untried_value", "eta_min")


def stream_gas(settings: Mapping[str, Any], dimension: Mapping[str, int],
               random_state: int | None) -> GasStream:
    """The :class:`GasStream` of an acting net's settings (``mcng.pipeline.config.
    net_settings``), its d_GP estimated with the dimension stage's ``dimension`` settings."""
    own = {key: value for key, value in settings.items() if key not in _NOT_STREAM}
    return GasStream(**own, dimension=dimension, random_state=random_state)


def copies_arrays(snapshots: Sequence[Snapshot]) -> dict[str, np.ndarray]:
    """The snapshots as stacked arrays (``steps``, ``entropy``, ``prototypes`` and the weights,
    one leading index per copy), for :func:`mcng.common.io.save_npz`."""
    if not snapshots:
        raise ValueError("no copies to save")
    first = snapshots[0].architecture
    return {"steps": np.array([s.steps for s in snapshots], dtype=np.int64),
            "entropy": np.array([s.entropy for s in snapshots]),
            "prototypes": np.stack([s.prototypes for s in snapshots]),
            **{key: np.stack([s.architecture[key] for s in snapshots]) for key in _WEIGHTS},
            **{key: np.asarray(first[key]) for key in _SCALARS}}


def copies_from_arrays(arrays: Mapping[str, np.ndarray]) -> list[Snapshot]:
    """:func:`copies_arrays`'s arrays as the snapshots again."""
    return [Snapshot(int(steps), np.asarray(arrays["prototypes"][k]),
                     {**{key: np.asarray(arrays[key][k]) for key in _WEIGHTS},
                      **{key: np.asarray(arrays[key]) for key in _SCALARS}},
                     float(arrays["entropy"][k]))
            for k, steps in enumerate(arrays["steps"])]
