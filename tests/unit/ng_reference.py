"""Plain-numpy references of :mod:`mcng.learning.gas`'s training loop, written from the equations
(the plain and smoothed rules in :func:`train_reference`, the literal eq. 4.9 rule in
:func:`train_literal_reference`).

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

def train_literal_reference(
    X: np.ndarray,
    init_idx: np.ndarray,
    sample_idx: np.ndarray,
    *,
    lambda_initial: float,
    lambda_final: float,
    eps_initial: float,
    eps_final: float,
    m: float,
    d_eff: float,
    eps_max: float = 0.9,
    eps0: float = 1.0,
    calibration_inputs: int = 5000,
) -> tuple[np.ndarray, np.ndarray, float]:
    """The literal eq. 4.9 rule (Villmann & Heinze, eqs. 4.4 and 4.9), step by step.

    Every unit moves by ε_s(t) · exp(−k_i/λ(t)) · (v − w_i) (eq. 4.4): the *winner's* local rate
    scales the whole neighbourhood update, with

        ε_s(t) = min(ε₀(t) · (1/Δt_s · 1/‖v − w_s‖^d_eff)^m, ε_max)            (eq. 4.9)

    computed directly, not in the log domain.  The set-up, as the module docstring of
    :mod:`mcng.learning.gas` states it:

    * Δt_s is t minus the step at which s last won; before its first win a unit counts as
      having last won at step −N (the mean interval of N equally likely winners);
    * ε₀(t) = eps0 · ε(t) / B₀^m with B₀ the median of 1/N · 1/‖v − w_s‖^d_eff over the first
      ``calibration_inputs`` inputs against the initial code book (inputs on a prototype left
      out).

    Returns the prototypes, the rate of every step, and ε₀(t)/ε(t).
    """
    X = np.asarray(X, dtype=np.float64)
    W = X[init_idx].copy()
    n_units = W.shape[0]
    steps = sample_idx.size
    t_last = max(steps - 1, 1)

    brackets = []
    for row in sample_idx[:calibration_inputs]:
        distance = np.sqrt(((X[row] - W) ** 2).sum(axis=1)).min()
        if distance > 0:
            brackets.append(1.0 / n_units / distance**d_eff)
    eps0_scale = eps0 / float(np.median(brackets)) ** m

    last_win = np.full(n_units, -n_units)
    rates = np.empty(steps)
    for t in range(steps):
        v = X[sample_idx[t]]
        frac = t / t_last
        lam = lambda_initial * (lambda_final / lambda_initial) ** frac
        eps = eps_initial * (eps_final / eps_initial) ** frac
        dist2 = ((v - W) ** 2).sum(axis=1)
        ranks = np.empty(n_units, dtype=int)
        ranks[np.argsort(dist2, kind="stable")] = np.arange(n_units)
        s = int(np.argmin(dist2))
        delta_t = t - last_win[s]
        last_win[s] = t
        with np.errstate(divide="ignore"):
            bracket = 1.0 / delta_t / np.sqrt(dist2[s]) ** d_eff
        rates[t] = min(eps * eps0_scale * bracket**m, eps_max)
        h = np.exp(-ranks / lam)
        W += rates[t] * h[:, None] * (v - W)
    return W, rates, eps0_scale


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
