"""The sensorimotor architecture: assemblies, competence and evaluation weights, anticipation.

Each of the N gas neurons (or the N situations of another :class:`SituationMap`) is a
*sensorimotor assembly* ``i`` with one node per motor command
``a`` (A = 3: 0 = left, 1 = straight, 2 = right).  Node ``(j, a)`` stands for "situation j,
reached by command a".  A connection from assembly ``i`` through command ``a`` to node
``(j, a)`` carries two weights:

* the **competence** ``w^c[i, a, j]`` -- how reliably command ``a`` leads from situation ``i``
  to situation ``j`` (an estimate of the transition probability P(j | i, a));
* the **evaluation** ``w^r[i, a, j]`` -- what that transition earned (a running mean of the
  evaluation signal: 1.0 straight, 0.5 turn, -1.0 collision by default).

Learning rules
--------------
For an observed transition ``(i, a) -> j`` with evaluation ``r`` (and a flag ``t`` that is 1
when the transition ended the sequence, i.e. a collision), with the counts
``n(i, a)`` (visits of command ``a`` in situation ``i``) and ``n(i, a, j)`` incremented first::

    eta_c = max(1 / n(i, a),    eta_min)
    eta_r = max(1 / n(i, a, j), eta_min)
    w^c[i, a, k] <- w^c[i, a, k] + eta_c * ([k == j] - w^c[i, a, k])      for every k
    w^r[i, a, j] <- w^r[i, a, j] + eta_r * (r - w^r[i, a, j])
    w^t[i, a, j] <- w^t[i, a, j] + eta_r * (t - w^t[i, a, j])

With ``eta_min = 0`` (the default) these are exact sample averages: ``w^c[i, a, :]`` is the
observed frequency of each target ``j`` after command ``a`` in ``i`` (it sums to 1 once the
command was tried), ``w^r[i, a, j]`` the mean evaluation of that transition and ``w^t`` the
fraction of those transitions that ended in a collision.  A positive ``eta_min`` turns them
into exponential moving averages that forget, for a non-stationary world; the first update is
still a full step, so ``w^c[i, a, :]`` stays a probability vector.

Action selection
----------------
* **Exploration** (the paper's footnote 5): the command tried least often in the current
  situation, ``argmin_a n(i, a)``; ties are broken by the seeded generator.
* **Reactive** (footnote 6): the command whose predicted next situation is best evaluated,
  ``argmax_a Q_1(i, a)`` with the expected evaluation ``Q_1(i, a) = sum_j w^c w^r``.
* **Anticipation** to depth D: hypothetical sequences spread along the learned transitions,
  their evaluation is cumulated (discounted by ``gamma`` per step) and backpropagated to the
  first command -- finite-horizon expected cumulative evaluation::

      V_0(j)    = 0
      Q_d(i, a) = sum_j w^c[i, a, j] * (w^r[i, a, j] + gamma * (1 - w^t[i, a, j]) * V_{d-1}(j))
      V_d(j)    = max_a' Q_d(j, a')

  and the command ``argmax_a Q_D(i, a)``.  Depth 1 is exactly the reactive rule.  A sequence
  ends at a collision (``w^t``), as a trial does, so no evaluation is cumulated after it; with
  no terminal flags given (``w^t = 0``) this is the plain form ``w^r + gamma max Q_{d-1}``.

Untried transitions: a target ``j`` never observed after ``(i, a)`` has ``w^c = 0`` and
contributes nothing.  A command never tried in situation ``i`` has no transitions at all; it
is valued as if it earned ``untried_value`` at every remaining step,
``Q_d = untried_value * (1 + gamma + ... + gamma^(d-1))``.  The default ``untried_value = 0``
lies between the collision penalty and the rewards of movement: a command known to be safe is
preferred to an unknown one, an unknown one to a command known to collide.  Ties (within
1e-12) are broken by the seeded generator.
"""

from __future__ import annotations

import math
from collections.abc import Callable, Mapping
from typing import TYPE_CHECKING, Any, Protocol

import numpy as np
from numba import njit

from mcng.common.progress import ProgressLike
from mcng.learning.gas import NeuralGas, winners
from mcng.world.commands import N_COMMANDS, TIE_TOLERANCE

if TYPE_CHECKING:
    from mcng.world.reward import RewardConfig

POLICIES = ("exploration", "reactive")
# The online record's arrays in a saved architecture (mcng.pipeline.intermediates.SENSORIMOTOR).
ONLINE_PREFIX = "online_"


@njit(cache=True)
def _learn_step(competence, evaluation, termination, transition_counts, visits, i, a, j, r,
                terminal, eta_min):  # pragma: no cover - compiled
    """The learning rules of the module docstring for one transition, in place."""
    visits[i, a] += 1
    transition_counts[i, a, j] += 1
    eta_c = max(1.0 / visits[i, a], eta_min)
    eta_r = max(1.0 / transition_counts[i, a, j], eta_min)
    keep = 1.0 - eta_c
    for target in range(competence.shape[2]):
        competence[i, a, target] *= keep
    competence[i, a, j] += eta_c
    evaluation[i, a, j] += eta_r * (r - evaluation[i, a, j])
    termination[i, a, j] += eta_r * (terminal - termination[i, a, j])


@njit(cache=True)
def _learn_transitions(competence, evaluation, termination, transition_counts, visits,
                       situations, commands, next_situations, rewards, terminals,
                       eta_min):  # pragma: no cover - compiled
    """:func:`_learn_step` for each transition, in order."""
    for k in range(situations.size):
        _learn_step(competence, evaluation, termination, transition_counts, visits,
                    situations[k], commands[k], next_situations[k], rewards[k], terminals[k],
                    eta_min)


class SensorimotorArchitecture:
    """Competence and evaluation weights between sensorimotor assemblies, and action selection.

    Parameters
    ----------
    n_assemblies:
        Number of sensorimotor assemblies N (the gas's neurons).
    n_commands:
        Number of motor commands A (nodes per assembly).
    discount:
        ``gamma``, the weight of each later step of a hypothetical sequence.
    untried_value:
        Per-step value of a command never tried in a situation (see the module docstring).
    eta_min:
        Floor of the learning rates; 0 gives exact sample averages.
    random_state:
        Seed or ``numpy.random.Generator`` for breaking ties.
    """

    def __init__(
        self,
        n_assemblies: int,
        n_commands: int = N_COMMANDS,
        discount: float = 0.9,
        untried_value: float = 0.0,
        eta_min: float = 0.0,
        random_state: int | np.random.Generator | None = None,
    ) -> None:
        if n_assemblies < 1 or n_commands < 1:
            raise ValueError("n_assemblies and n_commands must be positive")
        if not 0.0 <= discount <= 1.0:
            raise ValueError("discount must lie in [0, 1]")
        if not 0.0 <= eta_min <= 1.0:
            raise ValueError("eta_min must lie in [0, 1]")
        if not math.isfinite(untried_value):
            raise ValueError(f"untried_value must be a finite number, got {untried_value!r}")
        self.n_assemblies = int(n_assemblies)
        self.n_commands = int(n_commands)
        self.discount = float(discount)
        self.untried_value = float(untried_value)
        self.eta_min = float(eta_min)
        self.rng = np.random.default_rng(random_state)
        shape = (self.n_assemblies, self.n_commands, self.n_assemblies)
        self.competence_ = np.zeros(shape)
        self.evaluation_ = np.zeros(shape)
        self.termination_ = np.zeros(shape)
        self.transition_counts_ = np.zeros(shape, dtype=np.int64)
        self.visits_ = np.zeros(shape[:2], dtype=np.int64)
        # Q_d per depth d, valid until the next learning step (trials select without learning,
        # so each trial set computes each Q once instead of once per step).
        self._q_by_depth: dict[int, np.ndarray] = {}
        # 1 + gamma + ... + gamma^(d-1) per d: fixed with gamma, and computing it cost more
        # than an iteration of the anticipation, which the reactive policy runs at every step.
        self._horizon_weights: dict[int, float] = {}

    # ------------------------------------------------------------------ learning

    def learn(self, i: int, a: int, j: int, r: float, terminal: bool = False) -> None:
        """Learn from one transition ``(i, a) -> j`` that earned ``r``.

        ``terminal`` marks a transition after which a sequence ends (a collision).
        """
        i, a, j = int(i), int(a), int(j)
        if not (0 <= i < self.n_assemblies and 0 <= a < self.n_commands
                and 0 <= j < self.n_assemblies):
            raise IndexError(f"transition ({i}, {a}) -> {j} outside the {self.n_assemblies} "
                             f"assemblies and {self.n_commands} commands")
        r = float(r)
        # A NaN reward would enter the evaluation weights and, through them, every Q value.
        if not math.isfinite(r):
            raise ValueError(f"reward of transition ({i}, {a}) -> {j}: expected a finite "
                             f"number, got {r!r}")
        _learn_step(self.competence_, self.evaluation_, self.termination_,
                    self.transition_counts_, self.visits_, i, a, j, r,
                    float(bool(terminal)), self.eta_min)
        self._q_by_depth.clear()

    def learn_batch(
        self,
        situations: np.ndarray,
        commands: np.ndarray,
        next_situations: np.ndarray,
        rewards: np.ndarray,
        terminals: np.ndarray | None = None,
    ) -> SensorimotorArchitecture:
        """Learn from transitions in order (the rules depend on the order once ``eta_min > 0``).

        ``terminals`` (e.g. the collision flags of a random walk) default to all False.
        """
        situations = np.asarray(situations, dtype=np.int64)
        commands = np.asarray(commands, dtype=np.int64)
        next_situations = np.asarray(next_situations, dtype=np.int64)
        rewards = np.asarray(rewards, dtype=float)
        n = situations.shape[0]
        flags = np.zeros(n, bool) if terminals is None else np.asarray(terminals, dtype=bool)
        if not (situations.shape == commands.shape == next_situations.shape == rewards.shape
                == flags.shape == (n,)):
            raise ValueError("all transition arrays must be 1-D and of equal length")
        for name, values, bound in (("situations", situations, self.n_assemblies),
                                    ("commands", commands, self.n_commands),
                                    ("next_situations", next_situations, self.n_assemblies)):
            if n and (values.min() < 0 or values.max() >= bound):
                raise IndexError(f"{name} must lie in 0 … {bound - 1}")
        bad = np.flatnonzero(~np.isfinite(rewards))
        if bad.size:
            raise ValueError(f"rewards[{bad[0]}]: expected a finite number, got "
                             f"{float(rewards[bad[0]])!r} ({bad.size} non-finite of {n})")
        _learn_transitions(self.competence_, self.evaluation_, self.termination_,
                           self.transition_counts_, self.visits_, situations, commands,
                           next_situations, rewards, flags.astype(np.float64), self.eta_min)
        self._q_by_depth.clear()
        return self

    # ------------------------------------------------------------------ evaluation

    def q_values(self, depth: int = 1) -> np.ndarray:
        """``Q_depth`` for every assembly and command, shape (N, A) (read-only, cached)."""
        q = self._q_by_depth.get(depth)
        if q is None:
            q = self._q_by_depth[depth] = self._compute_q(depth)
            q.flags.writeable = False
        return q

    def _compute_q(self, depth: int) -> np.ndarray:
        if depth < 1:
            raise ValueError("depth must be at least 1")
        # Flat indices: once the random walk has been learned almost every command is tried,
        # and an empty index list skips the assignment (a masked one costs as much as a sum).
        untried = np.flatnonzero(self.visits_ == 0)
        continuation = self.discount * self.competence_ * (1.0 - self.termination_)
        immediate = np.einsum("iaj,iaj->ia", self.competence_, self.evaluation_)
        value = np.zeros(self.n_assemblies)
        for d in range(1, depth + 1):
            q = immediate + continuation @ value
            if untried.size:
                q.reshape(-1)[untried] = self.untried_value * self._horizon_weight(d)
            value = q.max(axis=1)
        return q

    def action_values(self, i: int, depth: int = 1) -> np.ndarray:
        """``Q_depth(i, a)`` for every command ``a`` in situation ``i``, shape (A,)."""
        return self.q_values(depth)[i]

    def _horizon_weight(self, d: int) -> float:
        # 1 + gamma + ... + gamma^(d-1), without dividing by zero at gamma = 1.
        weight = self._horizon_weights.get(d)
        if weight is None:
            weight = self._horizon_weights[d] = float(np.sum(self.discount ** np.arange(d)))
        return weight

    # ------------------------------------------------------------------ selection

    def select_exploration(self, i: int) -> int:
        """The command tried least often in situation ``i`` (seeded tie-break)."""
        return self._least_tried(self.visits_[i])

    def _least_tried(self, counts: np.ndarray) -> int:
        # The generator is drawn only on a tie of the counts: the exploration path depends on
        # the visit counts and the seed alone, never on the evaluation (see replay_online).
        # Python lists, not NumPy's reductions: for three commands they cost a fifth as much,
        # and this runs at every online step.
        counts = counts.tolist()
        fewest = min(counts)
        return self._choose([a for a, n in enumerate(counts) if n == fewest])

    def select_reactive(self, i: int, depth: int = 1) -> int:
        """The command with the best anticipated evaluation ``Q_depth(i, .)`` (seeded tie-break)."""
        values = self.action_values(i, depth).tolist()
        good_enough = max(values) - TIE_TOLERANCE
        return self._choose([a for a, value in enumerate(values) if value >= good_enough])

    def select(self, i: int, policy: str, depth: int = 1) -> int:
        """Dispatch to :meth:`select_exploration` or :meth:`select_reactive` by name."""
        if policy == "exploration":
            return self.select_exploration(i)
        if policy == "reactive":
            return self.select_reactive(i, depth)
        raise ValueError(f"unknown policy {policy!r}; expected one of {POLICIES}")

    def _choose(self, candidates: list[int]) -> int:
        if len(candidates) == 1:
            return candidates[0]
        # The draw of ``rng.choice(candidates)`` (an int64 below their number: the same
        # values and the same state after), without its argument handling, which costs
        # several times the draw itself.
        return candidates[int(self.rng.integers(len(candidates)))]

    # ------------------------------------------------------------------ persistence

    def to_arrays(self) -> dict[str, np.ndarray]:
        """The learned state and parameters as arrays, for :func:`mcng.common.io.save_npz`."""
        return {
            "competence": self.competence_.copy(),
            "evaluation": self.evaluation_.copy(),
            "termination": self.termination_.copy(),
            "transition_counts": self.transition_counts_.copy(),
            "visits": self.visits_.copy(),
            "discount": np.array(self.discount),
            "untried_value": np.array(self.untried_value),
            "eta_min": np.array(self.eta_min),
        }

    @classmethod
    def from_arrays(
        cls,
        arrays: dict[str, np.ndarray],
        random_state: int | np.random.Generator | None = None,
    ) -> SensorimotorArchitecture:
        """Rebuild an architecture from :meth:`to_arrays` output (the generator is new)."""
        competence = np.asarray(arrays["competence"], dtype=float)
        n_assemblies, n_commands, _ = competence.shape
        architecture = cls(
            n_assemblies,
            n_commands,
            discount=float(arrays["discount"]),
            untried_value=float(arrays["untried_value"]),
            eta_min=float(arrays["eta_min"]),
            random_state=random_state,
        )
        architecture.competence_ = competence.copy()
        architecture.evaluation_ = np.asarray(arrays["evaluation"], dtype=float).copy()
        architecture.termination_ = np.asarray(arrays["termination"], dtype=float).copy()
        architecture.transition_counts_ = np.asarray(arrays["transition_counts"],
                                                     dtype=np.int64).copy()
        architecture.visits_ = np.asarray(arrays["visits"], dtype=np.int64).copy()
        return architecture


class SituationMap(Protocol):
    """What turns a step into a situation (an assembly): a gas's winner (:class:`GasMap`), or
    :class:`mcng.learning.perfect_map.PerfectMap`, which reads the true geometry at the pose.

    A step is what the robot saw and where it was: ``classify(observation, pose)`` for one
    step (the :data:`Classify` of :func:`train_online` and the trials), ``situations`` for the
    arrays of a random walk.
    """

    n_situations: int

    def classify(self, observation: np.ndarray, pose: np.ndarray) -> int: ...

    def situations(self, observations: np.ndarray, poses: np.ndarray) -> np.ndarray: ...


# A situation from one step's observation and pose (the robot's (x, y, heading) after it).
Classify = Callable[[np.ndarray, np.ndarray], int]


class GasMap:
    """A fitted gas (anything with ``predict`` and ``n_units``) as a :class:`SituationMap`:
    the winner for the observation; the pose is not read."""

    def __init__(self, gas: Any) -> None:
        self.gas = gas
        self.n_situations = int(gas.n_units)
        self.classify = classifier_from_gas(gas)

    def situations(self, observations: np.ndarray, poses: np.ndarray) -> np.ndarray:
        """The winners of the observations."""
        return self.gas.predict(observations)


def learn_random_walk(
    architecture: SensorimotorArchitecture,
    walk: Mapping[str, np.ndarray],
    situation_map: SituationMap,
    reward: RewardConfig,
) -> SensorimotorArchitecture:
    """Learn a random walk's transitions (the collect stage's record) in order.

    A step's situation and the next one are ``situation_map``'s for its views and poses, and a
    collision ends a sequence.  Its evaluation is ``reward``'s for its command
    and collision, not the walk's record of it: the walk's path does not depend on the reward,
    so a reward variant reuses it.  The values are float64, the env's own, so that a turn earns
    the same in a random transition as in an online step (a float32 0.8 would not).
    """
    rewards = reward.of_steps(walk["actions"], walk["collisions"], dtype=np.float64)
    situations = situation_map.situations(walk["observations"], walk["poses"])
    next_situations = situation_map.situations(walk["next_observations"], walk["next_poses"])
    return architecture.learn_batch(situations, walk["actions"], next_situations, rewards,
                                    terminals=walk["collisions"])


def classifier_from_gas(gas: Any) -> Classify:
    """``classify(obs, pose) -> assembly``: the winner of a fitted gas (anything with
    ``predict``) for the observation.

    For a :class:`~mcng.learning.gas.NeuralGas` the winner is taken straight from its compiled
    kernel (the same nearest prototype, lowest index on ties, as ``predict``), without ``predict``'s
    checks of a whole data set: a trial calls this at every step.
    """
    if isinstance(gas, NeuralGas):
        prototypes = np.ascontiguousarray(gas.prototypes_, dtype=np.float64)
        row = np.empty((1, prototypes.shape[1]))

        def classify_with_kernel(observation: np.ndarray, pose: np.ndarray | None = None) -> int:
            row[0] = observation
            return int(winners(row, prototypes)[0])

        return classify_with_kernel

    def classify(observation: np.ndarray, pose: np.ndarray | None = None) -> int:
        return int(gas.predict(np.asarray(observation, dtype=float)[None, :])[0])

    return classify


def train_online(
    architecture: SensorimotorArchitecture,
    env: Any,
    classify: Classify,
    steps: int,
    policy: str,
    seed: int,
    depth: int = 1,
    progress: ProgressLike | None = None,
    after_step: Callable[[int], None] | None = None,
) -> dict[str, np.ndarray]:
    """Run ``env`` for ``steps`` steps, choosing by ``policy`` and learning from every step.

    A step's situation is ``classify(observation, pose)``, the pose from the env's ``info``;
    it is called once for every view, in order, so a map may learn each view as it classifies
    it (:mod:`mcng.learning.acting`).  ``after_step(steps_done)`` is called after each step's
    learning (e.g. to copy the weights at checkpoints).

    The environment is seeded once (``env.reset(seed=seed)``); after a termination or
    truncation it is reset without a seed, so its own generator places the robot at a random
    pose.  A collision marks the transition as terminal for anticipation.  Returns the online
    transitions: ``situation``, ``command``, ``next_situation``, ``reward``, ``collision``,
    ``goal_reached``, ``episode_end`` (a reset followed) and ``pose`` (after the step, (steps, 3)).
    """
    if policy not in POLICIES:
        raise ValueError(f"unknown policy {policy!r}; expected one of {POLICIES}")
    record: dict[str, list[Any]] = {key: [] for key in (
        "situation", "command", "next_situation", "reward", "collision", "goal_reached",
        "episode_end", "pose")}
    observation, info = env.reset(seed=seed)
    situation = classify(observation, info["pose"])
    for step in range(steps):
        command = architecture.select(situation, policy, depth)
        observation, reward, terminated, truncated, info = env.step(command)
        next_situation = classify(observation, info["pose"])
        collision = bool(info.get("collision", False))
        architecture.learn(situation, command, next_situation, float(reward), collision)
        ended = bool(terminated or truncated)
        for key, value in (("situation", situation), ("command", command),
                           ("next_situation", next_situation), ("reward", float(reward)),
                           ("collision", collision),
                           ("goal_reached", bool(info.get("goal_reached", False))),
                           ("episode_end", ended), ("pose", np.array(info["pose"], float))):
            record[key].append(value)
        if ended:
            observation, info = env.reset()
            situation = classify(observation, info["pose"])
        else:
            situation = next_situation
        if after_step is not None:
            after_step(step + 1)
        if progress is not None:
            progress.update(step + 1)
    if progress is not None:
        progress.close()
    return _as_arrays(record)


def replay_online(
    architecture: SensorimotorArchitecture,
    transitions: Mapping[str, np.ndarray],
    reward: RewardConfig,
) -> dict[str, np.ndarray]:
    """Learn from recorded exploration steps under ``reward``, as :func:`train_online` would.

    Under the ``exploration`` policy the online path -- the situations, the commands, the
    collisions, the poses and the resets -- does not depend on the reward: the policy picks
    the least-tried command, its generator is drawn only on ties of the visit counts, and the
    visit counts follow from the path alone.  So an architecture in the state another one was
    in before :func:`train_online` (the same random transitions, the same seed), whatever their
    rewards, learns the same steps again without simulating them: ``transitions`` (what
    :func:`train_online` returned, e.g. :func:`recorded_online` of a saved architecture) are
    learned in order, each step's reward recomputed under ``reward`` and a collision terminal.
    The architecture ends in the state, and the result is the record, that
    :func:`train_online` with the ``exploration`` policy under ``reward`` gives (to the bit).

    Every recorded command is checked against the one the exploration policy picks here (which
    also draws the generator as the simulation did): a record of another policy, seed or
    random walk is refused with ``ValueError`` rather than replayed into a wrong result.
    """
    record = _as_arrays(dict(transitions))
    situations, commands = record["situation"], record["command"]
    visits = architecture.visits_.copy()
    for step, (situation, command) in enumerate(zip(situations, commands, strict=True)):
        chosen = architecture._least_tried(visits[situation])
        if chosen != command:
            raise ValueError(
                f"step {step}: the record has command {command} in situation {situation}, the "
                f"exploration policy picks {chosen}: not this architecture's exploration path "
                "(another policy, seed or random walk), so it cannot be replayed")
        visits[situation, command] += 1
    record["reward"] = reward.of_steps(commands, record["collision"], dtype=np.float64)
    architecture.learn_batch(situations, commands, record["next_situation"], record["reward"],
                             terminals=record["collision"])
    return record


def online_arrays(online: Mapping[str, np.ndarray]) -> dict[str, np.ndarray]:
    """:func:`train_online`'s record as the ``online_*`` arrays of a saved architecture."""
    return {f"{ONLINE_PREFIX}{key}": value for key, value in online.items()}


def recorded_online(arrays: Mapping[str, np.ndarray]) -> dict[str, np.ndarray]:
    """The online record kept in a saved architecture's arrays (:func:`online_arrays`)."""
    return {key.removeprefix(ONLINE_PREFIX): value for key, value in arrays.items()
            if key.startswith(ONLINE_PREFIX)}


def _as_arrays(record: Mapping[str, Any]) -> dict[str, np.ndarray]:
    dtypes = {"situation": np.int64, "command": np.int64, "next_situation": np.int64,
              "reward": float, "collision": bool, "goal_reached": bool, "episode_end": bool,
              "pose": float}
    if set(record) != set(dtypes):
        raise ValueError(f"an online record has the keys {sorted(dtypes)}, not {sorted(record)}")
    arrays = {key: np.asarray(values, dtype=dtypes[key]) for key, values in record.items()}
    arrays["pose"] = arrays["pose"].reshape(-1, 3)
    return arrays
