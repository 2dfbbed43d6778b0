"""The neuron-count sweep: its nets, its table and the answer it gives."""

import numpy as np
import pandas as pd
import pytest

from mcng.config import ConfigError, base_net, net_settings, sweep_nets
from mcng.sweep import sweep_answer, sweep_table

CONFIG = {
    "gas": {"lambda_initial": 10.0, "lambda_final": 0.01, "eps_initial": 0.5,
            "eps_final": 0.005, "eps_max": 0.9, "entropy_checkpoints": 0},
    "nets": {"ng": {"n_units": 30, "steps": 100, "magnification_control": False},
             "mcng2": {"n_units": 30, "steps": 300, "magnification_control": True}},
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
    ({10: 30, 30: 30, 80: 29}, "No: more neurons do not"),
    ({10: 5, 30: 5, 80: 35}, "No, the opposite"),
])
def test_sweep_answer(collisions, start):
    answer = sweep_answer(sweep_table(*tables(collisions)))
    assert answer.startswith(start), answer
    assert "N = 80" in answer and "N = 30" in answer


def test_sweep_answer_needs_a_larger_net():
    assert "too few sizes" in sweep_answer(sweep_table(*tables({30: 3})))
