"""The magnification exponent, measured: the issue's targets, and checks of the estimator."""

from __future__ import annotations

import math

import numpy as np
import pytest

from mcng.experiment.magnification import (
    RAMP_KAPPA,
    alpha_theory,
    fit_exponent,
    magnification_table,
    measure_magnification,
    sample_ramp,
)

SEEDS = (0, 1, 2)
STEPS_1D = 900_000  # N = 30: 3·10⁴ steps per unit, the stationary state at λ_f = 1
STEPS_2D = 600_000  # N = 60 in 2-D so that enough cells lie away from the edge


@pytest.fixture(scope="module")
def one_d() -> dict[float, object]:
    return {m: measure_magnification(1, m, n_units=30, steps=STEPS_1D, random_state=SEEDS)
            for m in (0.0, 1.0, 2.0)}


def test_plain_ng_1d_has_alpha_one_third(one_d):
    result = one_d[0.0]
    assert abs(result.alpha_measured - 1 / 3) <= 0.07, result


def test_control_m2_1d_reaches_alpha_one_and_max_entropy(one_d):
    result = one_d[2.0]
    assert 0.9 <= result.alpha_measured <= 1.1, result
    assert result.entropy > 0.995 * math.log(30), result
    # The scale-free estimate keeps the cap out of the way (the known pitfall).
    assert result.capped_fraction < 0.01, result


def test_control_m1_1d(one_d):
    result = one_d[1.0]
    assert 0.6 <= result.alpha_measured <= 0.75, result


def test_control_increases_alpha_and_entropy_monotonically(one_d):
    alphas = [one_d[m].alpha_measured for m in (0.0, 1.0, 2.0)]
    entropies = [one_d[m].entropy for m in (0.0, 1.0, 2.0)]
    assert alphas == sorted(alphas) and entropies == sorted(entropies)


def test_control_m1_2d_reaches_alpha_one():
    result = measure_magnification(2, 1.0, n_units=60, steps=STEPS_2D, random_state=SEEDS)
    assert 0.9 <= result.alpha_measured <= 1.1, result
    assert result.units_fitted >= 15


# The literal rule (eq. 4.9 with one sample) under the schedule the default config gives the
# paper's nets: λ_f = 0.01, ε₀ calibrated so that the median initial rate is ε(t) (eps0 = 1).
LITERAL_DEFAULTS = {"control": "literal", "lambda_final": 0.01, "eps0": 1.0,
                    "lambda_initial": 15.0, "eps_initial": 0.5, "eps_final": 0.005,
                    "eps_max": 0.9}


def test_literal_rule_m2_1d_misses_alpha_one_and_the_cap_is_why():
    """Measured here: α' = 0.42 ± 0.09 (3 seeds), a third of the steps at the cap.

    In 1-D with m = 2 the weight of a sample is 1/‖v − w_s‖², whose mean over a cell
    diverges: the cap ε_max, not eq. 4.7, decides how far the control reaches.  The band is
    about ±2.5 standard errors of the three-seed mean around the measured value; it excludes
    both the theory (1) and the plain exponent (1/3).
    """
    result = measure_magnification(1, 2.0, n_units=30, steps=STEPS_1D, random_state=SEEDS,
                                   **LITERAL_DEFAULTS)
    assert 0.35 <= result.alpha_measured <= 0.6, result
    assert 0.25 <= result.capped_fraction <= 0.4, result


@pytest.mark.parametrize("m", [-0.99, 0.0, 1.0, 2.0, 10.0])
def test_literal_rule_stays_finite_on_the_ramp(m):
    """Every m the schema allows: no overflow, no NaN, a fitted exponent."""
    result = measure_magnification(1, m, n_units=30, steps=30_000, random_state=0,
                                   **LITERAL_DEFAULTS)
    assert math.isfinite(result.alpha_measured) and math.isfinite(result.entropy), result
    assert 0.0 <= result.capped_fraction <= 1.0


def _quantile_prototypes(n: int) -> np.ndarray:
    """Prototypes at the density's quantiles: an exactly equiprobable (α' = 1) code book."""
    u = (np.arange(n) + 0.5) / n
    return np.log1p(u * np.expm1(RAMP_KAPPA)) / RAMP_KAPPA


def test_estimator_recovers_known_exponents_1d():
    equiprobable = _quantile_prototypes(40)[:, None]
    assert fit_exponent(equiprobable)[0] == pytest.approx(1.0, abs=0.02)
    uniform = np.linspace(0.01, 0.99, 40)[:, None]
    assert fit_exponent(uniform)[0] == pytest.approx(0.0, abs=0.02)


def test_estimator_recovers_known_exponents_2d():
    q = _quantile_prototypes(10)
    equiprobable = np.array([(x, y) for x in q for y in q])
    slope, n_fit = fit_exponent(equiprobable)
    assert slope == pytest.approx(1.0, abs=0.05) and n_fit == 64
    g = np.linspace(0.05, 0.95, 10)
    grid = np.array([(x, y) for x in g for y in g])
    assert fit_exponent(grid)[0] == pytest.approx(0.0, abs=0.05)


def test_ramp_sampler_matches_density():
    x = sample_ramp(np.random.default_rng(0), 200_000, 1)[:, 0]
    # The CDF of the ramp is (e^{κx} − 1)/(e^κ − 1); compare at a few points.
    for point in (0.25, 0.5, 0.75):
        expected = np.expm1(RAMP_KAPPA * point) / np.expm1(RAMP_KAPPA)
        tol = 4 * math.sqrt(expected * (1 - expected) / x.size)
        assert abs((x < point).mean() - expected) < tol


def test_table_columns_and_theory():
    table = magnification_table([{"dim": 1, "m": 0.0}, {"dim": 1, "m": 1.0, "n_units": 10}],
                                random_state=(0, 1), steps=20_000)
    for column in ("dim", "control", "m", "alpha_theory", "alpha_measured", "alpha_std", "entropy",
                   "entropy_max", "replicates", "seeds"):
        assert column in table.columns
    assert table["alpha_theory"].tolist() == pytest.approx([1 / 3, 2 / 3])
    assert table["entropy_max"].tolist() == pytest.approx([math.log(30), math.log(10)])
    assert table["replicates"].tolist() == [2, 2]
    assert alpha_theory(2, 1.0) == 1.0
