"""The utility net (clustering by the utility of the action, the paper's second open problem):
its rule on small known cases, the frames' utility, and its claim that it can fail."""

from __future__ import annotations

import numpy as np
import pandas as pd
import pytest

from mcng.experiment.situations import placement_table, representation_table
from mcng.experiment.situations import representation_verdicts as verdicts_of
from mcng.experiment.verdicts import NOT_SUPPORTED, SUPPORTED
from mcng.learning.gas import NeuralGas, normalised_weights
from mcng.learning.kinds import NET_KINDS, kind_name
from mcng.learning.nets import fit_inputs
from mcng.learning.utility import collision_utility, steps_to_collision

SCHEDULE = {"steps": 20_000, "lambda_initial": 10.0, "lambda_final": 0.01, "random_state": 3}


def _ramp(n: int = 4000, seed: int = 0) -> np.ndarray:
    return np.random.default_rng(seed).random((n, 1))


def test_constant_utility_is_plain_ng_bit_for_bit():
    """Guards the rule's reduction: a constant weight (of any value) must give plain NG's code
    book for the same seed, to the bit; fails if the weight is not normalised exactly to 1 or
    the utility mode changes anything else of the NG step."""
    X = np.random.default_rng(1).random((997, 3))
    plain = NeuralGas(n_units=12, control="none", **SCHEDULE).fit(X)
    for value in (0.1, 1.0, 7.3):
        weighted = NeuralGas(n_units=12, control="utility", **SCHEDULE).fit(
            X, sample_weight=np.full(len(X), value))
        assert weighted.prototypes_.tobytes() == plain.prototypes_.tobytes()
        assert weighted.capped_fraction_ == 0.0 and weighted.rate_ratio_ == 1.0


def test_utility_concentrated_in_one_region_draws_units_there():
    """Guards that the weight is used: on a uniform 1-D density with ten times the utility on
    [0, 0.2), the utility net puts more units there than plain NG (about 7 against 4 of 20 by
    the weighted density's magnification); fails if the kernel ignores the weight."""
    X = _ramp()
    weight = np.where(X[:, 0] < 0.2, 10.0, 1.0)
    plain = NeuralGas(n_units=20, control="none", **SCHEDULE).fit(X)
    weighted = NeuralGas(n_units=20, control="utility", **SCHEDULE).fit(X, sample_weight=weight)
    in_region = [int((gas.prototypes_[:, 0] < 0.2).sum()) for gas in (plain, weighted)]
    assert in_region[1] >= in_region[0] + 2, in_region


def test_sample_weight_belongs_to_the_utility_rule_only():
    """Guards against a weight silently ignored (given to another rule) or missing."""
    X = _ramp(200)
    with pytest.raises(ValueError, match="sample_weight"):
        NeuralGas(n_units=4, steps=10, control="none").fit(X, sample_weight=np.ones(200))
    with pytest.raises(ValueError, match="sample_weight"):
        NeuralGas(n_units=4, steps=10, control="utility").fit(X)
    for bad in (np.ones(199), np.zeros(200), np.r_[-1.0, np.ones(199)]):
        with pytest.raises(ValueError, match="sample_weight"):
            normalised_weights(bad, 200)
    np.testing.assert_allclose(normalised_weights(np.r_[1.0, 3.0], 2), [0.5, 1.5])


def test_steps_to_collision_on_a_known_walk():
    """Guards the utility's clock: steps counted back from each collision, cut where the
    robot was moved to a fresh pose (continues False) and -1 where none follows."""
    collisions = np.array([0, 0, 1, 0, 0, 0, 1, 0], dtype=bool)
    continues = np.array([1, 1, 1, 1, 0, 1, 1], dtype=bool)
    assert steps_to_collision(collisions, continues).tolist() == [2, 1, 0, -1, -1, 1, 0, -1]


def test_collision_utility_from_the_walks_arrays():
    """Guards the weight's form and where a stretch is cut: from the poses alone."""
    poses = np.array([[0.0, 0, 0], [1, 0, 0], [2, 0, 0], [5, 5, 0]])
    next_poses = np.array([[1.0, 0, 0], [2, 0, 0], [2, 0, 0], [6, 5, 0]])
    walk = {"poses": poses, "next_poses": next_poses,
            "collisions": np.array([0, 0, 1, 0], dtype=bool)}
    np.testing.assert_allclose(collision_utility(walk, 4.0, 0.5), [2.0, 3.0, 5.0, 1.0])
    settings = {"control": "utility", "utility_gain": 0.0, "utility_discount": 0.5}
    np.testing.assert_array_equal(fit_inputs(settings, walk)["sample_weight"], np.ones(4))
    with pytest.raises(ValueError, match="discount"):
        collision_utility(walk, 1.0, 0.0)


def test_the_utility_kind_is_a_gas_compared_with_ng_without_a_table1_row():
    """Guards the registry entry the stages read: a gas, not plain, no magnification."""
    kind = NET_KINDS[kind_name({"control": "utility"})]
    assert kind.gas and not kind.plain and not kind.magnification and not kind.dimension
    assert kind.family != NET_KINDS["literal"].family


def _units_near_claim(units_near: int) -> dict:
    """The utility net's claim judged through the real placement and verdict functions on a
    1-D walk whose frames below 0.2 are near: NG has 3 of 30 units there in every seed, the
    utility net ``units_near``."""
    data = np.linspace(0.0, 1.0, 3000)[:, None]
    clear = np.where(data[:, 0] < 0.2, 0.01, 0.2)
    near = 0.05

    def code_book(k: int) -> np.ndarray:
        return np.r_[np.linspace(0.01, 0.19, k), np.linspace(0.25, 0.99, 30 - k)][:, None]

    records = [{"seed": seed, "net": net, "prototypes": code_book(k), "observations": data,
                "clearance": clear}
               for seed in range(10) for net, k in (("ng", 3), ("utility", units_near))]
    by_seed = placement_table(records, near)
    kinds = {"ng": "none", "utility": "utility"}
    table = representation_table(by_seed, {"ng": None, "utility": "ng"}, kinds=kinds)
    (row,) = verdicts_of(table, kinds)
    return row


def test_the_utility_claim_can_fail():
    """Guards that "the utility net puts more units on near views than NG" is decided by the
    data: a bad map (no unit on near views) is not supported, a good one (12 of 30) is; and the
    claim is worded and grouped as the utility net's, apart from the paper's."""
    bad, good = _units_near_claim(0), _units_near_claim(12)
    assert bad["verdict"] == NOT_SUPPORTED
    assert good["verdict"] == SUPPORTED
    assert good["id"] == "representation_utility_more_near_units_than_ng"
    assert good["claim"].startswith("The utility net utility") and "utility" in good["paper"]
    assert good["family"] == NET_KINDS["utility"].family


def test_the_utility_claim_leaves_the_papers_adjustment_alone():
    """Guards the separate family: adding a utility net does not change the controlled nets'
    Holm-adjusted p-values (fails if every non-plain net shares one family)."""
    rows = [{"net": net, "seed": seed, "n_units": 30, "units_near": k,
             "unit_share_near": k / 30, "data_share_near": 0.2,
             "median_unit_clearance": 0.1, "qe_near": 0.1, "qe_free": 0.05}
            for seed in range(5) for net, k in (("ng", 3), ("mc1", 5), ("mc2", 6),
                                                ("utility", 4))]
    by_seed = pd.DataFrame(rows)
    kinds = {"ng": "none", "mc1": "literal", "mc2": "smoothed", "utility": "utility"}
    paper = representation_table(by_seed, {"ng": None, "mc1": "ng", "mc2": "ng"}, kinds=kinds)
    beyond = representation_table(by_seed, {"ng": None, "mc1": "ng", "mc2": "ng",
                                            "utility": "ng"}, kinds=kinds)
    np.testing.assert_array_equal(paper["p_adjusted"].to_numpy(),
                                  beyond["p_adjusted"].to_numpy()[:3])
