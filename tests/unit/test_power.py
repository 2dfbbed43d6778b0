"""What the seeds can detect: the power columns of an undecided claim.

The sign-flip test's power is approximated by the one-sample t-test's
(:mod:`mcng.experiment.power`); the tests pin the exact floor of the sign-flip test, that the
two columns are each other's inverse, how close the approximation is at ten seeds, and which
claims get the columns.
"""

from __future__ import annotations

import math

import numpy as np
import pandas as pd
import pytest
from test_behaviour import rate_claim, seed_trials

from mcng.experiment.behaviour import claim_verdicts
from mcng.experiment.power import (
    detectable_effect,
    material_undecided,
    min_seeds,
    seeds_for_power,
    seeds_needed,
)
from mcng.experiment.seedstats import sign_flip_p
from mcng.experiment.verdicts import SUPPORTED, UNDECIDABLE


def test_the_sign_flip_floor():
    """Guards the exact bound: n seeds reach p = 2^-n at best, so 2.5 % needs six seeds
    (1/32 is not below it, 1/64 is) and 2.5 % / 20 (Bonferroni over twenty claims, 0.00125)
    needs ten (2^-9 = 0.00195, 2^-10 = 0.00098); below the floor nothing is detectable."""
    assert min_seeds(0.025) == 6
    assert min_seeds(0.025 / 20) == 10
    assert math.isnan(detectable_effect(1.0, 5, 0.025))
    assert detectable_effect(1.0, 6, 0.025) > 0
    assert seeds_needed(100.0, 1.0, 0.025) == 6
    assert seeds_needed(0.5, 0.0, 0.025 / 20) == 10  # no spread: the floor alone


@pytest.mark.parametrize("effect", [0.05, 0.2, 0.6])
def test_seeds_needed_is_the_fewest_whose_detectable_effect_reaches_it(effect):
    """Guards the search for the seeds: at the seeds returned the detectable effect is at
    most the observed one, one seed fewer it is larger (or the floor is reached)."""
    level, sd = 0.025 / 20, 0.3
    n = int(seeds_needed(effect, sd, level))
    assert detectable_effect(sd, n, level) <= effect
    if n > min_seeds(level):
        assert detectable_effect(sd, n - 1, level) > effect


def test_no_seeds_help_an_effect_on_the_wrong_side():
    """Guards the direction: an observed effect against the claim (or none) needs no finite
    number of seeds; a tiny one needs more than can be run."""
    assert math.isnan(seeds_needed(-0.1, 0.2, 0.025))
    assert math.isnan(seeds_needed(0.0, 0.2, 0.025))
    assert seeds_needed(1e-6, 1.0, 0.025) == math.inf


def test_the_sign_flip_test_has_about_80_percent_power_at_the_detectable_effect():
    """Guards the approximation at the run's shape (ten seeds, one-sided 2.5 %): normal seeds
    shifted by the detectable effect (0.996 sd) are found significant by the exact sign-flip
    test in 0.76 of 300 replicates (Monte-Carlo error 0.025): the t-test's 80 % overstates
    the permutation test's power a little.  Near the sign-flip floor it overstates it more
    (ten seeds at 2.5 % / 20: 0.60), which docs/method.md states."""
    level, n = 0.025, 10
    shift = detectable_effect(1.0, n, level)
    assert shift == pytest.approx(0.996, abs=0.001)
    rng = np.random.default_rng(5)
    hits = sum(sign_flip_p(rng.normal(shift, 1.0, n), 0.0, "greater") < level
               for _ in range(300))
    assert 0.7 <= hits / 300 <= 0.9


def test_only_undecided_claims_get_the_power_columns():
    """Guards which rows carry power: a supported claim has none; an undecided one has the
    effect its seeds detect at Bonferroni's level over the family (2.5 % / 2 here) from its
    own per-seed spread, and the seeds its observed distance from the null needs."""
    undecided_rates = [0.7, 0.4, 0.8, 0.6, 0.5, 0.9, 0.3, 0.7, 0.6, 0.8]
    metrics = pd.concat([seed_trials("ng", "right", [0.8] * 10, 10),
                         seed_trials("ng", "left", undecided_rates, 10)], ignore_index=True)
    claims = [rate_claim(["ng"], ["right"], claim_id="decided"),
              rate_claim(["ng"], ["left"], claim_id="open")]
    out = claim_verdicts(metrics, claims, n_bootstrap=300).set_index("id")
    assert out.loc["decided", "verdict"] == SUPPORTED
    assert np.isnan(out.loc["decided", ["detectable_effect", "seeds_needed"]].astype(float)).all()
    assert out.loc["open", "verdict"] == UNDECIDABLE
    rates = metrics[metrics["side"] == "left"].groupby("seed")["collided"].mean()
    level = 0.025 / 2
    assert out.loc["open", "detectable_effect"] == pytest.approx(
        detectable_effect(rates.std(ddof=1), 10, level))
    assert out.loc["open", "seeds_needed"] == seeds_needed(rates.mean() - 0.5,
                                                           rates.std(ddof=1), level)
    assert 10 < out.loc["open", "seeds_needed"] < 1000
    # The direction counts: claimed "less" than 0.5, a mean of 0.53 lies on the wrong side;
    # the claim stays undecided, with a detectable effect but no seeds that would help.
    wrong_side = seed_trials("ng", "left", [0.7, 0.4, 0.8, 0.3, 0.5, 0.6, 0.2, 0.7, 0.6, 0.5],
                             10)
    against = claim_verdicts(wrong_side, [rate_claim(["ng"], ["left"], "less", claim_id="x")],
                             n_bootstrap=300).set_index("id").loc["x"]
    assert against["verdict"] == UNDECIDABLE and against["detectable_effect"] > 0
    assert math.isnan(against["seeds_needed"])


def test_the_power_overlay_takes_the_most_any_material_undecided_claim_needs():
    """Guards the rule behind config/power.yaml's seeds: the largest seeds_needed over the
    undecided claims whose observed distance from the null is at least their margin; a
    smaller effect (0.05 against a margin of 0.1), a row without seeds and a row of another
    stage do not count."""
    claims = [{"id": "big", "kind": "compare", "margin": 0.1},
              {"id": "small", "kind": "compare", "margin": 0.1},
              {"id": "rate", "kind": "rate", "threshold": 0.5},
              {"id": "even_rate", "kind": "rate", "threshold": 0.5},
              {"id": "decided", "kind": "compare"}]
    verdicts = pd.DataFrame({
        "id": ["big", "small", "rate", "even_rate", "decided", "entropy_x"],
        "effect": [-0.2, 0.05, 0.3, 0.47, 0.4, 0.1],
        "seeds_needed": [40.0, 500.0, 12.0, 1632.0, np.nan, 999.0]})
    assert seeds_for_power(verdicts, claims) == 40
    # A rate within the default margin of its threshold does not count.
    assert [row[0] for row in material_undecided(verdicts, claims)] == ["big", "rate"]
    assert seeds_for_power(verdicts[verdicts["id"] == "rate"], claims) == 12
    assert seeds_for_power(verdicts.iloc[:0], claims) == 0


def test_the_command_prints_the_count_and_the_claims_behind_it(tmp_path, capsys):
    """Guards the command that derives config/power.yaml's seeds from a run's claims table."""
    from mcng.experiment.power import main

    claims = tmp_path / "claims.yaml"
    claims.write_text(
        "claims:\n"
        "  - {id: x, kind: compare, quantity: collided, nets: [mcng1], sides: [right],\n"
        "     direction: less, reference: [ng]}\n", encoding="utf-8")
    table = tmp_path / "claims.csv"
    pd.DataFrame({"id": ["x"], "effect": [-0.2], "seeds_needed": [33.0]}).to_csv(table)
    assert main([str(table), str(claims)]) == 0
    out = capsys.readouterr().out.splitlines()
    assert out[0] == "seeds: 33" and out[1].split()[:2] == ["x", "33"]


def test_the_power_overlay_has_the_seeds_the_default_fixture_asks_for():
    """Guards config/power.yaml against the default run: its seeds are 0 .. n-1 with n the
    count seeds_for_power gives on the default fixture's claims (tests/regression/default) and
    the paper's behaviour claims. A change of the default results that moves the count fails
    here until power.yaml is rewritten (python -m mcng.experiment.power)."""
    from pathlib import Path

    from mcng.common.yaml_files import load_yaml
    from mcng.experiment.claims import load_claims

    repo = Path(__file__).resolve().parents[2]
    verdicts = pd.read_csv(repo / "tests" / "regression" / "default" / "claims.csv")
    claims = load_claims(repo / "data" / "paper" / "behaviour_claims.yaml")
    seeds = load_yaml((repo / "config" / "power.yaml").read_text(encoding="utf-8"))["seeds"]
    assert seeds == list(range(seeds_for_power(verdicts, claims)))
