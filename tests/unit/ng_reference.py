"""Plain-numpy reference of :mod:`mcng.learning.gas`'s training loop, written from the equations.

Deliberately naive: full stable argsort and its inverse for the ranks, every unit updated,
exp(−k/λ) evaluated directly.  It takes the same pre-drawn indices as the kernel, so the two
must agree to rounding.  Also a synthetic stand-in for the robot data.
"""

from __future__ import annotations

import math

import numpy as np


def train_reference(
    X: np.ndarray,
    init_idx: np.ndarray,
    sample_idx: np.ndarray,
    *,
    lambda_initial: float,
    lambda_final: float,
    eps_initial: float,
    eps_final: float,
    m: float = 0.0,
    d_eff: float = 1.0,
    eps_max: float = 0.9,
    smoothing: float = 0.05,
) -> np.ndarray:
    X = np.asarray(X, dtype=np.float64)
    W = X[init_idx].copy()
    n_units = W.shape[0]
    steps = sample_idx.size
    t_last = max(steps - 1, 1)
    last_win = np.full(n_units, -1)
    wins = np.zeros(n_units, dtype=int)
    mean_dt = np.zeros(n_units)
    mean_dist = np.zeros(n_units)
    log_p = np.zeros(n_units)
    for t in range(steps):
        v = X[sample_idx[t]]
        frac = t / t_last
        lam = lambda_initial * (lambda_final / lambda_initial) ** frac
        eps = eps_initial * (eps_final / eps_initial) ** frac
        dist2 = ((v - W) ** 2).sum(axis=1)
        ranks = np.empty(n_units, dtype=int)
        ranks[np.argsort(dist2, kind="stable")] = np.arange(n_units)
        s = int(np.argmin(dist2))
        rate = eps
        if m != 0.0:
            dist_pow = dist2[s] ** (d_eff / 2)
            if wins[s] == 1:
                mean_dt[s], mean_dist[s] = t - last_win[s], dist_pow
            elif wins[s] > 1:
                mean_dt[s] += smoothing * ((t - last_win[s]) - mean_dt[s])
                mean_dist[s] += smoothing * (dist_pow - mean_dist[s])
            wins[s] += 1
            last_win[s] = t
            if wins[s] >= 2:
                log_p[s] = -math.log(mean_dt[s]) - math.log(max(mean_dist[s], 1e-300))
                centred = log_p[s] - log_p[wins >= 2].mean()
                rate = min(eps * math.exp(min(m * centred, 700.0)), eps_max)
            else:
                rate = min(eps, eps_max)
        h = np.exp(-ranks / lam)
        W += rate * h[:, None] * (v - W)
    return W

def robot_like_data(n: int = 19_535, seed: int = 0) -> np.ndarray:
    rng = np.random.default_rng(seed)
    X = np.clip(0.92 + 0.01 * rng.standard_normal((n, 8)), 0.0, 1.0)
    obstacle = rng.random(n) < 0.15
    n_obs = int(obstacle.sum())
    # An obstacle darkens a contiguous run of fields, more or less strongly.
    start = rng.integers(0, 8, n_obs)
    length = rng.integers(1, 4, n_obs)
    depth = rng.uniform(0.2, 0.9, n_obs)
    rows = np.flatnonzero(obstacle)
    for k in range(3):
        on = k < length
        X[rows[on], (start[on] + k) % 8] *= 1.0 - depth[on]
    return X.astype(np.float32)
