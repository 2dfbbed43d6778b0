"""Learning rules, action selection and anticipation of the sensorimotor architecture."""

from __future__ import annotations

import gymnasium as gym
import numpy as np
import pytest
from architectures import trap_architecture

from mcng.learning import sensorimotor
from mcng.learning.gas import NeuralGas
from mcng.learning.sensorimotor import SensorimotorArchitecture, classifier_from_gas, train_online
from mcng.world.collect import collect_random_walk
from mcng.world.commands import LEFT, N_COMMANDS, RIGHT, STRAIGHT, TIE_TOLERANCE
from mcng.world.env import KheperaEnv
from mcng.world.reward import RewardConfig


class CorridorEnv(gym.Env):
    """Cells 0..length-1 in a row; straight moves one cell on, turns stay; the last cell is a wall.

    Straight earns 1.0, a turn 0.5; moving straight from the last cell collides (-1.0, the
    move is undone, the episode ends).  A reset without options starts at a random cell.
    """

    def __init__(self, length: int = 6) -> None:
        self.length = length
        self.observation_space = gym.spaces.Box(0.0, 1.0, (8,), np.float32)
        self.action_space = gym.spaces.Discrete(3)
        self.cell = 0

    def _obs(self) -> np.ndarray:
        obs = np.zeros(8, np.float32)
        obs[0] = self.cell / (self.length - 1)
        return obs

    def reset(self, *, seed=None, options=None):
        super().reset(seed=seed)
        self.cell = int(self.np_random.integers(self.length))
        return self._obs(), {"pose": np.array([self.cell, 0.0, 0.0])}

    def step(self, action):
        collision = action == STRAIGHT and self.cell == self.length - 1
        if action == STRAIGHT and not collision:
            self.cell += 1
        reward = -1.0 if collision else (1.0 if action == STRAIGHT else 0.5)
        info = {"pose": np.array([self.cell, 0.0, 0.0]), "collision": bool(collision),
                "goal_reached": False}
        return self._obs(), reward, bool(collision), False, info


def corridor_classify(length: int):
    return lambda obs, pose: round(float(obs[0]) * (length - 1))


# ---------------------------------------------------------------------- learning rules


def test_competence_equals_observed_transition_frequencies():
    rng = np.random.default_rng(3)
    arch = SensorimotorArchitecture(4, random_state=0)
    targets = rng.choice(4, size=500, p=[0.6, 0.3, 0.1, 0.0])
    arch.learn_batch(np.zeros(500, int), np.full(500, STRAIGHT), targets, np.ones(500))
    expected = np.bincount(targets, minlength=4) / 500
    np.testing.assert_allclose(arch.competence_[0, STRAIGHT], expected, atol=1e-12)
    assert arch.competence_[0, STRAIGHT].sum() == pytest.approx(1.0)
    assert arch.visits_[0, STRAIGHT] == 500
    # Commands never tried predict nothing.
    assert np.all(arch.competence_[0, LEFT] == 0.0)


def test_evaluation_is_running_mean_per_transition():
    arch = SensorimotorArchitecture(3, random_state=0)
    for r in (1.0, 0.5, -1.0, 0.5):
        arch.learn(0, RIGHT, 2, r)
    arch.learn(0, RIGHT, 1, 0.2)
    assert arch.evaluation_[0, RIGHT, 2] == pytest.approx(0.25)
    assert arch.evaluation_[0, RIGHT, 1] == pytest.approx(0.2)
    assert arch.action_values(0)[RIGHT] == pytest.approx(0.8 * 0.25 + 0.2 * 0.2)


def test_eta_min_forgets_but_keeps_a_probability_vector():
    arch = SensorimotorArchitecture(2, eta_min=0.1, random_state=0)
    for _ in range(50):
        arch.learn(0, STRAIGHT, 0, 1.0)
    for _ in range(50):
        arch.learn(0, STRAIGHT, 1, 1.0)
    row = arch.competence_[0, STRAIGHT]
    assert row.sum() == pytest.approx(1.0)
    # Sample averages would give 0.5/0.5; forgetting tracks the recent target.
    assert row[1] > 0.99


def test_always_colliding_command_ends_with_the_lowest_value():
    """A random walk in which 'right' always collides and the others are safe."""
    rng = np.random.default_rng(11)
    n, n_states = 3000, 5
    situations = rng.integers(n_states, size=n)
    commands = rng.integers(3, size=n)
    next_situations = rng.integers(n_states, size=n)
    collide = commands == RIGHT
    rewards = np.where(collide, -1.0, np.where(commands == STRAIGHT, 1.0, 0.5))
    arch = SensorimotorArchitecture(n_states, random_state=0)
    arch.learn_batch(situations, commands, next_situations, rewards, terminals=collide)
    for depth in (1, 3):
        q = arch.q_values(depth)
        assert np.all(q.argmin(axis=1) == RIGHT)
        assert np.all(q.argmax(axis=1) == STRAIGHT)
    assert np.allclose(arch.termination_[:, RIGHT][arch.transition_counts_[:, RIGHT] > 0], 1.0)


def test_untried_commands_are_valued_at_untried_value_per_step():
    arch = SensorimotorArchitecture(2, discount=0.5, untried_value=0.2, random_state=0)
    arch.learn(0, STRAIGHT, 1, 1.0)
    assert arch.action_values(0, 1)[LEFT] == pytest.approx(0.2)
    assert arch.action_values(0, 3)[LEFT] == pytest.approx(0.2 * (1 + 0.5 + 0.25))
    # Straight leads to assembly 1 where nothing was tried: 1 + 0.5 * (0.2 * 1.5) at depth 3.
    assert arch.action_values(0, 3)[STRAIGHT] == pytest.approx(1.0 + 0.5 * 0.2 * 1.5)



def _textbook_q(arch: SensorimotorArchitecture, depth: int) -> np.ndarray:
    """The module docstring's recursion, written out as plainly as it reads."""
    tried = arch.visits_ > 0
    continuation = arch.discount * arch.competence_ * (1.0 - arch.termination_)
    immediate = np.einsum("iaj,iaj->ia", arch.competence_, arch.evaluation_)
    value = np.zeros(arch.n_assemblies)
    for d in range(1, depth + 1):
        q = immediate + continuation @ value
        q[~tried] = arch.untried_value * float(np.sum(arch.discount ** np.arange(d)))
        value = q.max(axis=1)
    return q


@pytest.mark.parametrize("untried_share", [0.0, 0.3])
def test_anticipation_is_the_recursion_bit_for_bit(untried_share):
    """The reactive policy recomputes Q at every online step, so Q is computed without the
    per-depth and masked work (cached horizon weights, flat indices of untried commands);
    the values must stay those of the plain recursion, to the bit."""
    rng = np.random.default_rng(3)
    n_states, n = 30, 4000
    arch = SensorimotorArchitecture(n_states, discount=0.9, untried_value=0.1, random_state=0)
    situations, commands = rng.integers(n_states, size=n), rng.integers(3, size=n)
    never_tried = rng.random((n_states, 3)) < untried_share
    keep = ~never_tried[situations, commands]
    arch.learn_batch(situations[keep], commands[keep], rng.integers(n_states, size=n)[keep],
                     rng.choice([1.0, 0.5, -1.0], size=n)[keep], rng.random(n)[keep] < 0.1)
    assert (arch.visits_ == 0).any() == (untried_share > 0)
    for step in range(40):
        for depth in (1, 2, 5, 8):
            np.testing.assert_array_equal(arch.q_values(depth), _textbook_q(arch, depth))
        i = step % n_states
        arch.learn(i, arch.select_reactive(i, 5), int(rng.integers(n_states)), 0.5,
                   bool(step % 7 == 0))


# ---------------------------------------------------------------------- selection


def test_exploration_equalises_visits():
    arch = SensorimotorArchitecture(2, random_state=5)
    for _ in range(31):
        a = arch.select_exploration(0)
        arch.learn(0, a, 1, 1.0)
        assert arch.visits_[0].max() - arch.visits_[0].min() <= 1
    assert sorted(arch.visits_[0]) == [10, 10, 11]


def test_reactive_depth_one_is_argmax_of_expected_evaluation():
    arch = SensorimotorArchitecture(3, random_state=0)
    arch.learn_batch([0, 0, 0, 0], [STRAIGHT, STRAIGHT, LEFT, RIGHT], [1, 2, 1, 2],
                     [1.0, -1.0, 0.5, 0.4])
    np.testing.assert_allclose(arch.action_values(0, 1), [0.5, 0.0, 0.4])
    assert arch.select_reactive(0, depth=1) == LEFT


def test_anticipation_avoids_a_trap_that_depth_one_walks_into():
    arch = trap_architecture()
    assert arch.select_reactive(0, depth=1) == STRAIGHT
    assert arch.select_reactive(0, depth=2) == LEFT
    assert arch.select_reactive(0, depth=4) == LEFT
    q2 = arch.action_values(0, 2)
    assert q2[STRAIGHT] == pytest.approx(1.0 + 0.9 * -1.0)  # every way out of 1 collides
    assert q2[LEFT] == pytest.approx(0.5 + 0.9 * 1.0)


def test_terminal_flag_stops_cumulation_after_a_collision():
    arch = trap_architecture()
    plain = SensorimotorArchitecture.from_arrays(
        {**arch.to_arrays(), "termination": np.zeros_like(arch.termination_)})
    # Without the flag the sequence would continue from 3 (0.5 per step) after the collision.
    assert plain.action_values(1, 2)[STRAIGHT] == pytest.approx(-1.0 + 0.9 * 0.5)
    assert arch.action_values(1, 2)[STRAIGHT] == pytest.approx(-1.0)


def test_same_seed_same_choices_and_different_seed_different_ties():
    def choices(seed):
        arch = SensorimotorArchitecture(3, random_state=seed)
        return [arch.select_reactive(i % 3, depth=2) for i in range(60)]

    assert choices(7) == choices(7)
    assert choices(7) != choices(8)


def test_selection_is_numpys_argmin_and_argmax_with_rng_choice_on_ties():
    # The selection rules written with NumPy's reductions and Generator.choice, as they were
    # before the list form: every choice and the generator's state after each are the same,
    # for random counts and values with ties of every size (values within the tolerance too).
    def least_tried(counts, rng):
        candidates = np.flatnonzero(counts == counts.min())
        return int(candidates[0]) if candidates.size == 1 else int(rng.choice(candidates))

    def best_valued(values, rng):
        candidates = np.flatnonzero(values >= values.max() - 1e-12)
        return int(candidates[0]) if candidates.size == 1 else int(rng.choice(candidates))

    data = np.random.default_rng(0)
    arch = SensorimotorArchitecture(40, random_state=11)
    reference = np.random.default_rng(11)
    arch.visits_[:] = data.integers(0, 3, size=arch.visits_.shape)
    q = data.choice([-1.0, 0.5, 0.5 + 5e-13, 0.5 + 1e-11, 1.0], size=(40, N_COMMANDS))
    arch._q_by_depth[1] = q
    ties = 0
    for _ in range(50):
        for i in range(40):
            assert arch.select_exploration(i) == least_tried(arch.visits_[i], reference)
            assert arch.select_reactive(i) == best_valued(q[i], reference)
            assert arch.rng.bit_generator.state == reference.bit_generator.state
            ties += (arch.visits_[i] == arch.visits_[i].min()).sum() > 1
    assert ties > 500  # the generator was drawn, on ties of two and of three

def test_a_best_value_too_large_for_the_tolerance_to_lower_is_still_chosen():
    """Guards ``>=`` in the reactive tie rule: the tolerance is absolute, and once the values
    are large (a reward of 1e5 is a valid config) ``best - TIE_TOLERANCE`` rounds back to
    ``best``, so a strict ``>`` would leave no candidate at all."""
    big = 1e5
    assert big - TIE_TOLERANCE == big  # the case this test is about
    arch = SensorimotorArchitecture(2, random_state=0)
    arch.learn(0, STRAIGHT, 1, big)
    # Q_1(0, straight) = 1 * 1e5; left and right are untried, valued at untried_value = 0.
    assert arch.select_reactive(0) == STRAIGHT
    arch.learn(1, LEFT, 0, big)
    arch.learn(1, RIGHT, 0, big)
    assert {arch.select_reactive(1) for _ in range(40)} == {LEFT, RIGHT}


def test_the_default_depth_is_the_reactive_rule():
    """Guards the ``depth = 1`` defaults: without a depth, Q and the choice are the reactive
    rule's, ``Q_1``, which in the trap differs from any deeper anticipation."""
    arch = trap_architecture()
    # Q_1(0, .) = w^c w^r of the one transition learned per command.
    expected = np.zeros(N_COMMANDS)
    expected[[LEFT, STRAIGHT, RIGHT]] = [0.5, 1.0, 0.4]
    np.testing.assert_array_equal(arch.q_values()[0], expected)
    np.testing.assert_array_equal(arch.action_values(0), expected)
    assert arch.select_reactive(0) == arch.select(0, "reactive") == STRAIGHT
    assert arch.select_reactive(0, depth=2) == LEFT  # not vacuous: depth matters here


def test_round_trip_through_arrays():
    arch = trap_architecture()
    copy = SensorimotorArchitecture.from_arrays(arch.to_arrays(), random_state=1)
    for depth in (1, 2, 5):
        np.testing.assert_array_equal(copy.q_values(depth), arch.q_values(depth))
    np.testing.assert_array_equal(copy.visits_, arch.visits_)
    assert copy.discount == arch.discount


def test_invalid_arguments_are_rejected():
    arch = SensorimotorArchitecture(2)
    with pytest.raises(ValueError):
        arch.q_values(0)
    with pytest.raises(ValueError):
        arch.select(0, "greedy")
    with pytest.raises(ValueError):
        arch.learn_batch([0, 1], [0], [1, 1], [1.0, 1.0])


@pytest.mark.parametrize(("keyword", "value"), [
    ("discount", -0.1), ("discount", np.nextafter(1.0, 2.0)), ("discount", 1.5),
    ("eta_min", -0.1), ("eta_min", np.nextafter(1.0, 2.0)), ("eta_min", 1.5)])
def test_rates_outside_zero_to_one_are_refused(keyword, value):
    """Guards the ranges of ``discount`` and ``eta_min``: [0, 1], both ends included."""
    with pytest.raises(ValueError, match=rf"{keyword} must lie in \[0, 1\]"):
        SensorimotorArchitecture(2, **{keyword: value})
    for allowed in (0.0, 1.0):
        assert getattr(SensorimotorArchitecture(2, **{keyword: allowed}), keyword) == allowed


def learn_as_written(arch: SensorimotorArchitecture, i, a, j, r, terminal) -> None:
    """The learning rules of the module docstring, step by step in NumPy (the reference)."""
    arch.visits_[i, a] += 1
    arch.transition_counts_[i, a, j] += 1
    eta_c = max(1.0 / arch.visits_[i, a], arch.eta_min)
    eta_r = max(1.0 / arch.transition_counts_[i, a, j], arch.eta_min)
    row = arch.competence_[i, a]
    row *= 1.0 - eta_c
    row[j] += eta_c
    arch.evaluation_[i, a, j] += eta_r * (r - arch.evaluation_[i, a, j])
    arch.termination_[i, a, j] += eta_r * (float(terminal) - arch.termination_[i, a, j])


@pytest.mark.parametrize("eta_min", [0.0, 0.05])
def test_compiled_learning_equals_the_rules_as_written_bit_for_bit(eta_min):
    rng = np.random.default_rng(3)
    n, size = 4000, 7  # few assemblies, so that counts grow and rates get small
    transitions = (rng.integers(0, size, n), rng.integers(0, 3, n), rng.integers(0, size, n),
                   rng.choice([1.0, 0.5, -1.0], n).astype(np.float32), rng.random(n) < 0.1)
    single, reference = (SensorimotorArchitecture(size, eta_min=eta_min) for _ in range(2))
    batch = SensorimotorArchitecture(size, eta_min=eta_min).learn_batch(
        *transitions[:4], terminals=transitions[4])
    for i, a, j, r, t in zip(*transitions, strict=True):
        single.learn(i, a, j, float(r), bool(t))
        learn_as_written(reference, int(i), int(a), int(j), float(r), bool(t))
    for arch in (batch, single):
        for key, value in reference.to_arrays().items():
            np.testing.assert_array_equal(arch.to_arrays()[key], value, err_msg=key)


def test_learning_refuses_situations_and_commands_out_of_range():
    arch = SensorimotorArchitecture(3)
    for transition in ((3, 0, 0), (0, 3, 0), (0, 0, -1)):
        with pytest.raises(IndexError):
            arch.learn(*transition, 1.0)
        with pytest.raises(IndexError):
            arch.learn_batch(*([v] for v in transition), [1.0])
    assert arch.visits_.sum() == 0  # nothing was learned from a refused batch


@pytest.mark.parametrize("transition", [(5, 0, 0), (8, 0, 0), (0, 4, 0), (0, 6, 0),
                                        (0, 0, 5), (0, 0, 8)])
def test_learn_refuses_every_index_past_the_end(transition):
    """Guards the range check of ``learn``: an index beyond the last one, not only the one
    just past it, is refused before the compiled kernel (which does not check bounds)."""
    arch = SensorimotorArchitecture(4, n_commands=3)
    with pytest.raises(IndexError, match=r"outside the 4 assemblies and 3 commands"):
        arch.learn(*transition, 1.0)
    assert arch.visits_.sum() == 0


def test_learn_batch_names_the_last_valid_index():
    """Guards the message of the batch range check: it names the largest index allowed."""
    arch = SensorimotorArchitecture(4, n_commands=3)
    for name, transition in (("situations", (4, 0, 0)), ("commands", (0, 3, 0)),
                             ("next_situations", (0, 0, 4))):
        last = 2 if name == "commands" else 3
        with pytest.raises(IndexError, match=rf"^{name} must lie in 0 … {last}$"):
            arch.learn_batch(*([v] for v in transition), [1.0])


def test_learn_batch_refuses_situations_that_are_not_one_dimensional():
    """Guards the shape check of ``learn_batch``: a 2-D situations array used to pass it (only
    the other arrays were compared with its first axis) and fail inside the compiled kernel."""
    arch = SensorimotorArchitecture(3)
    with pytest.raises(ValueError, match="all transition arrays must be 1-D"):
        arch.learn_batch([[0, 1], [1, 0]], [0, 0], [1, 1], [1.0, 1.0])
    assert arch.visits_.sum() == 0


def test_cached_q_values_follow_learning():
    arch = trap_architecture()
    fresh = SensorimotorArchitecture.from_arrays(arch.to_arrays())
    q5 = arch.q_values(5)
    assert arch.q_values(5) is q5  # computed once per depth ...
    assert not q5.flags.writeable
    arch.learn(0, STRAIGHT, 1, -1.0, terminal=True)  # ... until learning changes the weights
    fresh.learn(0, STRAIGHT, 1, -1.0, terminal=True)
    assert arch.q_values(5) is not q5
    np.testing.assert_array_equal(arch.q_values(5), fresh.q_values(5))
    arch.learn_batch([1], [LEFT], [0], [0.5])
    fresh.learn_batch([1], [LEFT], [0], [0.5])
    for depth in (1, 3, 5):
        np.testing.assert_array_equal(arch.q_values(depth), fresh.q_values(depth))


def test_classifier_of_a_neural_gas_is_its_predict():
    from mcng.learning.gas import NeuralGas

    rng = np.random.default_rng(0)
    prototypes = rng.random((30, 8))
    prototypes[7] = prototypes[3]  # a tie: the lower index wins, as in predict
    gas = NeuralGas.from_prototypes(prototypes)
    classify = classifier_from_gas(gas)
    observations = np.vstack([rng.random((500, 8)), prototypes]).astype(np.float32)
    labels = [classify(observation) for observation in observations]
    np.testing.assert_array_equal(labels, gas.predict(observations))
    assert classify(prototypes[7].astype(np.float32)) == gas.predict(prototypes[7:8])[0]


# ---------------------------------------------------------------------- online training


def test_train_online_exploration_learns_every_step_and_resets_on_collision():
    length = 5
    env = CorridorEnv(length)
    arch = SensorimotorArchitecture(length, random_state=0)
    out = train_online(arch, env, corridor_classify(length), 300, "exploration", seed=4)
    assert out["command"].shape == (300,) and out["pose"].shape == (300, 3)
    assert arch.visits_.sum() == 300
    # Every collision was an episode end, and a reset followed it.
    assert np.all(out["episode_end"][out["collision"]])
    ends = np.flatnonzero(out["episode_end"][:-1])
    assert ends.size > 0
    # Exploration equalises visits within each situation visited often.
    busy = arch.visits_.sum(axis=1) >= 9
    spread = arch.visits_[busy].max(axis=1) - arch.visits_[busy].min(axis=1)
    assert np.all(spread <= 1)
    # The wall command ends up worst at the wall.
    assert arch.q_values(1)[length - 1].argmin() == STRAIGHT


def test_train_online_is_deterministic_given_seeds():
    def run():
        arch = SensorimotorArchitecture(5, random_state=2)
        out = train_online(arch, CorridorEnv(5), corridor_classify(5), 120, "reactive", seed=9,
                           depth=2)
        return out, arch

    (a, arch_a), (b, arch_b) = run(), run()
    for key in a:
        np.testing.assert_array_equal(a[key], b[key])
    np.testing.assert_array_equal(arch_a.competence_, arch_b.competence_)


def test_train_online_continues_from_the_next_situation_and_resets_only_after_an_end():
    """Guards the reset branch of ``train_online``: a step that did not end the episode is
    followed from the situation it reached; only an ended one is followed by a reset."""
    class CountingResets(CorridorEnv):
        resets = 0

        def reset(self, *, seed=None, options=None):
            self.resets += 1
            return super().reset(seed=seed, options=options)

    env = CountingResets(5)
    arch = SensorimotorArchitecture(5, random_state=0)
    out = train_online(arch, env, corridor_classify(5), 200, "exploration", seed=2)
    ended = out["episode_end"]
    assert ended[:-1].any() and not ended[:-1].all()
    go_on = np.flatnonzero(~ended[:-1])
    np.testing.assert_array_equal(out["situation"][go_on + 1], out["next_situation"][go_on])
    assert env.resets == 1 + ended.sum()  # the seeded reset, then one per episode end


def test_train_online_reports_progress():
    class Recorder:
        def __init__(self):
            self.done, self.closed = [], False

        def update(self, done):
            self.done.append(done)

        def close(self):
            self.closed = True

    progress = Recorder()
    arch = SensorimotorArchitecture(5, random_state=0)
    train_online(arch, CorridorEnv(5), corridor_classify(5), 10, "exploration", 0,
                 progress=progress)
    assert progress.done[-1] == 10 and progress.closed


# ---------------------------------------------------------------------- replaying online steps

# The default's reward and the sensitivity run's two reward variants' values at once.
REWARD_A = {"straight": 1.0, "turn": 0.5, "collision": -1.0}
REWARD_B = {"straight": 1.0, "turn": 0.8, "collision": -5.0}
ONLINE_STEPS = 400


@pytest.fixture(scope="module")
def khepera_walk_and_gas():
    """A short random walk in the paper's arena and a gas on its views (as train_sensorimotor
    gets them from collect and train_gas)."""
    walk = collect_random_walk(300, seed=4)
    gas = NeuralGas.from_prototypes(walk["observations"][::25])
    return walk, gas


def khepera_architecture(walk, gas, reward: dict, random_state: int = 11):
    """An architecture after train_sensorimotor's random transitions under ``reward``."""
    architecture = SensorimotorArchitecture(gas.n_units, random_state=random_state)
    return sensorimotor.learn_random_walk(architecture, walk, sensorimotor.GasMap(gas),
                                          RewardConfig.from_dict(reward))


def test_a_random_transition_earns_what_the_env_pays_for_the_same_step(khepera_walk_and_gas):
    """The walk's steps are learned under the stage's reward in the env's float64: a turn of
    0.8 is 0.8 in a random transition as in an online step, not float32's 0.800000011920929."""
    walk, gas = khepera_walk_and_gas
    reward = RewardConfig.from_dict(REWARD_B)
    architecture = khepera_architecture(walk, gas, REWARD_B)
    learned = architecture.transition_counts_ > 0
    paid = {(command, collided): reward(command, collided)
            for command in (LEFT, STRAIGHT, RIGHT) for collided in (False, True)}
    # Every transition that only ever turned without a collision holds the env's turn value.
    turned = learned[:, [LEFT, RIGHT], :] & (architecture.termination_[:, [LEFT, RIGHT], :] == 0)
    assert turned.any()
    assert set(architecture.evaluation_[:, [LEFT, RIGHT], :][turned]) == {paid[(LEFT, False)]}
    assert paid[(LEFT, False)] == 0.8 != float(np.float32(0.8))


def simulated(walk, gas, reward: dict, policy: str = "exploration"):
    """train_sensorimotor's online steps in the simulator under ``reward``."""
    architecture = khepera_architecture(walk, gas, reward)
    env = KheperaEnv(terminate_on_collision=True, reward=reward)
    online = train_online(architecture, env, classifier_from_gas(gas), ONLINE_STEPS, policy,
                          seed=5)
    return architecture, online


def test_replaying_exploration_steps_under_another_reward_equals_simulating_them(
        khepera_walk_and_gas):
    walk, gas = khepera_walk_and_gas
    _, recorded = simulated(walk, gas, REWARD_A)
    expected_architecture, expected = simulated(walk, gas, REWARD_B)
    architecture = khepera_architecture(walk, gas, REWARD_B)
    # Through the saved arrays, as the workflow hands the record over.
    replayed = sensorimotor.replay_online(
        architecture, sensorimotor.recorded_online(sensorimotor.online_arrays(recorded)),
        RewardConfig.from_dict(REWARD_B))
    # Not vacuous: the steps collide and turn, so the rewards (and what is learned) differ.
    assert recorded["collision"].any() and (recorded["command"] != STRAIGHT).any()
    assert not np.array_equal(recorded["reward"], expected["reward"])
    assert set(replayed) == set(expected)
    for key in expected:
        assert replayed[key].dtype == expected[key].dtype, key
        assert np.array_equal(replayed[key], expected[key]), key
    arrays, expected_arrays = architecture.to_arrays(), expected_architecture.to_arrays()
    assert set(arrays) == set(expected_arrays)
    for key in expected_arrays:
        assert arrays[key].dtype == expected_arrays[key].dtype, key
        assert np.array_equal(arrays[key], expected_arrays[key]), key
    assert not np.array_equal(arrays["evaluation"],
                              simulated(walk, gas, REWARD_A)[0].to_arrays()["evaluation"])
    # The tie-breaks drew the generator as the simulation did (and it was drawn at all).
    assert (architecture.rng.bit_generator.state
            == expected_architecture.rng.bit_generator.state
            != np.random.default_rng(11).bit_generator.state)


def test_a_reactive_record_is_not_replayed(khepera_walk_and_gas):
    # The reactive policy picks by the learned evaluation: its path reads the reward.
    walk, gas = khepera_walk_and_gas
    _, recorded = simulated(walk, gas, REWARD_A, policy="reactive")
    with pytest.raises(ValueError, match="not this architecture's exploration path"):
        sensorimotor.replay_online(khepera_architecture(walk, gas, REWARD_B), recorded,
                      RewardConfig.from_dict(REWARD_B))


def test_an_exploration_record_of_another_seed_is_not_replayed(khepera_walk_and_gas):
    walk, gas = khepera_walk_and_gas
    _, recorded = simulated(walk, gas, REWARD_A)
    other = khepera_architecture(walk, gas, REWARD_B, random_state=12)
    with pytest.raises(ValueError, match=r"step \d+: the record has command"):
        sensorimotor.replay_online(other, recorded, RewardConfig.from_dict(REWARD_B))


def test_an_online_record_with_a_missing_array_is_refused():
    record = {"situation": [0], "command": [0], "next_situation": [0], "reward": [1.0]}
    with pytest.raises(ValueError, match="an online record has the keys"):
        sensorimotor.replay_online(SensorimotorArchitecture(2), record, RewardConfig())


def test_classifier_from_gas_uses_predict_on_one_row():
    class Nearest:
        prototypes = np.array([[0.0] * 8, [1.0] * 8])

        def predict(self, X):
            return np.argmin(((X[:, None, :] - self.prototypes) ** 2).sum(-1), axis=1)

    classify = classifier_from_gas(Nearest())
    assert classify(np.full(8, 0.9, np.float32)) == 1
    assert classify(np.zeros(8, np.float32)) == 0


def test_train_online_copies_poses_that_the_env_mutates_in_place():
    class InPlacePose(CorridorEnv):
        buffer = np.zeros(3)

        def step(self, action):
            obs, reward, terminated, truncated, info = super().step(action)
            self.buffer[:] = info["pose"]
            return obs, reward, terminated, truncated, {**info, "pose": self.buffer}

    arch = SensorimotorArchitecture(5, random_state=0)
    out = train_online(arch, InPlacePose(5), corridor_classify(5), 40, "exploration", seed=1)
    assert np.unique(out["pose"][:, 0]).size > 1


def test_train_online_learns_situation_command_next_situation_and_the_collision_flag():
    """In the corridor, straight from cell i leads to i + 1 and from the last cell collides:
    the learned weights must say so in that order, (situation, command) → next situation."""
    length = 5
    arch = SensorimotorArchitecture(length, random_state=0)
    out = train_online(arch, CorridorEnv(length), corridor_classify(length), 400,
                       "exploration", seed=3)
    for cell in range(length - 1):
        assert arch.visits_[cell, STRAIGHT] > 0, cell
        np.testing.assert_allclose(arch.competence_[cell, STRAIGHT], np.eye(length)[cell + 1])
        np.testing.assert_allclose(arch.competence_[cell, LEFT], np.eye(length)[cell])
    last = length - 1
    assert out["collision"].sum() > 0
    np.testing.assert_allclose(arch.competence_[last, STRAIGHT], np.eye(length)[last])
    assert arch.termination_[last, STRAIGHT, last] == 1.0
    assert arch.evaluation_[last, STRAIGHT, last] == -1.0
    # No other transition ever collided.
    others = np.ones_like(arch.termination_, dtype=bool)
    others[last, STRAIGHT, last] = False
    assert np.all(arch.termination_[others] == 0.0)


@pytest.mark.parametrize("bad", [float("nan"), float("inf"), -float("inf")])
def test_a_non_finite_reward_is_refused_where_it_enters_the_learning(bad):
    """Guards the reward check of learn and learn_batch: a NaN reward used to turn the
    planner's values into NaN silently (every Q value that reaches the transition)."""
    arch = SensorimotorArchitecture(3, random_state=0)
    with pytest.raises(ValueError, match=r"reward of transition \(0, 1\) -> 2: expected a "
                       rf"finite number, got {bad!r}"):
        arch.learn(0, 1, 2, bad)
    with pytest.raises(ValueError, match=rf"rewards\[1\]: expected a finite number, got "
                       rf"{bad!r} \(1 non-finite of 3\)"):
        arch.learn_batch([0, 1, 2], [1, 1, 1], [1, 2, 0], [1.0, bad, 0.5])
    assert not arch.visits_.any()  # refused before anything is learned
    arch.learn_batch([0, 1, 2], [1, 1, 1], [1, 2, 0], [1.0, -1.0, 0.5])
    arch.learn(0, 1, 2, 0.5)
    assert np.isfinite(arch.q_values(depth=3)).all()
    with pytest.raises(ValueError, match="untried_value must be a finite number, got nan"):
        SensorimotorArchitecture(3, untried_value=float("nan"))
