"""Measuring the magnification exponent α' of a (controlled) Neural Gas on known densities.

The theory (paper eqs. 4.1, 4.6, 4.7): the prototypes' point density ρ follows ρ ∝ P^α' with
α' = d/(d+2) · (m+1).  We check it directly.  The gas is trained on samples of a known,
smooth, non-uniform density on the unit cube — a truncated exponential ramp
p(x) = κ e^{κx} / (e^κ − 1) in 1-D (κ = 2: the density varies 7.4-fold) and the separable
product p(x) p(y) in 2-D — then

* the point density at each prototype is the inverse volume of its Voronoi cell: in 1-D
  2 / (w_{i+1} − w_{i−1}) between sorted neighbours; in 2-D one over the cell's area,
  counted on a fine grid over the square;
* units next to the boundary are excluded (in 1-D the two outermost on each side, in 2-D
  every unit whose cell touches the square's edge): NG theory holds in the interior;
* α' is the slope of the least-squares line of log ρ_i against log P(w_i).

Protocol, and why.  The theory describes the stationary state of the gas with an active
neighbourhood: the local learning rate acts through the neighbourhood (eq. 4.4).  As λ → 0
only the winner moves; a rate that is constant over a neuron's cell cannot shift its fixed
point (the cell's centroid), so a map under the smoothed rule slowly relaxes towards the
uncontrolled exponent.  With λ_f = 0.01, α' of the smoothed rule for m = 2 in 1-D (N = 30,
3 seeds) is 0.99 after 117 210 steps, 0.81 after 390 700 and 0.68 after 900 000 (the default
config's case); at λ_f = 1 the result no longer depends on the number of steps, and what
remains is a finite-size bias that vanishes as N grows (1-D, m = 2: ≈ 1.07 at N = 30, ≈ 1.01
at N = 100; m = 0: 0.35 and 0.33).  The literal rule weights each sample by
its own 1/‖v − w_s‖^(d·m), which does move a winner's fixed point, but for d·m = 2 in 1-D and
2-D that weight has no finite mean over a cell, so the cap ε_max shapes the result.  Every
case is therefore measured under both rules (``control``) and at both ends of the schedule
(``lambda_final``); :func:`theory_claimed` names the rows on which the theory is claimed to
hold.  Without ``steps`` a case trains ``STEPS_PER_UNIT`` steps per unit.  (The robot's nets
take their λ_f from the config, not from here: the paper's literal nets 0.01, the smoothed
nets 1.)
"""

from __future__ import annotations

from collections.abc import Iterable, Mapping
from dataclasses import asdict, dataclass, field
from typing import Any

import numpy as np
import pandas as pd

from mcng.experiment.verdicts import NOT_SUPPORTED, SUPPORTED
from mcng.learning.gas import NeuralGas, winners

RAMP_KAPPA = 2.0
MEASUREMENT_LAMBDA_FINAL = 1.0
# How far a measured exponent may lie from α(m+1) and still agree with the theory: the
# finite-size bias at N = 30 (1-D, m = 2: 1.07) fits inside, a miss of the kind the literal
# rule shows (0.55 for 1) does not.
THEORY_TOLERANCE = 0.1
STEPS_PER_UNIT = 20_000
_N_SAMPLES = 50_000
_GRID = 400


@dataclass(frozen=True)
class MagnificationResult:
    """One measurement: the exponent over ``seeds`` replicates, with its spread."""

    dim: int
    control: str
    m: float
    n_units: int
    steps: int
    lambda_final: float
    alpha_theory: float
    alpha_measured: float
    alpha_std: float
    entropy: float
    entropy_max: float
    replicates: int
    seeds: tuple[int, ...]
    alpha_per_seed: tuple[float, ...] = field(default=())
    capped_fraction: float = 0.0
    units_fitted: float = 0.0
    # Replicates whose prototypes left the unit cube (possible only with no cap on the
    # literal rule's rate, which may then exceed 1): no density to fit, α' NaN for them.
    diverged: int = 0

    def as_row(self) -> dict[str, Any]:
        row = asdict(self)
        row["seeds"] = " ".join(str(s) for s in self.seeds)
        row["alpha_per_seed"] = " ".join(f"{a:.4f}" for a in self.alpha_per_seed)
        return row


def ramp_density(x: np.ndarray, kappa: float = RAMP_KAPPA) -> np.ndarray:
    """The separable density on the unit cube: ∏_j κ e^{κ x_j} / (e^κ − 1); x is (n, d)."""
    x = np.atleast_2d(x)
    return np.prod(kappa * np.exp(kappa * x) / np.expm1(kappa), axis=1)


def sample_ramp(
    rng: np.random.Generator, n: int, dim: int, kappa: float = RAMP_KAPPA
) -> np.ndarray:
    """``n`` samples of :func:`ramp_density` in ``dim`` dimensions (inverse-CDF per axis)."""
    u = rng.random((n, dim))
    return np.log1p(u * np.expm1(kappa)) / kappa


# The fewest units whose map leaves enough interior units to fit an exponent (three): in 1-D
# exactly N - 4 units are interior; in 2-D the number of cells off the edge varies with the
# seed, and 25 units gave enough in every seed tried (20 failed in 1 of 5).
MIN_UNITS = {1: 7, 2: 25}


def alpha_theory(dim: int, m: float) -> float:
    """α' = d/(d+2) · (m+1) (eq. 4.7)."""
    return dim / (dim + 2.0) * (m + 1.0)


def point_density(prototypes: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """(indices of interior units, their point density) for prototypes in the unit cube.

    1-D: 2 / (w_{i+1} − w_{i−1}), excluding the two outermost units on each side.
    2-D: 1 / Voronoi cell area (counted on a grid), excluding cells that touch the edge.
    """
    dim = prototypes.shape[1]
    if dim == 1:
        order = np.argsort(prototypes[:, 0], kind="stable")
        w = prototypes[order, 0]
        rho = 2.0 / (w[2:] - w[:-2])
        return order[2:-2], rho[1:-1]
    if dim == 2:
        return _voronoi_density_2d(prototypes)
    raise ValueError(f"point_density supports dim 1 and 2, got {dim}")


def _voronoi_density_2d(prototypes: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    centres = (np.arange(_GRID) + 0.5) / _GRID
    gx, gy = np.meshgrid(centres, centres, indexing="ij")
    owner = winners(np.column_stack([gx.ravel(), gy.ravel()]), prototypes).reshape(_GRID, _GRID)
    area = np.bincount(owner.ravel(), minlength=len(prototypes)) / owner.size
    edge = np.unique(np.concatenate([owner[0], owner[-1], owner[:, 0], owner[:, -1]]))
    interior = np.setdiff1d(np.flatnonzero(area > 0), edge)
    return interior, 1.0 / area[interior]


def fit_exponent(prototypes: np.ndarray, kappa: float = RAMP_KAPPA) -> tuple[float, int]:
    """Slope of log ρ against log P over the interior units, and how many units were fitted."""
    idx, rho = point_density(prototypes)
    if idx.size < 3:
        raise ValueError(f"only {idx.size} interior units: too few to fit an exponent")
    log_p = np.log(ramp_density(prototypes[idx], kappa))
    slope = np.polyfit(log_p, np.log(rho), 1)[0]
    return float(slope), int(idx.size)


def measure_magnification(
    dim: int,
    m: float,
    control: str = "smoothed",
    n_units: int = 30,
    steps: int | None = None,
    random_state: int | Iterable[int] = 0,
    lambda_final: float = MEASUREMENT_LAMBDA_FINAL,
    kappa: float = RAMP_KAPPA,
    **gas_params: Any,
) -> MagnificationResult:
    """Train gases on the ramp density and measure α' (averaged over seeds if several).

    ``control`` is the rule (``"literal"`` or ``"smoothed"``; ``"none"`` needs m = 0);
    ``random_state`` is a seed or an iterable of seeds (one replicate each); ``steps``
    defaults to ``STEPS_PER_UNIT · n_units``; ``gas_params`` go to :class:`NeuralGas`
    (``d_eff`` defaults to ``dim``).
    """
    if dim not in (1, 2):
        raise ValueError(f"dim must be 1 or 2, got {dim}")
    if n_units < MIN_UNITS[dim]:
        raise ValueError(f"n_units must be at least {MIN_UNITS[dim]} in {dim}-D (enough "
                         f"interior units to fit an exponent), got {n_units}")
    seeds = (random_state,) if isinstance(random_state, int | np.integer) else tuple(random_state)
    if not seeds:
        raise ValueError("random_state must give at least one seed")
    steps = STEPS_PER_UNIT * n_units if steps is None else steps
    gas_params = {"d_eff": float(dim), **gas_params}

    alphas, entropies, capped, fitted = [], [], [], []
    for seed in seeds:
        rng = np.random.default_rng([int(seed), dim])
        X = sample_ramp(rng, _N_SAMPLES, dim, kappa)
        X_eval = sample_ramp(rng, _N_SAMPLES, dim, kappa)
        gas = NeuralGas(n_units=n_units, steps=steps, control=control, m=m,
                        lambda_final=lambda_final, random_state=rng, **gas_params)
        gas.fit(X, X_eval=X_eval)
        if left_the_cube(gas.prototypes_):
            alpha, n_fit = np.nan, 0
        else:
            alpha, n_fit = fit_exponent(gas.prototypes_, kappa)
        alphas.append(alpha)
        fitted.append(n_fit)
        entropies.append(gas.winner_entropy(X_eval))
        capped.append(gas.capped_fraction_)

    fits = np.asarray(alphas)[np.isfinite(alphas)]
    return MagnificationResult(
        dim=dim, control=control, m=float(m), n_units=n_units, steps=steps,
        lambda_final=float(lambda_final),
        alpha_theory=alpha_theory(dim, m),
        alpha_measured=float(np.mean(fits)) if fits.size else np.nan,
        alpha_std=float(np.std(fits, ddof=1)) if fits.size > 1 else 0.0,
        entropy=float(np.mean(entropies)), entropy_max=float(np.log(n_units)),
        replicates=len(seeds), seeds=tuple(int(s) for s in seeds),
        alpha_per_seed=tuple(alphas), capped_fraction=float(np.mean(capped)),
        units_fitted=float(np.mean(fitted)), diverged=len(alphas) - int(fits.size),
    )


def left_the_cube(prototypes: np.ndarray) -> bool:
    """Whether a prototype lies outside the unit cube, the support of every known density.

    A Neural Gas step moves a prototype a fraction at most 1 of the way to its input, so it
    stays in the inputs' convex hull; only a rate above 1 (the literal rule without a cap)
    carries it out, and then the map is no longer a map of the density.
    """
    return bool(np.any(~np.isfinite(prototypes)) or np.any(prototypes < 0.0)
                or np.any(prototypes > 1.0))


def theory_claimed(table: pd.DataFrame) -> pd.Series:
    """The rows of a magnification table on which α' = α(m+1) is claimed to hold.

    Every row with m = 0 (every rule is then the plain NG), and the smoothed rule at the end
    of the schedule where the theory's stationary state holds (λ_f = MEASUREMENT_LAMBDA_FINAL).
    Not the smoothed rule at small λ_f (the control fades as λ → 0) nor the literal rule with
    m ≠ 0, whose single-sample bracket has no finite mean for d_eff ≤ 2 (E[1/‖v − w‖²]
    diverges), so that the cap ε_max, not eq. 4.7, sets what it reaches.
    """
    plain = table["m"] == 0.0
    smoothed = (table["control"] == "smoothed") & np.isclose(table["lambda_final"],
                                                              MEASUREMENT_LAMBDA_FINAL)
    return plain | smoothed


def magnification_table(
    cases: Iterable[Mapping[str, Any]],
    random_state: int | Iterable[int] = (0, 1, 2),
    **defaults: Any,
) -> pd.DataFrame:
    """One row per case (a mapping of :func:`measure_magnification` arguments, at least
    ``dim`` and ``m``); ``defaults`` apply to every case unless the case overrides them."""
    rows = []
    for case in cases:
        kwargs = {"random_state": random_state, **defaults, **case}
        rows.append(measure_magnification(**kwargs).as_row())
    return pd.DataFrame(rows)


def magnification_verdicts(table: pd.DataFrame) -> list[dict]:
    """The theory's claim α' = α(m + 1), case by case and rule by rule (within
    ±THEORY_TOLERANCE), as rows in the columns of :data:`mcng.experiment.verdicts.VERDICT_COLUMNS`;
    the unit is the replicate.  Every row of the table is judged; the test says whether the theory
    is claimed to hold on it (:func:`theory_claimed`)."""
    rows = []
    claimed = theory_claimed(table).to_numpy()
    for row, on_claim in zip(table.itertuples(index=False), claimed, strict=True):
        error = abs(row.alpha_measured - row.alpha_theory)
        where = ("the theory is claimed to hold here" if on_claim
                 else "outside the cases the theory is claimed for")
        rows.append({
            "id": f"magnification_{row.control}_lambda{row.lambda_final:g}_{row.dim}d_m{row.m:g}",
            "section": "4 (theory)",
            "claim": (f"Magnification exponent α' = α(m+1) in {row.dim}-D with m = {row.m:g}, "
                      f"{row.control} rule, λ_f = {row.lambda_final:g}"),
            "paper": f"α' = {row.alpha_theory:.3f}",
            "test": f"mean over replicates within ±{THEORY_TOLERANCE:g} of the theory ({where})",
            "unit": "replicate", "unit_count": int(row.replicates),
            "observed": f"measured {row.alpha_measured:.3f} ± {row.alpha_std:.3f}, theory "
                        f"{row.alpha_theory:.3f}; entropy {row.entropy:.4f} of "
                        f"{row.entropy_max:.4f}; {100 * row.capped_fraction:.2f} % of steps at "
                        "the cap",
            "effect": float(row.alpha_measured), "effect_low": np.nan, "effect_high": np.nan,
            "p_value": np.nan,
            "verdict": SUPPORTED if error <= THEORY_TOLERANCE else NOT_SUPPORTED,
        })
    return rows
