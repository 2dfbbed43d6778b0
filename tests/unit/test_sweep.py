"""The neuron-count sweep: its nets, its table and the answer it gives."""

import numpy as np
import pandas as pd
import pytest

from mcng.experiment.seedstats import bootstrap_mean_interval, wilson_interval
from mcng.experiment.sweep import sweep_table, sweep_verdict
from mcng.pipeline.config import ConfigError, base_net, net_settings, sweep_nets, swept_nets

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


def test_sweep_of_listed_nets_only_sizes_those():
    config = {**CONFIG, "sweep": {"n_units": [10, 30, 80], "nets": ["mcng2"]}}
    assert swept_nets(config) == ["mcng2"]
    assert list(sweep_nets(config)) == ["ng", "mcng2", "mcng2_n10", "mcng2_n80"]
    # "all", the default, and a list naming every net in another order are the same sweep.
    everything = {**CONFIG, "sweep": {"n_units": [10, 30, 80], "nets": ["mcng2", "ng"]}}
    assert (list(sweep_nets(everything)) == list(sweep_nets(CONFIG))
            == list(sweep_nets({**CONFIG, "sweep": {**CONFIG["sweep"], "nets": "all"}})))


def tables(collisions_by_size, n_seeds=2, per_seed=20):
    """Sweep inputs: in every seed, ``collisions_by_size[N]`` of ``per_seed`` trials collide
    (a list gives one count per seed)."""
    entropy_rows, trial_rows = [], []
    for n_units, collided in collisions_by_size.items():
        name = "mcng2" if n_units == 30 else f"mcng2_n{n_units}"
        counts = collided if isinstance(collided, list) else [collided] * n_seeds
        for seed, count in enumerate(counts):
            entropy_rows.append({"seed": seed, "net": name, "n_units": n_units,
                                 "entropy": np.log(n_units) - 0.1 * (seed + 1)})
            trial_rows += [{"net": name, "seed": seed, "side": ("left", "right")[k % 2],
                            "collided": k < count, "reached_goal": k >= count}
                           for k in range(per_seed)]
        # Safe-start trials are not part of the sweep's collision rate.
        trial_rows.append({"net": name, "seed": 0, "side": "safe", "collided": True,
                           "reached_goal": False})
    base = {("mcng2" if n == 30 else f"mcng2_n{n}"): "mcng2" for n in collisions_by_size}
    return pd.DataFrame(entropy_rows), pd.DataFrame(trial_rows), base


def test_sweep_table_rows_per_size():
    table = sweep_table(*tables({30: 15, 10: 19, 80: [1, 3]}))
    assert list(table["n_units"]) == [10, 30, 80]
    row = table[table["n_units"] == 80].iloc[0]
    assert row["collision_rate"] == pytest.approx(0.1) and row["n_trials"] == 40
    assert row["collisions"] == 4
    assert row["collision_low"] < 0.1 < row["collision_high"]
    assert row["entropy_mean"] == pytest.approx(np.log(80) - 0.15)


def test_sweep_rate_intervals_are_over_seeds_not_pooled_trials():
    # Two seeds, one never colliding and one always: 40 trials pooled look precise (Wilson
    # about 0.35-0.65), but two seeds say next to nothing about the rate.
    entropy, metrics, base = tables({30: [0, 20], 80: [5, 15]})
    row = sweep_table(entropy, metrics, base).set_index("n_units").loc[30]
    assert row["collision_rate"] == 0.5
    assert (row["collision_low"], row["collision_high"]) == (0.0, 1.0)
    assert (row["collision_low"], row["collision_high"]) == bootstrap_mean_interval(
        np.array([0.0, 1.0]), 0.95, 2000, np.random.default_rng(0))
    pooled_low, pooled_high = wilson_interval(20, 40)
    assert row["collision_low"] < pooled_low and row["collision_high"] > pooled_high


def answer(collisions, n_seeds=6):
    entropy, metrics, base = tables(collisions, n_seeds)
    return sweep_verdict(sweep_table(entropy, metrics, base), metrics)


@pytest.mark.parametrize(("collisions", "n_seeds", "verdict", "start"), [
    ({10: 19, 30: 15, 80: 2}, 6, "supported", "Yes"),
    # The same trend in five seeds: p = 1/32, not below 2.5 %: not decidable.
    ({10: 19, 30: 15, 80: 2}, 5, "not decidable at this sample size", "Not decidable"),
    ({10: 15, 30: 15, 80: 15}, 6, "not supported", "No:"),
    ({10: 2, 30: 2, 80: 18}, 6, "not supported", "No:"),
    # The largest net beats the paper's size, but only because N = 30 is the worst: no trend.
    ({10: 6, 20: 6, 30: 15, 50: 6, 80: 6}, 6, "not supported", "No:"),
    # Pooled over trials a clear fall, but it comes from one seed of six: not decidable.
    ({10: [20, 10, 10, 10, 10, 10], 30: [10] * 6, 80: [0, 10, 10, 10, 10, 10]}, 6,
     "not decidable at this sample size", "Not decidable"),
])
def test_sweep_verdict_treats_the_seed_as_the_unit(collisions, n_seeds, verdict, start):
    row = answer(collisions, n_seeds)
    assert row["verdict"] == verdict, row["observed"]
    assert row["observed"].startswith(start), row["observed"]
    assert row["unit"] == "seed" and row["unit_count"] == n_seeds
    assert "N = 80 against N = 30" in row["observed"]


def test_sweep_verdict_needs_three_sizes():
    row = answer({30: 3, 80: 2})
    assert "too few sizes" in row["observed"] and row["verdict"].startswith("not decidable")


def test_cochran_armitage_against_a_known_value():
    from mcng.experiment.sweep import cochran_armitage

    # A textbook-sized example: proportions 0.1, 0.2, 0.3 in groups of 100, scores 0, 1, 2:
    # p_bar = 0.2, T = 20, Var = 0.16 * (500 - 300**2 / 300) = 32, z = 20 / sqrt(32).
    z, p = cochran_armitage(np.array([10, 20, 30]), np.array([100, 100, 100]),
                            np.array([0.0, 1.0, 2.0]))
    assert z == pytest.approx(20 / np.sqrt(32))
    assert p == pytest.approx(0.999797, abs=1e-6)  # the rate increases: no evidence it falls
