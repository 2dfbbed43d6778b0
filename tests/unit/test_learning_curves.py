"""The learning curves and the claim "learning while acting reaches the closed-set net's
collision rate in fewer environment steps" (mcng.experiment.learning_curves), on synthetic
per-seed curves."""

import numpy as np
import pandas as pd
import pytest

from mcng.experiment import learning_curves as lc
from mcng.experiment.curve_rows import CLOSED_SET, WHILE_ACTING
from mcng.experiment.verdicts import NOT_SUPPORTED, SUPPORTED, UNDECIDABLE, verdict_frame
from mcng.learning.kinds import BEYOND

CHECKPOINTS = (1000, 2000, 4000, 8000, 19535, 25535)
TRIALS = 10  # per side


def curve_rows(net, learning, seed, collisions, entropy=3.0, lived=0):
    """One seed's curve of ``net``: per checkpoint the collisions pooled over both sides (of
    2 x TRIALS), split between the left and the right start."""
    rows = []
    for steps, k in zip(CHECKPOINTS, collisions, strict=True):
        for side, part in (("left", (k + 1) // 2), ("right", k // 2)):
            rows.append({"seed": seed, "net": net, "learning": learning, "steps": steps,
                         "side": side, "trials": TRIALS, "collisions": part,
                         "entropy": entropy + steps / 1e5,
                         "lived_collisions": lived + steps // 100})
    return rows


def curves(closed_by_seed, acting_by_seed):
    """Per-seed rows of the closed net ``ng`` and the acting net ``ng_acting``."""
    rows = []
    for seed, (closed, acting) in enumerate(zip(closed_by_seed, acting_by_seed, strict=True)):
        rows += curve_rows("ng", CLOSED_SET, seed, closed)
        rows += curve_rows("ng_acting", WHILE_ACTING, seed, acting, entropy=2.5, lived=7)
    return pd.DataFrame(rows)


def judged(per_seed):
    steps = lc.steps_to_reach_table(per_seed, {"ng_acting": "ng"})
    (row,) = lc.steps_verdicts(steps)
    return steps, row


# The closed net's pooled collisions out of 20: it falls to 4/20 = 0.2 at its full life, so
# the target is 0.3 (6 of 20), first met at 8000 steps.
CLOSED = (18, 16, 12, 6, 5, 4)


def test_an_acting_net_that_never_gets_below_the_target_is_not_supported():
    """Guards "a claim must be able to fail": an acting net stuck at 0.9 on every seed is
    censored at twice the last checkpoint and the claim is *not supported* (fails if a
    censored net counted as reaching at its last checkpoint or were dropped)."""
    steps, row = judged(curves([CLOSED] * 10, [(18,) * 6] * 10))
    assert steps["acting_censored"].all()
    assert (steps["steps_acting"] == 2 * CHECKPOINTS[-1]).all()
    assert row["verdict"] == NOT_SUPPORTED and row["effect"] < 0
    assert "never in 10 of 10 seeds" in row["observed"]


def test_an_acting_net_four_times_sooner_on_every_seed_of_ten_is_supported():
    """Guards the supported side: reaching the target at a quarter of the closed net's steps
    on all ten seeds (log2 ratio 2 > the margin of one halving) is *supported*; fails if the
    ratio's direction is reversed or the test is two-sided."""
    # The closed net crosses at 8000 (seeds 0-4) or 4000 (5-9); the acting net at 2000 or 1000.
    closed = [CLOSED] * 5 + [(18, 16, 6, 6, 5, 4)] * 5
    acting = [(18, 6, 6, 6, 6, 6)] * 5 + [(6,) * 6] * 5
    steps, row = judged(curves(closed, acting))
    assert steps["log2_ratio"].tolist() == [2.0] * 10
    assert row["verdict"] == SUPPORTED and row["effect"] == 2.0
    assert row["family"] == BEYOND and row["unit_count"] == 10
    assert "median steps to reach 1 500 (ng_acting; never in 0 of 10 seeds) against 6 000" \
        in row["observed"]


def test_a_mixed_acting_net_is_not_decidable():
    """Guards the middle verdict: eight times sooner on five seeds and over twice later on five
    leaves the claim *not decidable* (a mean near one halving, the interval reaching well past
    it on both sides); fails if the verdict took the mean alone or ignored the interval."""
    sooner, later = (6,) * 6, (18, 18, 18, 18, 6, 6)
    steps, row = judged(curves([CLOSED] * 10, [sooner, later] * 5))  # ng crosses at 8000
    assert sorted(steps["log2_ratio"]) == pytest.approx([np.log2(8000 / 19535)] * 5 + [3] * 5)
    assert row["effect_low"] < 0 < 1 < row["effect_high"]
    assert row["verdict"] == UNDECIDABLE


def test_the_steps_to_reach_is_the_first_crossing():
    """Guards the first-crossing rule: a curve that dips to the target at 2000, rises above it
    and comes back at 8000 reached it at 2000 (fails if the last crossing, or the first
    checkpoint from which it stays below, were taken)."""
    rates = pd.Series([0.5, 0.3, 0.45, 0.2, 0.2, 0.2], index=CHECKPOINTS)
    assert lc.steps_to_reach(rates, 0.3) == (2000.0, False)
    assert lc.steps_to_reach(rates.iloc[::-1], 0.3) == (2000.0, False)
    assert lc.steps_to_reach(rates, 0.1) == (2.0 * CHECKPOINTS[-1], True)


def test_a_rate_equal_to_the_target_reaches_it_and_equal_steps_tie_at_zero():
    """Guards ties: a rate exactly at the target (0.8 = 0.7 + 0.1, which floating-point sums to
    0.7999...) counts as reached, and two nets that reach it at the same checkpoint give a log2
    ratio of 0 (fails if the comparison were strict or missed by rounding)."""
    closed = (20, 20, 20, 20, 16, 14)    # full life 0.7: target 0.8 = 16 of 20, met at 19535
    acting = (20, 20, 20, 20, 16, 16)
    steps, _ = judged(curves([closed] * 3, [acting] * 3))
    assert (steps["steps_closed"] == 19535).all() and (steps["steps_acting"] == 19535).all()
    assert (steps["log2_ratio"] == 0).all() and not steps["acting_censored"].any()


def test_the_table_pools_the_sides_per_seed_and_pairs_the_differences():
    """Guards the curves' table: the pooled rate of a seed is its collisions over both sides'
    trials, the mean is over seeds, the difference is acting less closed, the entropy of a map
    without units is nan, and the intervals are reproducible (fails if a side's rows were
    left out of the pooled one, the difference's sign reversed or the perfect map given an
    entropy)."""
    per_seed = curves([CLOSED, (17, 15, 11, 5, 3, 2)], [(12,) * 6, (9,) * 6])
    perfect = pd.DataFrame(curve_rows("perfect", CLOSED_SET, 0, (2,) * 6)
                           + curve_rows("perfect", CLOSED_SET, 1, (1,) * 6)
                           ).assign(entropy=np.nan)
    per_seed = pd.concat([per_seed, perfect], ignore_index=True)
    table = lc.learning_curves_table(per_seed, {"ng_acting": "ng"}, closed_set_end=19535)
    again = lc.learning_curves_table(per_seed, {"ng_acting": "ng"}, closed_set_end=19535)
    pd.testing.assert_frame_equal(table, again)
    row = table.set_index(["net", "steps", "side"])
    both = row.loc[("ng", 1000, lc.BOTH)]
    assert both["collision_rate"] == pytest.approx((18 / 20 + 17 / 20) / 2)
    assert both["trials"] == 40 and both["collisions"] == 35
    left = row.loc[("ng", 1000, "left")]
    assert left["collision_rate"] == pytest.approx((9 / 10 + 9 / 10) / 2)
    acting = row.loc[("ng_acting", 1000, lc.BOTH)]
    assert acting["difference"] == pytest.approx(((12 - 18) / 20 + (9 - 17) / 20) / 2)
    assert acting["closed"] == "ng" and np.isnan(row.loc[("ng", 1000, lc.BOTH), "difference"])
    assert acting["difference_low"] <= acting["difference"] <= acting["difference_high"]
    assert acting["lived_collisions"] == 7 + 10
    assert np.isnan(row.loc[("perfect", 1000, lc.BOTH), "entropy"])
    assert row.loc[("ng", 25535, lc.BOTH), "entropy"] == pytest.approx(3.0 + 0.25535)
    assert (table["closed_set_end"] == 19535).all()
    assert list(dict.fromkeys(table["side"])) == ["left", "right", lc.BOTH]


def test_a_verdict_row_is_judged_again_at_a_larger_p_value():
    """Guards the judge the claims stage uses for a family shared across sources: a supported
    row judged at a p-value above the level becomes not decidable when its interval reaches
    one halving, not supported when it does not."""
    assert lc.judged_at({"effect_low": 0.5, "effect_high": 3.0}, 0.001) == SUPPORTED
    assert lc.judged_at({"effect_low": 0.5, "effect_high": 3.0}, 0.04) == UNDECIDABLE
    assert lc.judged_at({"effect_low": 0.1, "effect_high": 0.9}, 0.04) == NOT_SUPPORTED


def test_the_verdict_rows_fit_the_verdict_table():
    """Guards the rows' form: they build a verdict frame (no unknown column) with the claim's
    id."""
    _, row = judged(curves([CLOSED] * 3, [(6,) * 6] * 3))
    frame = verdict_frame("learning_curves", [row])
    assert frame.loc[0, "id"] == lc.claim_id("ng_acting", "ng")
    assert frame.loc[0, "p_adjusted"] == row["p_adjusted"]


def test_a_family_spanning_two_sources_is_holm_adjusted_over_both():
    """Guards the claims stage's merge of the family beyond the paper: the utility net's
    representation claim and an acting net's learning-curve claim, each supported at p = 0.02
    in its own source (a family of one there), are adjusted together to 0.04 and judged again
    by their own rules; a family within one source keeps its source's adjustment; a shared
    family without a judge for a source is refused (fails if the merge only concatenated)."""
    from mcng.experiment import situations
    from mcng.experiment.verdicts import merge_verdicts

    utility = verdict_frame("representation", [
        {"id": "u", "family": BEYOND, "p_value": 0.02, "p_adjusted": 0.02,
         "effect_low": 0.01, "effect_high": 0.2, "verdict": SUPPORTED},
        {"id": "m", "family": "representation", "p_value": 0.01, "p_adjusted": 0.01,
         "effect_low": 0.01, "effect_high": 0.2, "verdict": SUPPORTED}])
    acting = verdict_frame("learning_curves", [
        {"id": "a", "family": BEYOND, "p_value": 0.02, "p_adjusted": 0.02,
         "effect_low": 0.2, "effect_high": 0.8, "verdict": SUPPORTED}])
    judges = {"representation": situations.judged_at, "learning_curves": lc.judged_at}
    merged = merge_verdicts([utility, acting], judges).set_index("id")
    assert merged.loc[["u", "a"], "p_adjusted"].tolist() == pytest.approx([0.04, 0.04])
    # The utility claim's interval reaches its margin 0.05; the acting net's stays below one
    # halving.
    assert merged.loc["u", "verdict"] == UNDECIDABLE
    assert merged.loc["a", "verdict"] == NOT_SUPPORTED
    assert merged.loc["m", "p_adjusted"] == 0.01 and merged.loc["m", "verdict"] == SUPPORTED
    assert merge_verdicts([utility], judges).set_index("id").loc["u", "verdict"] == SUPPORTED
    with pytest.raises(ValueError, match="no judge for 'learning_curves'"):
        merge_verdicts([utility, acting], {"representation": situations.judged_at})


def test_the_figure_draws_acting_nets_dashed_and_marks_the_closed_sets_end():
    """Guards the learning-curves figure: a panel per start and one of the entropy, the steps
    on a log axis, the acting net dashed in its closed net's colour, no entropy line for the
    perfect map, and the vertical mark at the table's closed_set_end (fails if the mark were
    drawn at another step or the styles swapped)."""
    from mcng.report.figures.learning_curves import figure_learning_curves

    perfect = pd.DataFrame(curve_rows("perfect", CLOSED_SET, 0, (2,) * 6)
                           + curve_rows("perfect", CLOSED_SET, 1, (1,) * 6)
                           ).assign(entropy=np.nan)
    per_seed = pd.concat([curves([CLOSED] * 2, [(6,) * 6] * 2), perfect], ignore_index=True)
    table = lc.learning_curves_table(per_seed, {"ng_acting": "ng"}, closed_set_end=19535)
    left, right, entropy = figure_learning_curves(table).axes
    assert left.get_xscale() == "log" and entropy.get_title().startswith("winner entropy")
    styles = {line.get_label(): (line.get_linestyle(), line.get_color())
              for line in left.get_lines() if not line.get_label().startswith("_")}
    assert styles["ng_acting (while acting)"] == ("--", styles["NG"][1])
    assert styles["NG"][0] == "-" and "perfect map" in styles
    assert len([line for line in entropy.get_lines()
                if not line.get_label().startswith("_")]) == 2
    marks = [line.get_xdata()[0] for line in right.get_lines()
             if line.get_label().startswith("_")]
    assert marks == [19535]


def test_the_written_tables_match_their_declared_schema(tmp_path):
    """Guards workflow/schemas/tables.yaml against the tables the stage writes: every column
    declared with its type, none undeclared, and the rate invariants hold (fails if a column
    is added, dropped or renamed on one side only)."""
    from pathlib import Path

    from mcng.common.io import write_csv
    from mcng.report.checks import table_problems

    per_seed = curves([CLOSED] * 3, [(6,) * 6, (18,) * 6, (6,) * 6])
    write_csv(tmp_path / "learning_curves.csv",
              lc.learning_curves_table(per_seed, {"ng_acting": "ng"}, closed_set_end=19535))
    write_csv(tmp_path / "learning_steps.csv",
              lc.steps_to_reach_table(per_seed, {"ng_acting": "ng"}))
    schema = Path(__file__).resolve().parents[2] / "workflow/schemas/tables.yaml"
    assert table_problems(tmp_path, schema, required=False) == []


def test_a_median_among_censored_seeds_is_said_as_more_than_the_life():
    """Guards the sentences: a median steps to reach that falls among the seeds that never got
    there (counted at twice the last checkpoint) is no number of steps; it is said as more than
    the steps lived, and a median within the life as its number."""
    from mcng.experiment.learning_curves import median_steps_text

    life = 25535
    assert median_steps_text(pd.Series([19535, 51070, 51070]), life) == "more than 25 535"
    assert median_steps_text(pd.Series([1000, 4000, 51070]), life) == "4 000"
