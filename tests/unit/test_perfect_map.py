"""The perfect-map control: its cell is a deterministic function of the pose that decides which
command's next step collides, and it learns through the nets' own sensorimotor functions."""

from __future__ import annotations

import numpy as np
import pytest

from mcng.learning import sensorimotor
from mcng.learning.nets import build_situation_map
from mcng.learning.perfect_map import PerfectMap
from mcng.learning.sensorimotor import SensorimotorArchitecture, learn_random_walk, train_online
from mcng.world.collect import collect_random_walk
from mcng.world.commands import COMMANDS, STRAIGHT
from mcng.world.env import KheperaEnv
from mcng.world.reward import RewardConfig
from mcng.world.robot import Robot
from mcng.world.scenario import default_scenario_path, load_scenario

TURNS, EDGES = (-4, -1, 0, 1, 4), (1, 5)
# Where each command moves, among TURNS: left +1 turn, straight 0, right -1.
COMMAND_DIRECTION = {0: TURNS.index(1), 1: TURNS.index(0), 2: TURNS.index(-1)}


@pytest.fixture(scope="module")
def scenario():
    return load_scenario(default_scenario_path())


@pytest.fixture(scope="module")
def perfect(scenario):
    return PerfectMap(scenario, None, TURNS, EDGES)


def test_the_cell_is_a_deterministic_function_of_the_pose(scenario, perfect):
    """Guards the control's premise: the same pose is the same situation, whatever the map
    object, the order of the queries or what the robot saw."""
    other = PerfectMap(scenario, None, TURNS, EDGES)
    poses = [(0.2, 0.5, 0.0), (1.8, 1.16, 2.0943951023931953), (1.0, 0.7, -2.5)]
    first = [perfect.cell(pose) for pose in poses]
    assert [other.cell(pose) for pose in reversed(poses)] == first[::-1]
    assert perfect.classify(np.zeros(8), poses[1]) == perfect.classify(np.ones(8), poses[1])
    assert list(perfect.situations(np.zeros((3, 8)), np.array(poses))) == first
    assert perfect.n_situations == 3 ** 5


def test_a_near_wall_ahead_and_free_space_are_different_cells(perfect):
    """Guards that the cell reads the geometry: facing the left wall from 2 cm is not the open
    floor, and its straight bin says the next straight step collides."""
    facing_wall = (0.0275 + 0.01, 0.7, np.pi)
    open_floor = (1.0, 0.35, np.pi)
    assert perfect.cell(facing_wall) != perfect.cell(open_floor)
    assert perfect.bins(facing_wall)[TURNS.index(0)] == 0
    assert list(perfect.bins(open_floor)) == [len(EDGES)] * len(TURNS)
    # Turning the same pose away from the wall changes the cell too.
    assert perfect.cell(facing_wall) != perfect.cell((*facing_wall[:2], 0.0))


def test_cell_bins_inverts_the_cell(perfect):
    cells = np.arange(perfect.n_situations)
    bins = perfect.cell_bins(cells)
    assert bins.shape == (perfect.n_situations, len(TURNS))
    np.testing.assert_array_equal(bins @ (perfect.n_bins ** np.arange(len(TURNS))), cells)


def test_the_cell_decides_whether_each_commands_next_step_collides(scenario, perfect):
    """The faithfulness the control rests on: over random free poses, a command's next step
    collides in the simulator exactly when its direction's bin is 0."""
    robot = Robot(scenario)
    rng = np.random.default_rng(7)
    checked = {True: 0, False: 0}
    while min(checked.values()) < 40:
        # Near the walls and obstacles as often as in the open: poses hug the left wall.
        pose = (rng.uniform(0.028, 0.08), rng.uniform(0.05, 1.35), rng.uniform(-np.pi, np.pi))
        if robot.placement_problem(pose) is not None:
            continue
        bins = perfect.bins(pose)
        for command in COMMANDS:
            robot.set_pose(pose)
            collided = robot.step(command)
            assert collided == (bins[COMMAND_DIRECTION[command]] == 0), (pose, command)
            checked[collided] += 1


def test_the_edges_and_turns_are_checked(scenario):
    with pytest.raises(ValueError, match="edges_steps must be positive and increase"):
        PerfectMap(scenario, None, TURNS, (5, 1))
    with pytest.raises(ValueError, match="turns must be distinct"):
        PerfectMap(scenario, None, (0, 0), EDGES)


@pytest.fixture(scope="module")
def walk():
    return collect_random_walk(400, seed=3, respawn_after=3)


def test_the_perfect_map_learns_through_the_nets_functions(scenario, walk):
    """The control goes through the nets' sensorimotor learning (learn_random_walk, then
    train_online in the simulator) with situations read from the poses; a collision is learned
    only where the cell says the command's next step collides."""
    perfect = build_situation_map({"map": "perfect", "turns": list(TURNS),
                                   "edges_steps": list(EDGES)}, None, scenario, None)
    assert isinstance(perfect, PerfectMap)
    architecture = SensorimotorArchitecture(perfect.n_situations, random_state=0)
    learn_random_walk(architecture, walk, perfect, RewardConfig())
    assert architecture.visits_.sum() == len(walk["actions"])
    cells = perfect.situations(walk["observations"], walk["poses"])
    np.testing.assert_array_equal(
        np.bincount(cells, minlength=perfect.n_situations),
        architecture.visits_.sum(axis=1))
    env = KheperaEnv(scenario, terminate_on_collision=True)
    online = train_online(architecture, env, perfect.classify, 300, "exploration", seed=5)
    np.testing.assert_array_equal(online["next_situation"],
                                  [perfect.cell(pose) for pose in online["pose"]])
    assert architecture.visits_.sum() == len(walk["actions"]) + 300
    # Faithful: every learned collision of a command came from a cell whose bin in that
    # command's direction is 0, and a straight step from any other cell never collided.
    collided = architecture.termination_.max(axis=2) > 0
    assert collided.any()
    bins = perfect.cell_bins(np.arange(perfect.n_situations))
    for command in COMMANDS:
        assert not (collided[:, command] & (bins[:, COMMAND_DIRECTION[command]] > 0)).any()
    tried_straight = architecture.visits_[:, STRAIGHT] > 0
    assert (tried_straight & (bins[:, COMMAND_DIRECTION[STRAIGHT]] > 0)).any()


def test_a_gas_map_gives_the_gas_winners_for_the_walk(walk):
    """The gas's situation map is its winners for the views, whatever the poses."""
    from mcng.learning.gas import NeuralGas

    gas = NeuralGas.from_prototypes(walk["observations"][::40])
    gas_map = sensorimotor.GasMap(gas)
    np.testing.assert_array_equal(
        gas_map.situations(walk["observations"], np.zeros_like(walk["poses"])),
        gas.predict(walk["observations"]))
    assert gas_map.classify(walk["observations"][5], walk["poses"][5]) == gas.predict(
        walk["observations"][5:6])[0]
    assert gas_map.n_situations == gas.n_units
