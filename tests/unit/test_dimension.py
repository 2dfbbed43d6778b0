"""The Grassberger–Procaccia estimator on sets of known dimension, and its contract.

Tolerances come from running each set-up below over 20 other seeds (mean, sd, range quoted);
each is about the observed mean error plus three standard deviations, rounded up, so a seed
change will not break it, yet a wrong exponent, a mis-placed scaling region or a broken Theiler
window fails:

* Closed manifolds (circle, 2-sphere in 8-D) have no boundary, so C(r) ∝ r^d holds up to large
  r: ±0.05 (observed 1.000 ± 0.003 and 2.002 ± 0.007).
* Uniform cubes are biased low by their faces (see the module docstring), more so as d grows
  because the usable radii grow and more points sit near a face; the mean bias is roughly
  0.02·d².  Accepted interval [d − LOWER_BIAS[d], d + 0.05]: the bias never pushes the estimate
  up, so the upper side stays tight.  Observed with 3 000 points (mean ± sd):
  0.996 ± 0.003, 1.951 ± 0.007, 2.860 ± 0.019, 3.706 ± 0.046, 4.514 ± 0.058.
* Hénon map (D₂ ≈ 1.21, Grassberger & Procaccia 1983), 3 000 points: ±0.07 (observed
  1.202 ± 0.016, range 1.17–1.23; the lacunar structure makes the local slopes oscillate).
* Lorenz attractor (D₂ ≈ 2.05), 2 500 points at dt = 0.05, Theiler window 10: ±0.12 (observed
  2.072 ± 0.035, range 2.01–2.13: 125 time units of orbit cover the attractor unevenly).
"""

from __future__ import annotations

import json
import re
import warnings

import numpy as np
import pytest
from matplotlib.figure import Figure
from ng_reference import robot_like_data
from scipy.spatial.distance import pdist, squareform

from mcng.learning import dimension as dimension_module
from mcng.learning.dimension import (
    CorrelationDimension,
    UnreliableDimensionWarning,
    correlation_dimension,
)
from mcng.learning.known_sets import circle, cube, henon, lorenz, sphere
from mcng.report.figures.dimension import figure_correlation_sum

N_POINTS = 3000
LOWER_BIAS = {1: 0.05, 2: 0.10, 3: 0.22, 4: 0.45, 5: 0.70}
UPPER_TOLERANCE = 0.05
HENON_D2, HENON_TOLERANCE = 1.21, 0.07
LORENZ_D2, LORENZ_TOLERANCE = 2.05, 0.12


# --- known dimensions ------------------------------------------------------------------------

@pytest.mark.parametrize("d", [1, 2, 3, 4, 5])
def test_uniform_cube_within_boundary_bias(d: int) -> None:
    points = cube(N_POINTS, np.random.default_rng(d), d)
    estimate = correlation_dimension(points).dimension
    assert d - LOWER_BIAS[d] <= estimate <= d + UPPER_TOLERANCE


def test_cube_estimates_increase_with_dimension() -> None:
    estimates = [correlation_dimension(cube(N_POINTS, np.random.default_rng(10 + d), d))
                 .dimension for d in range(1, 6)]
    assert np.all(np.diff(estimates) > 0.5)


@pytest.mark.parametrize(("make", "true_dimension"), [(circle, 1.0), (sphere, 2.0)])
def test_manifold_embedded_in_8d(make, true_dimension: float) -> None:
    points = make(N_POINTS, np.random.default_rng(7))
    assert points.shape == (N_POINTS, 8)
    estimate = correlation_dimension(points).dimension
    assert estimate == pytest.approx(true_dimension, abs=0.05)


def test_henon_map() -> None:
    estimate = correlation_dimension(henon(N_POINTS, np.random.default_rng(3))).dimension
    assert estimate == pytest.approx(HENON_D2, abs=HENON_TOLERANCE)


def test_lorenz_attractor_with_theiler_window() -> None:
    points = lorenz(2500, np.random.default_rng(4))
    estimate = correlation_dimension(points, theiler_window=10).dimension
    assert estimate == pytest.approx(LORENZ_D2, abs=LORENZ_TOLERANCE)


def test_theiler_window_removes_flow_bias_on_oversampled_lorenz() -> None:
    # At dt = 0.001 successive states are much closer than recurrences; counting them pulls
    # the slope toward the 1 of a single trajectory.  Only 20 time units of orbit: the
    # estimate itself varies a lot with the start (1.8–2.5), the gap from the window does not
    # (0.12–0.41 over 12 starts).
    points = lorenz(20_000, np.random.default_rng(5), dt=0.001)
    kwargs = {"max_points": 2500, "random_state": 0}
    without = correlation_dimension(points, theiler_window=0, **kwargs).dimension
    with_window = correlation_dimension(points, theiler_window=100, **kwargs).dimension
    assert with_window - without > 0.08


# --- the correlation sum itself ---------------------------------------------------------------

def test_scaling_region_skips_the_knee_of_a_noisy_circle() -> None:
    """A circle with 1 % Gaussian noise in 3-D: log C rises with slope ~3 below the noise
    scale and 1 above it.  The flat-region search finds the circle; a fit over every
    admissible radius would mix the two (1.38 here)."""
    rng = np.random.default_rng(0)
    t = rng.uniform(0.0, 2.0 * np.pi, 3000)
    points = np.column_stack([np.cos(t), np.sin(t), np.zeros_like(t)])
    points += rng.normal(0.0, 0.01, points.shape)
    result = correlation_dimension(points, max_points=3000, random_state=0)
    assert result.dimension == pytest.approx(1.0, abs=0.06)
    assert result.fit_range[0] > 0.05  # five noise widths: above the knee
    admissible = result.local_slopes[(result.correlation_sums >= 3000 / result.n_pairs)
                                     & (result.correlation_sums <= 0.1)]
    assert admissible.max() > 1.5  # the set does have a knee inside the admissible radii


def test_the_scaling_region_stays_below_saturation_on_robot_like_data() -> None:
    """Guards the saturation limit of the scaling region (C ≤ 0.1).  Robot-like views are a
    tight 8-D noise cloud (most frames) plus obstacle views spread far from it: above the
    cloud's size C(r) saturates and then creeps up through the sparse obstacle views with a
    slope below 1 over a long range of radii.  A fit allowed up there finds that range
    (0.8 here without the limit, 5.9 with it at C ≤ 0.3); below saturation it measures the
    cloud (6.36–6.67 over six seeds: 8 dimensions, of which 3 000 points resolve about 7).
    Every controlled net's m = 2/d_GP comes from this number."""
    points = robot_like_data(5000, seed=0)
    result = correlation_dimension(points, max_points=3000, random_state=0)
    assert result.correlation_sums[result.fit_mask()].max() <= 0.1
    assert result.dimension > 5.5


def test_correlation_sums_match_brute_force_with_theiler_window() -> None:
    points = np.random.default_rng(0).random((400, 3))
    window = 5
    result = correlation_dimension(points, theiler_window=window)
    steps = np.abs(np.subtract.outer(np.arange(400), np.arange(400)))
    upper = np.triu(steps > window)
    distances = squareform(pdist(points))[upper]
    assert result.n_pairs == distances.size
    expected = [(distances < r).mean() for r in result.radii[:-1]]
    np.testing.assert_allclose(result.correlation_sums[:-1], expected, rtol=0, atol=1e-12)
    assert result.correlation_sums[-1] == 1.0


def test_theiler_window_counts_steps_of_the_original_order_after_subsampling() -> None:
    # Points at integer positions on a line: a pair's distance is its separation in time, so
    # the window must remove exactly the pairs closer than window + 1.
    n, window, kept = 20_000, 30, 2000
    line = np.column_stack([np.arange(n, dtype=float), np.zeros(n)])
    result = correlation_dimension(line, max_points=kept, theiler_window=window, random_state=1)
    assert result.n_points == kept
    assert result.radii[0] > window
    # Windowing by position in the subsample instead would drop ~kept·window = 60 000 pairs;
    # in time order only ~(kept²/2)·(2·window/n) ≈ 6 000 fall inside it.
    all_pairs = kept * (kept - 1) // 2
    assert 0 < all_pairs - result.n_pairs < 12_000


def test_duplicates_count_at_every_radius() -> None:
    rng = np.random.default_rng(2)
    points = np.repeat(rng.random((300, 2)), 2, axis=0)  # each point twice, in succession
    with pytest.warns(UnreliableDimensionWarning, match="duplicate points"):
        with_duplicates = correlation_dimension(points)
    assert with_duplicates.correlation_sums[0] >= 300 / with_duplicates.n_pairs
    # The duplicates are neighbours in time, so a window of 1 removes all of them.
    windowed = correlation_dimension(points, theiler_window=1)
    assert windowed.correlation_sums[0] < 300 / windowed.n_pairs


# --- contract: reproducibility, invariance, result ---------------------------------------------

def test_same_random_state_same_result_and_other_state_other_subsample() -> None:
    points = np.random.default_rng(0).random((4000, 3))
    first = correlation_dimension(points, max_points=1000, random_state=42)
    again = correlation_dimension(points, max_points=1000, random_state=42)
    other = correlation_dimension(points, max_points=1000, random_state=43)
    assert first.to_dict() == again.to_dict()
    assert not np.array_equal(first.correlation_sums, other.correlation_sums)
    assert other.dimension == pytest.approx(first.dimension, abs=0.15)


def test_no_subsampling_ignores_random_state() -> None:
    points = np.random.default_rng(0).random((500, 2))
    results = [correlation_dimension(points, random_state=seed).to_dict() for seed in (1, 2)]
    assert results[0] == results[1]
    assert results[0]["n_points"] == 500


def test_invariant_to_scaling_and_translation() -> None:
    points = sphere(2000, np.random.default_rng(8))
    base = correlation_dimension(points)
    moved = correlation_dimension(1000.0 * points + 5.0)
    assert moved.dimension == pytest.approx(base.dimension, rel=1e-9)
    np.testing.assert_allclose(moved.radii, 1000.0 * base.radii, rtol=1e-9)
    np.testing.assert_array_equal(moved.correlation_sums, base.correlation_sums)


@pytest.mark.parametrize("scale", [1e300, 2.0 ** -1000, 1e-300])
def test_data_of_extreme_magnitude_give_the_dimension_of_the_set(scale: float) -> None:
    """Guards the rescaling of far-out data: at 1e300 the squared distances overflowed and the
    estimator ended in an internal error; at 1e-300 they underflowed to "all identical"."""
    points = sphere(2000, np.random.default_rng(8))
    base = correlation_dimension(points)
    scaled = correlation_dimension(scale * points)
    assert scaled.dimension == pytest.approx(base.dimension, rel=1e-9)
    np.testing.assert_allclose(scaled.radii, scale * base.radii, rtol=1e-9)
    np.testing.assert_array_equal(scaled.correlation_sums, base.correlation_sums)


def test_result_fields_are_consistent_and_json_ready() -> None:
    result = correlation_dimension(circle(1000, np.random.default_rng(9)), n_radii=25)
    assert isinstance(result, CorrelationDimension)
    assert result.radii.shape == result.correlation_sums.shape == result.local_slopes.shape
    assert result.radii.size == 25
    assert np.all(np.diff(result.radii) > 0)
    assert np.all(np.diff(result.correlation_sums) >= 0)
    low, high = result.fit_range
    assert result.radii[0] <= low < high <= result.radii[-1]
    inside = result.fit_mask()
    assert inside.sum() >= 4
    # Inside the chosen region the local slopes agree with the fit.
    assert np.all(np.abs(result.local_slopes[inside] - result.dimension) < 0.2)
    payload = json.loads(json.dumps(result.to_dict()))
    assert payload["dimension"] == result.dimension
    assert payload["fit_range"] == [low, high]
    assert len(payload["radii"]) == 25


def test_figure_shows_fit_and_slopes() -> None:
    result = correlation_dimension(sphere(1000, np.random.default_rng(10)))
    figure = figure_correlation_sum(result, title="sphere")
    assert isinstance(figure, Figure)
    upper, lower = figure.axes
    assert upper.get_title() == "sphere"
    assert any(f"{result.dimension:.3f}" in text.get_text()
               for text in lower.get_legend().get_texts())
    figure.canvas.draw()


# --- validation ------------------------------------------------------------------------------

@pytest.mark.parametrize(
    ("points", "message"),
    [
        (np.full((100, 2), np.nan), "NaN or infinite"),
        (np.concatenate([np.zeros((99, 2)), [[np.inf, 0.0]]]), "NaN or infinite"),
        (np.zeros(100), "2-D"),
        (np.zeros((10, 10, 2)), "2-D"),
        (np.zeros((10, 2)), "at least 50"),
        (np.zeros((100, 0)), "at least one feature"),
        ([["a", "b"]] * 100, "numeric"),
        (np.ones((100, 3)), "identical"),
    ],
)
def test_bad_points_raise(points, message: str) -> None:
    with pytest.raises(ValueError, match=rf"points.*{message}|{message}.*points"):
        correlation_dimension(points)


@pytest.mark.parametrize(
    ("kwargs", "message"),
    [
        ({"max_points": 10}, r"max_points must be at least 50"),
        ({"max_points": 1000.0}, r"max_points must be an integer"),
        ({"max_points": True}, r"max_points must be an integer"),
        ({"n_radii": 3}, r"n_radii must be at least 8"),
        ({"n_radii": "40"}, r"n_radii must be an integer"),
        ({"theiler_window": -1}, r"theiler_window must be at least 0"),
        ({"theiler_window": 1.5}, r"theiler_window must be an integer"),
        ({"theiler_window": 99}, r"theiler_window=99 leaves only 0 pairs"),
    ],
)
def test_bad_parameters_raise(kwargs: dict, message: str) -> None:
    points = np.random.default_rng(0).random((100, 2))
    with pytest.raises(ValueError, match=message):
        correlation_dimension(points, **kwargs)


def test_numpy_integers_are_accepted() -> None:
    points = np.random.default_rng(0).random((200, 2))
    result = correlation_dimension(points, max_points=np.int64(150), n_radii=np.int32(20),
                                   theiler_window=np.int64(0), random_state=0)
    assert result.n_points == 150


# --- the choice of the scaling region ---------------------------------------------------------
# On constructed pair counts and local slopes, so that each rule of the module docstring's step 4
# bites alone; the expected range follows from the rule.  With these counts a radius is
# admissible when FIT_POINTS ≤ count ≤ 0.1 · FIT_PAIRS.

FIT_PAIRS, FIT_POINTS = 10_000, 100
FLAT, ROUGH = 3.0, np.array([1.0, 2.0])   # any two neighbouring ROUGH slopes differ by 100 %


def counts_admitting(n_radii: int, low: int, high: int) -> np.ndarray:
    """Non-decreasing pair counts, the last being all pairs, whose admissible radii are
    exactly low … high (strictly inside both bounds)."""
    max_count = dimension_module._FIT_MAX_C * FIT_PAIRS
    return np.round(np.concatenate([
        np.geomspace(10, FIT_POINTS - 1, low),
        np.geomspace(FIT_POINTS + 1, max_count - 1, high - low + 1),
        np.geomspace(max_count + 1, FIT_PAIRS, n_radii - 1 - high),
    ]))


def rough_slopes_with_flat_run(n_radii: int, first: int, length: int) -> np.ndarray:
    """Local slopes that are flat (FLAT) on first … first + length − 1 and nowhere else: no
    two neighbours elsewhere are within the widest flatness tolerance of each other."""
    slopes = np.resize(ROUGH, n_radii)
    slopes[first:first + length] = FLAT
    return slopes


def scaling_region(counts: np.ndarray, slopes: np.ndarray) -> tuple[int, int]:
    return dimension_module._scaling_region(counts, FIT_PAIRS, FIT_POINTS, slopes)


@pytest.mark.parametrize("length", [8, 7])
def test_the_flat_run_covers_at_least_an_eighth_of_the_radii(length: int) -> None:
    """Guards the minimum length of the scaling region, n_radii // 8 radii (8 of 64): a
    flat run that long is the region; one radius shorter is no scaling region, and the whole
    admissible range is fitted instead."""
    n_radii, low, high, first = 64, 3, 60, 20
    counts = counts_admitting(n_radii, low, high)
    slopes = rough_slopes_with_flat_run(n_radii, first, length)
    expected = (first, first + length - 1) if length >= n_radii // 8 else (low, high)
    assert scaling_region(counts, slopes) == expected


@pytest.mark.parametrize("low", [0, 6])
def test_an_admissible_range_shorter_than_the_minimum_run_is_taken_whole(low: int) -> None:
    """Guards the cap of the minimum run length at the admissible range's length: four
    admissible radii of 40 (fewer than the minimum of five) form the region whole, even
    though their slopes are not flat; a shorter flat run inside them is not preferred.
    From the first radius (low = 0, as the relaxed bounds always start) or later."""
    n_radii, high = 40, low + 3
    counts = counts_admitting(n_radii, low, high)
    slopes = rough_slopes_with_flat_run(n_radii, low, 3)    # the fourth radius is off
    assert scaling_region(counts, slopes) == (low, high)


def test_the_last_admissible_radius_can_end_the_scaling_region() -> None:
    """Guards the inclusive end of the search: slopes flat from radius 20 on, beyond the
    admissible range (5 … 30) too, give the region 20 … 30, neither stopping short of the last
    admissible radius nor running past it."""
    n_radii, low, high, first = 40, 5, 30, 20
    counts = counts_admitting(n_radii, low, high)
    slopes = rough_slopes_with_flat_run(n_radii, first, n_radii - first)
    assert scaling_region(counts, slopes) == (first, high)


def test_radii_at_either_bound_of_the_pair_counts_are_admissible() -> None:
    """Guards the inclusive bounds n_points ≤ count ≤ 0.1 · n_pairs: the radius with exactly
    n_points pairs is the first admissible one, that with exactly 0.1 · n_pairs the last."""
    max_count = dimension_module._FIT_MAX_C * FIT_PAIRS
    counts = np.array([10, 50, FIT_POINTS, 200, 400, max_count, 2000, 4000, 8000, FIT_PAIRS],
                      dtype=float)
    first, last = np.flatnonzero(counts == FIT_POINTS)[0], np.flatnonzero(counts == max_count)[0]
    assert dimension_module._admissible_range(counts, FIT_PAIRS, FIT_POINTS) == (first, last)


def test_without_four_admissible_radii_the_range_is_all_but_the_last() -> None:
    """Guards the last resort of the admissible range: when neither the strict nor the relaxed
    bounds (C ≤ 0.5, at least 10 pairs) hold at four radii, the range runs from the first radius
    to the last but one (the last has C = 1, where the slope means nothing)."""
    counts = np.r_[10.0, 20.0, 4000.0, np.geomspace(6000, FIT_PAIRS, 37)]
    assert dimension_module._admissible_range(counts, FIT_PAIRS, FIT_POINTS) == (0, len(counts) - 2)


# --- data that cannot support an estimate ---------------------------------------------------

def lattice(side: int) -> np.ndarray:
    return np.stack(np.meshgrid(np.arange(side), np.arange(side)), -1).reshape(-1, 2) * 1.0


@pytest.mark.parametrize(("points", "wrong"), [
    (np.linspace(0.0, 1.0, 50)[:, None], 0.0),   # 50 points on a line: about 0, not 1
    (lattice(10), 1.34),                          # a 10 x 10 lattice: 1.34, not 2
    (np.round(np.random.default_rng(3).random((3000, 2)), 1), 1.12),   # rounded values
])
def test_quantised_data_warn_that_the_dimension_is_the_staircases(points, wrong) -> None:
    """Guards the staircase warning: on quantised data C(r) does not grow between radii of the
    scaling region, and the estimate (quoted) was returned without a word."""
    with warnings.catch_warnings(record=True) as caught:
        warnings.simplefilter("always")
        result = correlation_dimension(points)
    # Rounded values also repeat points: the duplicates warning may come beside this one.
    staircase = re.compile(r"points: the correlation sum does not grow between \d+ of the \d+ "
                           r"steps of the scaling region")
    assert any(issubclass(w.category, UnreliableDimensionWarning)
               and staircase.search(str(w.message)) for w in caught), caught
    assert result.dimension == pytest.approx(wrong, abs=0.01)


def test_many_duplicate_points_warn_of_the_low_bias() -> None:
    """Guards the duplicates warning: a third of the points repeated add pairs at distance 0
    to C at every radius and flatten the slope (1.89 for the square)."""
    points = np.random.default_rng(0).random((2000, 2))
    with pytest.warns(UnreliableDimensionWarning, match=r"duplicate points make up \d+% of the "
                      r"pairs at the scaling region's smallest radius \(1000 duplicate pairs\)"):
        correlation_dimension(np.r_[points, points[:1000]])


@pytest.mark.parametrize("points", [
    np.random.default_rng(1).random((50, 2)),
    np.random.default_rng(2).normal(size=(100, 5)),
    cube(N_POINTS, np.random.default_rng(3), 3),
    np.round(np.random.default_rng(4).random((3000, 3)), 2),   # rounded, but finely enough
    np.r_[(square := np.random.default_rng(5).random((2000, 2))), square[:20]],   # 20 repeated
])
def test_data_that_support_the_estimate_do_not_warn(points) -> None:
    """Guards the warnings against false alarms: continuous data, even few points, finely
    rounded values and a few duplicates estimate without one, nor with any stray numerical
    warning (NumPy's divide-by-zero, say), which would bury the ones that matter."""
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        correlation_dimension(points)
