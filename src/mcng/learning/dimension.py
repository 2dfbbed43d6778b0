"""The Grassberger–Procaccia correlation dimension of a point set.

Method
------
For ``n`` points the correlation sum is the fraction of distinct pairs closer than ``r``,

    C(r) = #{(i, j) : i < j, |i - j| > w, ‖x_i − x_j‖ < r} / #{(i, j) : i < j, |i - j| > w},

and for points on a set of dimension ``D`` it scales as ``C(r) ∝ r^D`` for radii small against
the set and large against the spacing of the points [Grassberger & Procaccia, Physica 9D,
1983].  The estimate is the slope of ``log C`` against ``log r`` in that *scaling region*.

1. At most ``max_points`` points are drawn at random, without replacement, and kept in their
   original order together with their original (time) indices.  The Theiler window ``w``
   excludes pairs closer than ``w + 1`` steps *in the original ordering*, so it works on the
   subsample as on the full series: successive states of a flow are near each other because
   they are successive, not because the attractor is dense there, and counting them pulls the
   slope toward 1 at small radii.
2. Pair distances are computed block-wise (``scipy.spatial.distance.cdist`` on row blocks, the
   same distances as ``pdist``) and binned at once into a fine logarithmic histogram, so only
   one block of rows is held at a time and the cost is one pass over the ``n(n-1)/2`` pairs.
   Duplicate points (distance 0) count at every radius, as in the definition; many of them
   flatten C at small r, which the flatness search below then avoids.
   The ``n_radii`` radii are fine-histogram edges spaced evenly in ``log r`` from the radius
   where the first few (``_GRID_MIN_PAIRS``) pairs are counted to the largest distance; ``C``
   is exact at each of them.
3. Local slopes ``d log C / d log r`` (central differences) are computed at every radius.
4. The scaling region is searched only among radii with enough pairs for a stable slope
   (at least ``n_points`` pairs, i.e. on average two neighbours per point) and below
   saturation (``C ≤ _FIT_MAX_C``).  Among all runs of consecutive radii there, at least
   ``max(_MIN_FIT_RADII, n_radii // 8)`` long, whose local slopes stay within ``±_SLOPE_TOL``
   (relative) of the run's median, the longest is taken, ties going to the smallest spread of
   slopes.  If no run is that flat the tolerance is widened step by step; in the end the whole
   admissible range is used.
5. The dimension is the least-squares slope of ``log C`` against ``log r`` over that run.

Data far from unit magnitude (beyond 1e±100) are divided by a power of two first, so that the
squared distances neither overflow nor underflow; the radii are reported in the data's unit.
Where the data cannot support the estimate an :class:`UnreliableDimensionWarning` says why:
the correlation sum does not grow between radii of the scaling region (quantised data: 50
points on a line give about 0, a 10 x 10 lattice 1.34), or duplicate points bias its slope low
by more than the flatness tolerance.

Bias
----
The estimate is biased *low* for sets with boundaries.  Near a face of a uniform cube a ball
of radius ``r`` is partly empty, so ``C(r)`` grows more slowly than ``r^d`` and the local slope
falls as ``d − O(d·r)``.  With a finite sample the usable radii are bounded below by pair
statistics (here a few thousand pairs) and the fraction of points near a face grows with ``d``,
so the bias grows with the dimension, roughly as 0.02·d²: with 3 000 points in a unit cube we
measure 1.00, 1.95, 2.86, 3.71 and 4.51 for d = 1 … 5 (means over 20 seeds; see
``tests/unit/test_dimension.py`` and ``benchmarks/bench_dimension.py``).  Closed manifolds
(a circle, a sphere) have no such bias.  Sampling many points is the only cure; the estimator
does not correct for it.  Sets of high
dimension are underestimated in any case, because ``n`` points cannot resolve more than about
``2 log10 n`` dimensions [Eckmann & Ruelle, Physica 56D, 1992].
"""

from __future__ import annotations

import numbers
import warnings
from collections.abc import Sequence
from dataclasses import dataclass
from typing import Any

import numpy as np
from scipy.spatial.distance import cdist

# Fewer points than this give too few pairs for any scaling region.
MIN_POINTS = 50
# Below this many radii a flat run of local slopes cannot be told from noise.
MIN_N_RADII = 8
# The grid starts where this many pairs are counted (excluding the zero/underflow bin).
_GRID_MIN_PAIRS = 10
# The fine histogram: 1000 bins a decade is 0.23 % in r, far below any slope's resolution;
# ten decades below the bounding-box diagonal reach far beyond the data's precision.
_FINE_BINS_PER_DECADE = 1000
_FINE_DECADES = 10
# Above this C the pairs start to feel the set's extent (saturation).
_FIT_MAX_C = 0.1
# With too few points for that, the bound is relaxed to this.
_RELAXED_MAX_C = 0.5
# The shortest scaling region, in radii (the actual minimum is also n_radii / 8).
_MIN_FIT_RADII = 4
# Relative flatness of local slopes accepted in a scaling region, and how it is widened.
_SLOPE_TOL = 0.05
_SLOPE_TOL_GROWTH = 1.5
_SLOPE_TOL_STEPS = 4
# Rows of the distance matrix computed at once: 512 × 5 000 doubles is 20 MB.
_BLOCK_ROWS = 512
# Squared distances overflow beyond about 1e154 and underflow below 1e-154: data whose largest
# magnitude lies outside this range are brought near 1 by a power of two first (exact; the
# dimension does not depend on the unit), and the radii are reported in the data's unit.
_SAFE_MAGNITUDE = 1e100


class UnreliableDimensionWarning(UserWarning):
    """The data cannot support the estimate: the correlation sum is a staircase over the
    scaling region (quantised data: too few distinct distances there), or duplicate points
    make up so many of its pairs that the slope is biased low beyond the flatness tolerance."""


@dataclass(frozen=True)
class CorrelationDimension:
    """The result of :func:`correlation_dimension`.

    Attributes:
        dimension: the estimate, the least-squares slope of log C vs log r over ``fit_range``.
        radii: the radii r, increasing, evenly spaced in log r.
        correlation_sums: C(r), the fraction of counted pairs closer than r.
        local_slopes: d log C / d log r at each radius (central differences).
        fit_range: (r_low, r_high), the first and last radius of the scaling region.
        fit_intercept: the fitted line's intercept, log C ≈ dimension · log r + fit_intercept
            (natural logarithms).
        n_points: the number of points used (after subsampling).
        n_pairs: the number of pairs counted (after the Theiler window).
        theiler_window: pairs with |i − j| ≤ theiler_window in the original order were excluded.
    """

    dimension: float
    radii: np.ndarray
    correlation_sums: np.ndarray
    local_slopes: np.ndarray
    fit_range: tuple[float, float]
    fit_intercept: float
    n_points: int
    n_pairs: int
    theiler_window: int

    def fit_mask(self) -> np.ndarray:
        """Boolean mask of the radii inside the scaling region."""
        low, high = self.fit_range
        return (self.radii >= low) & (self.radii <= high)

    def to_dict(self) -> dict[str, Any]:
        """The result as plain floats, ints and lists, ready for JSON."""
        return {
            "dimension": float(self.dimension),
            "radii": [float(r) for r in self.radii],
            "correlation_sums": [float(c) for c in self.correlation_sums],
            "local_slopes": [float(s) for s in self.local_slopes],
            "fit_range": [float(self.fit_range[0]), float(self.fit_range[1])],
            "fit_intercept": float(self.fit_intercept),
            "n_points": int(self.n_points),
            "n_pairs": int(self.n_pairs),
            "theiler_window": int(self.theiler_window),
        }

    @classmethod
    def from_dict(cls, values: dict[str, Any]) -> CorrelationDimension:
        """The result back from :meth:`to_dict`'s plain values (e.g. a stage's JSON file)."""
        return cls(
            dimension=float(values["dimension"]),
            radii=np.asarray(values["radii"], dtype=float),
            correlation_sums=np.asarray(values["correlation_sums"], dtype=float),
            local_slopes=np.asarray(values["local_slopes"], dtype=float),
            fit_range=(float(values["fit_range"][0]), float(values["fit_range"][1])),
            fit_intercept=float(values["fit_intercept"]),
            n_points=int(values["n_points"]),
            n_pairs=int(values["n_pairs"]),
            theiler_window=int(values["theiler_window"]),
        )


def correlation_dimension(
    points: np.ndarray | Sequence[Sequence[float]],
    max_points: int = 5000,
    n_radii: int = 40,
    theiler_window: int = 0,
    random_state: int | np.random.Generator | None = None,
) -> CorrelationDimension:
    """Estimate the Grassberger–Procaccia correlation dimension of ``points``.

    Args:
        points: array (n_points, n_features), rows in time order if ``theiler_window > 0``.
        max_points: at most this many rows, drawn at random, are used (cost grows as its
            square: about 0.2 s for 5 000 points here).
        n_radii: number of radii at which C(r) is evaluated.
        theiler_window: pairs with |i − j| ≤ theiler_window in the original row order are not
            counted; 0 counts all distinct pairs.
        random_state: seed or generator for the subsample; irrelevant if no subsampling.

    Returns:
        A :class:`CorrelationDimension`.

    Raises:
        ValueError: for points that are not a finite 2-D array of at least ``MIN_POINTS`` rows,
            for bad ``max_points``, ``n_radii`` or ``theiler_window``, and when the Theiler
            window leaves too few pairs or the distances span no range of radii.
    """
    data = _check_points(points)
    max_points = _check_int("max_points", max_points, MIN_POINTS)
    n_radii = _check_int("n_radii", n_radii, MIN_N_RADII)
    theiler_window = _check_int("theiler_window", theiler_window, 0)

    indices = _subsample_indices(len(data), max_points, random_state)
    scale = _unit_scale(data)
    sample = data[indices] if scale == 1.0 else data[indices] / scale
    fine_counts, log_low, log_step = _fine_pair_histogram(sample, indices, theiler_window)
    n_pairs = int(fine_counts[-1])
    if n_pairs < _GRID_MIN_PAIRS * 10:
        raise ValueError(
            f"theiler_window={theiler_window} leaves only {n_pairs} pairs of "
            f"{len(sample)} points; use a smaller window or more points"
        )
    edges = _grid_edges(fine_counts, n_radii)
    radii = np.exp(log_low + edges * log_step)
    if scale != 1.0:
        radii = radii * scale
    counts = fine_counts[edges].astype(float)
    log_r, log_c = np.log(radii), np.log(counts / n_pairs)
    slopes = np.gradient(log_c, log_r)
    first, last = _scaling_region(counts, n_pairs, len(sample), slopes)
    _warn_if_unsupported(counts, int(fine_counts[0]), first, last)
    dimension, intercept = np.polyfit(log_r[first:last + 1], log_c[first:last + 1], 1)
    return CorrelationDimension(
        dimension=float(dimension),
        radii=radii,
        correlation_sums=counts / n_pairs,
        local_slopes=slopes,
        fit_range=(float(radii[first]), float(radii[last])),
        fit_intercept=float(intercept),
        n_points=len(sample),
        n_pairs=n_pairs,
        theiler_window=theiler_window,
    )


def _check_points(points: Any) -> np.ndarray:
    try:
        data = np.asarray(points, dtype=float)
    except (TypeError, ValueError) as error:
        raise ValueError(f"points must be a numeric array: {error}") from error
    if data.ndim != 2:
        raise ValueError(f"points must be a 2-D array (n_points, n_features); got shape "
                         f"{data.shape}")
    if data.shape[1] < 1:
        raise ValueError("points must have at least one feature (column)")
    if data.shape[0] < MIN_POINTS:
        raise ValueError(f"points has {data.shape[0]} rows; at least {MIN_POINTS} are needed "
                         f"for a scaling region")
    if not np.isfinite(data).all():
        raise ValueError("points contains NaN or infinite values")
    return data


def _unit_scale(data: np.ndarray) -> float:
    """1, or the power of two that brings data of extreme magnitude near 1."""
    magnitude = float(np.max(np.abs(data)))
    if magnitude == 0.0 or 1.0 / _SAFE_MAGNITUDE <= magnitude <= _SAFE_MAGNITUDE:
        return 1.0
    return float(np.ldexp(1.0, int(np.frexp(magnitude)[1])))


def _warn_if_unsupported(counts: np.ndarray, duplicates: int, first: int, last: int) -> None:
    """Warn (:class:`UnreliableDimensionWarning`) where the scaling region cannot carry a slope.

    ``duplicates`` counts the pairs below the fine grid (distance 0, or below 1e-10 of the
    diagonal).  They add to C at every radius, so the local slope at r is the set's times
    1 − duplicates / C(r): above ``_SLOPE_TOL`` at the region's first radius, the bias there
    exceeds the flatness the region is chosen by.  And where C does not grow between two radii
    of the region the data have no distance between them: the slope is that of a staircase
    (points on a grid, rounded values), not of the set.
    """
    window = counts[first:last + 1]
    flat = int(np.sum(np.diff(window) == 0))
    if flat:
        warnings.warn(
            f"points: the correlation sum does not grow between {flat} of the "
            f"{len(window) - 1} steps of the scaling region (too few distinct distances: "
            "quantised data, e.g. points on a grid or rounded values); the dimension is that "
            "of the quantisation's staircase, not of the set", UnreliableDimensionWarning,
            stacklevel=3)
    share = duplicates / window[0]
    if share > _SLOPE_TOL:
        warnings.warn(
            f"points: duplicate points make up {share:.0%} of the pairs at the scaling "
            f"region's smallest radius ({duplicates} duplicate pairs); the dimension is "
            "biased low by up to that share", UnreliableDimensionWarning, stacklevel=3)


def _check_int(name: str, value: Any, minimum: int) -> int:
    # bool is an Integral, but True as a window size is surely a mistake.
    if isinstance(value, bool) or not isinstance(value, numbers.Integral):
        raise ValueError(f"{name} must be an integer; got {value!r}")
    if value < minimum:
        raise ValueError(f"{name} must be at least {minimum}; got {value}")
    return int(value)


def _subsample_indices(
    n: int, max_points: int, random_state: int | np.random.Generator | None
) -> np.ndarray:
    """Sorted original indices of the rows used, so that time order survives subsampling."""
    if n <= max_points:
        return np.arange(n)
    rng = np.random.default_rng(random_state)
    return np.sort(rng.choice(n, size=max_points, replace=False))


def _fine_pair_histogram(
    sample: np.ndarray, indices: np.ndarray, theiler_window: int
) -> tuple[np.ndarray, float, float]:
    """Cumulative pair counts at fine log-spaced edges.

    Returns ``(cum, log_low, log_step)`` with ``cum[k]`` the number of counted pairs closer than
    ``exp(log_low + k * log_step)``; ``cum[-1]`` is the number of all counted pairs.
    """
    # No distance exceeds the bounding-box diagonal, so the histogram's top is known up front
    # and the pairs can be binned block by block without storing them.
    diagonal = float(np.linalg.norm(np.ptp(sample, axis=0)))
    if diagonal == 0.0:
        raise ValueError("points are all identical; their dimension is undefined")
    n_bins = _FINE_BINS_PER_DECADE * _FINE_DECADES
    log_high = np.log(diagonal) * (1 + 1e-12) + 1e-12
    log_step = _FINE_DECADES * np.log(10.0) / n_bins
    log_low = log_high - n_bins * log_step
    # Since indices are sorted, the partners of row i outside the window form a suffix.
    first_partner = np.searchsorted(indices, indices + theiler_window, side="right")
    first_partner = np.maximum(first_partner, np.arange(len(indices)) + 1)
    hist = np.zeros(n_bins + 1, dtype=np.int64)
    for start in range(0, len(sample) - 1, _BLOCK_ROWS):
        stop = min(start + _BLOCK_ROWS, len(sample) - 1)
        hist += _bin_block(sample, start, stop, first_partner, log_low, log_step, n_bins)
    return np.cumsum(hist), float(log_low), float(log_step)


def _bin_block(
    sample: np.ndarray, start: int, stop: int, first_partner: np.ndarray,
    log_low: float, log_step: float, n_bins: int,
) -> np.ndarray:
    """Histogram of the counted pairs (i, j > i) for rows start ≤ i < stop.

    Bin 0 holds distances below the grid (including duplicates at distance 0); bin k ≥ 1
    holds [edge_{k−1}, edge_k).
    """
    columns_from = start + 1
    distances = cdist(sample[start:stop], sample[columns_from:], metric="sqeuclidean")
    keep = np.arange(columns_from, len(sample)) >= first_partner[start:stop, None]
    position = distances[keep]
    # In place, since this runs over every pair: position = (log d - log_low) / log_step + 1,
    # with log d = ½ log d² (one sqrt pass fewer). Truncating after clipping at 0 is the
    # floor for in-range values and sends everything below the grid (d = 0 too) to bin 0.
    with np.errstate(divide="ignore"):
        np.log(position, out=position)
    position *= 0.5 / log_step
    position += 1.0 - log_low / log_step
    np.clip(position, 0.0, n_bins, out=position)
    return np.bincount(position.astype(np.intp), minlength=n_bins + 1)


def _grid_edges(cum: np.ndarray, n_radii: int) -> np.ndarray:
    """Fine-histogram edge indices of the radii: evenly spaced in log r over the data."""
    underflow = cum[0]
    low = int(np.searchsorted(cum, underflow + _GRID_MIN_PAIRS, side="left"))
    high = int(np.searchsorted(cum, cum[-1], side="left"))
    edges = np.unique(np.round(np.linspace(low, high, n_radii)).astype(np.intp))
    if edges.size < MIN_N_RADII:
        raise ValueError("points: the pair distances span too narrow a range of radii to "
                         "estimate a dimension")
    return edges


def _scaling_region(
    counts: np.ndarray, n_pairs: int, n_points: int, slopes: np.ndarray
) -> tuple[int, int]:
    """First and last radius index (inclusive) of the scaling region."""
    low, high = _admissible_range(counts, n_pairs, n_points)
    min_length = min(max(_MIN_FIT_RADII, len(slopes) // 8), high - low + 1)
    tolerance = _SLOPE_TOL
    for _ in range(_SLOPE_TOL_STEPS):
        run = _longest_flat_run(slopes[low:high + 1], min_length, tolerance)
        if run is not None:
            return low + run[0], low + run[1]
        tolerance *= _SLOPE_TOL_GROWTH
    return low, high


def _admissible_range(counts: np.ndarray, n_pairs: int, n_points: int) -> tuple[int, int]:
    """Radii (first, last) with enough pairs and below saturation.

    C is non-decreasing, so the admissible radii are contiguous.  Small sets may have no
    radius meeting both bounds; the bounds are then relaxed, and in the end only the last
    radius (C = 1, where the slope is meaningless) is dropped.
    """
    for min_count, max_c in ((n_points, _FIT_MAX_C), (_GRID_MIN_PAIRS, _RELAXED_MAX_C)):
        inside = np.flatnonzero((counts >= min_count) & (counts <= max_c * n_pairs))
        if inside.size >= _MIN_FIT_RADII:
            return int(inside[0]), int(inside[-1])
    return 0, len(counts) - 2


def _longest_flat_run(
    slopes: np.ndarray, min_length: int, tolerance: float
) -> tuple[int, int] | None:
    """The longest run (first, last) with all slopes within ±tolerance of its median.

    Ties go to the run whose slopes spread least; ``None`` if no run of ``min_length`` is flat.
    """
    best: tuple[int, float, int, int] | None = None
    n = len(slopes)
    for first in range(n - min_length + 1):
        for last in range(first + min_length - 1, n):
            window = slopes[first:last + 1]
            median = float(np.median(window))
            if median <= 0 or np.max(np.abs(window - median)) > tolerance * median:
                continue
            candidate = (last - first + 1, -float(np.std(window)), first, last)
            if best is None or candidate[:2] > best[:2]:
                best = candidate
    return None if best is None else (best[2], best[3])
