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


def test_newcombe_interval_gives_newcombes_textbook_value():
    from mcng.experiment.seedstats import newcombe_interval

    # Newcombe (1998), Statistics in Medicine 17, 873, Table II example (a): 56/70 - 48/80.
    low, high = newcombe_interval(56, 70, 48, 80)
    assert (low, high) == pytest.approx((0.0524, 0.3339), abs=5e-4)
