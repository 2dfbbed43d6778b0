"""Sensory statistics on hand-made poses whose clearance and kind are known."""

from __future__ import annotations

import math
import re

import numpy as np
import pandas as pd
import pytest
from scipy import stats

from mcng.experiment.situations import (
    AHEAD,
    FREE,
    SIDE,
    WALL,
    clearance,
    clearance_histogram,
    more_units_near_verdict,
    prototype_placement,
    representation_summary,
    representation_table,
    situation_kinds,
    situation_shares,
)
from mcng.experiment.verdicts import NOT_SUPPORTED, SUPPORTED, UNDECIDABLE
from mcng.world.scenario import Obstacle, Scenario

RADIUS = 0.025


@pytest.fixture(scope="module")
def arena() -> Scenario:
    """A 1 m square with a cylinder of radius 0.1 at (0.3, 0.5) and a 0.2 x 0.1 box at
    (0.75, 0.5)."""
    return Scenario(1.0, 1.0, 0.05, (
        Obstacle("C", "cylinder", (0.3, 0.5), 0.1, radius=0.1),
        Obstacle("B", "box", (0.75, 0.5), 0.1, size=(0.2, 0.1)),
    ), {}, {})


def test_clearance_is_the_distance_from_the_edge(arena):
    poses = np.array([
        [0.3, 0.75, 0.0],    # 0.15 above the cylinder (top at 0.6), 0.25 from the top wall
        [0.05, 0.9, 0.0],    # corner: 0.05 from the left wall
        [0.75, 0.58, 0.0],   # 0.03 above the box's top edge (0.55)
        [0.9, 0.6, 0.0],     # box corner (0.85, 0.55): a 3-4-5 triangle of 0.05 x 0.05 -> 0.0707
        [0.3, 0.5, 0.0],     # inside the cylinder: -0.1 from its wall
    ])
    expected = np.array([0.15, 0.05, 0.03, math.hypot(0.05, 0.05), -0.1]) - RADIUS
    assert clearance(arena, poses, RADIUS) == pytest.approx(expected)


def test_inside_a_box_is_negative(arena):
    assert clearance(arena, np.array([[0.75, 0.5, 0.0]]), 0.0) == pytest.approx([-0.05])


def test_kinds_by_nearest_surface_and_bearing(arena):
    near = 0.05
    poses = np.array([
        [0.5, 0.2, 0.0],            # 0.2 from the bottom wall, 0.22 from the cylinder: free
        [0.5, 0.04, 0.0],           # 0.04 from the bottom wall: wall
        [0.43, 0.5, math.pi],       # 0.03 from the cylinder, facing it: ahead
        [0.43, 0.5, math.pi / 2],   # the same place, the cylinder at 90 deg: side
        [0.43, 0.5, math.pi - math.radians(44)],  # 44 deg off: still ahead
        [0.43, 0.5, math.pi - math.radians(46)],  # 46 deg off: side
        [0.75, 0.6, -math.pi / 2],  # 0.05 above the box facing down: clearance 0.025 -> ahead
    ])
    kinds = situation_kinds(arena, poses, RADIUS, near, ahead_deg=45.0)
    assert kinds.tolist() == [FREE, WALL, AHEAD, SIDE, AHEAD, SIDE, AHEAD]
    shares = situation_shares(kinds)
    assert shares == {FREE: 1 / 7, AHEAD: 3 / 7, SIDE: 2 / 7, WALL: 1 / 7}


def test_histogram_shares_with_an_open_last_bin():
    values = np.array([-0.01, 0.005, 0.015, 0.03, 0.5, 2.0])
    hist = clearance_histogram(values, [0.0, 0.01, 0.02, 0.1])
    assert hist["share"].tolist() == pytest.approx([2 / 6, 1 / 6, 1 / 6, 2 / 6])
    assert hist["clearance_high"].iloc[-1] == np.inf
    assert hist["share"].sum() == pytest.approx(1.0)


def data_with_rare_near_views(rng):
    """900 free frames around 0 (clearance 0.3) and 100 near frames around 1 (clearance 0.01)."""
    free = rng.normal(0.0, 0.05, size=(900, 2))
    near = rng.normal(1.0, 0.05, size=(100, 2))
    return np.vstack([free, near]), np.r_[np.full(900, 0.3), np.full(100, 0.01)]


def test_placement_counts_units_on_near_views():
    data, clear = data_with_rare_near_views(np.random.default_rng(0))
    # Three units in free space, one on the near views, one far from everything.
    prototypes = np.array([[0.0, 0.0], [0.05, 0.0], [0.0, 0.05], [1.0, 1.0], [5.0, 5.0]])
    placement = prototype_placement(prototypes, data, clear, near=0.05)
    assert placement["codes_near"].tolist() == [False, False, False, True, False]
    assert placement["frames"].sum() == 1000 and placement["frames"].iloc[4] == 0
    assert np.isnan(placement["median_clearance"].iloc[4])
    summary = representation_summary(prototypes, data, clear, near=0.05)
    assert summary["units_near"] == 1 and summary["unit_share_near"] == pytest.approx(0.2)
    assert summary["data_share_near"] == pytest.approx(0.1)
    # One unit for 100 near frames, three for 900 free ones: similar errors here.
    assert 0 < summary["qe_near"] < 0.2 and 0 < summary["qe_free"] < 0.2


def by_seed_frame(units_near: dict[str, list[int]], n_units: int = 30) -> pd.DataFrame:
    rows = [{"net": net, "seed": seed, "n_units": n_units, "units_near": k,
             "unit_share_near": k / n_units, "data_share_near": 0.2,
             "median_unit_clearance": 0.1, "qe_near": 0.1, "qe_free": 0.05}
            for net, counts in units_near.items() for seed, k in enumerate(counts)]
    return pd.DataFrame(rows)


NG_NEAR = [5, 6, 4, 5, 5, 6, 4, 5, 5, 6]  # plain NG's units on near views, ten seeds of 30


def test_more_near_units_in_every_seed_is_supported_at_ten_seeds():
    """Guards the direction and the pairing of the representation test: a net with a few more
    near units than NG in each of ten seeds is supported, at the sign-flip test's floor 2^-10,
    although NG's own seeds differ far more than that (fails if the test looks the other way,
    or compares each seed with NG's mean rather than with NG on the same seed)."""
    ng = [2, 12, 3, 11, 2, 12, 3, 11, 2, 12]
    more = [k + extra for k, extra in zip(ng, [1, 2, 1, 1, 2, 1, 2, 1, 1, 2], strict=True)]
    found = more_units_near_verdict(by_seed_frame({"ng": ng, "more": more}), "more")
    assert found["verdict"] == SUPPORTED
    assert found["seeds"] == 10 and found["p_value"] == pytest.approx(2.0 ** -10)
    assert found["effect"] == pytest.approx(np.mean(np.subtract(more, ng)) / 30)
    assert "higher in 10, lower in 0" in found["observed"]


def test_one_extreme_seed_is_not_a_finding_though_the_pooled_units_say_so():
    """Guards why the seed is the unit: one seed whose every unit codes near views, and nine
    whose differences from NG go both ways.  Pooled over seeds the units look like a finding
    (Fisher's exact test, the statistic this replaces, gives p = 0.010 < 0.025); per seed it
    is one seed against nine that cancel, and the claim is not decidable."""
    ng = [5] * 10
    net = [30, 4, 6, 4, 6, 4, 6, 4, 6, 4]
    pooled = stats.fisher_exact([[sum(net), 300 - sum(net)], [sum(ng), 300 - sum(ng)]],
                                alternative="greater").pvalue
    assert pooled < 0.025
    found = more_units_near_verdict(by_seed_frame({"ng": ng, "net": net}), "net")
    assert found["verdict"] == UNDECIDABLE
    assert found["p_value"] > 0.25 and "higher in 5, lower in 5" in found["observed"]


def test_fewer_near_units_in_every_seed_is_not_supported():
    """Guards the "not supported" side: a net with fewer near units than NG in every seed has
    an interval below the margin 0.05 (fails if the margin or the interval is ignored)."""
    fewer = [k - cut for k, cut in zip(NG_NEAR, [3, 2, 3, 4, 2, 3, 2, 3, 4, 3], strict=True)]
    found = more_units_near_verdict(by_seed_frame({"ng": NG_NEAR, "fewer": fewer}), "fewer")
    assert found["verdict"] == NOT_SUPPORTED
    assert found["effect_high"] < 0.0 < found["p_value"]


@pytest.mark.parametrize(("dropped", "missing"), [("net", "[3, 7]"), ("ng", "[7]")])
def test_a_seed_one_net_lacks_is_refused_not_dropped(dropped, missing):
    """Guards the pairing: the nets of a seed are compared with each other, so a seed that
    one of them lacks is an error naming that net and the seeds (fails if the seeds are
    silently narrowed to those both have)."""
    frame = by_seed_frame({"ng": NG_NEAR, "net": [k + 2 for k in NG_NEAR]})
    seeds = [3, 7] if dropped == "net" else [7]
    frame = frame[~((frame["net"] == dropped) & frame["seed"].isin(seeds))]
    with pytest.raises(ValueError, match=rf"net '{dropped}' has no placement for seeds "
                                         rf"{re.escape(missing)}"):
        more_units_near_verdict(frame, "net")


def test_representation_table_judges_only_controlled_nets():
    frame = by_seed_frame({"ng": NG_NEAR, "mcng1": [k + 7 for k in NG_NEAR]})
    table = representation_table(frame, {"ng": None, "mcng1": "ng"})
    assert table["net"].tolist() == ["ng", "mcng1"]
    assert table["verdict"].tolist() == ["", SUPPORTED]
    assert table.loc[1, "units_near"] == sum(NG_NEAR) + 70 and table.loc[1, "units"] == 300


def test_representation_verdicts_are_claims_rows_for_the_controlled_nets_only():
    """Guards the claims rows: one per controlled net, its unit the seed and its count the
    seeds, its test the per-seed sign-flip test (fails if the rows say the pooled units)."""
    from mcng.experiment.situations import representation_verdicts
    from mcng.experiment.verdicts import merge_verdicts, verdict_frame

    by_seed = by_seed_frame({"ng": NG_NEAR, "mcng1": [k + 7 for k in NG_NEAR]})
    table = representation_table(by_seed, {"ng": None, "mcng1": "ng"})
    rows = representation_verdicts(table)
    assert [row["id"] for row in rows] == ["representation_mcng1_more_near_units_than_ng"]
    assert rows[0]["unit"] == "seed" and rows[0]["unit_count"] == 10
    assert "per-seed difference" in rows[0]["test"] and "sign-flip" in rows[0]["test"]
    assert rows[0]["verdict"] == table.loc[table["net"] == "mcng1", "verdict"].iloc[0]
    merged = merge_verdicts([verdict_frame("representation", rows)])
    assert merged["source"].tolist() == ["representation"]
