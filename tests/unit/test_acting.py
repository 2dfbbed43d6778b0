"""Learning the map while acting (mcng.learning.acting): the stream gas and the loop."""

from __future__ import annotations

import math

import numpy as np
import pytest
from test_sensorimotor import CorridorEnv

from mcng.learning.acting import (
    GasStream,
    copies_arrays,
    copies_from_arrays,
    learn_while_acting,
    stream_gas,
)
from mcng.learning.gas import NeuralGas, draw_indices
from mcng.learning.sensorimotor import SensorimotorArchitecture
from mcng.world.commands import STRAIGHT

SCHEDULE = {"lambda_initial": 10.0, "lambda_final": 0.01, "eps_initial": 0.5,
            "eps_final": 0.005}


def feed(gas: GasStream, views: np.ndarray) -> list[int]:
    return [gas.classify(view) for view in views]


def test_a_plain_stream_is_the_neural_gas_of_its_views_bit_for_bit():
    """Within its schedule a plain stream is NG: fed the rows a closed-set gas draws (its code
    book, then its inputs), it ends at that gas's prototypes exactly.  Guards the schedule,
    the kernel's step count and the code book of the stream."""
    data = np.random.default_rng(1).random((500, 3))
    steps = 4000
    gas = NeuralGas(12, steps=steps, random_state=7, **SCHEDULE).fit(data)
    init_idx, sample_idx = draw_indices(len(data), 12, steps, 7)
    stream = GasStream(12, steps=steps, **SCHEDULE)
    feed(stream, data[init_idx])
    feed(stream, data[sample_idx])
    assert stream.trained_steps_ == steps
    np.testing.assert_array_equal(stream.prototypes_, gas.prototypes_)


def test_the_first_views_are_the_code_book_and_each_its_own_situation():
    views = np.random.default_rng(2).random((5, 2))
    stream = GasStream(5, steps=100, **SCHEDULE)
    assert feed(stream, views) == [0, 1, 2, 3, 4]
    np.testing.assert_array_equal(stream.prototypes_, views)
    assert stream.trained_steps_ == 0


def test_on_a_stationary_uniform_stream_the_units_settle_on_its_quantiles():
    """What the online net converges to: on a stationary stream from the uniform density on
    [0, 1], the units end (λ → 0) one per 1/N of the interval, at its N quantile midpoints."""
    n_units = 10
    views = np.random.default_rng(3).random((60_000, 1))
    stream = GasStream(n_units, steps=40_000, **SCHEDULE)
    feed(stream, views)
    expected = (np.arange(n_units) + 0.5) / n_units
    np.testing.assert_allclose(np.sort(stream.prototypes_[:, 0]), expected, atol=0.02)


def test_after_its_steps_the_schedule_holds_its_final_rate():
    """A stream has no last step: after ``steps`` views λ and ε stay at their final values
    (the winner alone moves, by ε_f of its distance), they do not decay further."""
    views = np.random.default_rng(4).random((400, 2))
    stream = GasStream(4, steps=50, **SCHEDULE)
    feed(stream, views)
    before = stream.prototypes_.copy()
    view = np.array([0.3, 0.9])
    winner = int(np.argmin(((before - view) ** 2).sum(axis=1)))
    stream.classify(view)
    moved = before.copy()
    moved[winner] += SCHEDULE["eps_final"] * (view - before[winner])
    np.testing.assert_allclose(stream.prototypes_, moved, rtol=0, atol=1e-15)


def test_a_controlled_stream_calibrates_on_its_first_views_then_switches_the_control_on():
    """d_GP (and eq. 4.9's scale) come from the stream's own first views: on a uniform 2-D
    stream d_GP is about 2, m = 2 / d_GP, and the control is on from the next view only."""
    views = np.random.default_rng(5).random((3000, 2))
    stream = GasStream(20, steps=3000, control="literal", calibration_steps=1500,
                       dimension={"max_points": 1500, "n_radii": 30, "theiler_window": 0},
                       random_state=0, **SCHEDULE)
    feed(stream, views[:1499])
    assert not stream.calibrated and math.isnan(stream.d_gp_)
    stream.classify(views[1499])
    assert stream.calibrated
    assert stream.d_gp_ == pytest.approx(2.0, abs=0.25)
    assert stream.m_ == pytest.approx(2.0 / stream.d_gp_)
    assert math.isfinite(stream.eps0_scale_)
    feed(stream, views[1500:])
    assert stream.rate_ratio_ != 1.0  # the control changed the local rates


def test_a_stream_refuses_the_utility_rule_and_a_calibration_not_beyond_its_code_book():
    with pytest.raises(ValueError, match="utility"):
        GasStream(5, steps=10, control="utility")
    with pytest.raises(ValueError, match="calibration_steps"):
        GasStream(5, steps=10, control="literal", calibration_steps=5)
    with pytest.raises(ValueError, match="controlled stream only"):
        GasStream(5, steps=10, calibration_steps=50)


def test_learning_while_acting_in_a_corridor_finds_the_wall_and_keeps_copies():
    """The loop on a stationary world: a corridor of 6 cells whose last one is a wall.  The
    map, learned from the robot's own views, gives the often-seen cells (2 … 5: a reset puts
    the robot anywhere, and it only moves on) a unit each, on the cell; the weights learned in
    the same steps value straight at the wall's cell below a turn.  The copies are the map and
    weights at the checkpoints."""
    length = 6
    stream = GasStream(length, steps=1500, lambda_initial=3.0, lambda_final=0.01,
                       eps_initial=0.5, eps_final=0.01)
    architecture = SensorimotorArchitecture(length, eta_min=0.05, random_state=0)
    views = np.zeros((length, 8))
    views[:, 0] = np.arange(length) / (length - 1)
    online, copies = learn_while_acting(stream, architecture, CorridorEnv(length), 3000,
                                        "exploration", seed=1, checkpoints=[100, 3000],
                                        evaluation=views)
    assert [copy.steps for copy in copies] == [100, 3000]
    np.testing.assert_array_equal(copies[-1].prototypes, stream.prototypes_)
    np.testing.assert_array_equal(copies[-1].architecture["competence"],
                                  architecture.competence_)
    assert not np.array_equal(copies[0].prototypes, copies[1].prototypes)
    units = stream.winners(views[2:])
    assert len(set(units.tolist())) == 4
    np.testing.assert_allclose(stream.prototypes_[units, 0], views[2:, 0], atol=0.02)
    assert np.argmax(architecture.q_values(1)[units[-1]]) != STRAIGHT
    assert len(online["command"]) == 3000 and online["collision"].any()


def test_checkpoints_outside_the_life_are_refused():
    stream = GasStream(6, steps=10)
    architecture = SensorimotorArchitecture(6)
    with pytest.raises(ValueError, match="checkpoints"):
        learn_while_acting(stream, architecture, CorridorEnv(6), 50, "exploration", 0,
                           checkpoints=[3, 50], evaluation=np.zeros((2, 8)))


def test_copies_survive_their_arrays():
    views = np.random.default_rng(6).random((200, 8)).astype(np.float32)
    stream = stream_gas({"n_units": 4, "steps": 100, "control": "none", "learning": "acting",
                         "closed": "ng", "eta_min": 0.1, "entropy_checkpoints": 50, **SCHEDULE},
                        {}, None)
    architecture = SensorimotorArchitecture(4, eta_min=0.1)
    _, copies = learn_while_acting(stream, architecture, CorridorEnv(6), 60, "exploration", 3,
                                   checkpoints=[10, 60], evaluation=views)
    again = copies_from_arrays(copies_arrays(copies))
    for copy, restored in zip(copies, again, strict=True):
        assert copy.steps == restored.steps and copy.entropy == restored.entropy
        np.testing.assert_array_equal(copy.prototypes, restored.prototypes)
        for key, values in copy.architecture.items():
            np.testing.assert_array_equal(values, restored.architecture[key])


def test_an_acting_net_is_placed_beside_ng_but_makes_no_claim_on_where_its_units_sit():
    """Its claim is about time (the learning curve): the representation table shows where its
    units sit, and judges nothing, so the paper's and the utility net's families stay as they
    are (fails if a kind without a family is judged)."""
    import pandas as pd

    from mcng.experiment.situations import representation_table, representation_verdicts

    rows = [{"net": net, "seed": seed, "n_units": 30, "units_near": k,
             "unit_share_near": k / 30, "data_share_near": 0.2,
             "median_unit_clearance": 0.1, "qe_near": 0.1, "qe_free": 0.05}
            for seed in range(6) for net, k in (("ng", 3), ("mc1", 9), ("ng_acting", 12))]
    kinds = {"ng": "none", "mc1": "literal", "ng_acting": "acting"}
    table = representation_table(pd.DataFrame(rows), {"ng": None, "mc1": "ng",
                                                      "ng_acting": "ng"}, kinds=kinds)
    acting = table.set_index("net").loc["ng_acting"]
    assert acting["units_near"] == 72 and acting["verdict"] == ""
    assert [row["group"] for row in representation_verdicts(table, kinds)] == ["mc1"]
