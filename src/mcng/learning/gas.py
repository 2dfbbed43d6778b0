"""Neural Gas (Martinetz et al.) with optional magnification control (Villmann & Heinze, eq. 4.9).

Training is online: at step ``t = 0 … T−1`` one input ``v`` is drawn uniformly at random from
the training set, the prototypes are ranked by their distance to ``v`` (rank ``k_i = 0`` for
the winner ``s``; ranks are the inverse permutation of the argsort, ties broken by the lower
unit index), and every prototype moves (eqs. 3.3, 3.4, 4.4)::

    w_i ← w_i + ε_s(t) · exp(−k_i / λ(t)) · (v − w_i)

with the exponential schedules λ(t) = λ_i (λ_f/λ_i)^(t/(T−1)) and ε(t) = ε_i (ε_f/ε_i)^(t/(T−1)).
Without control (``m = 0``) ``ε_s(t) = ε(t)``.

Magnification control
---------------------
The local rate should follow ⟨ε_s⟩ ∝ P(w_s)^m (eq. 4.5), which moves the magnification
exponent from α = d/(d+2) to α' = α(m+1) (eq. 4.7).  The paper estimates P(w_s) from what the
net already knows, P(w_s) ∝ p_s ρ_s (eq. 4.8): the winner probability p_s by 1/Δt_s (Δt_s =
steps since s last won) and the receptive-field density ρ_s by 1/‖v − w_s‖^d_eff (eq. 4.9).

Two rules are implemented (``control=``); ``"none"`` is the plain NG, and ``"utility"`` is no
magnification control but the utility-weighted NG below.

``"literal"`` is eq. 4.9 as the paper writes it, with one sample of each factor: the
instantaneous Δt_s (steps since s last won; a unit's first win counts from step −N, the
expected interval of N equiprobable units) and the current ‖v − w_s‖^d_eff::

    ε_s(t) = min(ε₀(t) · (1/Δt_s · 1/‖v − w_s‖^d_eff)^m, ε_max)

The bracket's scale depends on N, d_eff and the units of the data, so ε₀(t) is tied to the
schedule by a stated rule: ε₀(t) = eps0 · ε(t) / B₀^m, where B₀ is the median bracket of the
initial code book (prototypes on random data points) over the first inputs, with Δt_s = N
(:func:`literal_reference_bracket`).  With ``eps0 = 1`` the median local rate equals ε(t) at
the start.  With m = 2/d_eff the weight of a sample is 1/‖v − w_s‖² whatever d: it shifts a
unit's fixed point even when only the winner moves, so this rule keeps an effect at small λ.
The single samples are noisy (Δt_s is geometric, 1/‖v−w_s‖^d heavy-tailed), and steps whose
rate hits ε_max are counted (``capped_fraction_``).

``"smoothed"`` is a smoothed, scale-free version of eq. 4.9:

1. per neuron, exponential moving averages over that neuron's own wins (weight
   ``smoothing`` per win) of the two factors *separately*:
   ``Δ̄_s ← Δ̄_s + β (Δt_s − Δ̄_s)`` and ``D̄_s ← D̄_s + β (‖v − w_s‖^d_eff − D̄_s)``.
   The mean interval estimates 1/p_s and the mean d_eff-th power distance is proportional to
   the receptive-field volume, so ``P̂_s = 1 / (Δ̄_s · D̄_s)`` estimates P(w_s) up to a factor
   common to all neurons.  Averaging the ratio instead would estimate E[1/(Δt·‖v−w‖^d)],
   which is dominated by its tail.
2. the estimate is taken relative to its geometric mean over the neurons (the mean of
   ``log P̂_i`` over all neurons that have an estimate, recomputed every step), which removes
   the arbitrary factor: ``r_s = P̂_s / exp(mean_i log P̂_i)``.
3. the local rate is ``ε_s(t) = min(ε(t) · r_s^m, ε_max)``, evaluated in the log domain so that
   no r_s, however extreme, overflows.  The schedule ε(t) plays the role of eq. 4.9's ε_0.

A neuron has no estimate until it has won twice (its first Δt_s would be the time since the
start, not an interval); until then it learns at ε(t) and is left out of the mean.  D̄_s is
floored at 1e-300 so a prototype sitting exactly on repeated inputs gives a large but finite
r_s, which the cap then bounds.  The fraction of steps at which the cap bound is reported
as ``capped_fraction_``; with this estimator it is small, which is the point.  Without the
smoothing and the relative scale (the literal rule), one sample's arbitrary scale lets the cap
absorb steps; ``eps0`` above sets that scale.

Clustering by utility
---------------------
``"utility"`` weights each input by the utility of the action in that situation
(:mod:`mcng.learning.utility` says which): ``fit(X, sample_weight=u)`` gives every row a weight
u ≥ 0, normalised to mean 1, and the step on row v learns at ``ε_s(t) = min(ε(t) · u(v),
ε_max)``.  For small steps the stationary point of Σ u(v) h (v − w) is the one of plain NG on
the density P(v) u(v): the units follow the utility-weighted density with NG's exponent.  A
constant weight normalises to exactly 1, and the rule is then the plain NG bit for bit (the
same multiply by 1.0; the cap bounds only rates above ε_max, which ε(t) ≤ ε_initial never is
while ε_initial ≤ ε_max).

Performance
-----------
The loop is compiled with numba (``fastmath`` off, so the result is the same on every run).
Neighbours whose weight exp(−k/λ) is below 1e-20 are skipped: only the ranks k whose weight
q^k (q = exp(−1/λ), a running product) is at least 1e-20 move, at most ``⌈46 λ⌉ + 1``
units, which late in training means the winner and a few neighbours.  Their updates would
change a prototype by less than 1e-20 of its distance to the input, far below what any
result here can see.

The kernel keeps the prototypes transposed, one lane per unit (padded to a multiple of 8
lanes that sit at +inf), so that the loops over the units vectorise.  No sum is reordered:
every distance, rank, rate and update is the one a scalar loop computes, bit for bit (the
tests compare with the scalar kernel kept in ``tests/unit/gas_baseline.py``).  The
winner is the lowest index of the smallest distance, found branch-free.  When 8 or more
units move, all are ranked by counting (rank_i = #{j: d_j < d_i} + #{j < i: d_j = d_i}, the
ranks of the stable sort: N² comparisons without a branch) and every lane is updated under a
mask; with fewer, a partial insertion sort finds them.  :func:`winners` (the nearest
prototype of many rows: the entropy checkpoints, ``predict``) runs the same lane loops per
row.  ``benchmarks/bench_gas.py`` measures the speed against that baseline.
"""

from __future__ import annotations

import inspect
import itertools
import math
from typing import Any, ClassVar, Literal, NamedTuple, get_args

import numpy as np
from numba import njit

from mcng.common.progress import ProgressLike
from mcng.learning.entropy import winner_entropy
from mcng.learning.param_constraints import Constraint, Interval, OneOf, RandomState, check_params

# Neighbourhood weights below this are skipped (see the module docstring).
_H_CUTOFF = 1e-20
_H_CUTOFF_LOG = -math.log(_H_CUTOFF)
# Floor of the smoothed distance power, so log(D̄_s) stays finite on repeated inputs.
_DIST_FLOOR = 1e-300
# The kernels keep the units in lanes, padded to a multiple of this (8 doubles: one AVX-512
# or two AVX2 registers), so that the loops over units vectorise without a remainder.
_LANES = 8
# With at least this many units moving, rank them all by counting (branch-free, N² compares
# that vectorise); with fewer, the partial insertion sort's few steps are cheaper.
_COUNT_MIN = 8
_INT64_MAX = np.iinfo(np.int64).max
# How many of the first inputs calibrate the literal rule's ε₀ (see literal_reference_bracket).
_CALIBRATION_INPUTS = 5000

Control = Literal["none", "literal", "smoothed", "utility"]
CONTROLS: tuple[str, ...] = get_args(Control)
# The kernel's integer codes of the rules (ControlRule.mode; train_segment's callers read them).
CONTROL_MODES = {"none": 0, "smoothed": 1, "literal": 2, "utility": 3}
# No weights: what the kernel reads for every rule but the utility's.
_NO_WEIGHTS = np.empty(0)


class Schedule(NamedTuple):
    """The schedules λ(t) and ε(t) of a training of ``t_last + 1`` steps (as a float)."""

    t_last: float
    lambda_initial: float
    lambda_final: float
    eps_initial: float
    eps_final: float


class ControlRule(NamedTuple):
    """The magnification control as the kernel reads it.

    ``mode`` is 0 (no control), 1 (smoothed) or 2 (literal); ``log_eps0_scale`` is
    log(ε₀(t) / ε(t)) of the literal rule (0 for the others).
    """

    mode: int
    m: float
    d_eff: float
    eps_max: float
    smoothing: float
    log_eps0_scale: float


class ControlState(NamedTuple):
    """Per-neuron state of the magnification control, carried between kernel segments."""

    last_win: np.ndarray
    wins: np.ndarray
    mean_dt: np.ndarray
    mean_dist: np.ndarray
    log_p: np.ndarray

    @classmethod
    def start(cls, n_units: int) -> ControlState:
        """The state before the first step: no unit has won."""
        return cls(np.full(n_units, -1, dtype=np.int64), np.zeros(n_units, dtype=np.int64),
                   np.zeros(n_units), np.zeros(n_units), np.zeros(n_units))

    def relative_log_density(self) -> np.ndarray:
        """Each unit's log density estimate relative to the mean over the units that have one
        (NaN for the others)."""
        out = np.full(self.log_p.shape, np.nan)
        known = self.wins >= 2
        if known.any():
            out[known] = self.log_p[known] - self.log_p[known].mean()
        return out


@njit(cache=True)
def _train_kernel(
    X: np.ndarray,
    sample_idx: np.ndarray,
    W: np.ndarray,
    t_start: int,
    t_stop: int,
    schedule: Schedule,
    control: ControlRule,
    state: ControlState,
    weight: np.ndarray,
) -> tuple[int, float]:
    """Train ``W`` in place on steps ``t_start … t_stop−1``.

    ``weight`` is the utility rule's weight of every row of ``X`` (read in mode 3 only).
    Returns how many steps were capped and the sum over the steps of log(ε_s(t) / ε(t)).
    ``state`` carries the control's per-neuron arrays between calls, so training in segments
    gives the same result as training in one call.  (``log_p`` of a unit without an estimate
    is set to 0 on entry; it is not read otherwise.)
    """
    t_last, lambda_initial, lambda_final, eps_initial, eps_final = schedule
    mode, m, d_eff, eps_max, smoothing, log_eps0_scale = control
    last_win, wins, mean_dt, mean_dist, log_p = state
    n_units, dim = W.shape
    n_lanes = _lanes(n_units)
    half_d = 0.5 * d_eff
    log_eps_max = math.log(eps_max)
    WT = _lane_layout(W, n_lanes)
    dist2 = np.empty(n_lanes)
    bits = dist2.view(np.int64)
    order = np.empty(n_units, dtype=np.int64)
    keys = np.empty(n_units)
    rank = np.empty(n_units, dtype=np.int64)
    # Per lane: the neighbourhood weight of this step, −1 for a unit that does not move.
    gain = np.full(n_lanes, -1.0)
    weights = np.empty(n_units)
    n_known = _start_estimates(wins, log_p)
    capped = 0
    sum_log_ratio = 0.0
    for t in range(t_start, t_stop):
        row = sample_idx[t]
        frac = t / t_last
        lam = lambda_initial * (lambda_final / lambda_initial) ** frac
        eps_t = eps_initial * (eps_final / eps_initial) ** frac
        _lane_distances(X, row, WT, dist2, n_lanes)
        s = _lane_argmin(bits, n_lanes)

        # Below, everything up to the log-rate sum and the update is independent of the rate,
        # so that the CPU can overlap it with the control's dependent pow, log and exp.
        rate = eps_t
        if mode == 1:
            rate, was_capped, n_known = _local_rate(
                s, t, dist2[s], eps_t, m, half_d, log_eps_max, smoothing,
                last_win, wins, mean_dt, mean_dist, log_p, n_known,
            )
            capped += was_capped
        elif mode == 2:
            rate, was_capped = _literal_rate(
                s, t, dist2[s], eps_t, m, half_d, log_eps_max, log_eps0_scale, last_win,
            )
            capped += was_capped
        elif mode == 3:
            rate = eps_t * weight[row]
            if rate > eps_max:
                rate = eps_max
                capped += 1

        # The weights exp(−k/λ) of ranks k = 0, 1, … as the running product of
        # q = exp(−1/λ), up to the first one below the cutoff: these ranks move.
        n_ranked = min(n_units, math.ceil(_H_CUTOFF_LOG * lam) + 1)
        q = math.exp(-1.0 / lam)
        h = 1.0
        n_moved = 0
        for k in range(n_ranked):
            weights[k] = h
            n_moved += 1
            h *= q
            if h < _H_CUTOFF:
                break
        # Many units move: rank them all by counting, then update every lane under a mask.
        # A few: the winner, and the next nearest by insertion.
        many = n_moved >= _COUNT_MIN
        if many:
            _ranks_by_counting(dist2, rank)
            for i in range(n_units):
                k = rank[i]
                gain[i] = weights[k] if k < n_moved else -1.0
        else:
            order[0] = s
            if n_moved > 1:
                _partial_order(dist2, order, keys, n_moved)

        if mode != 0:
            # Floored so that a rate that underflows (m < 0) keeps the sum finite.
            sum_log_ratio += math.log(max(rate, _DIST_FLOOR)) - math.log(eps_t)
        if many:
            for j in range(dim):
                vj = X[row, j]
                for i in range(n_lanes):
                    w = WT[j, i]
                    g = gain[i]
                    moved = w + (rate * g) * (vj - w)
                    WT[j, i] = moved if g >= 0.0 else w
        else:
            for k in range(n_moved):
                i = order[k]
                c = rate * weights[k]
                for j in range(dim):
                    WT[j, i] += c * (X[row, j] - WT[j, i])
    for i in range(n_units):
        for j in range(dim):
            W[i, j] = WT[j, i]
    return capped, sum_log_ratio


def train_segment(
    X: np.ndarray,
    sample_idx: np.ndarray,
    W: np.ndarray,
    t_start: int,
    t_stop: int,
    schedule: Schedule,
    control: ControlRule,
    state: ControlState,
    weight: np.ndarray = _NO_WEIGHTS,
) -> tuple[int, float]:
    """Train ``W`` in place on steps ``t_start … t_stop−1`` (the step ``t`` on row
    ``X[sample_idx[t]]``), under ``schedule`` and ``control``, carrying ``state``: the kernel
    :meth:`NeuralGas.fit` runs, for a caller that draws its own inputs (a stream:
    :mod:`mcng.learning.acting`).  Returns the capped steps and the sum of log(ε_s(t) / ε(t))."""
    return _train_kernel(X, sample_idx, W, t_start, t_stop, schedule, control, state, weight)


@njit(cache=True, inline="always")
def _lanes(n_units: int) -> int:
    """Lanes for ``n_units`` units: rounded up to a whole number of SIMD registers."""
    return (n_units + _LANES - 1) // _LANES * _LANES


@njit(cache=True)
def _lane_layout(W: np.ndarray, n_lanes: int) -> np.ndarray:
    """``W`` transposed (features × lanes); the padding lanes sit at infinity, so that their
    squared distance is +inf and they never win nor rank before a unit."""
    n_units, dim = W.shape
    WT = np.full((dim, n_lanes), np.inf)
    for i in range(n_units):
        for j in range(dim):
            WT[j, i] = W[i, j]
    return WT


@njit(cache=True, inline="always")
def _lane_distances(
    X: np.ndarray, row: int, WT: np.ndarray, dist2: np.ndarray, n_lanes: int
) -> None:
    """Squared distances of ``X[row]`` to every lane, a feature at a time over all lanes so
    that the loop vectorises, each summed over the features in order (d₀² + d₁² + …, equal
    to a scalar loop's 0.0 + d₀² + d₁² + … since d₀² is never −0.0).  With no features every
    distance is 0, the padding's too: the lowest index still wins and ranks come in order."""
    dim = WT.shape[0]
    if dim == 0:
        for i in range(n_lanes):
            dist2[i] = 0.0
    else:
        v0 = X[row, 0]
        for i in range(n_lanes):
            diff = v0 - WT[0, i]
            dist2[i] = diff * diff
        for j in range(1, dim):
            vj = X[row, j]
            for i in range(n_lanes):
                diff = vj - WT[j, i]
                dist2[i] += diff * diff


@njit(cache=True, inline="always")
def _lane_argmin(bits: np.ndarray, n_lanes: int) -> int:
    """Index of the smallest squared distance, the lowest on ties, from ``bits``: the
    distances viewed as int64 (``dist2.view(np.int64)``, made once by the caller).

    Branch-free: the bit patterns of non-negative doubles (and +inf) order as the values do,
    and an integer minimum vectorises (a floating-point one does not without fastmath)."""
    smallest = _INT64_MAX
    for i in range(n_lanes):
        smallest = min(smallest, bits[i])
    s = n_lanes
    for i in range(n_lanes):
        s = min(s, i if bits[i] == smallest else n_lanes)
    return s


@njit(cache=True)
def _ranks_by_counting(dist2: np.ndarray, rank: np.ndarray) -> None:
    """Stable ranks of the first ``rank.shape[0]`` of ``dist2`` (the units; the rest are
    +inf padding): rank_i = #{j: d_j < d_i} + #{j < i: d_j = d_i}, the inverse permutation
    of ``numpy.argsort(kind="stable")``.

    The strict counts vectorise; their sum is n(n−1)/2 exactly when no two units tie, and
    only then is the tie term needed.
    """
    n_units = rank.shape[0]
    n_lanes = dist2.shape[0]
    total = 0
    for i in range(n_units):
        di = dist2[i]
        r = 0
        for j in range(n_lanes):
            r += dist2[j] < di
        rank[i] = r
        total += r
    if total != n_units * (n_units - 1) // 2:
        for i in range(n_units):
            di = dist2[i]
            for j in range(i):
                rank[i] += dist2[j] == di


@njit(cache=True)
def _partial_order(dist2: np.ndarray, order: np.ndarray, keys: np.ndarray, n_ranked: int) -> None:
    """Put the indices of the ``n_ranked`` smallest ``dist2`` into ``order[:n_ranked]``, sorted.

    ``dist2`` holds one distance per unit (``order.shape[0]`` of them) and may be padded
    after them.  A stable insertion sort (strict ``<``): equal distances keep the lower index
    first, like ``numpy.argsort(kind="stable")``.  ``keys`` keeps the sorted distances beside
    ``order``, so that a comparison needs no indirect load.
    """
    filled = 0
    for i in range(order.shape[0]):
        d = dist2[i]
        if filled == n_ranked and not d < keys[filled - 1]:
            continue
        pos = filled if filled < n_ranked else n_ranked - 1
        while pos > 0 and d < keys[pos - 1]:
            order[pos] = order[pos - 1]
            keys[pos] = keys[pos - 1]
            pos -= 1
        order[pos] = i
        keys[pos] = d
        if filled < n_ranked:
            filled += 1


@njit(cache=True)
def _start_estimates(wins: np.ndarray, log_p: np.ndarray) -> int:
    """Set ``log_p`` of the units without an estimate (fewer than 2 wins) to 0, so that the
    sum of ``log_p`` in index order equals the sum over the units that have one (adding 0.0
    to a sum that starts at +0.0 changes nothing); return how many have one."""
    n_known = 0
    for i in range(wins.shape[0]):
        if wins[i] >= 2:
            n_known += 1
        else:
            log_p[i] = 0.0
    return n_known


@njit(cache=True)
def _local_rate(
    s: int,
    t: int,
    dist2_s: float,
    eps_t: float,
    m: float,
    half_d: float,
    log_eps_max: float,
    smoothing: float,
    last_win: np.ndarray,
    wins: np.ndarray,
    mean_dt: np.ndarray,
    mean_dist: np.ndarray,
    log_p: np.ndarray,
    n_known: int,
) -> tuple[float, int, int]:
    """Update winner ``s``'s density estimate; return (its local rate, 1 if capped, the new
    number of units with an estimate).  ``log_p`` is 0 for units without one
    (:func:`_start_estimates`) and ``n_known`` counts those with one."""
    dist_pow = dist2_s**half_d
    if wins[s] == 1:
        # First real interval: start the averages from it.
        mean_dt[s] = t - last_win[s]
        mean_dist[s] = dist_pow
    elif wins[s] > 1:
        mean_dt[s] += smoothing * ((t - last_win[s]) - mean_dt[s])
        mean_dist[s] += smoothing * (dist_pow - mean_dist[s])
    wins[s] += 1
    last_win[s] = t
    if wins[s] < 2:
        return min(eps_t, math.exp(log_eps_max)), 0, n_known
    if wins[s] == 2:
        n_known += 1
    log_p[s] = -math.log(mean_dt[s]) - math.log(max(mean_dist[s], _DIST_FLOOR))

    total = 0.0
    for i in range(log_p.shape[0]):
        total += log_p[i]
    rate, capped = _capped(math.log(eps_t) + m * (log_p[s] - total / n_known), log_eps_max)
    return rate, capped, n_known


@njit(cache=True)
def _literal_rate(
    s: int,
    t: int,
    dist2_s: float,
    eps_t: float,
    m: float,
    half_d: float,
    log_eps_max: float,
    log_eps0_scale: float,
    last_win: np.ndarray,
) -> tuple[float, int]:
    """Eq. 4.9 with one sample: winner ``s``'s rate from its Δt_s and ‖v − w_s‖ (1 if capped).

    In the log domain, so that no bracket overflows: log ε_s = log ε₀(t) + m · log(1/Δt_s ·
    1/‖v − w_s‖^d_eff).  An input on the prototype (distance 0) is floored at 1e-300.
    """
    log_bracket = -math.log(t - last_win[s]) - half_d * math.log(max(dist2_s, _DIST_FLOOR))
    last_win[s] = t
    return _capped(math.log(eps_t) + log_eps0_scale + m * log_bracket, log_eps_max)


@njit(cache=True)
def _capped(log_rate: float, log_eps_max: float) -> tuple[float, int]:
    """A local rate from its logarithm, at most ε_max, and 1 if it was capped."""
    if log_rate >= log_eps_max:
        return math.exp(log_eps_max), 1
    return math.exp(log_rate), 0


@njit(cache=True)
def winners(X: np.ndarray, W: np.ndarray) -> np.ndarray:
    """Index of the nearest prototype for every row of ``X`` (lowest index on ties).

    The distances to all prototypes are computed a feature at a time over the lanes of
    :func:`_lane_layout` (the same sums as a scalar loop) and the nearest found by
    :func:`_lane_argmin`.
    """
    n = X.shape[0]
    n_lanes = _lanes(W.shape[0])
    WT = _lane_layout(W, n_lanes)
    dist2 = np.empty(n_lanes)
    bits = dist2.view(np.int64)
    out = np.empty(n, dtype=np.int64)
    for p in range(n):
        _lane_distances(X, p, WT, dist2, n_lanes)
        out[p] = _lane_argmin(bits, n_lanes)
    return out


def information_optimal_exponent(d_eff: float) -> float:
    """The control exponent m = 2 / d_eff that makes α' = α(m+1) = 1 (maximal winner entropy)."""
    if not np.isfinite(d_eff) or d_eff <= 0:
        raise ValueError(f"d_eff must be a positive finite dimension, got {d_eff!r}")
    return 2.0 / float(d_eff)


class NeuralGas:
    """Online Neural Gas, optionally magnification-controlled, in scikit-learn's conventions.

    Parameters (every one after ``n_units`` keyword-only; checked by ``fit`` against
    ``_PARAMETER_CONSTRAINTS``; ``get_params``/``set_params`` read and change them)
    ----------
    n_units : number of prototypes N.
    steps : number of online training steps T (one input each).
    control : the magnification control rule: ``"none"`` (plain NG), ``"literal"`` (eq. 4.9
        with one sample of Δt_s and ‖v − w_s‖) or ``"smoothed"`` (per-neuron moving averages,
        relative to their geometric mean); or ``"utility"``, the NG whose local rate is
        weighted by ``fit``'s ``sample_weight``; see the module docstring.
    m : magnification control exponent (m > −1); must be 0 with ``control="none"``.
        α' = d/(d+2)·(m+1), so m = 2/d aims at α' = 1 (maximal winner entropy).
    d_eff : effective (intrinsic) dimension used in the density estimate; required with a
        control rule.
    eps_max : upper bound of the controlled local learning rate, in (0, 1]; None for no
        bound (eq. 4.9 as written, whose rate can then exceed 1 and overshoot the input).
    lambda_initial, lambda_final : neighbourhood range schedule (> 0).
    eps_initial, eps_final : learning-rate schedule, in (0, 1].
    entropy_checkpoints : how many times (evenly spaced, the last at the end) the winner
        entropy on the evaluation data is recorded in ``entropy_trace_``; 0 for none.
    random_state : seed (or ``numpy.random.Generator``) for initialisation and input order.
    smoothing : per-win weight β of the ``smoothed`` rule's moving averages, in (0, 1].
    eps0 : the ``literal`` rule's ε₀(t) relative to its calibrated value ε(t) / B₀^m (> 0);
        1 makes the median local rate of the initial code book equal ε(t).

    Attributes
    ----------
    prototypes_ : (n_units, d) float64 array of the learned prototypes.
    winner_counts_ : (n_units,) int array of wins on ``X_eval`` (or ``X``) after training.
    entropy_trace_ : (k, 2) array of (training step, winner entropy in nats).
    capped_fraction_ : fraction of steps whose local rate hit ``eps_max`` (0 without control
        or weights).
    rate_ratio_ : geometric mean over the steps of ε_s(t) / ε(t) (1 without control or
        weights).
    eps0_scale_ : ε₀(t) / ε(t) of the ``literal`` rule (NaN for the other rules).
    log_density_ : (n_units,) the control's final log density estimate relative to its mean
        over the neurons (NaN for neurons without an estimate, all NaN without control).
    n_features_in_ : input dimension d.
    """

    _PARAMETER_CONSTRAINTS: ClassVar[dict[str, Constraint]] = {
        "n_units": Interval(1, None, "left", integer=True),
        "steps": Interval(1, None, "left", integer=True),
        "control": OneOf(CONTROLS),
        "m": Interval(-1, None, "neither", why="m <= -1 inverts the control"),
        "d_eff": Interval(0, None, "neither", none=True, why="a dimension"),
        "eps_max": Interval(0, 1, "right", none=True, why="a learning rate (None: no cap)"),
        "lambda_initial": Interval(0, None, "neither", why="a range"),
        "lambda_final": Interval(0, None, "neither", why="a range"),
        "eps_initial": Interval(0, 1, "right", why="a learning rate"),
        "eps_final": Interval(0, 1, "right", why="a learning rate"),
        "entropy_checkpoints": Interval(0, None, "left", integer=True),
        "random_state": RandomState(),
        "smoothing": Interval(0, 1, "right", why="a moving average's weight"),
        "eps0": Interval(0, None, "neither", why="a rate factor"),
    }

    def __init__(
        self,
        n_units: int = 30,
        *,
        steps: int = 100_000,
        control: Control = "none",
        m: float = 0.0,
        d_eff: float | None = None,
        eps_max: float | None = 0.9,
        lambda_initial: float = 15.0,
        lambda_final: float = 0.01,
        eps_initial: float = 0.5,
        eps_final: float = 0.005,
        entropy_checkpoints: int = 0,
        random_state: int | np.random.Generator | None = None,
        smoothing: float = 0.05,
        eps0: float = 1.0,
    ) -> None:
        self.n_units = n_units
        self.steps = steps
        self.control = control
        self.m = m
        self.d_eff = d_eff
        self.eps_max = eps_max
        self.lambda_initial = lambda_initial
        self.lambda_final = lambda_final
        self.eps_initial = eps_initial
        self.eps_final = eps_final
        self.entropy_checkpoints = entropy_checkpoints
        self.random_state = random_state
        self.smoothing = smoothing
        self.eps0 = eps0

    # -- validation -------------------------------------------------------------------------

    def _validate_params(self) -> None:
        check_params(self._PARAMETER_CONSTRAINTS, self.get_params())
        # What one parameter may be depends on another:
        if self.control == "none" and self.m != 0.0:
            raise ValueError(
                f"m = {self.m!r} needs a control rule (control='literal' or 'smoothed'); "
                "with control='none' m must be 0"
            )
        if self.control not in ("none", "utility") and self.d_eff is None:
            raise ValueError(
                f"d_eff must be a finite number > 0 with control={self.control!r} (it is the "
                "exponent of the receptive-field density estimate), got None"
            )

    # -- scikit-learn's estimator protocol --------------------------------------------------

    @classmethod
    def _get_param_names(cls) -> list[str]:
        return [name for name in inspect.signature(cls.__init__).parameters if name != "self"]

    def get_params(self, deep: bool = True) -> dict[str, Any]:
        """The constructor's parameters and their values (``deep`` is there for scikit-learn:
        a gas holds no estimators)."""
        return {name: getattr(self, name) for name in self._get_param_names()}

    def set_params(self, **params: Any) -> NeuralGas:
        """Set constructor parameters by name (checked at the next ``fit``); returns the gas."""
        valid = self._get_param_names()
        for name, value in params.items():
            if name not in valid:
                raise ValueError(f"invalid parameter {name!r} for NeuralGas "
                                 f"(valid: {', '.join(valid)})")
            setattr(self, name, value)
        return self

    def _validate_data(self, X: np.ndarray, name: str, dim: int | None = None) -> np.ndarray:
        X = np.asarray(X, dtype=np.float64)
        if X.ndim != 2:
            raise ValueError(f"{name} must be a 2-D array (samples × features), got {X.shape}")
        if not np.all(np.isfinite(X)):
            raise ValueError(f"{name} contains NaN or inf")
        if dim is not None and X.shape[1] != dim:
            raise ValueError(f"{name} has {X.shape[1]} features, the gas has {dim}")
        return np.ascontiguousarray(X)

    # -- training ---------------------------------------------------------------------------

    def fit(
        self,
        X: np.ndarray,
        y: None = None,
        *,
        X_eval: np.ndarray | None = None,
        progress: ProgressLike | None = None,
        sample_weight: np.ndarray | None = None,
    ) -> NeuralGas:
        """Train on the rows of ``X``; win counts and entropies are taken on ``X_eval`` (or ``X``).

        ``y`` is ignored (there for scikit-learn's convention: NG is unsupervised).
        ``sample_weight`` (one weight ≥ 0 per row, not all 0) is the utility rule's, required
        with ``control="utility"`` and refused by the others (it would be ignored there).
        ``progress`` (e.g. :class:`mcng.common.progress.Progress`) gets ``update(steps_done)``
        calls.
        """
        self._validate_params()
        X = self._validate_data(X, "X")
        if X.shape[0] < self.n_units:
            raise ValueError(
                f"X has {X.shape[0]} points, fewer than n_units={self.n_units}: "
                "the prototypes are initialised on distinct points"
            )
        X_eval = X if X_eval is None else self._validate_data(X_eval, "X_eval", X.shape[1])
        weight = _NO_WEIGHTS
        if (self.control == "utility") != (sample_weight is not None):
            raise ValueError("sample_weight is needed with control='utility' and only there "
                             f"(control={self.control!r})")
        if sample_weight is not None:
            weight = normalised_weights(sample_weight, X.shape[0])

        init_idx, sample_idx = draw_indices(
            X.shape[0], self.n_units, self.steps, self.random_state
        )
        W = X[init_idx].copy()
        state = ControlState.start(self.n_units)
        t_last = float(max(self.steps - 1, 1))
        m = float(self.m)
        d_eff = float(self.d_eff) if self.d_eff is not None else 0.0
        log_eps0_scale = np.nan
        if self.control == "literal":
            # A unit's first interval counts from step −N (see the module docstring).
            state.last_win[:] = -self.n_units
            log_b0 = literal_reference_bracket(X[sample_idx[:_CALIBRATION_INPUTS]], W, d_eff)
            log_eps0_scale = math.log(self.eps0) - m * log_b0

        schedule = Schedule(t_last, float(self.lambda_initial), float(self.lambda_final),
                            float(self.eps_initial), float(self.eps_final))
        # No cap is a bound no rate reaches: eq. 4.9 as written.
        eps_max = math.inf if self.eps_max is None else float(self.eps_max)
        rule = ControlRule(CONTROL_MODES[self.control], m, d_eff, eps_max,
                           float(self.smoothing),
                           0.0 if np.isnan(log_eps0_scale) else float(log_eps0_scale))
        trace = []
        capped = 0
        sum_log_ratio = 0.0
        for t0, t1, record in _segments(self.steps, self.entropy_checkpoints):
            seg_capped, seg_log_ratio = train_segment(X, sample_idx, W, t0, t1, schedule, rule,
                                                      state, weight)
            capped += seg_capped
            sum_log_ratio += seg_log_ratio
            if record:
                trace.append((t1, winner_entropy(winners(X_eval, W), self.n_units, "labels")))
            if progress is not None:
                progress.update(t1)

        self.prototypes_ = W
        self.n_features_in_ = X.shape[1]
        self.winner_counts_ = np.bincount(winners(X_eval, W), minlength=self.n_units)
        self.entropy_trace_ = np.array(trace, dtype=float).reshape(-1, 2)
        self.capped_fraction_ = capped / self.steps
        self.rate_ratio_ = math.exp(sum_log_ratio / self.steps)
        self.eps0_scale_ = math.exp(log_eps0_scale)
        self.log_density_ = state.relative_log_density()
        return self

    # -- use --------------------------------------------------------------------------------

    @classmethod
    def from_prototypes(cls, prototypes: np.ndarray, **params: object) -> NeuralGas:
        """A fitted gas restored from saved prototypes (for classifying, not for training)."""
        W = np.array(prototypes, dtype=np.float64)
        if W.ndim != 2 or W.shape[0] < 1 or not np.all(np.isfinite(W)):
            raise ValueError(f"prototypes must be a finite 2-D array, got shape {W.shape}")
        gas = cls(n_units=W.shape[0], **params)
        gas.prototypes_ = W
        gas.n_features_in_ = W.shape[1]
        return gas

    def fit_predict(self, X: np.ndarray, y: None = None, **fit_params: Any) -> np.ndarray:
        """Train on ``X`` (as :meth:`fit`, with its keyword arguments) and return the index of
        the winning prototype for every row of ``X``."""
        return self.fit(X, y, **fit_params).predict(X)

    def predict(self, X: np.ndarray) -> np.ndarray:
        """Index of the winning (nearest) prototype for every row of ``X``."""
        self._check_fitted()
        X = self._validate_data(X, "X", self.n_features_in_)
        return winners(X, self.prototypes_)

    def winner_entropy(self, X: np.ndarray) -> float:
        """Winner entropy (nats) of the trained gas on the rows of ``X`` (eq. 4.2)."""
        return winner_entropy(self.predict(X), self.n_units, kind="labels")

    def _check_fitted(self) -> None:
        if not hasattr(self, "prototypes_"):
            raise RuntimeError("this NeuralGas is not fitted yet; call fit(X) first")


def normalised_weights(sample_weight: np.ndarray, n_rows: int) -> np.ndarray:
    """The utility rule's weights: ``sample_weight`` over its mean, so that the mean local rate
    is the schedule's; a constant weight is exactly 1 (no rounding of w / mean(w)), which
    makes the rule the plain NG."""
    weight = np.asarray(sample_weight, dtype=np.float64)
    if weight.shape != (n_rows,):
        raise ValueError(f"sample_weight must have one weight per row of X ({n_rows}), got "
                         f"shape {weight.shape}")
    if not np.all(np.isfinite(weight)) or np.any(weight < 0) or not np.any(weight > 0):
        raise ValueError("sample_weight must be finite, >= 0 and not all 0")
    if np.all(weight == weight[0]):
        return np.ones(n_rows)
    return np.ascontiguousarray(weight / weight.mean())


def literal_reference_bracket(inputs: np.ndarray, prototypes: np.ndarray, d_eff: float) -> float:
    """log B₀: the median of log(1/Δt · 1/‖v − w_s‖^d_eff) with Δt = N, over ``inputs``.

    ``w_s`` is each input's nearest prototype.  This sets the literal rule's scale ε₀(t) =
    eps0 · ε(t) / B₀^m, so that the median local rate of ``prototypes`` is eps0 · ε(t).
    Inputs that coincide with a prototype (the initial prototypes are data points) are left
    out: their bracket is infinite.
    """
    nearest = winners(inputs, prototypes)
    dist2 = ((inputs - prototypes[nearest]) ** 2).sum(axis=1)
    dist2 = dist2[dist2 > 0]
    if dist2.size == 0:
        raise ValueError("every calibration input coincides with a prototype: the literal "
                         "rule's scale is undefined on this data")
    n_units = prototypes.shape[0]
    return float(np.median(-math.log(n_units) - 0.5 * d_eff * np.log(dist2)))


def draw_indices(
    n_points: int,
    n_units: int,
    steps: int,
    random_state: int | np.random.Generator | None,
) -> tuple[np.ndarray, np.ndarray]:
    """The random draws of one training run: initial prototype rows and one input row per step.

    Drawn up front (initialisation first, then the inputs) so that any implementation given
    the same seed trains on exactly the same inputs.
    """
    rng = np.random.default_rng(random_state)
    init_idx = rng.choice(n_points, size=n_units, replace=False)
    sample_idx = rng.integers(0, n_points, size=steps)
    return init_idx, sample_idx


def _segments(steps: int, checkpoints: int) -> list[tuple[int, int, bool]]:
    """Step ranges to train between entropy checkpoints (or progress reports, at least 20)."""
    n_seg = max(checkpoints, 20) if steps >= 20 else 1
    bounds = np.unique(np.round(np.linspace(0, steps, n_seg + 1)).astype(np.int64))
    marks = set()
    if checkpoints:
        marks = {int(b) for b in np.round(np.linspace(0, steps, checkpoints + 1)[1:])}
        bounds = np.union1d(bounds, sorted(marks))
    return [(int(a), int(b), int(b) in marks) for a, b in itertools.pairwise(bounds)]
