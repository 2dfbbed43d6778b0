"""The neuron-count sweep: its nets, its table and the answer it gives."""

import numpy as np
import pandas as pd
import pytest

from mcng.config import ConfigError, base_net, net_settings, sweep_nets
from mcng.sweep import sweep_answer, sweep_table

CONFIG = {
    "gas": {"lambda_initial": 10.0, "lambda_final": 0.01, "eps_initial": 0.5,
            "eps_final": 0.005, "eps_max": 0.9, "entropy_checkpoints": 0},
    "nets": {"ng": {"n_units": 30, "steps": 100, "control": "none"},
             "mcng2": {"n_units": 30, "steps": 300, "control": "literal"}},
    "sweep": {"n_units": [10, 30, 80]},
}


def test_sweep_adds_size_variants_and_keeps_the_configured_nets():
    nets = sweep_nets(CONFIG)
    assert list(nets) == ["ng", "mcng2", "ng_n10", "ng_n80", "mcng2_n10", "mcng2_n80"]
    assert net_settings(CONFIG, "mcng2_n80")["n_units"] == 80
    assert net_settings(CONFIG, "mcng2_n80")["steps"] == 300
    assert base_net(CONFIG, "mcng2_n80") == "mcng2" and base_net(CONFIG, "ng") == "ng"
    with pytest.raises(ConfigError, match=r"nets\.ng_n5"):
        net_settings(CONFIG, "ng_n5")
    assert list(sweep_nets({**CONFIG, "sweep": {"n_units": []}})) == ["ng", "mcng2"]


def tables(collisions_by_size):
    entropy_rows, trial_rows = [], []
    for n_units, collided in collisions_by_size.items():
        name = "mcng2" if n_units == 30 else f"mcng2_n{n_units}"
        for seed in (0, 1):
            entropy_rows.append({"seed": seed, "net": name, "n_units": n_units,
                                 "entropy": np.log(n_units) - 0.1 * (seed + 1)})
        trial_rows += [{"net": name, "collided": k < collided, "reached_goal": k >= collided}
                       for k in range(40)]
    base = {("mcng2" if n == 30 else f"mcng2_n{n}"): "mcng2" for n in collisions_by_size}
    return pd.DataFrame(entropy_rows), pd.DataFrame(trial_rows), base


def test_sweep_table_rows_per_size():
    table = sweep_table(*tables({30: 30, 10: 38, 80: 4}))
    assert list(table["n_units"]) == [10, 30, 80]
    row = table[table["n_units"] == 80].iloc[0]
    assert row["collision_rate"] == pytest.approx(0.1) and row["n_trials"] == 40
    assert row["collision_low"] < 0.1 < row["collision_high"]
    assert row["entropy_mean"] == pytest.approx(np.log(80) - 0.15)


@pytest.mark.parametrize(("collisions", "start"), [
    ({10: 38, 30: 30, 80: 4}, "Yes"),
    ({10: 30, 30: 30, 80: 29}, "No: the collision rate"),
    ({10: 5, 30: 5, 80: 35}, "No, the opposite"),
    # The largest net beats the paper's size, but only because N = 30 is the worst: no trend.
    ({10: 12, 20: 12, 30: 30, 50: 12, 80: 12}, "No: the collision rate"),
])
def test_sweep_answer(collisions, start):
    answer = sweep_answer(sweep_table(*tables(collisions)))
    assert answer.startswith(start), answer
    assert "N = 80 against N = 30" in answer


def test_sweep_answer_needs_three_sizes():
    assert "too few sizes" in sweep_answer(sweep_table(*tables({30: 3, 80: 2})))


def test_cochran_armitage_against_a_known_value():
    from mcng.sweep import cochran_armitage

    # A textbook-sized example: proportions 0.1, 0.2, 0.3 in groups of 100, scores 0, 1, 2:
    # p_bar = 0.2, T = 20, Var = 0.16 * (500 - 300**2 / 300) = 32, z = 20 / sqrt(32).
    z, p = cochran_armitage(np.array([10, 20, 30]), np.array([100, 100, 100]),
                            np.array([0.0, 1.0, 2.0]))
    assert z == pytest.approx(20 / np.sqrt(32))
    assert p == pytest.approx(0.999797, abs=1e-6)  # the rate increases: no evidence it falls
