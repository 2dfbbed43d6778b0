"""The interval over seeds covers: expanded BCa at ten seeds, and its degenerate cases.

The interval of a mean over seeds (:func:`mcng.experiment.seedstats.bootstrap_mean_interval`)
backs every "not supported" verdict, so an interval that is too narrow makes that verdict too
easy.  The test draws seeds of a known rate and counts how often the interval holds it.
"""

from __future__ import annotations

import warnings

import numpy as np
import pytest

from mcng.experiment.seedstats import bootstrap_mean_interval, expanded_level

SEEDS = 10           # the default run's
TRIALS = 21          # trials per seed and start in the default run
RATE = 0.15          # a skewed rate, like mcNG1's collisions from the right
REPLICATES = 800
RESAMPLES = 999


def test_the_interval_over_ten_seeds_covers_the_true_rate():
    """Guards the coverage of the interval over seeds at the default run's ten seeds.

    Each replicate draws ten per-seed collision rates Binomial(21, 0.15) / 21 and asks
    whether the nominal 95 % interval holds 0.15.  Over 4000 replicates (generator seed 7)
    the expanded BCa interval covers in 0.941 (Monte-Carlo error 0.004), the percentile
    interval it replaces in 0.899 (0.005), plain BCa at 95 % in about 0.88-0.91.  Here 800
    replicates from one fixed generator: the Monte-Carlo error of a coverage near 0.94 is
    sqrt(0.94 * 0.06 / 800) = 0.008, so the bound 0.90 lies five errors below the method's
    coverage; on these draws the percentile interval covers in 0.880 and fails the test.
    """
    rng = np.random.default_rng(2026)
    covered = 0
    for _ in range(REPLICATES):
        rates = rng.binomial(TRIALS, RATE, SEEDS) / TRIALS
        low, high = bootstrap_mean_interval(rates, 0.95, RESAMPLES, rng)
        covered += low <= RATE <= high
    assert covered / REPLICATES >= 0.90


def test_the_expanded_level_is_hesterbergs():
    """Guards the expansion: at ten units and 95 %, t_9 = 2.262 times sqrt(10/9) is 2.385,
    and 1 - 2 Phi(-2.385) = 0.9829; the level falls towards 95 % as the units grow, and one
    unit (no interval) leaves it alone."""
    assert expanded_level(0.95, 10) == pytest.approx(0.9829, abs=2e-4)
    levels = [expanded_level(0.95, n) for n in (3, 10, 30, 1000)]
    assert levels == sorted(levels, reverse=True)
    assert 0.95 < levels[-1] < 0.951
    assert expanded_level(0.95, 1) == 0.95
    # Two units are the first with an interval: t_1 = 12.71, so the level is 1 - 2 Phi(-17.97).
    from scipy import special, stats

    two = 1.0 - 2.0 * special.ndtr(-np.sqrt(2.0) * stats.t.ppf(0.975, 1))
    assert expanded_level(0.95, 2) == pytest.approx(two) and two > 0.9999


def test_equal_values_give_their_value_without_a_warning():
    """Guards BCa's first degenerate case: with every seed at the same value there is no
    spread to jackknife (scipy warns and returns nan); every resample has that mean, so the
    interval is that value, and nothing is warned."""
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        assert bootstrap_mean_interval(np.full(10, 0.3), 0.95, RESAMPLES,
                                       np.random.default_rng(0)) == (0.3, 0.3)


def test_an_undefined_bias_correction_falls_back_to_the_percentile_interval():
    """Guards BCa's second degenerate case: with five resamples of (0, 1/3, 2/3) none of the
    resample means lies below the observed one (generator seed 410), the bias correction is
    infinite and scipy's BCa bounds are nan.  The interval is then the percentile interval of
    the same resamples: finite, within the data's range, and nothing is warned."""
    values = np.array([0.0, 1.0, 2.0]) / 3.0
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        low, high = bootstrap_mean_interval(values, 0.95, 5, np.random.default_rng(410))
    assert np.isfinite(low) and np.isfinite(high)
    assert 0.0 <= low <= high <= 2.0 / 3.0
    # Exactly the percentile interval at the expanded level, of scipy's own resamples.
    from scipy import stats

    level = expanded_level(0.95, values.size)
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        means = stats.bootstrap((values,), np.mean, n_resamples=5, confidence_level=level,
                                method="BCa", vectorized=True,
                                rng=np.random.default_rng(410)).bootstrap_distribution
    assert (low, high) == tuple(np.quantile(means, [(1.0 - level) / 2.0, (1.0 + level) / 2.0]))
