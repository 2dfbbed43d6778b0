"""Sensory statistics on hand-made poses whose clearance and kind are known."""

from __future__ import annotations

import math

import numpy as np
import pandas as pd
import pytest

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


def test_verdict_supported_not_supported_and_undecidable():
    frame = by_seed_frame({"ng": [3, 4, 3, 4, 3], "more": [12, 11, 13, 12, 12],
                           "fewer": [0, 1, 0, 0, 1], "same": [4, 3, 3, 4, 4]})
    assert more_units_near_verdict(frame, "more")["verdict"] == SUPPORTED
    assert more_units_near_verdict(frame, "fewer")["verdict"] == NOT_SUPPORTED
    small = by_seed_frame({"ng": [1], "same": [2]}, n_units=10)
    assert more_units_near_verdict(small, "same")["verdict"] == UNDECIDABLE


def test_representation_table_judges_only_controlled_nets():
    frame = by_seed_frame({"ng": [3, 4], "mcng1": [12, 11]})
    table = representation_table(frame, {"ng": None, "mcng1": "ng"})
    assert table["net"].tolist() == ["ng", "mcng1"]
    assert table["verdict"].tolist() == ["", SUPPORTED]
    assert table.loc[1, "units_near"] == 23 and table.loc[1, "units"] == 60


def test_representation_verdicts_are_claims_rows_for_the_controlled_nets_only():
    import pandas as pd

    from mcng.experiment.situations import representation_table, representation_verdicts
    from mcng.experiment.verdicts import merge_verdicts, verdict_frame

    by_seed = pd.DataFrame([
        {"net": net, "seed": seed, "units_near": near, "n_units": 30, "data_share_near": 0.1,
         "median_unit_clearance": 0.2, "qe_near": 0.1, "qe_free": 0.05}
        for seed in (0, 1) for net, near in (("ng", 3), ("mcng1", 12))])
    table = representation_table(by_seed, {"ng": None, "mcng1": "ng"})
    rows = representation_verdicts(table)
    assert [row["id"] for row in rows] == ["representation_mcng1_more_near_units_than_ng"]
    assert rows[0]["unit"] == "unit" and rows[0]["unit_count"] == 60
    assert rows[0]["verdict"] == table.loc[table["net"] == "mcng1", "verdict"].iloc[0]
    merged = merge_verdicts([verdict_frame("representation", rows)])
    assert merged["source"].tolist() == ["representation"]
