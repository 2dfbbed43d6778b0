"""Table 1 regenerated over seeds."""

import numpy as np
import pandas as pd
import pytest

from mcng.tables import counts_entropy, entropy_by_seed, entropy_table

PAPER = pd.DataFrame({"n_units": [30, 30], "steps": [100, 300],
                      "entropy_ng": [3.1, np.nan], "entropy_controlled": [3.3, 3.35],
                      "h_max": [3.401, 3.401]})


def test_counts_entropy():
    assert counts_entropy(np.full(30, 7)) == pytest.approx(np.log(30))
    assert counts_entropy(np.array([5, 0, 0])) == 0.0
    assert counts_entropy(np.array([1, 1, 0, 0])) == pytest.approx(np.log(2))
    with pytest.raises(ValueError, match="winner_counts"):
        counts_entropy(np.zeros(3))


def record(seed, net, counts, steps, control):
    return {"seed": seed, "net": net, "magnification_control": control,
            "winner_counts": np.asarray(counts), "m": 0.4 if control else 0.0,
            "d_eff": 5.0 if control else np.nan, "n_units": 30, "steps": steps}


def test_entropy_table_pairs_controlled_nets_with_the_plain_one():
    skewed = np.r_[np.full(29, 1), 100]
    even = np.full(30, 4)
    records = [record(s, "ng", skewed, 100, False) for s in (0, 1)]
    records += [record(0, "mc1", even, 100, True), record(1, "mc1", skewed, 100, True)]
    records += [record(s, "mc2", even, 300, True) for s in (0, 1)]
    by_seed = entropy_by_seed(records)
    assert list(by_seed["net"]) == ["mc1", "mc1", "mc2", "mc2", "ng", "ng"]
    table = entropy_table(by_seed, PAPER)
    assert list(table["net_controlled"]) == ["mc1", "mc2"]
    first, second = table.iloc[0], table.iloc[1]
    assert first["net_ng"] == "ng" and second["net_ng"] == ""  # no NG with 300 steps
    assert np.isnan(second["entropy_ng_mean"])
    assert second["compared_with"] == "ng"
    assert first["seeds_controlled_above"] == 1  # seed 1 ties the NG, it is not above
    assert second["seeds_controlled_above"] == 2
    assert first["paper_entropy_ng"] == 3.1 and second["paper_entropy_controlled"] == 3.35
    assert first["entropy_controlled_max"] == pytest.approx(np.log(30))
    assert table["h_max"].eq(np.log(30)).all()
