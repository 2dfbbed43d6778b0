"""The Neural Gas kernels of main as of commit 7e25bc1, frozen as the baseline.

``mcng.learning.gas``'s optimised kernels must give exactly (bit for bit) what these give: the same
prototypes, winners, control state, capped steps and log-rate sum for the same inputs.  The
benchmark (``benchmarks/bench_gas.py``) times them side by side.  Copied verbatim from
``src/mcng/gas.py`` (``_train_kernel``, ``_partial_order``, ``_local_rate``, ``_literal_rate``,
``_winners`` and their constants); do not optimise them.
"""

from __future__ import annotations

import math

import numpy as np
from numba import njit

_H_CUTOFF = 1e-20
_H_CUTOFF_LOG = -math.log(_H_CUTOFF)
_DIST_FLOOR = 1e-300


@njit(cache=True)
def _train_kernel(
    X: np.ndarray,
    sample_idx: np.ndarray,
    W: np.ndarray,
    t_start: int,
    t_stop: int,
    t_last: float,
    lambda_initial: float,
    lambda_final: float,
    eps_initial: float,
    eps_final: float,
    mode: int,
    m: float,
    d_eff: float,
    eps_max: float,
    smoothing: float,
    log_eps0_scale: float,
    last_win: np.ndarray,
    wins: np.ndarray,
    mean_dt: np.ndarray,
    mean_dist: np.ndarray,
    log_p: np.ndarray,
) -> tuple[int, float]:
    """Train ``W`` in place on steps ``t_start … t_stop−1``.

    Returns how many steps were capped and the sum over the steps of log(ε_s(t) / ε(t)).
    ``mode`` is 0 (no control), 1 (smoothed) or 2 (literal); ``log_eps0_scale`` is
    log(ε₀(t) / ε(t)) of the literal rule.  The per-neuron arrays carry the control state
    between calls, so training in segments gives the same result as training in one call.
    """
    n_units, dim = W.shape
    half_d = 0.5 * d_eff
    log_eps_max = math.log(eps_max)
    dist2 = np.empty(n_units)
    order = np.empty(n_units, dtype=np.int64)
    capped = 0
    sum_log_ratio = 0.0
    for t in range(t_start, t_stop):
        v = X[sample_idx[t]]
        frac = t / t_last
        lam = lambda_initial * (lambda_final / lambda_initial) ** frac
        eps_t = eps_initial * (eps_final / eps_initial) ** frac
        for i in range(n_units):
            acc = 0.0
            for j in range(dim):
                diff = v[j] - W[i, j]
                acc += diff * diff
            dist2[i] = acc
        n_ranked = min(n_units, math.ceil(_H_CUTOFF_LOG * lam) + 1)
        _partial_order(dist2, order, n_ranked)
        s = order[0]

        rate = eps_t
        if mode == 1:
            rate, was_capped = _local_rate(
                s, t, dist2[s], eps_t, m, half_d, log_eps_max, smoothing,
                last_win, wins, mean_dt, mean_dist, log_p,
            )
            capped += was_capped
        elif mode == 2:
            rate, was_capped = _literal_rate(
                s, t, dist2[s], eps_t, m, half_d, log_eps_max, log_eps0_scale, last_win,
            )
            capped += was_capped
        if mode != 0:
            # Floored so that a rate that underflows (m < 0) keeps the sum finite.
            sum_log_ratio += math.log(max(rate, _DIST_FLOOR)) - math.log(eps_t)

        q = math.exp(-1.0 / lam)
        h = 1.0
        for k in range(n_ranked):
            i = order[k]
            c = rate * h
            for j in range(dim):
                W[i, j] += c * (v[j] - W[i, j])
            h *= q
            if h < _H_CUTOFF:
                break
    return capped, sum_log_ratio


@njit(cache=True)
def _partial_order(dist2: np.ndarray, order: np.ndarray, n_ranked: int) -> None:
    """Put the indices of the ``n_ranked`` smallest ``dist2`` into ``order[:n_ranked]``, sorted.

    A stable insertion sort (strict ``<``): equal distances keep the lower index first, like
    ``numpy.argsort(kind="stable")``.
    """
    n_units = dist2.shape[0]
    filled = 0
    for i in range(n_units):
        d = dist2[i]
        if filled == n_ranked and not d < dist2[order[filled - 1]]:
            continue
        pos = filled if filled < n_ranked else n_ranked - 1
        while pos > 0 and d < dist2[order[pos - 1]]:
            order[pos] = order[pos - 1]
            pos -= 1
        order[pos] = i
        if filled < n_ranked:
            filled += 1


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
) -> tuple[float, int]:
    """Update winner ``s``'s density estimate and return (its local rate, 1 if capped)."""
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
        return min(eps_t, math.exp(log_eps_max)), 0
    log_p[s] = -math.log(mean_dt[s]) - math.log(max(mean_dist[s], _DIST_FLOOR))

    total = 0.0
    count = 0
    for i in range(log_p.shape[0]):
        if wins[i] >= 2:
            total += log_p[i]
            count += 1
    log_rate = math.log(eps_t) + m * (log_p[s] - total / count)
    if log_rate >= log_eps_max:
        return math.exp(log_eps_max), 1
    return math.exp(log_rate), 0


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
    log_rate = math.log(eps_t) + log_eps0_scale + m * log_bracket
    if log_rate >= log_eps_max:
        return math.exp(log_eps_max), 1
    return math.exp(log_rate), 0


@njit(cache=True)
def _winners(X: np.ndarray, W: np.ndarray) -> np.ndarray:
    """Index of the nearest prototype for every row of ``X`` (lowest index on ties)."""
    n, dim = X.shape
    out = np.empty(n, dtype=np.int64)
    for p in range(n):
        best = np.inf
        arg = 0
        for i in range(W.shape[0]):
            acc = 0.0
            for j in range(dim):
                diff = X[p, j] - W[i, j]
                acc += diff * diff
            if acc < best:
                best = acc
                arg = i
        out[p] = arg
    return out
