"""Where the experiment's randomness comes from: the statistics' seed, each trial's noise
seed, the redraw of jittered starts; and from where "near" is measured."""

from __future__ import annotations

import math
from types import SimpleNamespace

import numpy as np
import pandas as pd
import pytest
from test_behaviour import compare_claim, seed_trials
from test_trials import StripEnv, always_zero, straight_lover

from mcng.experiment.behaviour import behaviour_table, claim_verdicts, trial_metrics_frame
from mcng.experiment.situations import FREE, sensory_table, situation_kinds
from mcng.experiment.trials import jittered_starts, run_trial_set, trial_starts
from mcng.world.scenario import Obstacle, Scenario

# ---------------------------------------------------------------------- the statistics' seed


def _noisy_seeds() -> pd.DataFrame:
    """20 seeds (more than the exact sign-flip test enumerates) whose rate differences vary
    from seed to seed, so that the bootstrap and the random sign flips both draw."""
    rng = np.random.default_rng(12)
    return pd.concat([seed_trials("mcng1", "right", rng.uniform(0.2, 0.7, 20), 10),
                      seed_trials("ng", "right", rng.uniform(0.3, 0.8, 20), 10)])


def test_the_verdicts_depend_on_the_seed_given_and_on_nothing_else():
    """Guards the seeding of the claims' bootstrap and sign flips (``seed`` to
    ``default_rng(seed)``, passed on to the random sign flips) and of the behaviour table's
    bootstrap: the same seed gives the same intervals and p-values, another seed other ones.
    An unseeded generator fails the first, a fixed one the second."""
    metrics = _noisy_seeds()
    claims = [compare_claim("collided")]

    def run(seed: int) -> tuple[pd.DataFrame, pd.DataFrame]:
        np.random.default_rng().random(7)  # what ran before must not matter
        return (claim_verdicts(metrics, claims, n_bootstrap=300, seed=seed),
                behaviour_table(metrics, n_bootstrap=300, seed=seed))

    (a, table_a), (b, table_b), (c, table_c) = run(4), run(4), run(5)
    pd.testing.assert_frame_equal(a, b)
    pd.testing.assert_frame_equal(table_a, table_b)
    row_a, row_c = a.iloc[0], c.iloc[0]
    assert (row_a.effect_low, row_a.effect_high) != (row_c.effect_low, row_c.effect_high)
    assert row_a.p_value != row_c.p_value
    assert not table_a["collision_low"].equals(table_c["collision_low"])


# ---------------------------------------------------------------------- trials' noise seeds

class RecordingStripEnv(StripEnv):
    """The strip of test_trials, recording the seed of every reset."""

    def __init__(self) -> None:
        super().__init__(half_width=2.5, goal_x=100.0)
        self.scenario = SimpleNamespace(starts={"left": (0.0, 0.0, 0.0),
                                                "right": (0.0, 1.0, 0.0)})
        self.seeds: list[int | None] = []

    def reset(self, *, seed=None, options=None):
        self.seeds.append(seed)
        return super().reset(seed=seed, options=options)


@pytest.mark.parametrize("max_steps", [3, {"left": 2, "right": 7}])
def test_trial_k_of_a_set_resets_with_seed_plus_k(max_steps):
    """Guards each trial's own noise seed: trial k of a set (counted over all sides in order,
    the nominal start first) resets the environment with ``seed + k``, however long the
    trials before it ran."""
    env = RecordingStripEnv()
    starts = {"left": np.zeros((2, 3)), "right": np.array([[0.0, 1.0, 0.0]] * 3)}
    trials = run_trial_set(env, straight_lover(), always_zero, starts, max_steps, seed=11)
    assert env.seeds == [11, 12, 13, 14, 15]
    assert trials.groupby(["side", "start"]).ngroups == 5


# ---------------------------------------------------------------------- jittered starts

def test_a_jittered_start_too_close_to_a_surface_is_drawn_again():
    """Guards the redraw rule: each jittered start is one pose drawn at a time from the
    generator; a pose whose centre is not farther than ``min_clearance`` from every surface
    is dropped and the next draw taken, so the starts are the valid draws in order."""
    scenario = Scenario(1.0, 1.0, 0.05, (), {"left": (0.06, 0.5, 0.0)}, {"left": 0.9})
    min_clearance, std = 0.05, 0.02
    starts = trial_starts(scenario, "left", 30, std, 5.0, min_clearance,
                          np.random.default_rng(3))
    stream = jittered_starts((0.06, 0.5, 0.0), 200, std, 5.0, np.random.default_rng(3))
    valid = stream[[scenario.clearance(x, y)[0] > min_clearance for x, y, _ in stream]]
    np.testing.assert_array_equal(starts[0], (0.06, 0.5, 0.0))
    np.testing.assert_array_equal(starts[1:], valid[:30])
    # The rule was exercised: one of the first 30 draws fell too close to the left wall.
    assert np.flatnonzero(stream[:, 0] <= 0.05)[0] < 30
    assert np.all(starts[1:, 0] > min_clearance)


def test_jittered_starts_that_never_fit_are_refused_naming_the_side():
    scenario = Scenario(1.0, 1.0, 0.05, (), {"left": (0.5, 0.5, 0.0)}, {"left": 0.9})
    with pytest.raises(ValueError, match=r"jittered start 0 of 'left': no free pose in 1000"):
        trial_starts(scenario, "left", 2, 0.01, 5.0, 0.6, np.random.default_rng(0))


# ---------------------------------------------------------------------- near: edge or centre

RADIUS = 0.03
NEAR = 0.05


def test_near_frames_are_measured_from_the_robots_edge():
    """Guards the situations' "near": a frame is near when the robot's *edge* is closer than
    ``near`` to a surface.  Centres 0.06 and 0.07 from the bottom wall are near (edges 0.03
    and 0.04 from it), a centre 0.09 away is not; measured from the centre none would be.
    "Far" likewise: a centre 0.22 from the wall is not beyond 0.2 (its edge is 0.19 away)."""
    scenario = Scenario(1.0, 1.0, 0.05, (), {}, {}, name="strip")
    poses = np.array([[0.5, 0.06, 0.0], [0.5, 0.07, 0.0], [0.5, 0.09, 0.0], [0.5, 0.22, 0.0],
                      [0.5, 0.5, 0.0]])
    kinds = situation_kinds(scenario, poses, RADIUS, NEAR)
    assert [k != FREE for k in kinds] == [True, True, False, False, False]
    table = sensory_table(scenario, {0: {"poses": poses, "collisions": np.zeros(5, bool)}},
                          RADIUS, {"near": NEAR, "far": 0.2, "ahead_deg": 45.0})
    assert table.loc[0, "near_share"] == pytest.approx(2 / 5)
    # Far: the edge beyond 0.2 from everything, only the pose in the middle (edge 0.47 away).
    assert table.loc[0, "far_share"] == pytest.approx(1 / 5)


def test_near_steps_of_an_approach_are_measured_from_the_robots_centre():
    """Guards the behaviour's "near" (near_free_space_share): the approach's steps whose
    *centre* lies within ``near`` of the point the straight run would hit.  A straight trial
    towards a cylinder: the steps counted are exactly those, not those whose edge is."""
    cylinder = Obstacle("C", "cylinder", (0.6, 0.5), 0.1, radius=0.05)
    scenario = Scenario(1.0, 1.0, 0.05, (cylinder,), {}, {})
    step_length, n = 0.021, 20
    x = 0.2 + step_length * np.arange(n)
    frame = pd.DataFrame({
        "net": "ng", "side": "left", "seed": 0, "start": 0, "step": np.arange(n), "x": x,
        "y": 0.5, "heading": 0.0, "command": pd.array([pd.NA, *[1] * (n - 1)], dtype="Int64"),
        "assembly": np.arange(n) % 2, "reward": [np.nan, *[1.0] * (n - 1)],
        "collision": False, "goal_reached": False})
    metrics = trial_metrics_frame(frame, scenario, {"step_length": step_length,
                                                    "radius": RADIUS},
                                  {(0, "ng"): np.array([True, False])}, near=0.1)
    hit_x = 0.6 - 0.05  # the cylinder's nearest point on the line y = 0.5
    run_steps = math.ceil((hit_x - RADIUS - 0.2) / step_length)
    assert metrics.loc[0, "straight_steps"] == run_steps
    approach = x < hit_x
    centre_near = approach & (np.abs(x - hit_x) < 0.1)
    edge_near = approach & (np.abs(x - hit_x) - RADIUS < 0.1)
    assert centre_near.sum() != edge_near.sum()  # the two conventions differ here
    assert metrics.loc[0, "near_steps"] == centre_near.sum()
    assert metrics.loc[0, "near_free_space_share"] == pytest.approx(
        np.mean(np.arange(n)[centre_near] % 2 == 0))
