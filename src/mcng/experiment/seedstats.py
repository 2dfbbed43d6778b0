"""Statistics with the seed as the unit of replication.

Each seed trains one gas and one set of weights; all its trials reuse them, so trials of a
seed are not independent replications.  The nets of a seed are also *paired*: they are tried
from the same start poses with the same noise seeds.  So every test here works on one number
per seed (a rate, or a within-seed effect such as a rate difference between two nets):

* the **interval** is a BCa bootstrap over seeds (``scipy.stats.bootstrap``, ``method="BCa"``:
  a cluster bootstrap, since a seed carries all its trials with it) at Hesterberg's *expanded*
  level (:func:`expanded_level`).  Any bootstrap interval of a mean is too narrow at ten
  units: it scales with the plug-in spread (a factor sqrt((n-1)/n)) and normal rather than
  Student quantiles.  At ten seeds of binomial rates a nominal 95 % percentile or plain BCa
  interval covers the true mean in about 88-91 % of replications, the expanded BCa interval
  in about 93 % (``tests/unit/test_interval_coverage.py``);
* the **test** is the exact sign-flip permutation test of the mean per-seed value against a
  null value (``scipy.stats.permutation_test`` with ``permutation_type="samples"``: Fisher's
  randomisation test of paired differences, exact over all 2^n sign patterns for up to
  ``EXACT_UP_TO`` seeds).  With n seeds all on the claimed side the smallest p-value is
  2^-n: five seeds can never reach a one-sided 2.5 % level (1/32), six can (1/64);
* proportions within one seed keep their Wilson score interval (``statsmodels``).

Verdicts: **supported** when the one-sided p-value is below ``(1 - confidence) / 2`` (so that
it agrees with the two-sided interval shown) -- where a stage judges a family of claims, the
p-value Holm-adjusted over the family (:mod:`mcng.experiment.multiplicity`,
:meth:`SeedTest.judged_at`); **not supported** when the interval excludes
every effect at least ``margin`` in the claimed direction; otherwise **not decidable at this
sample size**.
"""

from __future__ import annotations

import warnings
from dataclasses import dataclass

import numpy as np

from mcng.experiment.verdicts import NOT_SUPPORTED, SUPPORTED, UNDECIDABLE

DIRECTIONS = ("less", "greater")
# Up to this many seeds the sign-flip test enumerates all 2^n patterns (65 536 at 16).
EXACT_UP_TO = 16
_RANDOM_FLIPS = 20000
# How the tables name the interval of :func:`bootstrap_mean_interval`.
INTERVAL = "expanded BCa bootstrap interval"


def wilson_interval(successes: int, n: int, confidence: float = 0.95) -> tuple[float, float]:
    """Wilson score interval for a binomial proportion; (nan, nan) when ``n == 0``."""
    if n == 0:
        return (np.nan, np.nan)
    if not 0 <= successes <= n:
        raise ValueError(f"successes must lie in [0, n], got {successes} of {n}")
    from statsmodels.stats.proportion import proportion_confint  # heavy: only where used

    low, high = proportion_confint(successes, n, alpha=1.0 - confidence, method="wilson")
    # At 0 and n the bounds are exactly 0 and 1; the formula only gets there up to rounding.
    return (0.0 if successes == 0 else float(low), 1.0 if successes == n else float(high))


def check_direction(direction: object, where: str) -> str:
    """``direction`` if it is 'less' or 'greater'; a ValueError naming ``where`` otherwise."""
    if direction not in DIRECTIONS:
        raise ValueError(f"{where}: direction must be one of {DIRECTIONS}, got {direction!r}")
    return str(direction)


def sign_flip_p(values: np.ndarray, null: float, direction: str,
                rng: np.random.Generator | None = None) -> float:
    """One-sided p-value of the exact sign-flip test of ``mean(values) == null``.

    ``direction`` 'greater' tests for a mean above ``null``.  Values equal to ``null`` carry
    no sign and change nothing.  nan for fewer than two values.
    """
    from scipy import stats

    check_direction(direction, "sign_flip_p")
    d = np.asarray(values, dtype=float) - null
    if d.size < 2:
        return np.nan
    if np.all(d == 0):
        return 1.0
    exact = d.size <= EXACT_UP_TO
    result = stats.permutation_test(
        (d,), np.mean, permutation_type="samples", alternative=direction, vectorized=True,
        n_resamples=np.inf if exact else _RANDOM_FLIPS,
        rng=None if exact else (rng if rng is not None else np.random.default_rng(0)))
    return float(result.pvalue)


def expanded_level(confidence: float, n: int) -> float:
    """The bootstrap level whose interval of a mean over ``n`` units has ``confidence``.

    Hesterberg's expansion (*What teachers should know about the bootstrap*, Am. Stat. 69,
    2015): the level at which a normal interval with the plug-in spread is as wide as the
    Student interval at ``confidence``, 1 - 2 Phi(-sqrt(n / (n-1)) t_{n-1, 1 - alpha/2}).
    0.983 for 95 % at ten units; it tends to ``confidence`` as ``n`` grows.
    """
    from scipy import special, stats

    if n < 2:
        return confidence
    t = stats.t.ppf(0.5 + confidence / 2.0, n - 1)
    return float(1.0 - 2.0 * special.ndtr(-np.sqrt(n / (n - 1.0)) * t))


def bootstrap_mean_interval(values: np.ndarray, confidence: float, n_bootstrap: int,
                            rng: np.random.Generator) -> tuple[float, float]:
    """Expanded BCa bootstrap interval of the mean over the units in ``values``.

    BCa is undefined where scipy gives nan: when every value is the same (no spread to
    jackknife; every resample has that mean, so that mean is the interval) and, rarely with
    few resamples, when no resample mean falls on one side of the observed one (the bias
    correction is infinite).  The second case falls back to the percentile interval at the
    same level, from the same resamples.
    """
    from scipy import stats

    v = np.asarray(values, dtype=float)
    if v.size < 2:
        return (np.nan, np.nan)
    if np.all(v == v[0]):
        return (float(v[0]), float(v[0]))
    level = expanded_level(confidence, v.size)
    with warnings.catch_warnings(), np.errstate(invalid="ignore", divide="ignore"):
        warnings.simplefilter("ignore", (stats.DegenerateDataWarning, RuntimeWarning))
        result = stats.bootstrap((v,), np.mean, n_resamples=n_bootstrap,
                                 confidence_level=level, method="BCa", vectorized=True, rng=rng)
    low, high = result.confidence_interval
    if not (np.isfinite(low) and np.isfinite(high)):
        means = result.bootstrap_distribution
        low, high = np.quantile(means, [(1.0 - level) / 2.0, (1.0 + level) / 2.0])
    return (float(low), float(high))


@dataclass(frozen=True)
class SeedTest:
    """The mean of one number per unit, its interval, the one-sided p-value and the verdict,
    with the claim it tested (``null``, ``direction``, ``margin``, ``confidence``) so that it
    can be judged again at an adjusted p-value, and the per-unit ``values`` (for power)."""

    effect: float
    low: float
    high: float
    p_value: float
    verdict: str
    n: int
    null: float = 0.0
    direction: str = "greater"
    margin: float = 0.0
    confidence: float = 0.95
    values: tuple[float, ...] = ()

    def judged_at(self, p_value: float) -> str:
        """The verdict with ``p_value`` (e.g. Holm-adjusted) in place of the raw one."""
        return verdict(p_value, self.low, self.high, self.null, self.direction, self.margin,
                       self.confidence)


def seed_test(values: np.ndarray, null: float, direction: str, margin: float = 0.0,
              confidence: float = 0.95, n_bootstrap: int = 2000,
              seed: int = 0) -> SeedTest:
    """Test the claim "the mean per-unit value lies beyond ``null`` in ``direction``".

    "Not supported" needs the interval to exclude every mean at least ``margin`` beyond
    ``null`` in the claimed direction.  The bootstrap draws from ``default_rng(seed)``, so the
    result does not depend on what was computed before.
    """
    check_direction(direction, "seed_test")
    v = np.asarray(values, dtype=float)
    v = v[~np.isnan(v)]
    rng = np.random.default_rng(seed)
    low, high = bootstrap_mean_interval(v, confidence, n_bootstrap, rng)
    p_value = sign_flip_p(v, null, direction, rng)
    effect = float(v.mean()) if v.size else np.nan
    return SeedTest(effect, low, high, p_value,
                    verdict(p_value, low, high, null, direction, margin, confidence), int(v.size),
                    float(null), direction, float(margin), float(confidence),
                    tuple(float(x) for x in v))


def verdict(p_value: float, low: float, high: float, null: float, direction: str,
            margin: float, confidence: float = 0.95) -> str:
    """The verdict from a one-sided p-value and a two-sided interval (see the module doc)."""
    if np.isnan(p_value) or np.isnan(low):
        return UNDECIDABLE
    if p_value < (1.0 - confidence) / 2.0:
        return SUPPORTED
    ruled_out = high < null + margin if direction == "greater" else low > null - margin
    return NOT_SUPPORTED if ruled_out else UNDECIDABLE
