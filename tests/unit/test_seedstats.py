"""The seed-level statistics against textbook values, and the verdict rule's borders."""

from __future__ import annotations

import numpy as np
import pytest

from mcng.experiment.seedstats import (
    bootstrap_mean_interval,
    seed_test,
    sign_flip_p,
    verdict,
    wilson_interval,
)
from mcng.experiment.verdicts import NOT_SUPPORTED, SUPPORTED, UNDECIDABLE

# Darwin's Zea mays: height differences (eighths of an inch) of 15 crossed and self-fertilised
# pairs.  Fisher (The Design of Experiments, 1935, section 21) counted 1 726 of the 2^15 sign
# patterns at least as extreme in either direction: one-sided 863 / 32 768.
DARWIN = np.array([49, -67, 8, 16, 6, 23, 28, 41, 14, 29, 56, 24, 75, 60, -48])


def test_sign_flip_gives_fishers_value_on_darwins_data():
    result = seed_test(DARWIN, 0.0, "greater")
    assert result.p_value == pytest.approx(863 / 32768, abs=1e-12)
    # ... a borderline case: significant at 5 % one-sided, not at the 2.5 % the verdicts use.
    assert result.verdict == UNDECIDABLE and result.n == 15


@pytest.mark.parametrize(("n", "expected"), [(5, UNDECIDABLE), (6, SUPPORTED)])
def test_all_seeds_on_one_side_need_six_seeds(n, expected):
    # All n seeds above the null: p = 2^-n, 1/32 = 0.031 > 0.025 but 1/64 = 0.016 < 0.025.
    values = np.linspace(0.6, 0.9, n)
    assert sign_flip_p(values, 0.5, "greater") == pytest.approx(2.0 ** -n)
    assert seed_test(values, 0.5, "greater").verdict == expected
    assert sign_flip_p(values, 0.5, "less") == pytest.approx(1.0)


def test_values_at_the_null_carry_no_sign():
    assert sign_flip_p(np.array([0.5, 0.5, 0.5]), 0.5, "greater") == 1.0
    # Four zeros and one positive: the one sign decides, p = 1/2.
    assert sign_flip_p(np.array([0.0, 0.0, 0.0, 0.0, 1.0]), 0.0, "greater") == 0.5
    assert np.isnan(sign_flip_p(np.array([1.0]), 0.0, "greater"))


def test_bootstrap_interval_is_seeded_and_covers_the_mean():
    values = np.array([0.1, 0.3, 0.2, 0.5, 0.4, 0.3, 0.2, 0.6])
    a = bootstrap_mean_interval(values, 0.95, 2000, np.random.default_rng(1))
    b = bootstrap_mean_interval(values, 0.95, 2000, np.random.default_rng(1))
    assert a == b and a[0] < values.mean() < a[1]
    # The standard error of the mean is 0.058: a 95 % interval about +-0.11 wide each way.
    assert 0.07 < values.mean() - a[0] < 0.15 and 0.07 < a[1] - values.mean() < 0.15
    assert bootstrap_mean_interval(np.full(4, 0.25), 0.95, 100, np.random.default_rng(0)) \
        == (0.25, 0.25)


def test_verdict_rule_borders():
    # Not significant; interval (-0.05, 0.08) excludes a decrease of 0.1: not supported.
    assert verdict(0.3, -0.05, 0.08, 0.0, "less", 0.1) == NOT_SUPPORTED
    # The interval reaches -0.1 exactly: an effect of the margin is still possible.
    assert verdict(0.3, -0.1, 0.08, 0.0, "less", 0.1) == UNDECIDABLE
    assert verdict(0.0249, -0.3, -0.01, 0.0, "less", 0.1) == SUPPORTED
    assert verdict(0.0251, -0.3, -0.01, 0.0, "less", 0.1) == UNDECIDABLE
    # Rate claims: margin 0 relative to the threshold.
    assert verdict(0.9, 0.2, 0.45, 0.5, "greater", 0.0) == NOT_SUPPORTED
    assert verdict(0.9, 0.2, 0.55, 0.5, "greater", 0.0) == UNDECIDABLE
    with pytest.raises(ValueError, match="direction must be one of"):
        seed_test(np.ones(3), 0.0, "lower")


@pytest.mark.parametrize(("k", "n", "low", "high"), [
    # Newcombe (1998), Statistics in Medicine 17:857, Table I, Wilson score method.
    (81, 263, 0.2553, 0.3662),
    (15, 148, 0.0624, 0.1605),
    (0, 20, 0.0, 0.1611),
    (1, 29, 0.0061, 0.1718),
])
def test_wilson_interval_from_statsmodels_matches_published_values(k, n, low, high):
    got = wilson_interval(k, n)
    assert got == (pytest.approx(low, abs=6e-5), pytest.approx(high, abs=6e-5))


def test_wilson_interval_edge_cases():
    assert all(np.isnan(wilson_interval(0, 0)))
    low, high = wilson_interval(10, 10)
    assert high == 1.0 and 0.69 < low < 0.73
    assert wilson_interval(5, 10, 0.99)[0] < wilson_interval(5, 10, 0.95)[0]
    with pytest.raises(ValueError, match="11 of 10"):
        wilson_interval(11, 10)


def test_the_greater_verdict_rules_out_an_effect_of_the_margin_above_the_null():
    """Guards the "greater" branch's margin: not supported needs the interval's top below
    ``null + margin``; a top exactly at it leaves an effect of the margin possible."""
    assert verdict(0.3, -0.2, 0.05, 0.0, "greater", 0.1) == NOT_SUPPORTED
    assert verdict(0.3, -0.2, 0.1, 0.0, "greater", 0.1) == UNDECIDABLE
    assert verdict(0.3, -0.2, 0.15, 0.0, "greater", 0.1) == UNDECIDABLE


def test_a_p_value_exactly_at_the_border_is_not_supported():
    """Guards the strict ``p < (1 - confidence) / 2``: at confidence 0.75 the border is 1/8,
    the exact p-value of three seeds all above the null (2^-3)."""
    assert verdict(0.125, 0.6, 0.8, 0.5, "greater", 0.0, confidence=0.75) == UNDECIDABLE
    result = seed_test(np.array([0.6, 0.7, 0.8]), 0.5, "greater", confidence=0.75)
    assert result.p_value == 2.0 ** -3
    assert result.verdict == UNDECIDABLE


def test_the_effect_is_the_mean_of_the_non_nan_values():
    """Guards ``SeedTest.effect``: the mean over the units that have a value."""
    result = seed_test(np.array([0.25, np.nan, 0.75, 0.5]), 0.0, "greater")
    assert result.effect == pytest.approx(0.5) and result.n == 3


@pytest.mark.parametrize("n", [3, 4])
def test_all_values_one_beyond_the_null_on_the_claimed_side_give_two_to_minus_n(n):
    """Guards the all-at-the-null shortcut: it must take only differences of exactly 0, not
    values one above or one below the null, for either direction (p = 2^-n)."""
    assert sign_flip_p(np.full(n, 1.5), 0.5, "greater") == pytest.approx(2.0 ** -n)
    assert sign_flip_p(np.full(n, -0.5), 0.5, "less") == pytest.approx(2.0 ** -n)
    assert sign_flip_p(np.full(n, 0.2), 1.2, "less") == pytest.approx(2.0 ** -n)


def test_two_seeds_give_a_p_value_and_an_interval():
    """Guards the size limits: two values have a sign-flip p-value (1/4 when both lie on the
    claimed side) and a bootstrap interval.  Each resample mean of two values is the smaller,
    their midpoint or the larger, the ends with probability 1/4 each (> 2.5 %), so the 95 %
    percentile interval runs from the smaller to the larger."""
    values = np.array([0.25, 0.75])
    assert sign_flip_p(values, 0.0, "greater") == pytest.approx(0.25)
    assert bootstrap_mean_interval(values, 0.95, 2000, np.random.default_rng(0)) \
        == (0.25, 0.75)
    result = seed_test(values, 0.0, "greater")
    assert (result.low, result.high) == (0.25, 0.75) and result.p_value == pytest.approx(0.25)


def test_one_seed_has_no_interval_and_is_undecidable():
    """Guards the one-value case: no interval (nan, not the value twice), no p-value, and the
    verdict undecidable."""
    assert all(np.isnan(bootstrap_mean_interval(np.array([0.9]), 0.95, 100,
                                                np.random.default_rng(0))))
    result = seed_test(np.array([0.9]), 0.5, "greater")
    assert np.isnan(result.low) and np.isnan(result.high) and np.isnan(result.p_value)
    assert result.verdict == UNDECIDABLE and result.n == 1


def test_the_constant_data_shortcut_takes_only_equal_values():
    """Guards the shortcut for constant data: values whose first is the largest are not
    constant, and their interval covers their mean."""
    low, high = bootstrap_mean_interval(np.array([3.0, 1.0, 2.0]), 0.95, 2000,
                                        np.random.default_rng(0))
    assert low < 2.0 < high


# 17 values, with signs mixed so that Monte Carlo estimates of their p-value (about 0.4)
# differ from one generator to another.
SEVENTEEN = np.linspace(-1.0, 1.0, 17) + 0.05


def test_the_sign_flip_test_is_exact_up_to_16_values():
    """Guards ``EXACT_UP_TO``: at 16 values all above the null the p-value is exactly 2^-16,
    whatever the generator; a Monte Carlo estimate from fewer than 2^16 random patterns
    cannot be below 1/(resamples + 1)."""
    for rng in (None, np.random.default_rng(1), np.random.default_rng(2)):
        assert sign_flip_p(np.full(16, 1.0), 0.0, "greater", rng) == 2.0 ** -16


def test_above_16_values_the_p_value_depends_on_the_generator_only():
    """Guards the Monte Carlo branch from 17 values on: it draws from the generator it is
    given, so ``seed_test`` gives the same p-value for the same seed and another for
    another seed."""
    first = seed_test(SEVENTEEN, 0.0, "greater", seed=1).p_value
    assert seed_test(SEVENTEEN, 0.0, "greater", seed=1).p_value == first
    assert seed_test(SEVENTEEN, 0.0, "greater", seed=2).p_value != first
    assert sign_flip_p(SEVENTEEN, 0.0, "greater", np.random.default_rng(3)) \
        != sign_flip_p(SEVENTEEN, 0.0, "greater", np.random.default_rng(4))


def test_seed_test_without_a_margin_uses_margin_zero():
    """Guards the default margin 0: an interval entirely below the null rules out any
    increase, so "greater" is not supported without a margin being passed."""
    values = np.array([0.40, 0.42, 0.45, 0.41, 0.43])
    assert seed_test(values, 0.5, "greater").verdict == NOT_SUPPORTED
    assert seed_test(values, 0.5, "greater") == seed_test(values, 0.5, "greater", margin=0.0)


def test_wilson_interval_refuses_negative_counts_and_is_exactly_0_at_no_successes():
    """Guards the count checks (a negative n is not "no trials"; negative successes are
    refused, naming the values) and the exact 0.0 lower bound at zero successes (at 95 % the
    formula gives 5.6e-17 for n = 3 and 7, and 0 only up to rounding for other n)."""
    with pytest.raises(ValueError, match="0 of -1"):
        wilson_interval(0, -1)
    with pytest.raises(ValueError, match="-1 of 10"):
        wilson_interval(-1, 10)
    for n in (3, 6, 7, 12):
        assert wilson_interval(0, n)[0] == 0.0
