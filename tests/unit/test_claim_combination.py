"""How a claim of several parts becomes one verdict, and the verdict rules at their borders.

A rate claim names several nets and sides; each (net, side) is a part, tested alone over
seeds.  The claim is supported only when every part is, not supported as soon as one part
is, and reports the largest p-value (an intersection-union test) with the effect of that
part.  Property-based (Hypothesis) where the rule should hold over many inputs.
"""

from __future__ import annotations

import math
from pathlib import Path

import numpy as np
import pandas as pd
import pytest
from hypothesis import HealthCheck, example, given, settings
from hypothesis import strategies as st
from test_behaviour import rate_claim, seed_trials

from mcng.experiment.behaviour import claim_verdicts, load_claims
from mcng.experiment.seedstats import seed_test, verdict
from mcng.experiment.situations import more_units_near_verdict
from mcng.experiment.verdicts import NOT_SUPPORTED, SUPPORTED, UNDECIDABLE, VERDICTS
from mcng.report.checks import invariant_problems

CLAIMS = Path(__file__).resolve().parents[2] / "data" / "paper" / "behaviour_claims.yaml"
PER_SEED = 5
# Per-seed rates of PER_SEED trials: every possible one.
RATES = st.sampled_from([k / PER_SEED for k in range(PER_SEED + 1)])
# Derandomized: the suite gives the same result on every run; the examples still cover the
# space (the combination test's cases include every mix of part verdicts).
SETTINGS = settings(max_examples=60, deadline=None, derandomize=True,
                    suppress_health_check=[HealthCheck.too_slow])


def _judge(metrics: pd.DataFrame, claims: list[dict]) -> pd.DataFrame:
    # Each claim judged alone (no family): the parts are judged beside the whole here.
    return claim_verdicts(metrics, claims, n_bootstrap=200, family=None).set_index("id")


# ---------------------------------------------------------------------- rate claims, combined

@st.composite
def multi_part_metrics(draw: st.DrawFn) -> tuple[pd.DataFrame, list[tuple[str, str]]]:
    """Two or three nets on one or two sides, every part with its own per-seed rates."""
    n_seeds = draw(st.integers(2, 8))
    nets = ["ng", "mcng1", "mcng2"][:draw(st.integers(2, 3))]
    sides = ["left", "right"][:draw(st.integers(1, 2))]
    parts = [(net, side) for net in nets for side in sides]
    # A part is often the same in every seed, so that parts are supported (six or more seeds
    # beyond the threshold) or not supported (all at it or short of it) as well as mixed.
    rates = st.one_of(RATES.map(lambda r: [r] * n_seeds),
                      st.lists(RATES, min_size=n_seeds, max_size=n_seeds))
    frames = [seed_trials(net, side, draw(rates), PER_SEED) for net, side in parts]
    return pd.concat(frames, ignore_index=True), parts


@SETTINGS
@given(data=multi_part_metrics(), direction=st.sampled_from(["less", "greater"]))
def test_a_rate_claim_is_supported_only_when_every_part_is(data, direction):
    """Guards the combination of a multi-part rate claim: supported iff every part is, not
    supported iff some part is, otherwise undecidable; the reported p-value is the largest
    of the parts' and the effect and interval are that part's."""
    metrics, parts = data
    nets = sorted({n for n, _ in parts}, key=[p[0] for p in parts].index)
    sides = sorted({s for _, s in parts}, key=[p[1] for p in parts].index)
    whole = rate_claim(nets, sides, direction, claim_id="whole")
    alone = [rate_claim([n], [s], direction, claim_id=f"{n} {s}") for n, s in parts]
    out = _judge(metrics, [whole, *alone])
    part_rows = out.drop(index="whole")
    part_verdicts = part_rows["verdict"].tolist()
    expected = (NOT_SUPPORTED if NOT_SUPPORTED in part_verdicts
                else SUPPORTED if set(part_verdicts) == {SUPPORTED} else UNDECIDABLE)
    assert out.loc["whole", "verdict"] == expected
    assert out.loc["whole", "p_value"] == part_rows["p_value"].max()
    weakest = part_rows.loc[part_rows["p_value"].idxmax()]
    assert out.loc["whole", "effect"] == weakest["effect"]
    assert (out.loc["whole", "effect_low"], out.loc["whole", "effect_high"]) == \
        (weakest["effect_low"], weakest["effect_high"])


def test_one_unsupported_part_of_three_decides_the_claim():
    """Guards "all must agree": two parts supported (p = 1/64) and one far on the wrong side
    make the claim not supported, with the failing part's p-value (1) reported."""
    metrics = pd.concat([seed_trials("ng", "right", [0.8] * 6, 10),
                         seed_trials("mcng1", "right", [0.8] * 6, 10),
                         seed_trials("mcng2", "right", [0.2] * 6, 10)])
    out = _judge(metrics, [rate_claim(["ng", "mcng1", "mcng2"], ["right"], claim_id="all"),
                           rate_claim(["ng", "mcng1"], ["right"], claim_id="two")])
    assert out.loc["two", "verdict"] == SUPPORTED
    assert out.loc["two", "p_value"] == pytest.approx(2.0 ** -6)
    assert out.loc["all", "verdict"] == NOT_SUPPORTED
    assert out.loc["all", "p_value"] == 1.0
    assert out.loc["all", "effect"] == pytest.approx(0.2)


def test_a_supported_part_beside_an_undecidable_one_leaves_the_claim_undecidable():
    """Guards "every part must be supported": ng from the right is supported (six seeds at
    0.8), ng from the left undecidable (half its seeds above 0.5): the claim is undecidable,
    with the left part's p-value."""
    metrics = pd.concat([seed_trials("ng", "right", [0.8] * 6, 10),
                         seed_trials("ng", "left", [0.8, 0.2] * 3, 10)])
    out = _judge(metrics, [rate_claim(["ng"], ["left", "right"], claim_id="both"),
                           rate_claim(["ng"], ["left"], claim_id="left"),
                           rate_claim(["ng"], ["right"], claim_id="right")])
    assert out["verdict"].to_dict() == {"both": UNDECIDABLE, "left": UNDECIDABLE,
                                        "right": SUPPORTED}
    assert out.loc["both", "p_value"] == out.loc["left", "p_value"] > 0.1


# ---------------------------------------------------------------------- a threshold of 0.1

def test_the_safe_situations_claim_is_judged_against_its_threshold_of_0_1():
    """Guards the use of a rate claim's own threshold: the paper file's safe-situations claim
    reads "collision rate below 0.1".  Every net colliding in 20 % of its safe trials in each
    of six seeds is below 0.5 but above 0.1: not supported; 0 % is supported."""
    claim = next(c for c in load_claims(CLAIMS) if c["id"] == "safe_situations_collision_free")
    assert claim["threshold"] == 0.1 and claim["direction"] == "less"
    nets = claim["nets"]
    some = pd.concat([seed_trials(net, "safe", [0.2] * 6, 10) for net in nets])
    none = pd.concat([seed_trials(net, "safe", [0.0] * 6, 10) for net in nets])
    assert _judge(some, [claim]).loc[claim["id"], "verdict"] == NOT_SUPPORTED
    judged = _judge(none, [claim]).loc[claim["id"]]
    assert judged["verdict"] == SUPPORTED
    assert judged["reference"] == "rate < 0.1"
    assert "above 0.1 in 0 of 6 seeds" in judged["observed"]


# ---------------------------------------------------------------------- the verdict rule

PROBABILITIES = st.floats(0.0, 1.0)
EFFECTS = st.floats(-1.0, 1.0)


@settings(max_examples=300, deadline=None, derandomize=True)
@given(p=PROBABILITIES, a=EFFECTS, b=EFFECTS, null=st.floats(-0.5, 0.5),
       margin=st.floats(0.0, 0.5), confidence=st.floats(0.5, 0.99))
@example(p=0.025, a=-0.3, b=-0.01, null=0.0, margin=0.1, confidence=0.95)
@example(p=0.3, a=0.2, b=0.5, null=0.5, margin=0.0, confidence=0.95)
@example(p=0.3, a=-0.1, b=0.2, null=0.0, margin=0.1, confidence=0.95)
def test_the_verdict_rule_over_many_inputs(p, a, b, null, margin, confidence):
    """Guards :func:`mcng.experiment.seedstats.verdict`: supported exactly when p < (1 −
    confidence)/2; else not supported exactly when the interval lies strictly short of
    null + margin in the claimed direction; the two directions mirror each other; a
    smaller p-value or an interval further in the claimed direction never weakens it."""
    low, high = min(a, b), max(a, b)
    rank = {NOT_SUPPORTED: 0, UNDECIDABLE: 1, SUPPORTED: 2}
    greater = verdict(p, low, high, null, "greater", margin, confidence)
    if p < (1.0 - confidence) / 2.0:
        assert greater == SUPPORTED
    else:
        assert greater == (NOT_SUPPORTED if high < null + margin else UNDECIDABLE)
    assert verdict(p, -high, -low, -null, "less", margin, confidence) == greater
    assert rank[verdict(p / 2, low, high, null, "greater", margin, confidence)] \
        >= rank[greater]
    assert rank[verdict(p, low + 0.1, high + 0.1, null, "greater", margin, confidence)] \
        >= rank[greater]
    assert verdict(math.nan, low, high, null, "greater", margin, confidence) == UNDECIDABLE


# ---------------------------------------------------------------------- representation

def _by_seed(counts: dict[str, list[int]], n_units: int = 30) -> pd.DataFrame:
    return pd.DataFrame([{"net": net, "seed": seed, "n_units": n_units, "units_near": k,
                          "unit_share_near": k / n_units}
                         for net, ks in counts.items() for seed, k in enumerate(ks)])


def test_the_representation_verdict_is_the_seed_test_of_the_per_seed_differences():
    """Guards one statistic for one claim form: the representation claim is the behaviour
    claims' seed test (:func:`mcng.experiment.seedstats.seed_test`) of the per-seed share
    differences, with its margin: not supported only when the interval's upper bound lies
    strictly below the margin."""
    ng = [10, 9, 11, 10, 10, 9, 11, 10, 10, 9]
    fewer = [8, 8, 10, 7, 9, 9, 8, 9, 10, 8]
    frame = _by_seed({"ng": ng, "mcng1": fewer})
    differences = np.array(fewer) / 30 - np.array(ng) / 30
    expected = seed_test(differences, 0.0, "greater", 0.05)
    found = more_units_near_verdict(frame, "mcng1")
    assert [found[k] for k in ("effect", "effect_low", "effect_high", "p_value", "verdict")] \
        == [expected.effect, expected.low, expected.high, expected.p_value, expected.verdict]
    high = expected.high
    assert -0.2 < high < 0.0
    at = more_units_near_verdict(frame, "mcng1", margin=high)
    beyond = more_units_near_verdict(frame, "mcng1", margin=math.nextafter(high, 1.0))
    assert at["effect_high"] == high
    assert at["verdict"] == UNDECIDABLE and beyond["verdict"] == NOT_SUPPORTED


COUNTS = st.lists(st.integers(0, 29), min_size=10, max_size=10)


@settings(max_examples=40, deadline=None, derandomize=True)
@given(k_ref=COUNTS, k=COUNTS, seed=st.integers(0, 9))
def test_more_near_units_never_weaken_the_representation_p_value(k_ref, k, seed):
    """Guards the direction of the representation test: one more unit on near views for the
    controlled net in one seed never raises its p-value, so never takes away "supported"."""
    raised = [*k[:seed], k[seed] + 1, *k[seed + 1:]]
    before, after = (more_units_near_verdict(_by_seed({"ng": k_ref, "mcng1": ks}), "mcng1",
                                             n_bootstrap=100)
                     for ks in (k, raised))
    assert after["p_value"] <= before["p_value"] + 1e-12
    assert after["verdict"] == SUPPORTED or before["verdict"] != SUPPORTED


# ---------------------------------------------------------------------- the claims table

@pytest.mark.parametrize(("p_value", "flagged"), [
    (0.0, False), (1.0, False), (math.nan, False), (1.0 + 1e-6, True), (-1e-6, True),
    (2.0 ** -6, False)])
def test_the_claims_tables_p_values_must_lie_in_the_unit_interval(p_value, flagged):
    """Guards the claims table's p-value invariant (mcng.report.checks): a p-value outside
    [0, 1] is a problem naming the table and column; 0, 1 and a missing value (not
    decidable) are not."""
    claims = pd.DataFrame({"id": ["a", "b"], "p_value": [0.5, p_value],
                           "verdict": [SUPPORTED, VERDICTS[1]]})
    problems = invariant_problems({"claims": claims})
    assert any(p.startswith("claims.p_value: values outside [0, 1]") for p in problems) \
        is flagged
    assert len(problems) == int(flagged)


def test_every_p_value_the_claims_produce_satisfies_the_invariant():
    """The combined claims' p-values and verdicts pass the table's invariant."""
    rng = np.random.default_rng(3)
    metrics = pd.concat([seed_trials(net, side, rng.choice([0.0, 0.4, 1.0], 7), PER_SEED)
                         for net in ("ng", "mcng1") for side in ("left", "right")])
    claims = [rate_claim(["ng", "mcng1"], ["left", "right"], d, t, f"{d}{t}")
              for d in ("less", "greater") for t in (0.1, 0.5, 0.9)]
    out = claim_verdicts(metrics, claims, n_bootstrap=200)
    assert invariant_problems({"claims": out}) == []
