"""Benchmark: our Grassberger–Procaccia estimate against scikit-dimension's ``CorrInt``.

For each set of known correlation dimension, prints the truth, our estimate, error and time,
and ``skdim.id.CorrInt`` (defaults k1=10, k2=20: the slope of log C between the median 10th-
and 20th-neighbour distances) on the same points.  CorrInt has no Theiler window, so it sees
the flows' temporal neighbours.  The last row is the workflow's case, timed only: an 8-D random
walk in [0, 1] of 19 535 steps, subsampled to 5 000 points with a Theiler window of 10.

Run: ``.venv/bin/python benchmarks/bench_dimension.py [--points N] [--seed S]``
"""

from __future__ import annotations

import argparse
import time
import warnings
from collections.abc import Callable
from dataclasses import dataclass

import numpy as np
from scipy.integrate import solve_ivp
from scipy.stats import special_ortho_group

from mcng.dimension import correlation_dimension


@dataclass(frozen=True)
class Case:
    name: str
    true_dimension: float | None
    points: np.ndarray
    theiler_window: int = 0


def embedded(points: np.ndarray, dim: int, rng: np.random.Generator) -> np.ndarray:
    """Pad to ``dim`` coordinates and rotate at random."""
    padded = np.zeros((len(points), dim))
    padded[:, :points.shape[1]] = points
    return padded @ special_ortho_group.rvs(dim, random_state=rng).T


def circle(n: int, rng: np.random.Generator) -> np.ndarray:
    angle = rng.uniform(0.0, 2 * np.pi, n)
    return embedded(np.column_stack([np.cos(angle), np.sin(angle)]), 8, rng)


def sphere(n: int, rng: np.random.Generator) -> np.ndarray:
    directions = rng.standard_normal((n, 3))
    return embedded(directions / np.linalg.norm(directions, axis=1, keepdims=True), 8, rng)


def henon(n: int, rng: np.random.Generator, a: float = 1.4, b: float = 0.3) -> np.ndarray:
    x, y = rng.uniform(-0.1, 0.1, 2)
    for _ in range(1000):  # fall onto the attractor
        x, y = 1.0 - a * x * x + y, b * x
    orbit = np.empty((n, 2))
    for i in range(n):
        x, y = 1.0 - a * x * x + y, b * x
        orbit[i] = x, y
    return orbit


def lorenz(n: int, rng: np.random.Generator, dt: float = 0.05) -> np.ndarray:
    def field(_t: float, state: np.ndarray) -> list[float]:
        x, y, z = state
        return [10.0 * (y - x), x * (28.0 - z) - y, x * y - 8.0 / 3.0 * z]

    times = 20.0 + dt * np.arange(n)  # 20 time units of transient discarded
    start = np.array([1.0, 1.0, 20.0]) + rng.normal(0.0, 1.0, 3)
    solution = solve_ivp(field, (0.0, times[-1]), start, t_eval=times, method="LSODA",
                         rtol=1e-8, atol=1e-8)
    return solution.y.T


def random_walk_8d(n: int, rng: np.random.Generator, step: float = 0.02) -> np.ndarray:
    """A reflected random walk in [0, 1]^8, shaped like the robot's sensory series."""
    path = 0.5 + np.cumsum(rng.normal(0.0, step, (n, 8)), axis=0)
    return np.abs((path + 1.0) % 2.0 - 1.0)  # fold into [0, 1] by reflection


def cases(n: int, rng: np.random.Generator) -> list[Case]:
    found = [Case(f"cube d={d}", float(d), rng.random((n, d))) for d in range(1, 6)]
    found += [
        Case("circle in 8-D", 1.0, circle(n, rng)),
        Case("2-sphere in 8-D", 2.0, sphere(n, rng)),
        Case("Henon map", 1.21, henon(n, rng)),
        Case("Lorenz (w=10)", 2.05, lorenz(n, rng), theiler_window=10),
        Case("8-D walk 19535 (w=10)", None, random_walk_8d(19_535, rng), theiler_window=10),
    ]
    return found


def timed(estimate: Callable[[], float]) -> tuple[float, float]:
    start = time.perf_counter()
    value = estimate()
    return value, time.perf_counter() - start


def corrint(points: np.ndarray) -> float:
    import skdim  # imported late: it is an optional (bench) dependency

    if points.shape[1] < 2:
        # CorrInt refuses one feature; a zero column leaves every distance unchanged.
        points = np.column_stack([points, np.zeros(len(points))])
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        return float(skdim.id.CorrInt().fit(points).dimension_)


def row(case: Case, max_points: int, seed: int) -> str:
    ours, ours_time = timed(lambda: correlation_dimension(
        case.points, max_points=max_points, theiler_window=case.theiler_window,
        random_state=seed).dimension)
    # CorrInt gets the same points ours uses: subsampled the same way when there are more.
    if len(case.points) > max_points:
        chosen = np.sort(np.random.default_rng(seed).choice(len(case.points), max_points,
                                                             replace=False))
        sample = case.points[chosen]
    else:
        sample = case.points
    theirs, theirs_time = timed(lambda: corrint(sample))
    truth = case.true_dimension
    if truth is None:
        return (f"{case.name:<22} {'-':>5} {ours:7.3f} {'':>7} {ours_time:7.3f}"
                f" {theirs:8.3f} {'':>7} {theirs_time:7.3f}")
    return (f"{case.name:<22} {truth:5.2f} {ours:7.3f} {ours - truth:+7.3f} {ours_time:7.3f}"
            f" {theirs:8.3f} {theirs - truth:+7.3f} {theirs_time:7.3f}")


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--points", type=int, default=3000, help="points per known set")
    parser.add_argument("--max-points", type=int, default=5000)
    parser.add_argument("--seed", type=int, default=0)
    args = parser.parse_args()
    warm_up = np.random.default_rng(0).random((200, 2))
    correlation_dimension(warm_up), corrint(warm_up)  # imports and first-call costs untimed
    print(f"{'set':<22} {'true':>5} {'ours':>7} {'error':>7} {'time/s':>7}"
          f" {'CorrInt':>8} {'error':>7} {'time/s':>7}")
    for case in cases(args.points, np.random.default_rng(args.seed)):
        print(row(case, args.max_points, args.seed), flush=True)


if __name__ == "__main__":
    main()
