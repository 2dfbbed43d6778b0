"""Wilson and Newcombe intervals against published values; tables; claim verdicts; figures."""

from __future__ import annotations

from pathlib import Path

import matplotlib.pyplot as plt
import numpy as np
import pandas as pd
import pytest

from mcng.behaviour import (
    NOT_SUPPORTED,
    SUPPORTED,
    UNDECIDABLE,
    behaviour_table,
    claim_verdicts,
    cliffs_delta,
    load_claims,
    newcombe_interval,
    trial_metrics_frame,
    wilson_interval,
)
from mcng.figures.behaviour import figure_behaviour_stats, figure_trials

CLAIMS = Path(__file__).resolve().parents[2] / "data" / "paper" / "behaviour_claims.yaml"


# ---------------------------------------------------------------------- intervals


@pytest.mark.parametrize(("k", "n", "low", "high"), [
    # Newcombe (1998), Statistics in Medicine 17:857, Table I, Wilson score method.
    (81, 263, 0.2553, 0.3662),
    (15, 148, 0.0624, 0.1605),
    (0, 20, 0.0, 0.1611),
    (1, 29, 0.0061, 0.1718),
])
def test_wilson_interval_matches_published_values(k, n, low, high):
    got = wilson_interval(k, n)
    assert got == (pytest.approx(low, abs=6e-5), pytest.approx(high, abs=6e-5))


def test_wilson_interval_edge_cases():
    assert all(np.isnan(wilson_interval(0, 0)))
    low, high = wilson_interval(10, 10)
    assert high == 1.0 and 0.69 < low < 0.73
    assert wilson_interval(5, 10, 0.99)[0] < wilson_interval(5, 10, 0.95)[0]
    with pytest.raises(ValueError):
        wilson_interval(11, 10)


@pytest.mark.parametrize(("counts", "low", "high"), [
    # Newcombe (1998), Statistics in Medicine 17:873, Table II, method 10.
    ((56, 70, 48, 80), 0.0524, 0.3339),
    ((9, 10, 3, 10), 0.1705, 0.8090),
    ((5, 56, 0, 29), -0.0381, 0.1926),
    ((0, 10, 0, 20), -0.1611, 0.2775),
])
def test_newcombe_interval_matches_published_values(counts, low, high):
    assert newcombe_interval(*counts) == (pytest.approx(low, abs=6e-5),
                                          pytest.approx(high, abs=6e-5))


def test_cliffs_delta_counts_pairs_and_treats_inf_as_latest():
    assert cliffs_delta(np.array([1, 2]), np.array([3, 4])) == -1.0
    assert cliffs_delta(np.array([1, 3]), np.array([2, 2])) == 0.0
    # Pairs: (5,5) tie, (5,inf) <, (inf,5) >, (inf,inf) tie.
    assert cliffs_delta(np.array([5, np.inf]), np.array([5, np.inf])) == 0.0
    assert cliffs_delta(np.array([np.inf]), np.array([1.0, 2.0])) == 1.0


# ---------------------------------------------------------------------- tables


def trials(net, side, n, collision_rate, first, rng, curvature_mean=2.0, turn_fraction=0.3):
    """Constructed trial metrics: the first round(collision_rate * n) trials collide."""
    collided = np.arange(n) < round(collision_rate * n)
    first = np.broadcast_to(np.asarray(first, dtype=float), (n,))
    return pd.DataFrame({
        "net": net, "side": side, "seed": np.arange(n) % 5, "start": np.arange(n),
        "collided": collided, "reached_goal": [not c for c in collided], "steps": 40,
        "first_avoidance_step": first, "n_turns": 5,
        "turn_fraction": rng.normal(turn_fraction, 0.02, n),
        "curvature": rng.normal(curvature_mean, 0.3, n),
        "cumulative_evaluation": 30.0 - 10.0 * np.array(collided),
    })


def paper_like_metrics(n=60, seed=0):
    """NG and mcNG2 collide often and avoid late; mcNG1 rarely collides and avoids early."""
    rng = np.random.default_rng(seed)
    parts = []
    for side in ("left", "right"):
        parts.append(trials("ng", side, n, 0.8, rng.integers(9, 14, n), rng, 2.5))
        parts.append(trials("mcng1", side, n, 0.05, rng.integers(5, 9, n), rng, 1.6))
        parts.append(trials("mcng2", side, n, 1.0, rng.integers(11, 16, n), rng, 1.5, 0.05))
    return pd.concat(parts, ignore_index=True)


def test_behaviour_table_counts_rates_and_order():
    metrics = paper_like_metrics(n=20)
    metrics.loc[(metrics.net == "ng") & (metrics.side == "left"), "first_avoidance_step"] = \
        [np.nan] * 5 + [4.0] * 15
    shuffled = metrics.sample(frac=1.0, random_state=1)
    table = behaviour_table(shuffled)
    assert list(zip(table.net, table.side, strict=True)) == [
        ("ng", "left"), ("ng", "right"), ("mcng1", "left"), ("mcng1", "right"),
        ("mcng2", "left"), ("mcng2", "right")]
    ng_left = table.iloc[0]
    assert ng_left.n_trials == 20 and ng_left.collisions == 16 and ng_left.collision_rate == 0.8
    assert (ng_left.collision_low, ng_left.collision_high) == wilson_interval(16, 20)
    assert ng_left.goals == 4
    assert ng_left.median_first_avoidance_step == 4.0 and ng_left.n_never_avoided == 5
    assert table.iloc[4].collision_rate == 1.0
    per_seed = behaviour_table(metrics, by=("net", "side", "seed"))
    assert len(per_seed) == 6 * 5 and per_seed.n_trials.sum() == len(metrics)


def test_trial_metrics_frame_gives_one_row_per_trial():
    step = {"x": 0.0, "y": 0.0, "heading": 0.0, "assembly": 0, "collision": False,
            "goal_reached": False}
    rows = []
    for start in ("nominal", 0):
        for k, command in enumerate([pd.NA, 1, 0, 1]):
            rows.append({"net": "ng", "side": "left", "seed": 0, "start": start, "step": k,
                         "command": command, "reward": np.nan if k == 0 else 1.0,
                         **{**step, "x": 0.1 * k}})
    frame = pd.DataFrame(rows)
    frame["command"] = frame["command"].astype("Int64")
    metrics = trial_metrics_frame(frame)
    assert len(metrics) == 2
    assert list(metrics["first_avoidance_step"]) == [2.0, 2.0]
    assert list(metrics["steps"]) == [3, 3]
    assert set(metrics.columns) >= {"net", "side", "seed", "start", "collided", "curvature"}


# ---------------------------------------------------------------------- verdicts


def compare_claim(quantity, direction="less", nets=("mcng1",), reference=("ng",),
                  sides=("right",)):
    return {"id": f"{quantity}_{direction}", "kind": "compare", "quantity": quantity,
            "nets": list(nets), "reference": list(reference), "sides": list(sides),
            "direction": direction, "margin": 0.1, "text": "t", "paper": {"ng": 11}}


def verdicts(metrics, claims):
    out = claim_verdicts(behaviour_table(metrics), metrics, claims, n_bootstrap=500)
    return dict(zip(out["id"], out["verdict"], strict=True)), out


def test_collision_comparison_verdicts():
    metrics = paper_like_metrics()
    claims = [compare_claim("collided"), compare_claim("collided", "greater")]
    verdict, out = verdicts(metrics, claims)
    assert verdict == {"collided_less": SUPPORTED, "collided_greater": NOT_SUPPORTED}
    assert out["test"].iloc[0].startswith("Fisher")
    assert out["effect"].iloc[0] == pytest.approx(3 / 60 - 48 / 60)
    # Three trials a side cannot decide a 1/3 vs 2/3 difference.
    small = pd.concat([trials("mcng1", "right", 3, 1 / 3, 7, np.random.default_rng(0)),
                       trials("ng", "right", 3, 2 / 3, 11, np.random.default_rng(1))])
    assert verdicts(small, claims[:1])[0]["collided_less"] == UNDECIDABLE
    # Equal rates in many trials rule out a reduction by the margin (0.1): not supported.
    equal = pd.concat([trials("mcng1", "right", 400, 0.5, 7, np.random.default_rng(2)),
                       trials("ng", "right", 400, 0.5, 11, np.random.default_rng(3))])
    verdict, out = verdicts(equal, claims[:1])
    assert verdict["collided_less"] == NOT_SUPPORTED and out["effect_low"].iloc[0] > -0.1


def test_first_avoidance_verdicts_and_never_avoiding_trials():
    metrics = paper_like_metrics()
    claim = compare_claim("first_avoidance_step")
    verdict, out = verdicts(metrics, [claim])
    assert verdict[claim["id"]] == SUPPORTED
    assert out["test"].iloc[0].startswith("Mann-Whitney") and out["effect"].iloc[0] < -0.9
    # The same distribution in both nets: an effect of 0.1 in Cliff's delta is ruled out.
    same = metrics.copy()
    rng = np.random.default_rng(5)
    same["first_avoidance_step"] = rng.integers(5, 15, len(same)).astype(float)
    same = pd.concat([same] * 4, ignore_index=True)
    same["first_avoidance_step"] = rng.integers(5, 15, len(same)).astype(float)
    assert verdicts(same, [claim])[0][claim["id"]] == NOT_SUPPORTED
    # mcNG1 never turns: "never" is later than step 11, so "earlier" is not supported.
    never = metrics.copy()
    never.loc[never.net == "mcng1", "first_avoidance_step"] = np.nan
    verdict, out = verdicts(never, [claim])
    assert verdict[claim["id"]] == NOT_SUPPORTED and out["effect"].iloc[0] == 1.0
    # Two trials each, overlapping: not decidable.
    tiny = pd.concat([trials("mcng1", "right", 2, 0.0, [7, 12], rng),
                      trials("ng", "right", 2, 0.0, [11, 8], rng)])
    assert verdicts(tiny, [claim])[0][claim["id"]] == UNDECIDABLE


def test_pooled_curvature_and_collision_claims():
    metrics = paper_like_metrics()
    pooled = {"nets": ("mcng1", "mcng2"), "reference": ("ng",), "sides": ("left", "right")}
    claims = [compare_claim("curvature", **pooled), compare_claim("collided", **pooled)]
    verdict, out = verdicts(metrics, claims)
    assert verdict["curvature_less"] == SUPPORTED
    assert out["n_group"].iloc[0] == 240 and out["n_reference"].iloc[0] == 120
    # mcNG2 always collides, mcNG1 rarely: pooled 126/240 vs NG's 96/120.
    assert verdict["collided_less"] == SUPPORTED
    assert out["effect"].iloc[1] == pytest.approx(126 / 240 - 96 / 120)


def rate_claim(net_sides, direction="greater", threshold=0.5):
    nets = sorted({n for n, _ in net_sides})
    sides = sorted({s for _, s in net_sides})
    return {"id": f"rate_{direction}", "kind": "rate", "quantity": "collided", "nets": nets,
            "sides": sides, "direction": direction, "threshold": threshold}


def test_rate_verdicts_need_every_side():
    metrics = paper_like_metrics()
    both = rate_claim([("mcng2", "left"), ("mcng2", "right")])
    verdict, out = verdicts(metrics, [both])
    assert verdict["rate_greater"] == SUPPORTED and out["p_value"].iloc[0] < 1e-10
    mixed = metrics.copy()
    left = (mixed.net == "mcng2") & (mixed.side == "left")
    mixed.loc[left, "collided"] = np.arange(left.sum()) % 2 == 0  # 30/60
    assert verdicts(mixed, [both])[0]["rate_greater"] == UNDECIDABLE
    mixed.loc[left, "collided"] = np.arange(left.sum()) % 10 == 0  # 6/60
    assert verdicts(mixed, [both])[0]["rate_greater"] == NOT_SUPPORTED
    low = rate_claim([("mcng1", "right")], direction="less")
    assert verdicts(metrics, [low])[0]["rate_less"] == SUPPORTED
    absent = rate_claim([("ghost", "right")])
    assert verdicts(metrics, [absent])[0]["rate_greater"] == UNDECIDABLE


def test_verdicts_are_deterministic_given_the_seed():
    metrics = paper_like_metrics(n=15)
    claims = [compare_claim("curvature"), compare_claim("first_avoidance_step")]
    table = behaviour_table(metrics)
    a = claim_verdicts(table, metrics, claims, n_bootstrap=300, seed=4)
    b = claim_verdicts(table, metrics, claims, n_bootstrap=300, seed=4)
    pd.testing.assert_frame_equal(a, b)


def test_the_paper_claims_file_is_complete_and_evaluates():
    claims = load_claims(CLAIMS)
    ids = [c["id"] for c in claims]
    assert len(ids) == len(set(ids)) >= 8
    for claim in claims:
        assert {"section", "text", "kind", "quantity", "nets", "sides", "direction",
                "paper"} <= set(claim)
        assert claim["kind"] in ("rate", "compare")
        assert set(claim["nets"]) <= {"ng", "mcng1", "mcng2"}
    by_id = {c["id"]: c for c in claims}
    assert by_id["mcng1_avoids_earlier_than_ng_right"]["paper"] == {"ng_right": 11,
                                                                    "mcng1_right": 7}
    metrics = paper_like_metrics()
    out = claim_verdicts(behaviour_table(metrics), metrics, claims, n_bootstrap=200)
    assert list(out["id"]) == ids
    assert set(out["verdict"]) <= {SUPPORTED, NOT_SUPPORTED, UNDECIDABLE}
    # The constructed data follow the paper, so its specific claims come out supported.
    verdict = dict(zip(out["id"], out["verdict"], strict=True))
    for claim_id in ("ng_collides_right", "mcng1_avoids_right",
                     "mcng1_collides_less_than_ng_right", "mcng1_avoids_earlier_than_ng_right",
                     "mcng2_collides_both_starts", "mcng2_turns_rarely",
                     "controlled_less_curved"):
        assert verdict[claim_id] == SUPPORTED, claim_id


# ---------------------------------------------------------------------- figures


def fake_trial(side):
    direction = 1.0 if side == "left" else -1.0
    steps = np.arange(8)
    frame = pd.DataFrame({
        "step": steps, "x": 0.6 - direction * (0.5 - 0.021 * steps), "y": 0.4,
        "heading": 0.0, "command": pd.array([pd.NA, *[1] * 7], dtype="Int64"), "assembly": 0,
        "reward": [np.nan, *[1.0] * 6, -1.0], "collision": [False] * 7 + [True],
        "goal_reached": False})
    return frame


def test_figures_draw_one_column_per_net():
    trials_by_net = {net: {side: fake_trial(side) for side in ("left", "right")}
                     for net in ("mcng2", "ng", "mcng1")}
    figure = figure_trials(trials_by_net, scenario=None)
    assert len(figure.axes) == 6
    assert [ax.get_title() for ax in figure.axes[:3]] == ["NG", "mcNG1", "mcNG2"]
    # 8 body circles per start in each arena panel.
    assert sum(len(c.get_paths()) for c in figure.axes[0].collections) == 16
    plt.close(figure)
    stats_figure = figure_behaviour_stats(behaviour_table(paper_like_metrics(n=10)))
    assert len(stats_figure.axes) == 2
    plt.close(stats_figure)


def test_five_nets_wrap_onto_a_second_row_of_three():
    nets = ("ng", "mcng1", "mcng2", "mcng1_smoothed", "mcng2_smoothed")
    trials_by_net = {net: {side: fake_trial(side) for side in ("left", "right")} for net in nets}
    figure = figure_trials(trials_by_net, scenario=None)
    titled = [ax.get_title() for ax in figure.axes if ax.get_title()]
    assert titled == ["NG", "mcNG1", "mcNG2", "mcNG1 smoothed", "mcNG2 smoothed"]
    assert len(figure.axes) == 12  # 2 rows of 3 nets, arena and evaluation each
    assert sum(not ax.axison for ax in figure.axes) == 2  # the empty sixth place
    plt.close(figure)
