"""Behaviour tables and claim verdicts with the seed as the unit; Figure 3 counted; figures."""

from __future__ import annotations

import os
import subprocess
import sys
from pathlib import Path

import numpy as np
import pandas as pd
import pytest
from scipy import stats

from mcng.experiment.behaviour import (
    behaviour_table,
    check_claim,
    claim_verdicts,
    cliffs_delta,
    figure3_counts,
    free_space_assemblies,
    load_claims,
    load_figure3,
    trial_metrics_frame,
    wilson_interval,
)
from mcng.experiment.claims import ONSET, ONSET_METRICS
from mcng.experiment.verdicts import (
    NOT_SUPPORTED,
    SUPPORTED,
    UNDECIDABLE,
    VERDICT_COLUMNS,
    merge_verdicts,
    verdict_frame,
)
from mcng.report.figures.behaviour import figure_behaviour_stats, figure_trials
from mcng.world.robot import RobotConfig

CLAIMS = Path(__file__).resolve().parents[2] / "data" / "paper" / "behaviour_claims.yaml"


def test_cliffs_delta_counts_pairs_and_treats_inf_as_latest():
    assert cliffs_delta(np.array([1, 2]), np.array([3, 4])) == -1.0
    assert cliffs_delta(np.array([1, 3]), np.array([2, 2])) == 0.0
    # Pairs: (5,5) tie, (5,inf) <, (inf,5) >, (inf,inf) tie.
    assert cliffs_delta(np.array([5, np.inf]), np.array([5, np.inf])) == 0.0
    assert cliffs_delta(np.array([np.inf]), np.array([1.0, 2.0])) == 1.0


# ---------------------------------------------------------------------- constructed trials


def seed_trials(net, side, rates, per_seed=20, first=8.0, curvature=2.0, shift=0.0):
    """Metrics of ``per_seed`` trials in each seed; seed s collides at rate ``rates[s]``.

    Numeric quantities rise with the trial index (plus ``shift``), the same in every seed.
    """
    rows = []
    for seed, rate in enumerate(rates):
        collided = np.arange(per_seed) < round(rate * per_seed)
        k = np.arange(per_seed, dtype=float)
        rows.append(pd.DataFrame({
            "net": net, "side": side, "seed": seed, "start": np.arange(per_seed),
            "collided": collided, "reached_goal": ~collided, "steps": 40,
            "first_avoidance_step": first + k / per_seed + shift,
            # Two more turns away after the first: the heading-based onset follows it.
            "heading_onset_step": first + 2 + k / per_seed + shift,
            "n_turns": 5, "turn_fraction": 0.2 + 0.01 * k,
            "curvature": curvature + 0.1 * k / per_seed + shift,
            "cumulative_evaluation": 30.0 - 10.0 * collided,
        }))
    return pd.concat(rows, ignore_index=True)


def paper_like_metrics(n_seeds=10, per_seed=12):
    """NG collides from the right, mcNG1 from neither side, mcNG2 from both; mcNG1 avoids
    earlier than NG, mcNG2 later; the controlled nets move less curved."""
    rng = np.random.default_rng(0)

    def rates(centre):
        return np.clip(centre + rng.uniform(-0.1, 0.1, n_seeds), 0.0, 1.0)

    parts = []
    for side, ng_rate in (("left", 0.1), ("right", 0.8)):
        parts.append(seed_trials("ng", side, rates(ng_rate), per_seed, 11.0, 2.5))
        parts.append(seed_trials("mcng1", side, rates(0.1), per_seed, 7.0, 1.6))
        parts.append(seed_trials("mcng2", side, rates(0.9), per_seed, 13.0, 1.5))
    metrics = pd.concat(parts, ignore_index=True)
    metrics.loc[metrics.net == "mcng2", "turn_fraction"] -= 0.15
    return metrics


def compare_claim(quantity, direction="less", nets=("mcng1",), reference=("ng",),
                  sides=("right",), margin=0.1):
    """A compare claim on ``quantity``; an onset metric is named as the claims file names it
    (quantity ``onset`` with its ``onset_metric``)."""
    onset = {"quantity": ONSET, "onset_metric": quantity} if quantity in ONSET_METRICS else {}
    return {"id": f"{quantity}_{direction}", "kind": "compare", "quantity": quantity,
            "nets": list(nets), "reference": list(reference), "sides": list(sides),
            "direction": direction, "margin": margin, "text": "t", "paper": {"ng": 11},
            **onset}


def rate_claim(nets, sides, direction="greater", threshold=0.5, claim_id=None):
    return {"id": claim_id or f"rate_{direction}", "kind": "rate", "quantity": "collided",
            "nets": list(nets), "sides": list(sides), "direction": direction,
            "threshold": threshold}


def verdicts(metrics, claims):
    # Each claim judged alone (no family): these tests pin the rule for one claim.
    out = claim_verdicts(metrics, claims, n_bootstrap=500, family=None)
    return dict(zip(out["id"], out["verdict"], strict=True)), out


# ---------------------------------------------------------------------- tables


def test_behaviour_table_averages_seeds_and_keeps_per_seed_rows():
    metrics = paper_like_metrics(n_seeds=4, per_seed=10)
    table = behaviour_table(metrics.sample(frac=1.0, random_state=1))
    assert list(zip(table.net, table.side, strict=True)) == [
        ("ng", "left"), ("ng", "right"), ("mcng1", "left"), ("mcng1", "right"),
        ("mcng2", "left"), ("mcng2", "right")]
    ng_right = table.iloc[1]
    per_seed_rates = metrics[(metrics.net == "ng") & (metrics.side == "right")] \
        .groupby("seed")["collided"].mean()
    assert ng_right.n_seeds == 4 and ng_right.n_trials == 40
    assert ng_right.collision_rate == pytest.approx(per_seed_rates.mean())
    assert ng_right.collision_low <= ng_right.collision_rate <= ng_right.collision_high
    # The interval is over seeds: no wider than the seeds' own range.
    assert per_seed_rates.min() <= ng_right.collision_low
    assert ng_right.collision_high <= per_seed_rates.max()
    per_seed = behaviour_table(metrics, by=("net", "side", "seed"))
    assert len(per_seed) == 6 * 4 and per_seed.n_trials.sum() == len(metrics)
    row = per_seed.iloc[0]
    assert (row.collision_low, row.collision_high) == wilson_interval(row.collisions,
                                                                      row.n_trials)


# ---------------------------------------------------------------------- the unit is the seed


def test_pooling_would_call_a_clustered_effect_significant_the_seed_test_does_not():
    """One seed's maps collide always, three seeds' maps as often as NG: pooled over trials a
    Fisher test calls mcNG1 worse at any level, over seeds it is one seed of four (p = 1/2)."""
    metrics = pd.concat([seed_trials("mcng1", "right", [1.0, 0.5, 0.5, 0.5], 21),
                         seed_trials("ng", "right", [0.0, 0.5, 0.5, 0.5], 21)])
    group, ref = (metrics[metrics.net == n]["collided"] for n in ("mcng1", "ng"))
    pooled = stats.fisher_exact([[group.sum(), (~group).sum()], [ref.sum(), (~ref).sum()]],
                                alternative="greater").pvalue
    assert pooled < 0.001
    verdict, out = verdicts(metrics, [compare_claim("collided", "greater")])
    assert out["p_value"].iloc[0] == pytest.approx(0.5)
    assert verdict["collided_greater"] == UNDECIDABLE
    assert out["unit"].iloc[0] == "seed" and out["unit_count"].iloc[0] == 4


@pytest.mark.parametrize(("n_seeds", "expected"), [(5, UNDECIDABLE), (6, SUPPORTED)])
def test_borderline_p_for_every_claim_kind(n_seeds, expected):
    """Every seed on the claimed side: p = 2^-n, 1/32 misses the 2.5 % level, 1/64 makes it,
    for a rate claim, a rate comparison and a numeric comparison alike."""
    high, low = [0.8] * n_seeds, [0.2] * n_seeds
    metrics = pd.concat([seed_trials("mcng1", "right", low, 10, first=7.0),
                         seed_trials("ng", "right", high, 10, first=11.0)])
    claims = [rate_claim(["ng"], ["right"]),
              compare_claim("collided"),
              compare_claim("first_avoidance_step")]
    verdict, out = verdicts(metrics, claims)
    assert list(out["p_value"]) == pytest.approx([2.0 ** -n_seeds] * 3)
    assert set(verdict.values()) == {expected}
    assert list(out["unit_count"]) == [n_seeds] * 3


def test_collision_comparison_not_supported_when_equal_in_every_seed():
    equal = pd.concat([seed_trials("mcng1", "right", [0.5] * 10, 20),
                       seed_trials("ng", "right", [0.5] * 10, 20)])
    verdict, out = verdicts(equal, [compare_claim("collided")])
    assert verdict["collided_less"] == NOT_SUPPORTED
    assert out["effect_low"].iloc[0] == out["effect_high"].iloc[0] == 0.0


def test_first_avoidance_never_counts_as_latest():
    metrics = paper_like_metrics()
    claim = compare_claim("first_avoidance_step")
    verdict, out = verdicts(metrics, [claim])
    assert verdict[claim["id"]] == SUPPORTED and out["effect"].iloc[0] == -1.0
    never = metrics.copy()
    never.loc[never.net == "mcng1", "first_avoidance_step"] = np.nan
    verdict, out = verdicts(never, [claim])
    assert verdict[claim["id"]] == NOT_SUPPORTED and out["effect"].iloc[0] == 1.0


def test_pooled_and_per_net_claims_differ_when_the_nets_do():
    """mcNG2 collides more than NG, mcNG1 less: pooled they cancel, one at a time they do not."""
    metrics = pd.concat([seed_trials("ng", side, [0.5] * 8, 10) for side in ("left", "right")]
                        + [seed_trials("mcng1", side, [0.1] * 8, 10) for side in ("left", "right")]
                        + [seed_trials("mcng2", side, [0.9] * 8, 10)
                           for side in ("left", "right")])
    both = ["left", "right"]
    claims = [dict(compare_claim("collided", nets=("mcng1", "mcng2"), sides=both), id="pooled"),
              dict(compare_claim("collided", nets=("mcng1",), sides=both), id="mcng1"),
              dict(compare_claim("collided", nets=("mcng2",), sides=both), id="mcng2")]
    verdict, out = verdicts(metrics, claims)
    assert verdict == {"pooled": NOT_SUPPORTED, "mcng1": SUPPORTED, "mcng2": NOT_SUPPORTED}
    assert out["effect"].tolist() == pytest.approx([0.0, -0.4, 0.4])


def test_the_sides_filter_selects_the_sides_data():
    """NG collides from the right and not from the left: the same claim flips with `sides`."""
    metrics = pd.concat([seed_trials("ng", "right", [0.9] * 8, 10),
                         seed_trials("ng", "left", [0.1] * 8, 10)])
    right = rate_claim(["ng"], ["right"], claim_id="right")
    left = rate_claim(["ng"], ["left"], claim_id="left")
    both = rate_claim(["ng"], ["left", "right"], claim_id="both")
    verdict, out = verdicts(metrics, [right, left, both])
    assert verdict == {"right": SUPPORTED, "left": NOT_SUPPORTED, "both": NOT_SUPPORTED}
    assert out["effect"].tolist() == pytest.approx([0.9, 0.1, 0.1])  # the weakest combination


def test_rate_claims_on_absent_nets_are_undecidable():
    metrics = paper_like_metrics(n_seeds=6)
    verdict, out = verdicts(metrics, [rate_claim(["ghost"], ["right"])])
    assert verdict["rate_greater"] == UNDECIDABLE and "no trials" in out["observed"].iloc[0]


def test_a_rate_claim_on_one_seed_says_it_has_no_interval_instead_of_nan():
    claim = rate_claim(["ng"], ["right"])
    _, one = verdicts(seed_trials("ng", "right", [0.9], 10), [claim])
    assert "mean rate 0.90 (no interval from one seed), above 0.5 in 1 of 1 seeds" \
        in one["observed"].iloc[0]
    assert "nan" not in one["observed"].iloc[0]
    _, two = verdicts(seed_trials("ng", "right", [0.8, 1.0], 10), [claim])
    assert "mean rate 0.90 [0.80, 1.00], above 0.5 in 2 of 2 seeds" in two["observed"].iloc[0]


@pytest.mark.parametrize(("edit", "message"), [
    ({"direction": "lower"}, r"claim 'rate_greater': direction must be one of"),
    ({"kind": "ratio"}, r"claim 'rate_greater': kind must be one of"),
    ({"sides": ["middle"]}, r"claim 'rate_greater': unknown side 'middle'"),
    ({"sides": "right"}, r"claim 'rate_greater': sides must be a non-empty list"),
    ({"quantity": "curvature"}, r"claim 'rate_greater': quantity must be one of"),
    ({"threshold": 1.5}, r"claim 'rate_greater': threshold must be a number in \(0, 1\)"),
    ({"status": "rumoured"}, r"claim 'rate_greater': status must be one of"),
    ({"margin": 0.1}, r"claim 'rate_greater': unknown key 'margin' for kind 'rate'"),
])
def test_malformed_claims_are_refused_naming_the_claim(edit, message):
    claim = {**rate_claim(["ng"], ["right"]), **edit}
    with pytest.raises(ValueError, match=message):
        check_claim(claim)
    with pytest.raises(ValueError, match=message):
        claim_verdicts(paper_like_metrics(n_seeds=2, per_seed=2), [claim])


def test_a_claims_file_with_an_unknown_direction_is_refused_on_load(tmp_path):
    text = CLAIMS.read_text().replace("direction: greater", "direction: upward", 1)
    path = tmp_path / "claims.yaml"
    path.write_text(text)
    with pytest.raises(ValueError, match=r"claim 'ng_collides_right': direction"):
        load_claims(path)


CONFIGURED = ["ng", "mcng1", "mcng2", "mcng1_smoothed", "mcng2_smoothed"]


def claims_file_with(tmp_path, *edits):
    """A copy of the paper's claims file with each ``(old, new)`` edit made once."""
    text = CLAIMS.read_text()
    for old, new in edits:
        assert old in text
        text = text.replace(old, new, 1)
    path = tmp_path / "claims.yaml"
    path.write_text(text)
    return path


@pytest.mark.parametrize(("old", "new", "message"), [
    # One of two pooled nets: without the check the claim is judged on mcng1 alone.
    ("nets: [mcng1, mcng2]\n    reference: [ng]\n    sides: [left, right]\n"
     "    direction: less\n    margin: 0.1\n    paper: {controlled: less curved}",
     "nets: [mcng1, mcgn2]\n    reference: [ng]\n    sides: [left, right]\n"
     "    direction: less\n    margin: 0.1\n    paper: {controlled: less curved}",
     r"claim 'controlled_less_curved': nets\[1\]: unknown net 'mcgn2' \(configured: ng, "),
    ("nets: [mcng2]\n    reference: [ng, mcng1]", "nets: [mcng2]\n    reference: [ng, mcgn1]",
     r"claim 'mcng2_turns_rarely': reference\[1\]: unknown net 'mcgn1'"),
    # A rate claim's net: without the check "not decidable", no trials.
    ("nets: [ng]\n    sides: [right]", "nets: [nq]\n    sides: [right]",
     r"claim 'ng_collides_right': nets\[0\]: unknown net 'nq'"),
])
def test_a_claims_net_outside_the_configured_nets_is_refused_on_load(tmp_path, old, new,
                                                                     message):
    """Guards the claims file's net names against the configured nets (a typo in one of two
    pooled nets silently dropped that net; one in a rate claim gave "not decidable")."""
    path = claims_file_with(tmp_path, (old, new))
    load_claims(path)  # without the configured nets there is nothing to check against
    with pytest.raises(ValueError, match=message):
        load_claims(path, nets=CONFIGURED)
    assert len(load_claims(CLAIMS, nets=CONFIGURED)) == len(load_claims(CLAIMS))


@pytest.mark.parametrize(("old", "new", "message"), [
    ("  mcng2: {left: collision", "  mcgn2: {left: collision",
     r"figure3.mcgn2: unknown net 'mcgn2' \(configured: ng, "),
    ("  ng: {left: pass, right", "  ng: {lefft: pass, right",
     r"figure3.ng.lefft: unknown side 'lefft'"),
])
def test_a_figure3_row_of_an_unknown_net_or_side_is_refused_on_load(tmp_path, old, new,
                                                                    message):
    """Guards figure3's nets (against the configured ones) and sides: an unknown one silently
    lost its row of the Figure 3 table."""
    path = claims_file_with(tmp_path, (old, new))
    with pytest.raises(ValueError, match=message):
        load_figure3(path, nets=CONFIGURED)
    assert load_figure3(CLAIMS, nets=CONFIGURED) == load_figure3(CLAIMS)


def test_a_figure3_outcome_other_than_collision_or_pass_is_refused_naming_net_and_side(
        tmp_path):
    """Guards figure3's outcomes: a misspelt one would count no seed as doing what the paper
    shows."""
    path = claims_file_with(tmp_path, ("  ng: {left: pass, right: collision",
                                       "  ng: {left: pass, right: colision"))
    with pytest.raises(ValueError, match=r"figure3\.ng\.right: outcome must be 'collision' or "
                                         r"'pass', got 'colision'"):
        load_figure3(path)


def test_a_claims_file_with_a_repeated_id_is_refused_naming_the_first_repeated(tmp_path):
    """Guards the ids' uniqueness (the merged claims table refuses a repeated id only after
    every stage has run) and that the message names the first id used twice."""
    path = claims_file_with(
        tmp_path, ("id: mcng2_collides_both_starts", "id: mcng1_avoids_right"),
        ("id: controlled_less_curved", "id: mcng1_collides_less_than_ng_right"))
    with pytest.raises(ValueError, match=r"claim id 'mcng1_avoids_right' is used more than "
                                         r"once"):
        load_claims(path)


@pytest.mark.parametrize("threshold", [-0.1, 0, 1])
def test_a_rate_claims_threshold_must_lie_strictly_between_0_and_1(threshold):
    """Guards the open interval (0, 1): a rate is never below 0 or above 1, so a threshold at
    or beyond either end makes the claim untestable."""
    with pytest.raises(ValueError, match=rf"claim 'rate_greater': threshold must be a number "
                                         rf"in \(0, 1\), got {threshold}$"):
        check_claim(rate_claim(["ng"], ["right"], threshold=threshold))


def test_a_rate_claim_without_a_threshold_is_accepted_and_judged_against_one_half():
    """Guards the default threshold: the check accepts it and the verdict uses 0.5."""
    claim = rate_claim(["ng"], ["right"])
    del claim["threshold"]
    check_claim(claim)
    _, out = verdicts(seed_trials("ng", "right", [0.8, 0.9], 10), [claim])
    assert out["reference"].iloc[0] == "rate > 0.5"


@pytest.mark.parametrize("margin", [-0.5, -1e-9])
def test_a_compare_claims_negative_margin_is_refused_naming_it(margin):
    """Guards the margin's sign: a negative one would call a claim "not supported" by an
    interval that still allows an effect in the claimed direction."""
    with pytest.raises(ValueError, match=rf"claim 'curvature_less': margin must be a "
                                         rf"non-negative number, got {margin}$"):
        check_claim(compare_claim("curvature", margin=margin))


def test_a_compare_claim_with_margin_zero_or_none_is_accepted():
    """Guards the margin check's border (0 is allowed) and the default (judged with 0.1)."""
    check_claim(compare_claim("curvature", margin=0))
    claim = compare_claim("curvature")
    del claim["margin"]
    check_claim(claim)
    _, out = verdicts(paper_like_metrics(n_seeds=3, per_seed=4), [claim])
    assert out["test"].iloc[0].endswith("; margin 0.1")


@pytest.mark.parametrize("nets", [[], ["ng", 2], "ng"])
def test_nets_must_be_a_non_empty_list_of_names(nets):
    """Guards each part of the nets check: a list, not empty, of strings."""
    with pytest.raises(ValueError, match=r"claim 'rate_greater': nets must be a non-empty list "
                                         r"of names"):
        check_claim(rate_claim(["ng"], ["right"]) | {"nets": nets})


def test_a_compare_claims_reference_must_be_a_list_of_names():
    """Guards that ``reference`` is checked for compare claims: a string would be read as
    nets named by its letters, and find no trials."""
    with pytest.raises(ValueError, match=r"claim 'curvature_less': reference must be a "
                                         r"non-empty list of names, got 'ng'"):
        check_claim(compare_claim("curvature") | {"reference": "ng"})


@pytest.mark.parametrize(("removed", "named"), [
    (("quantity",), "quantity"),
    # Sorted: direction, id, kind, nets, quantity, sides.
    (("quantity", "nets"), "nets"),
    (("sides", "direction"), "direction"),
])
def test_a_missing_required_key_is_refused_naming_the_first_in_sorted_order(removed, named):
    """Guards the required keys and that the message names the first missing one."""
    claim = {k: v for k, v in rate_claim(["ng"], ["right"]).items() if k not in removed}
    with pytest.raises(ValueError, match=rf"claim 'rate_greater': missing key '{named}'$"):
        check_claim(claim)


def test_the_first_of_several_unknown_keys_or_sides_is_named():
    """Guards the messages: the first unknown key in sorted order, the first unknown side in
    the claim's order."""
    claim = rate_claim(["ng"], ["right"]) | {"reference": ["ng"], "margin": 0.1}
    with pytest.raises(ValueError, match=r"unknown key 'margin' for kind 'rate'"):
        check_claim(claim)
    claim = rate_claim(["ng"], ["top", "middle"])
    with pytest.raises(ValueError, match=r"unknown side 'top'"):
        check_claim(claim)


def test_verdicts_are_deterministic_given_the_seed():
    metrics = paper_like_metrics(n_seeds=20, per_seed=5)  # 20 seeds: random sign flips
    claims = [compare_claim("curvature"), compare_claim("first_avoidance_step")]
    a = claim_verdicts(metrics, claims, n_bootstrap=300, seed=4)
    b = claim_verdicts(metrics, claims, n_bootstrap=300, seed=4)
    pd.testing.assert_frame_equal(a, b)


def test_the_paper_claims_file_is_complete_and_evaluates():
    claims = load_claims(CLAIMS)
    ids = [c["id"] for c in claims]
    assert len(ids) == len(set(ids)) >= 20
    by_id = {c["id"]: c for c in claims}
    # Item 4 of the issue: the implied claims and the untested stated ones are encoded.
    assert by_id["ng_passes_left"]["status"] == "implied"
    assert by_id["mcng1_passes_left"]["status"] == "implied"
    assert by_id["safe_situations_collision_free"]["sides"] == ["safe"]
    assert set(by_id["safe_situations_collision_free"]["nets"]) == {"ng", "mcng1", "mcng2"}
    assert by_id["mcng2_codes_the_wall_as_free_space_right"]["quantity"] == \
        "near_free_space_share"
    for net in ("mcng1", "mcng2"):
        for claim_id in (f"{net}_less_curved", f"{net}_better_evaluated",
                         f"{net}_fewer_collisions"):
            assert by_id[claim_id]["nets"] == [net]
    metrics = paper_like_metrics()
    metrics["near_free_space_share"] = np.where(metrics["net"] == "mcng2", 0.8, 0.1)
    metrics = pd.concat([metrics, seed_trials("ng", "safe", [0.0] * 10, 4),
                         seed_trials("mcng1", "safe", [0.0] * 10, 4),
                         seed_trials("mcng2", "safe", [0.0] * 10, 4)], ignore_index=True)
    out = verdict_frame("behaviour", claim_verdicts(metrics, claims, n_bootstrap=200)
                        .to_dict("records"))
    assert list(out["id"]) == ids and list(out.columns) == list(VERDICT_COLUMNS)
    verdict = dict(zip(out["id"], out["verdict"], strict=True))
    # The constructed data follow the paper, so its claims come out supported.
    for claim_id in ("ng_collides_right", "mcng1_avoids_right", "ng_passes_left",
                     "mcng1_passes_left", "mcng1_collides_less_than_ng_right",
                     "mcng1_avoids_earlier_than_ng_right", "mcng2_collides_both_starts",
                     "mcng2_turns_rarely", "mcng2_avoids_later_than_mcng1_right",
                     "mcng1_less_curved", "mcng2_less_curved", "safe_situations_collision_free",
                     "mcng2_codes_the_wall_as_free_space_right"):
        assert verdict[claim_id] == SUPPORTED, claim_id
    assert verdict["mcng2_fewer_collisions"] == NOT_SUPPORTED


def test_figure3_counts_seeds_doing_what_the_paper_shows():
    metrics = pd.concat([seed_trials("ng", "right", [1.0, 0.0, 1.0], 3),
                         seed_trials("ng", "left", [0.0, 0.0, 1.0], 3)])
    # Only start 0 counts: seed_trials makes start 0 collide whenever the rate is above 0.
    counts = figure3_counts(metrics, load_figure3(CLAIMS))
    assert counts["summary"].tolist() == ["ng passes from the left: 2 of 3 seeds",
                                          "ng collides from the right: 2 of 3 seeds"]


def test_free_space_assemblies_read_the_front_fields():
    azimuths = [22.5, 7.5, -7.5, -22.5, -67.5, -142.5, 142.5, 67.5]
    prototypes = np.array([[0.1] * 4 + [0.9] * 4, [0.6] * 4 + [0.0] * 4])
    assert free_space_assemblies(prototypes, azimuths, 0.3).tolist() == [True, False]


def test_merged_verdicts_refuse_a_repeated_id():
    a = verdict_frame("entropy", [{"id": "x", "verdict": SUPPORTED}])
    b = verdict_frame("sweep", [{"id": "x", "verdict": SUPPORTED}])
    with pytest.raises(ValueError, match="'x' appears in more than one"):
        merge_verdicts([a, b])
    with pytest.raises(ValueError, match="unknown column 'verdikt'"):
        verdict_frame("entropy", [{"id": "y", "verdikt": SUPPORTED}])
    assert merge_verdicts([a])["source"].tolist() == ["entropy"]


def test_verdict_messages_name_the_first_unknown_column_and_the_first_repeated_id():
    """Guards which value the verdict table's refusals name: the first unknown column in
    sorted order, and the first id seen twice."""
    with pytest.raises(ValueError, match=r"unknown column 'alpha'"):
        verdict_frame("entropy", [{"id": "y", "zeta": 1, "alpha": 2}])
    a = verdict_frame("entropy", [{"id": "a"}, {"id": "b"}])
    b = verdict_frame("sweep", [{"id": "b"}, {"id": "a"}])
    with pytest.raises(ValueError, match=r"claim id 'b' appears in more than one"):
        merge_verdicts([a, b])


def test_importing_the_claims_module_does_not_load_pandas():
    """Guards that the claims file is checked without pandas: the Snakefile imports
    :mod:`mcng.experiment.claims` at load, and :mod:`mcng.experiment.verdicts` imports pandas
    only for type checking."""
    import mcng

    src = str(Path(mcng.__file__).resolve().parents[1])
    env = {**os.environ, "PYTHONPATH": os.pathsep.join([src, os.environ.get("PYTHONPATH", "")])}
    code = "import sys, mcng.experiment.claims; print('pandas' in sys.modules)"
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True,
                         check=True, env=env)
    assert out.stdout.strip() == "False"


def test_trial_metrics_frame_gives_one_row_per_trial():
    step = {"x": 0.0, "y": 0.0, "heading": 0.0, "assembly": 0, "collision": False,
            "goal_reached": False}
    rows = []
    for start in (1, 0):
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


# ---------------------------------------------------------------------- figures

DIAMETER = RobotConfig().body_diameter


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
    figure = figure_trials(trials_by_net, scenario=None, body_diameter=DIAMETER)
    assert len(figure.axes) == 6
    assert [ax.get_title() for ax in figure.axes[:3]] == ["NG", "mcNG1", "mcNG2"]
    # 8 body circles per start in each arena panel.
    assert sum(len(c.get_paths()) for c in figure.axes[0].collections) == 16
    table = behaviour_table(paper_like_metrics(n_seeds=3, per_seed=4))
    stats_figure = figure_behaviour_stats(table)
    assert len(stats_figure.axes) == 2


def test_five_nets_wrap_onto_a_second_row_of_three():
    nets = ("ng", "mcng1", "mcng2", "mcng1_smoothed", "mcng2_smoothed")
    trials_by_net = {net: {side: fake_trial(side) for side in ("left", "right")} for net in nets}
    figure = figure_trials(trials_by_net, scenario=None, body_diameter=DIAMETER)
    titled = [ax.get_title() for ax in figure.axes if ax.get_title()]
    assert titled == ["NG", "mcNG1", "mcNG2", "mcNG1 smoothed", "mcNG2 smoothed"]
    assert len(figure.axes) == 12  # 2 rows of 3 nets, arena and evaluation each
    assert sum(not ax.axison for ax in figure.axes) == 2  # the empty sixth place


def test_animation_writes_a_small_gif_with_a_frame_per_step(tmp_path):
    from PIL import Image

    from mcng.report.figures.animation import animate_trials
    from mcng.world.scenario import default_scenario_path, load_scenario

    azimuths = [22.5, 7.5, -7.5, -22.5, -67.5, -142.5, 142.5, 67.5]
    widths = [15.0] * 4 + [75.0] * 4
    by_side = {}
    for side in ("right", "left"):
        frame = fake_trial(side).iloc[:4].copy()
        for i in range(8):
            frame[f"sensor_{i}"] = np.linspace(0.0, 1.0, len(frame))
        by_side[side] = frame
    path = tmp_path / "trial.gif"
    prototypes = np.full((3, 8), 0.5)
    frames = animate_trials(path, by_side, load_scenario(default_scenario_path()), prototypes,
                            np.array([True, False, False]), azimuths, widths, "NG",
                            body_radius=DIAMETER / 2)
    assert frames == 8
    with Image.open(path) as gif:
        assert gif.format == "GIF" and gif.n_frames == 8
    assert path.stat().st_size < 400_000
    assert list(tmp_path.iterdir()) == [path]  # no temporary file left behind


def test_blitted_frames_are_full_redraws_of_each_state():
    from matplotlib.backends.backend_agg import FigureCanvasAgg
    from matplotlib.figure import Figure

    from mcng.report.figures.animation import _blitted_frames

    figure = Figure(figsize=(3, 2), dpi=50)
    FigureCanvasAgg(figure)
    ax = figure.add_subplot()
    ax.plot([0, 1], [0, 1], color="black")  # still
    ax.set_xlim(-0.2, 1.2)
    ax.set_ylim(-0.2, 1.2)
    (point,) = ax.plot([], [], "o", color="red", markersize=8)
    label = ax.set_title("")
    positions = [0.1, 0.5, 0.9]

    def draw(index):
        point.set_data([positions[index]], [1 - positions[index]])
        label.set_text(f"frame {index}")

    blitted = list(_blitted_frames(figure, [point, label], draw, len(positions)))
    for index, frame in enumerate(blitted):
        draw(index)
        for artist in (point, label):
            artist.set_animated(False)
        figure.canvas.draw()
        full = np.asarray(figure.canvas.buffer_rgba())
        for artist in (point, label):
            artist.set_animated(True)
        assert frame.shape == full.shape
        assert np.array_equal(frame, full), index
    # The moving point moved: no two frames alike.
    assert not np.array_equal(blitted[0], blitted[1])


def test_trials_split_from_the_long_frame_are_the_groupby_trials_in_step_order():
    from mcng.experiment.trial_path import TrialPath, split_trials
    from mcng.experiment.trials import trial_metrics

    rng = np.random.default_rng(5)
    rows = []
    for net, side, seed, start in [("mcng1", "right", 1, 0), ("ng", "left", 0, 2),
                                   ("ng", "left", 0, 0)]:
        for k in range(int(rng.integers(3, 9))):
            rows.append({"net": net, "side": side, "seed": seed, "start": start, "step": k,
                         "x": rng.random(), "y": rng.random(), "heading": rng.random(),
                         "command": pd.NA if k == 0 else int(rng.integers(0, 3)),
                         "assembly": int(rng.integers(0, 5)), "reward": rng.random(),
                         "collision": False, "goal_reached": bool(k == 4)})
    frame = pd.DataFrame(rows).sample(frac=1.0, random_state=1)  # rows out of order
    frame["command"] = frame["command"].astype("Int64")
    keys = ["net", "side", "seed", "start"]
    split = list(split_trials(frame, keys))
    grouped = list(frame.groupby(keys, sort=False))
    assert [key for key, _ in split] == [key for key, _ in grouped]
    for (_, path), (_, group) in zip(split, grouped, strict=True):
        expected = TrialPath.from_frame(group.sort_values("step"))
        for name in ("step", "x", "y", "heading", "command", "assembly", "reward"):
            np.testing.assert_array_equal(getattr(path, name), getattr(expected, name))
        assert trial_metrics(path) == pytest.approx(trial_metrics(group.sort_values("step")),
                                                    nan_ok=True)
