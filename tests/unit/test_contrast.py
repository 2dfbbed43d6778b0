"""The contrast over the planner: the seed-paired differences in collision rate over a grid of
planner settings, the range where the claim holds, and its figure (constructed tables)."""

from __future__ import annotations

import functools

import numpy as np
import pandas as pd
import pytest
from matplotlib.figure import Figure

from mcng.experiment.contrast import (
    contrast_pairs,
    contrast_ranges,
    contrast_table,
    range_tests,
    seed_difference_table,
    seed_differences,
)
from mcng.experiment.multiplicity import holm_adjusted
from mcng.experiment.seedstats import seed_test
from mcng.report.figures.contrast import figure_contrast

SEEDS = range(10)
DEPTHS = (1, 2, 3, 4)
PENALTIES = (-1.0, -5.0)


def by_seed(rates: dict[tuple[str, str], list[float]]) -> pd.DataFrame:
    """A behaviour_by_seed table: per (net, side) one collision rate per seed."""
    return pd.DataFrame([{"net": net, "side": side, "seed": seed, "collision_rate": rate}
                         for (net, side), values in rates.items()
                         for seed, rate in zip(SEEDS, values, strict=True)])


def grid_tables(rate_of) -> tuple[dict, dict]:
    """Per grid variant its table and coordinates; ``rate_of(net, side, depth, penalty, seed)``."""
    tables, coordinates = {}, {}
    for depth in DEPTHS:
        for penalty in PENALTIES:
            name = f"depth{depth}_collision{penalty:g}"
            tables[name] = by_seed({(net, side): [rate_of(net, side, depth, penalty, seed)
                                                  for seed in SEEDS]
                                    for net in ("ng", "mcng1", "mcng2")
                                    for side in ("left", "right")})
            coordinates[name] = [("sensorimotor.depth", depth), ("reward.collision", penalty)]
    return tables, coordinates


PAIRS = [("mcng1", "ng"), ("mcng2", "ng")]
# Fewer resamples than a run's: the intervals here are far from zero or exactly at it.
N_BOOTSTRAP = 400


def contrast(rate_of) -> pd.DataFrame:
    tables, coordinates = grid_tables(rate_of)
    return contrast_table(tables, seed_difference_table(tables, coordinates, PAIRS), PAIRS,
                          n_bootstrap=N_BOOTSTRAP)


@functools.cache
def ranges(rate_of) -> pd.DataFrame:
    """:func:`contrast_ranges` of ``rate_of``'s grid, indexed by difference, side and line."""
    differences = seed_difference_table(*grid_tables(rate_of), PAIRS)
    return contrast_ranges(contrast(rate_of), differences,
                           n_bootstrap=N_BOOTSTRAP).set_index(["net", "side", "line"])


def paper_like(net, side, depth, _penalty, seed):
    """NG collides from the right at every depth; mcNG1 less so from depth 3 on (by 0.3, with a
    seed's noise of +-0.05), and at depth 2 a little less on average but not in every seed
    (its interval spans zero); mcNG2 as NG; from the left, all as NG."""
    base = 0.6 + 0.05 * ((seed % 3) - 1)
    if net == "mcng1" and side == "right" and depth >= 3:
        return base - 0.3 + 0.02 * (seed % 2)
    if net == "mcng1" and side == "right" and depth == 2:
        return base + (0.3 if seed % 2 else -0.36)
    return base


@functools.cache
def paper_table() -> pd.DataFrame:
    return contrast(paper_like)


def test_the_pairs_are_the_papers_controlled_nets_with_their_plain_net():
    counterparts = {"ng": None, "mcng1": "ng", "mcng2": "ng", "mcng1_smoothed": "ng"}
    assert contrast_pairs(counterparts) == PAIRS
    assert contrast_pairs({"ng": None, "mcng2": "ng"}) == [("mcng2", "ng")]


def test_the_difference_is_paired_within_seeds():
    """Guards the pairing: a difference per seed, the net's rate less the reference's, on the
    seeds both have (shuffled rows change nothing)."""
    rates = [(7 * s % 10) / 10 for s in SEEDS]  # not in the seeds' order
    table = by_seed({("ng", "right"): [0.5 - 0.01 * s for s in SEEDS],
                     ("mcng1", "right"): rates})
    differences = seed_differences(table.sample(frac=1.0, random_state=1), "mcng1", "ng",
                                   "right")
    assert differences.index.tolist() == list(SEEDS)
    assert np.allclose(differences.to_numpy(), [rates[s] - 0.5 + 0.01 * s for s in SEEDS])
    with pytest.raises(ValueError, match="no collision rate of 'mcng2' from the right start"):
        seed_differences(table, "mcng2", "ng", "right")


def test_the_table_has_a_row_per_variant_side_and_pair_with_seedstats_interval():
    tables, _ = grid_tables(paper_like)
    table = paper_table()
    assert len(table) == len(DEPTHS) * len(PENALTIES) * 2 * len(PAIRS)
    first = table.iloc[0]
    assert (first["net"], first["side"], first["line"], first["x"]) == ("mcng1", "left", -1.0, 1)
    assert first["x_key"] == "sensorimotor.depth" and first["line_key"] == "reward.collision"
    # The interval and p-value are seedstats' own on the per-seed differences.
    row = table.loc[(table["net"] == "mcng1") & (table["side"] == "right")
                    & (table["x"] == 4) & (table["line"] == -5.0)].iloc[0]
    differences = seed_differences(tables["depth4_collision-5"], "mcng1", "ng", "right")
    expected = seed_test(differences.to_numpy(float), 0.0, "less", n_bootstrap=N_BOOTSTRAP)
    assert (row["difference"], row["low"], row["high"], row["p_value"], row["verdict"]) == (
        expected.effect, expected.low, expected.high, expected.p_value, expected.verdict)
    assert row["n_seeds"] == 10 and row["below_zero"] and not row["above_zero"]
    assert row["net_rate"] == pytest.approx(row["reference_rate"] + row["difference"])


def test_the_range_is_the_depths_where_the_interval_lies_below_zero():
    """Guards the range: mcNG1 collides less from the right from depth 3 on, at both penalties;
    at depth 2 its mean difference is below zero but its interval is not; nowhere else does any
    difference exclude zero."""
    summary = ranges(paper_like)
    for penalty in PENALTIES:
        right = summary.loc[("mcng1", "right", penalty)]
        mean_below = paper_table().query("net == 'mcng1' and side == 'right' and x == 2")
        assert (mean_below["difference"] < 0).all() and (mean_below["high"] > 0).all()
        assert right["holds_at"] == "3–4" and right["n_holds"] == 2
        assert right["summary"].startswith(
            f"mcNG1 − NG, right start, reward.collision = {penalty:g}: below zero, its interval "
            "excluding zero, at sensorimotor.depth 3–4 (2 of 4); supported at a single "
            "sensorimotor.depth after Holm's correction over the 4: 3–4; averaged over 1–4, ")
        for key in [("mcng1", "left", penalty), ("mcng2", "right", penalty)]:
            assert summary.loc[key, "n_holds"] == 0 and pd.isna(summary.loc[key, "holds_at"])


def test_where_the_controlled_net_is_worse_the_range_excludes_it():
    """Guards the direction: where mcNG1 collides *more* than NG (depth 2 at penalty -5) the
    range leaves that depth out and names it as reversed."""
    def worse_at_two(net, side, depth, penalty, seed):
        if net == "mcng1" and side == "right" and depth == 2 and penalty == -5.0:
            return 0.9 - 0.01 * seed
        return paper_like(net, side, depth, penalty, seed) if depth != 2 else \
            paper_like(net, side, 3, penalty, seed)

    summary = ranges(worse_at_two)
    worse = summary.loc[("mcng1", "right", -5.0)]
    assert worse["holds_at"] == "3–4" and worse["reversed_at"] == "2"
    assert "; above zero (more collisions), its interval excluding zero, at 2; " in \
        worse["summary"]
    assert summary.loc[("mcng1", "right", -1.0), "holds_at"] == "2–4"


def test_an_interval_touching_zero_is_not_in_the_range():
    """Equal rates in every seed: the difference is exactly zero, not below it."""
    summary = ranges(lambda *_: 0.4)
    assert (summary["n_holds"] == 0).all() and summary["reversed_at"].isna().all()
    assert summary["supported_adjusted_at"].isna().all()
    assert (summary["range_verdict"] != "supported").all()
    assert summary["summary"].iloc[0].startswith(
        "mcNG1 − NG, left start, reward.collision = -1: at no sensorimotor.depth of the 4 is it "
        "below zero with its interval excluding zero; supported at a single sensorimotor.depth "
        "after Holm's correction over the 4: none; averaged over 1–4, +0.000 [+0.000, +0.000]")


def test_each_points_p_value_is_holm_adjusted_over_its_line():
    """Guards the family of the per-setting correction: the line (pair, side, penalty), not the
    whole table nor a single point; the adjusted verdict is judged at the adjusted value."""
    table = paper_table()
    for _, line in table.groupby(["net", "side", "line"]):
        assert np.allclose(line["p_adjusted"], holm_adjusted(line["p_value"].to_numpy()))
    assert (table["p_adjusted"] >= table["p_value"]).all()
    assert (table["p_adjusted"] > table["p_value"]).any()
    raw_only = table.loc[(table["verdict"] == "supported")
                         & (table["verdict_adjusted"] != "supported")]
    assert (raw_only["p_adjusted"] >= 0.025).all()


def one_good_depth(net, side, depth, penalty, seed):
    """mcNG1 collides less from the right at depth 4 only (by 0.3 in every seed); elsewhere it
    collides more by 0.05 to 0.15, varying over seeds: a point holds, the range does not."""
    base = paper_like("ng", side, depth, penalty, seed)
    if net != "mcng1" or side != "right":
        return base
    return base - 0.3 if depth == 4 else base + 0.05 + 0.01 * seed


def test_the_range_test_averages_each_seed_over_the_line_and_adjusts_over_lines():
    """Guards the test over the range: the per-seed mean over x, tested once per line, Holm
    over every line. A single good depth among worse ones holds at that point but fails over
    the range; a difference at every depth from 3 on passes it."""
    differences = seed_difference_table(*grid_tables(one_good_depth), PAIRS)
    tests = range_tests(differences, n_bootstrap=N_BOOTSTRAP).set_index(
        ["net", "side", "line"])
    line = differences.query("net == 'mcng1' and side == 'right' and line == -1.0")
    averaged = line.groupby("seed")["difference"].mean().to_numpy()
    expected = seed_test(averaged, 0.0, "less", n_bootstrap=N_BOOTSTRAP)
    got = tests.loc[("mcng1", "right", -1.0)]
    assert (got["range_difference"], got["range_p_value"], got["range_x"]) == (
        pytest.approx(expected.effect), expected.p_value, "1–4")
    assert np.allclose(tests["range_p_adjusted"],
                       holm_adjusted(tests["range_p_value"].to_numpy()))
    assert len(tests) == len(PAIRS) * 2 * len(PENALTIES)
    assert ranges(one_good_depth).loc[("mcng1", "right", -1.0), "holds_at"] == "4"
    assert got["range_verdict"] != "supported"
    assert ranges(paper_like).loc[("mcng1", "right", -1.0), "range_verdict"] == "supported"


def test_no_pair_is_refused():
    with pytest.raises(ValueError, match="no controlled net"):
        seed_difference_table(*grid_tables(paper_like), [])


def test_the_figure_has_a_panel_per_side_and_a_line_per_difference_and_penalty():
    figure = figure_contrast(paper_table())
    assert isinstance(figure, Figure)
    left, right = figure.axes
    assert [ax.get_title() for ax in (left, right)] == ["left start", "right start"]
    assert len(right.get_lines()) == len(PAIRS) * len(PENALTIES) + 1  # and the zero line
    assert len(right.collections) == len(PAIRS) * len(PENALTIES)      # the shaded intervals
    assert right.get_xlabel() == "sensorimotor.depth"
