"""Throughput of the Neural Gas kernels against main's frozen kernels, the numpy reference and
MiniSom, all in the same run.

All train N = 30 units on the same 8-D data (19 535 robot-like vectors); the compiled kernels
run the smoothed magnification control (m = 2/3, d_eff = 3) over the whole schedule
λ 15 → 0.01.  Measured:

- the training kernel (``mcng.learning.gas._train_kernel``) beside main's kernel as it was
  before the optimisation, kept in ``tests/unit/gas_baseline.py``: the two run the same steps in
  alternation, ``reps`` times each; steps/s from the fastest and the median run, wall and
  CPU time, and the ratio of the two kernels measured in this run (the machine's load
  changes between runs, the ratio much less);
- the nearest-prototype search (``_winners``, the entropy checkpoints' and ``predict``'s
  work) beside main's, over all rows, in alternation;
- a whole fit as the pipeline's mcng1 runs it (literal rule, 117 210 steps, 50 entropy
  checkpoints), with the current kernels and with main's in their place;
- the plain-numpy reference and MiniSom, slow, so on fewer steps, once each.

Prints, does not assert.

    .venv/bin/python benchmarks/bench_gas.py [kernel_steps] [reps]
"""

from __future__ import annotations

import contextlib
import datetime
import os
import platform
import statistics
import sys
import time
from collections.abc import Callable, Iterator
from pathlib import Path

import numba
import numpy as np

try:
    from minisom import MiniSom  # the ``bench`` extra
except ImportError:
    MiniSom = None

from mcng.learning import gas
from mcng.learning.gas import NeuralGas, draw_indices

sys.path.insert(0, str(Path(__file__).resolve().parents[1] / "tests" / "unit"))
import gas_baseline
from ng_reference import robot_like_data, train_reference

N_UNITS = 30
M, D_EFF = 2 / 3, 3.0
SCHEDULE = {"lambda_initial": 15.0, "lambda_final": 0.01, "eps_initial": 0.5, "eps_final": 0.005}
# The nearest-prototype kernel's name (it may become public).
WINNERS = "winners" if hasattr(gas, "winners") else "_winners"


def baseline_train(X: np.ndarray, sample_idx: np.ndarray, W: np.ndarray, t_start: int,
                   t_stop: int, schedule: gas.Schedule, control: gas.ControlRule,
                   state: gas.ControlState, _weight: np.ndarray) -> tuple[int, float]:
    """The frozen kernel behind the current kernel's arguments (it has no utility rule, so
    no weights)."""
    return gas_baseline._train_kernel(X, sample_idx, W, t_start, t_stop, *schedule, *control,
                                      *state)


def train(kernel: Callable, X: np.ndarray, steps: int) -> tuple[np.ndarray, tuple]:
    """One smoothed-control run of ``kernel`` over all ``steps``, from a fresh state."""
    init_idx, sample_idx = draw_indices(len(X), N_UNITS, steps, 0)
    W = X[init_idx].copy()
    state = gas.ControlState.start(N_UNITS)
    schedule = gas.Schedule(float(max(steps - 1, 1)), SCHEDULE["lambda_initial"],
                            SCHEDULE["lambda_final"], SCHEDULE["eps_initial"],
                            SCHEDULE["eps_final"])
    rule = gas.ControlRule(gas._MODE["smoothed"], M, D_EFF, 0.9, 0.05, 0.0)
    sums = kernel(X, sample_idx, W, 0, steps, schedule, rule, state, gas._NO_WEIGHTS)
    return W, (sums, *state)


def timed(fn: Callable[[], object]) -> tuple[float, float, object]:
    wall, cpu = time.perf_counter(), time.process_time()
    out = fn()
    return time.perf_counter() - wall, time.process_time() - cpu, out


def alternate(fns: dict[str, Callable[[], object]], reps: int) -> dict[str, dict]:
    """Run each of ``fns`` ``reps`` times, in alternating order; wall and CPU times."""
    runs = {name: {"wall": [], "cpu": [], "out": None} for name in fns}
    names = list(fns)
    for r in range(reps):
        for name in names if r % 2 == 0 else names[::-1]:
            wall, cpu, out = timed(fns[name])
            runs[name]["wall"].append(wall)
            runs[name]["cpu"].append(cpu)
            runs[name]["out"] = out
    return runs


def rates(run: dict, work: float) -> dict[str, float]:
    """Work per second from the fastest and the median run, wall and CPU."""
    return {f"{clock} {how}": work / stat(run[clock])
            for clock in ("wall", "cpu") for how, stat in (("min", min),
                                                             ("median", statistics.median))}


def print_rates(label: str, runs: dict[str, dict], work: float, unit: str,
                per_run: bool = False) -> dict:
    """The table of rates (or, with ``per_run``, seconds per run) and the same-run ratio of
    the first entry over the second."""
    table = {name: rates(run, work) for name, run in runs.items()}
    cols = list(next(iter(table.values())))
    shown = {name: {c: (1.0 / v if per_run else v) for c, v in row.items()}
             for name, row in table.items()}
    fmt = "{:15.2f}" if per_run else "{:15,.0f}"
    print(f"{label}\n  {'':26s}" + "".join(f"{c:>15s}" for c in cols) + f"   ({unit})")
    for name, row in shown.items():
        print(f"  {name:26s}" + "".join(fmt.format(row[c]) for c in cols))
    new, old = table.values()
    print(f"  {'speed-up (same run)':26s}" + "".join(f"{new[c] / old[c]:14.2f}x" for c in cols))
    return table


def cpu_name() -> str:
    with contextlib.suppress(OSError):
        for line in Path("/proc/cpuinfo").read_text().splitlines():
            if line.startswith("model name"):
                return line.split(":", 1)[1].strip()
    return platform.machine()


@contextlib.contextmanager
def baseline_kernels() -> Iterator[None]:
    """``mcng.learning.gas`` with main's frozen kernels in place of the current ones."""
    saved = gas._train_kernel, getattr(gas, WINNERS)
    gas._train_kernel = baseline_train
    setattr(gas, WINNERS, gas_baseline._winners)
    try:
        yield
    finally:
        gas._train_kernel = saved[0]
        setattr(gas, WINNERS, saved[1])


# Issue 13's aim for the kernel with control, N = 30, d = 8, on this machine.
RATE_GOAL = 2_000_000


def main() -> None:
    kernel_steps = int(sys.argv[1]) if len(sys.argv) > 1 else 390_700
    reps = int(sys.argv[2]) if len(sys.argv) > 2 else 7
    slow_steps = 20_000
    X = np.ascontiguousarray(robot_like_data(), dtype=np.float64)
    print(f"{datetime.date.today()}  {cpu_name()}, {os.cpu_count()} CPUs, "
          f"Python {sys.version.split()[0]}, numba {numba.__version__}")
    print(f"data: {X.shape[0]} x {X.shape[1]}, N = {N_UNITS} units, smoothed control "
          f"(m = 2/3, d_eff = 3), lambda 15 -> 0.01, eps 0.5 -> 0.005")

    for kernel in (gas._train_kernel, baseline_train):
        train(kernel, X, 1000)  # compile (or load the cache) outside the timing
    runs = alternate({"mcng kernel": lambda: train(gas._train_kernel, X, kernel_steps),
                      "main's kernel (frozen)": lambda: train(baseline_train, X,
                                                              kernel_steps)}, reps)
    table = print_rates(f"\nNG training kernel, {kernel_steps} steps, {reps} runs each, "
                        "alternating:", runs, kernel_steps, "steps/s")
    (W_new, state_new), (W_old, state_old) = (run["out"] for run in runs.values())
    same = W_new.tobytes() == W_old.tobytes() and all(
        np.array_equal(a, b) for a, b in zip(state_new[1:], state_old[1:], strict=True)
    ) and state_new[0] == state_old[0]
    print(f"  results bit-identical: {'yes' if same else 'NO'}")
    ratio = table["mcng kernel"]["cpu median"] / table["main's kernel (frozen)"]["cpu median"]
    print(f"  goal >= 1.6x main's kernel in the same run (CPU, median): "
          f"{'met' if ratio >= 1.6 else 'NOT met'} ({ratio:.2f}x)")
    fastest = table["mcng kernel"]["cpu min"]
    print(f"  goal >= {RATE_GOAL:,.0f} steps/s (issue 13; CPU, fastest run): "
          f"{'met' if fastest >= RATE_GOAL else 'NOT met'} ({fastest:,.0f})")

    winners_new, winners_old = getattr(gas, WINNERS), gas_baseline._winners
    winners_reps = 5 * reps
    runs = alternate({"mcng _winners": lambda: winners_new(X, W_new),
                      "main's _winners (frozen)": lambda: winners_old(X, W_new)},
                     winners_reps)
    print_rates(f"\nnearest prototype of every row ({X.shape[0]} rows x {N_UNITS} units), "
                f"{winners_reps} calls each, alternating:", runs, X.shape[0], "rows/s")
    labels_new, labels_old = (run["out"] for run in runs.values())
    print(f"  winners identical: {'yes' if np.array_equal(labels_new, labels_old) else 'NO'}")

    fit_params = {"n_units": N_UNITS, "steps": 117_210, "control": "literal", "m": M,
                  "d_eff": D_EFF, "entropy_checkpoints": 50, "random_state": 0, **SCHEDULE}

    def fit_baseline() -> NeuralGas:
        with baseline_kernels():
            return NeuralGas(**fit_params).fit(X)

    fit_reps = max(2, reps // 2)
    runs = alternate({"mcng kernels": lambda: NeuralGas(**fit_params).fit(X),
                      "main's kernels (frozen)": fit_baseline}, fit_reps)
    print_rates(f"\na fit as mcng1's (literal, 117210 steps, 50 entropy checkpoints), "
                f"{fit_reps} fits each, alternating:", runs, 1.0, "s per fit", per_run=True)
    fit_new, fit_old = (run["out"] for run in runs.values())
    print("  fits bit-identical: "
          f"{'yes' if fit_new.prototypes_.tobytes() == fit_old.prototypes_.tobytes() else 'NO'}")

    def reference() -> None:
        init_idx, sample_idx = draw_indices(len(X), N_UNITS, slow_steps, 0)
        train_reference(X, init_idx, sample_idx, m=M, d_eff=D_EFF, **SCHEDULE)

    def minisom() -> None:
        som = MiniSom(5, 6, X.shape[1], sigma=1.5, learning_rate=0.5, random_seed=0)
        som.random_weights_init(X)
        som.train(X, slow_steps, random_order=True)

    ours = table["mcng kernel"]["wall median"]
    print(f"\nslower implementations, {slow_steps} steps once each (wall):")
    slower = [("numpy reference", reference)]
    if MiniSom is None:
        print("  MiniSom is not installed (pip install -e '.[bench]'): left out")
    else:
        slower.append(("MiniSom 5x6 train", minisom))
    for name, fn in slower:
        rate = slow_steps / timed(fn)[0]
        print(f"  {name:26s}{rate:15,.0f} steps/s  -> the mcng kernel (median) is "
              f"{ours / rate:,.0f}x faster")


if __name__ == "__main__":
    main()
