"""Throughput of the Neural Gas kernel against the plain-numpy reference and MiniSom.

All three train N = 30 units on the same 8-D data (19 535 robot-like vectors); the compiled
kernel runs the magnification control (m = 2/3, d_eff = 3).  The reference and MiniSom are
slow, so they run fewer steps; rates are steps per second.  Prints, does not assert.

    .venv/bin/python benchmarks/bench_gas.py [kernel_steps]
"""

from __future__ import annotations

import sys
import time
from pathlib import Path

from minisom import MiniSom

from mcng.gas import NeuralGas, draw_indices

sys.path.insert(0, str(Path(__file__).resolve().parents[1] / "tests" / "unit"))
from ng_reference import robot_like_data, train_reference

N_UNITS = 30
SCHEDULE = {"lambda_initial": 15.0, "lambda_final": 0.01, "eps_initial": 0.5, "eps_final": 0.005}


def rate(fn, steps: int) -> float:
    start = time.perf_counter()
    fn(steps)
    return steps / (time.perf_counter() - start)


def main() -> None:
    kernel_steps = int(sys.argv[1]) if len(sys.argv) > 1 else 390_700
    slow_steps = 20_000
    X = robot_like_data()

    def kernel(steps: int) -> None:
        NeuralGas(n_units=N_UNITS, steps=steps, control="smoothed", m=2 / 3, d_eff=3.0,
                  random_state=0, **SCHEDULE).fit(X)

    def reference(steps: int) -> None:
        init_idx, sample_idx = draw_indices(len(X), N_UNITS, steps, 0)
        train_reference(X, init_idx, sample_idx, m=2 / 3, d_eff=3.0, **SCHEDULE)

    def minisom(steps: int) -> None:
        som = MiniSom(5, 6, X.shape[1], sigma=1.5, learning_rate=0.5, random_seed=0)
        som.random_weights_init(X)
        som.train(X, steps, random_order=True)

    kernel(1000)  # compile (or load the cache) outside the timing
    ours = rate(kernel, kernel_steps)
    ref = rate(reference, slow_steps)
    som = rate(minisom, slow_steps)
    print(f"data: {X.shape[0]} x {X.shape[1]}, N = {N_UNITS} units")
    print(f"mcng kernel (control on): {ours:12,.0f} steps/s  ({kernel_steps} steps)")
    print(f"numpy reference         : {ref:12,.0f} steps/s  ({slow_steps} steps)"
          f"  -> kernel is {ours / ref:,.0f}x faster")
    print(f"MiniSom 5x6 train       : {som:12,.0f} steps/s  ({slow_steps} steps)"
          f"  -> kernel is {ours / som:,.0f}x faster")
    print(f"target >= 1,000,000 steps/s: {'met' if ours >= 1e6 else 'NOT met'}")


if __name__ == "__main__":
    main()
