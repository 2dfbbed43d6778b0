"""Point sets of known correlation dimension, for testing and benchmarking estimators.

Each generator takes the number of points ``n`` and a ``numpy.random.Generator`` and returns
an ``(n, features)`` array; the same generator state gives the same points.

=====================  =========  ==========================================================
set                    D₂         notes
=====================  =========  ==========================================================
``cube(n, rng, d)``    d          uniform in [0, 1]^d; estimates are biased low by the faces
``circle``             1          unit circle, randomly rotated into 8-D
``sphere``             2          unit 2-sphere, randomly rotated into 8-D
``henon``              ≈ 1.21     Hénon map a = 1.4, b = 0.3 [Grassberger & Procaccia 1983]
``lorenz``             ≈ 2.05     Lorenz attractor (σ = 10, ρ = 28, β = 8/3) sampled every
                                  ``dt``; a flow, so use a Theiler window (10 at dt = 0.05)
=====================  =========  ==========================================================

``KNOWN_SETS`` lists them with their true dimension and the Theiler window they need.
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass
from functools import partial

import numpy as np
from scipy.integrate import solve_ivp
from scipy.stats import special_ortho_group

HENON_D2 = 1.21
LORENZ_D2 = 2.05


def embed(points: np.ndarray, dim: int, rng: np.random.Generator) -> np.ndarray:
    """Pad to ``dim`` coordinates and rotate at random, so no axis is special."""
    padded = np.zeros((len(points), dim))
    padded[:, :points.shape[1]] = points
    return padded @ special_ortho_group.rvs(dim, random_state=rng).T


def cube(n: int, rng: np.random.Generator, d: int) -> np.ndarray:
    """``n`` points uniform in the unit cube [0, 1]^d (dimension ``d``)."""
    return rng.random((n, d))


def circle(n: int, rng: np.random.Generator) -> np.ndarray:
    """``n`` points uniform on the unit circle, randomly rotated into 8-D (dimension 1)."""
    angle = rng.uniform(0.0, 2 * np.pi, n)
    return embed(np.column_stack([np.cos(angle), np.sin(angle)]), 8, rng)


def sphere(n: int, rng: np.random.Generator) -> np.ndarray:
    """``n`` points uniform on the unit 2-sphere, randomly rotated into 8-D (dimension 2)."""
    directions = rng.standard_normal((n, 3))
    return embed(directions / np.linalg.norm(directions, axis=1, keepdims=True), 8, rng)


def henon(n: int, rng: np.random.Generator, a: float = 1.4, b: float = 0.3) -> np.ndarray:
    """``n`` successive points of the Hénon map (D₂ ≈ 1.21), after 1 000 steps of transient."""
    x, y = rng.uniform(-0.1, 0.1, 2)
    orbit = np.empty((n, 2))
    for step in range(-1000 - n, 0):  # the first 1 000 steps fall onto the attractor
        x, y = 1.0 - a * x * x + y, b * x
        if step >= -n:
            orbit[step + n] = x, y
    return orbit


def lorenz(n: int, rng: np.random.Generator, dt: float = 0.05) -> np.ndarray:
    """``n`` states of the Lorenz attractor (D₂ ≈ 2.05) every ``dt``, after 20 time units.

    The start is (1, 1, 20) plus standard normal noise; integrated with LSODA at
    rtol = atol = 1e-8.
    """
    def field(_t: float, state: np.ndarray) -> list[float]:
        x, y, z = state
        return [10.0 * (y - x), x * (28.0 - z) - y, x * y - 8.0 / 3.0 * z]

    transient = 20.0  # time units, long enough to forget the start
    times = transient + dt * np.arange(n)
    start = np.array([1.0, 1.0, 20.0]) + rng.normal(0.0, 1.0, 3)
    solution = solve_ivp(field, (0.0, times[-1]), start, t_eval=times, method="LSODA",
                         rtol=1e-8, atol=1e-8)
    if not solution.success:
        raise RuntimeError(f"Lorenz integration failed: {solution.message}")
    return solution.y.T


@dataclass(frozen=True)
class KnownSet:
    """A point set of known correlation dimension and the Theiler window it needs."""

    name: str
    true_dimension: float
    generate: Callable[[int, np.random.Generator], np.ndarray]
    theiler_window: int = 0


KNOWN_SETS: tuple[KnownSet, ...] = (
    *(KnownSet(f"cube d={d}", float(d), partial(cube, d=d)) for d in range(1, 6)),
    KnownSet("circle in 8-D", 1.0, circle),
    KnownSet("2-sphere in 8-D", 2.0, sphere),
    KnownSet("Henon map", HENON_D2, henon),
    KnownSet("Lorenz", LORENZ_D2, lorenz, theiler_window=10),
)
