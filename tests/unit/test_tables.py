"""Table 1 regenerated over seeds."""

import numpy as np
import pandas as pd
import pytest

from mcng.experiment.tables import entropy_by_seed, entropy_table

PAPER = pd.DataFrame({"n_units": [30, 30], "steps": [100, 300],
                      "entropy_ng": [3.1, np.nan], "entropy_controlled": [3.3, 3.35],
                      "h_max": [3.401, 3.401]})


def record(seed, net, counts, steps, control):
    controlled = control != "none"
    return {"seed": seed, "net": net, "control": control, "lambda_final": 0.01,
            "winner_counts": np.asarray(counts), "m": 0.4 if controlled else 0.0,
            "d_eff": 5.0 if controlled else np.nan, "n_units": 30, "steps": steps,
            "capped_fraction": 0.01 * seed if controlled else 0.0, "rate_ratio": 1.0}


def test_entropy_table_pairs_controlled_nets_with_the_plain_one():
    skewed = np.r_[np.full(29, 1), 100]
    even = np.full(30, 4)
    records = [record(s, "ng", skewed, 100, "none") for s in (0, 1)]
    records += [record(0, "mc1", even, 100, "literal"), record(1, "mc1", skewed, 100, "literal")]
    records += [record(s, "mc2", even, 300, "literal") for s in (0, 1)]
    by_seed = entropy_by_seed(records)
    assert list(by_seed["net"]) == ["mc1", "mc1", "mc2", "mc2", "ng", "ng"]
    table = entropy_table(by_seed, PAPER)
    assert list(table["net_controlled"]) == ["mc1", "mc2"]
    assert list(table["control"]) == ["literal", "literal"]
    assert table["capped_fraction_mean"].tolist() == pytest.approx([0.005, 0.005])
    first, second = table.iloc[0], table.iloc[1]
    assert first["net_ng"] == "ng" and second["net_ng"] == ""  # no NG with 300 steps
    assert np.isnan(second["entropy_ng_mean"])
    assert second["compared_with"] == "ng"
    assert first["seeds_controlled_above"] == 1  # seed 1 ties the NG, it is not above
    assert second["seeds_controlled_above"] == 2
    assert first["paper_entropy_ng"] == 3.1 and second["paper_entropy_controlled"] == 3.35
    assert first["entropy_controlled_max"] == pytest.approx(np.log(30))
    assert table["h_max"].eq(np.log(30)).all()


def test_the_papers_values_stand_beside_the_papers_rule_only():
    even = np.full(30, 4)
    records = [record(s, "ng", even, 100, "none") for s in (0, 1)]
    records += [record(s, net, even, 100, control) for s in (0, 1)
                for net, control in (("mc1", "literal"), ("mc1_smoothed", "smoothed"))]
    table = entropy_table(entropy_by_seed(records), PAPER).set_index("net_controlled")
    assert table.loc["mc1", "paper_entropy_controlled"] == 3.3
    assert np.isnan(table.loc["mc1_smoothed", "paper_entropy_controlled"])
    # The plain net's paper value belongs to the NG column of every row of its size.
    assert table.loc["mc1_smoothed", "paper_entropy_ng"] == 3.1
    assert table.loc["mc1_smoothed", "compared_with"] == "ng"


def test_entropy_verdicts_are_paired_over_seeds():
    from mcng.experiment.tables import entropy_table, entropy_verdicts

    def by_seed(n_seeds, above):
        rows = []
        for seed in range(n_seeds):
            common = {"seed": seed, "n_units": 30, "steps": 100, "lambda_final": 0.01,
                      "d_gp": 4.0, "h_max": np.log(30), "capped_fraction": 0.0,
                      "rate_ratio": 1.0}
            rows.append({**common, "net": "ng", "control": "none", "m": 0.0,
                         "entropy": 3.30})
            rows.append({**common, "net": "mcng1", "control": "literal", "m": 0.5,
                         "entropy": 3.35 if seed < above else 3.25})
        return pd.DataFrame(rows)

    paper = pd.DataFrame({"n_units": [30], "steps": [100], "entropy_ng": [3.1],
                          "entropy_controlled": [3.3]})
    verdicts = {}
    for n_seeds, above in ((6, 6), (5, 5), (6, 0)):
        frame = by_seed(n_seeds, above)
        rows = entropy_verdicts(frame, entropy_table(frame, paper))
        verdicts[(n_seeds, above)] = rows[0]["verdict"]
        assert rows[0]["unit"] == "seed" and rows[0]["unit_count"] == n_seeds
    # Six of six seeds higher: p = 1/64; five of five: 1/32, not below 2.5 %.
    assert verdicts == {(6, 6): "supported", (5, 5): "not decidable at this sample size",
                        (6, 0): "not supported"}


def test_every_control_rule_gets_its_own_entropy_verdict():
    from mcng.experiment.tables import entropy_verdicts
    from mcng.experiment.verdicts import merge_verdicts, verdict_frame

    even, skewed = np.full(30, 4), np.r_[np.full(29, 1), 100]
    records = [record(s, "ng", skewed, 100, "none") for s in range(6)]
    records += [record(s, net, even, 100, control) for s in range(6)
                for net, control in (("mc1", "literal"), ("mc1_smoothed", "smoothed"))]
    by_seed = entropy_by_seed(records)
    rows = entropy_verdicts(by_seed, entropy_table(by_seed, PAPER))
    assert [row["id"] for row in rows] == ["entropy_mc1_above_ng",
                                           "entropy_mc1_smoothed_above_ng"]
    assert "literal rule" in rows[0]["claim"] and "smoothed rule" in rows[1]["claim"]
    assert rows[0]["paper"].startswith("3.3000") and "smoothed rule" in rows[1]["paper"]
    assert len(merge_verdicts([verdict_frame("entropy", rows)])) == 2


def test_a_utility_net_has_no_table1_row_nor_is_it_the_plain_partner():
    """Guards Table 1's selection by kind (mcng.learning.kinds.NET_KINDS): the utility net is
    neither magnification-controlled nor plain; fails if the rows are chosen by control !=
    "none" (it would get a row and an entropy claim) or == "none" alone."""
    even = np.full(30, 4)
    records = [record(s, net, even, 100, control) for s in (0, 1)
               for net, control in (("ng", "none"), ("mc1", "literal"), ("u", "utility"))]
    table = entropy_table(entropy_by_seed(records), PAPER)
    assert list(table["net_controlled"]) == ["mc1"]
    assert list(table["compared_with"]) == ["ng"]
