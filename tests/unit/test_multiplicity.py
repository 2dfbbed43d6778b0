"""Holm's correction over a family of claims, and the verdicts decided on its values.

Each stage that judges several claims on one run (behaviour, Table 1's entropy, the
representation) Holm-adjusts their p-values; a claim is supported only when its adjusted
p-value clears the level.  The hand-computed example follows Holm (1979): sort the m
p-values, multiply the i-th smallest by m - i + 1, carry the running maximum, cap at 1.
"""

from __future__ import annotations

import math

import numpy as np
import pandas as pd
import pytest
from test_behaviour import compare_claim, rate_claim, seed_trials
from test_situations import by_seed_frame

from mcng.experiment.behaviour import claim_verdicts
from mcng.experiment.multiplicity import holm_adjusted
from mcng.experiment.power import seeds_needed
from mcng.experiment.situations import representation_table
from mcng.experiment.tables import entropy_table, entropy_verdicts
from mcng.experiment.verdicts import SUPPORTED, UNDECIDABLE, verdict_frame
from mcng.report.checks import invariant_problems


def test_holm_adjusted_values_are_holms_on_a_hand_computed_example():
    """Guards the step-down values (not Bonferroni's, not Hochberg's): sorted 0.005, 0.01,
    0.03, 0.04 times 4, 3, 2, 1 give 0.02, 0.03, 0.06, 0.04 and, with the running maximum,
    0.02, 0.03, 0.06, 0.06 (Bonferroni would give 0.04 and 0.16 for the middle two).  A nan
    is no member of the family: it neither counts in m nor gets a value."""
    p = [0.01, 0.04, math.nan, 0.03, 0.005]
    adjusted = holm_adjusted(p)
    assert adjusted[[0, 1, 3, 4]] == pytest.approx([0.03, 0.06, 0.06, 0.02])
    assert math.isnan(adjusted[2])
    assert holm_adjusted([0.3, 0.6]) == pytest.approx([0.6, 0.6])  # capped by the max, at 1
    assert holm_adjusted([0.7, 0.8]) == pytest.approx([1.0, 1.0])
    assert len(holm_adjusted([])) == 0
    with pytest.raises(ValueError, match="p-values must lie in"):
        holm_adjusted([0.5, 1.5])


def _family_metrics() -> pd.DataFrame:
    # NG collides from the right in ten seeds of ten; mcNG1 avoids it in six seeds of six.
    return pd.concat([seed_trials("ng", "right", [0.8] * 10, 10),
                      seed_trials("mcng1", "right", [0.2] * 6, 10)], ignore_index=True)


def _family_claims() -> list[dict]:
    return [rate_claim(["ng"], ["right"], "greater", claim_id="ng_collides"),
            rate_claim(["mcng1"], ["right"], "less", claim_id="mcng1_avoids"),
            {**compare_claim("collided"), "id": "mcng1_fewer"}]


def test_a_claim_supported_alone_is_not_once_its_family_is_adjusted():
    """Guards "the verdict is decided on the adjusted p-value".  Three claims, raw p-values
    2^-10 (ten seeds all beyond 0.5), 1/64 and 1/64 (six seeds): alone each is below the
    one-sided 2.5 % level and supported.  In one family Holm gives 3 / 1024 = 0.0029,
    2 / 64 = 0.031 and 0.031: the first stays supported, the other two (raw 0.016 < 0.025,
    adjusted 0.031 > 0.025) are no longer -- not decidable, since their intervals exclude
    nothing."""
    metrics, claims = _family_metrics(), _family_claims()
    alone = claim_verdicts(metrics, claims, n_bootstrap=300, family=None).set_index("id")
    family = claim_verdicts(metrics, claims, n_bootstrap=300).set_index("id")
    assert (alone["verdict"] == SUPPORTED).all()
    assert (alone["family"] == "").all()
    assert alone["p_adjusted"].tolist() == alone["p_value"].tolist()
    assert family["p_value"].tolist() == pytest.approx([2.0 ** -10, 2.0 ** -6, 2.0 ** -6])
    assert family["p_adjusted"].tolist() == pytest.approx([3 * 2.0 ** -10, 2 * 2.0 ** -6,
                                                           2 * 2.0 ** -6])
    assert (family["family"] == "behaviour").all()
    assert family["verdict"].to_dict() == {"ng_collides": SUPPORTED,
                                           "mcng1_avoids": UNDECIDABLE,
                                           "mcng1_fewer": UNDECIDABLE}
    # The merged table keeps both p-values and passes the claims table's invariants.
    frame = verdict_frame("behaviour", family.reset_index().to_dict("records"))
    assert invariant_problems({"claims": frame}) == []


def test_an_adjusted_p_value_below_the_raw_one_is_an_invariant_problem():
    """Guards the claims table's invariant: Holm never lowers a p-value, and gives one
    exactly where there is a raw one."""
    claims = pd.DataFrame({"id": ["a", "b", "c"], "p_value": [0.01, 0.2, np.nan],
                           "p_adjusted": [0.03, 0.2, np.nan],
                           "verdict": [SUPPORTED, UNDECIDABLE, UNDECIDABLE]})
    assert invariant_problems({"claims": claims}) == []
    for column, row, value in (("p_adjusted", 0, 0.005), ("p_adjusted", 2, 0.5),
                               ("p_adjusted", 1, np.nan)):
        bad = claims.copy()
        bad.loc[row, column] = value
        problems = invariant_problems({"claims": bad})
        assert problems == [f"claims.p_adjusted: below p_value or missing where it is not in "
                            f"claims {[bad.loc[row, 'id']]}"]


def test_table_1s_claims_are_a_family_of_their_own():
    """Guards the entropy family: two controlled nets, each higher than NG in six seeds of
    six (raw p 1/64 each, supported alone) are, Holm-adjusted over the two (1/32), not
    supported any more at the 2.5 % level."""
    rows = []
    for seed in range(6):
        common = {"seed": seed, "n_units": 30, "steps": 100, "lambda_final": 0.01,
                  "d_gp": 4.0, "h_max": np.log(30), "capped_fraction": 0.0, "rate_ratio": 1.0}
        rows.append({**common, "net": "ng", "control": "none", "m": 0.0, "entropy": 3.30})
        for net in ("mcng1", "mcng2"):
            rows.append({**common, "net": net, "control": "literal", "m": 0.5,
                         "entropy": 3.35 + 0.001 * seed})
    by_seed = pd.DataFrame(rows)
    paper = pd.DataFrame({"n_units": [30], "steps": [100], "entropy_ng": [3.1],
                          "entropy_controlled": [3.3]})
    judged = entropy_verdicts(by_seed, entropy_table(by_seed, paper))
    assert [r["p_value"] for r in judged] == pytest.approx([2.0 ** -6] * 2)
    assert [r["p_adjusted"] for r in judged] == pytest.approx([2.0 ** -5] * 2)
    assert {r["family"] for r in judged} == {"entropy"}
    assert [r["verdict"] for r in judged] == [UNDECIDABLE] * 2


def test_the_representation_claims_are_a_family_of_their_own():
    """Guards the representation family: mc1 and mc2 each two units above NG in eight of ten
    seeds and one or two below in the other two give the sign-flip p = 20/1024 = 0.0195, each
    supported alone; beside mc3 (above in every seed, p = 2^-10) Holm gives them 2 x 0.0195 =
    0.039 and neither is supported, while mc3 stays so."""
    ng = [5] * 10
    near = [7] * 8 + [4, 3]
    frame = by_seed_frame({"ng": ng, "mc1": near, "mc2": near, "mc3": [15] * 10})
    alone = representation_table(frame, {"ng": None, "mc1": "ng"}).set_index("net")
    assert alone.loc["mc1", "verdict"] == SUPPORTED
    table = representation_table(frame, {"ng": None, "mc1": "ng", "mc2": "ng",
                                         "mc3": "ng"}).set_index("net")
    controlled = ["mc1", "mc2", "mc3"]
    raw, adjusted = table.loc[controlled, "p_value"], table.loc[controlled, "p_adjusted"]
    assert raw["mc1"] == pytest.approx(20 / 1024) and raw["mc3"] == pytest.approx(2.0 ** -10)
    assert adjusted.tolist() == pytest.approx(holm_adjusted(raw.to_numpy()).tolist())
    assert raw["mc1"] < 0.025 < adjusted["mc1"]
    assert adjusted["mc1"] == pytest.approx(2 * raw["mc1"])
    assert table.loc[controlled, "verdict"].tolist() == [UNDECIDABLE, UNDECIDABLE, SUPPORTED]
    assert math.isnan(table.loc["ng", "p_adjusted"])
    # An undecided claim says what its seeds could detect, at Bonferroni's 2.5 % / 3.
    differences = np.array(near) / 30 - np.array(ng) / 30
    assert table.loc["mc1", "seeds_needed"] == seeds_needed(
        differences.mean(), differences.std(ddof=1), 0.025 / 3)
    assert table.loc["mc1", "seeds_needed"] > 10 and np.isnan(table.loc["mc3", "seeds_needed"])


@pytest.mark.parametrize("bad", [np.array(0.01), np.array([[0.01, 0.02]])],
                         ids=["scalar", "two-dimensional"])
def test_holm_refuses_p_values_that_are_not_a_list(bad):
    """Guards the shape check: a family is a one-dimensional list of p-values."""
    with pytest.raises(ValueError, match="one-dimensional"):
        holm_adjusted(bad)


def test_holm_refuses_p_values_outside_zero_to_one_and_names_only_those():
    """Guards the range check, at both ends: 0 and 1 are p-values, -0.1 and 1.1 are not, and
    the message lists exactly the values outside [0, 1]."""
    np.testing.assert_array_equal(holm_adjusted([0.0, 1.0]), [0.0, 1.0])
    with pytest.raises(ValueError) as refused:
        holm_adjusted([0.0, -0.1, 0.5, 1.0, 1.1])
    assert str(refused.value) == "p-values must lie in [0, 1], got [-0.1, 1.1]"
    for alone in (-0.1, 1.1):
        with pytest.raises(ValueError, match=r"got \[" + str(alone)):
            holm_adjusted([0.5, alone])
