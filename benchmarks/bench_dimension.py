"""Benchmark: our Grassberger–Procaccia estimate against scikit-dimension's ``CorrInt``.

For each set of known correlation dimension in ``mcng.learning.known_sets.KNOWN_SETS``, prints the
truth, our estimate, error and time, and ``skdim.id.CorrInt`` (defaults k1=10, k2=20: the
slope of log C between the median 10th- and 20th-neighbour distances) on the same points.
CorrInt has no Theiler window, so it sees the flows' temporal neighbours.  The last row is the
workflow's case, timed only: an 8-D random walk in [0, 1] of 19 535 steps, subsampled to 5 000
points with a Theiler window of 10.

Run: ``.venv/bin/python benchmarks/bench_dimension.py [--points N] [--seed S]``
"""

from __future__ import annotations

import argparse
import time
import warnings
from collections.abc import Callable
from dataclasses import dataclass

import numpy as np

from mcng.learning.dimension import correlation_dimension
from mcng.learning.known_sets import KNOWN_SETS


@dataclass(frozen=True)
class Case:
    name: str
    true_dimension: float | None
    points: np.ndarray
    theiler_window: int = 0


def random_walk_8d(n: int, rng: np.random.Generator, step: float = 0.02) -> np.ndarray:
    """A reflected random walk in [0, 1]^8, shaped like the robot's sensory series."""
    path = 0.5 + np.cumsum(rng.normal(0.0, step, (n, 8)), axis=0)
    return np.abs((path + 1.0) % 2.0 - 1.0)  # fold into [0, 1] by reflection


def cases(n: int, rng: np.random.Generator) -> list[Case]:
    found = [Case(known.name + (f" (w={known.theiler_window})" if known.theiler_window else ""),
                  known.true_dimension, known.generate(n, rng), known.theiler_window)
             for known in KNOWN_SETS]  # in order: every set draws from the same rng
    found.append(
        Case("8-D walk 19535 (w=10)", None, random_walk_8d(19_535, rng), theiler_window=10))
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
