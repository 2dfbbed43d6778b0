"""What a run's seeds can detect: power of the seed-level test, as a normal-theory estimate.

The exact sign-flip test of a mean over n seeds (:func:`mcng.experiment.seedstats.sign_flip_p`)
has no closed-form power.  For its power this module uses the one-sample t-test's
(``statsmodels.stats.power.TTestPower``, one-sided), an approximation stated as such: the
permutation test of a mean and the t-test agree in large samples (Fisher's randomisation
argument), and the per-seed spread ``sd`` is the observed one, taken as the truth.  One
exact bound is added: with n seeds the smallest sign-flip p-value is 2^-n, so below
:func:`min_seeds` seeds no effect at all can be detected, whatever the t-test says.
"""

from __future__ import annotations

from collections.abc import Iterable, Mapping
from typing import TYPE_CHECKING, Any

import numpy as np

from mcng.experiment.claims import DEFAULT_MARGIN, DEFAULT_THRESHOLD
from mcng.experiment.verdicts import UNDECIDABLE

if TYPE_CHECKING:
    import pandas as pd

    from mcng.experiment.seedstats import SeedTest

POWER = 0.8
# Beyond this many seeds the search stops: the effect is too small to be worth seeds.
MAX_SEEDS = 10**6
# A spread this small relative to the effect is rounding (the same rate in every seed).
_NO_SPREAD = 1e-12


def min_seeds(level: float) -> int:
    """The fewest seeds at which the exact sign-flip test can reach ``p < level`` (2^-n)."""
    if not 0 < level < 1:
        raise ValueError(f"level must lie in (0, 1), got {level!r}")
    n = 2
    while 2.0 ** -n >= level:
        n += 1
    return n


def detectable_effect(sd: float, n: int, level: float, power: float = POWER) -> float:
    """The smallest mean effect (distance from the null, in the claimed direction) that a
    one-sided test at ``level`` detects with ``power`` over ``n`` seeds of spread ``sd``.

    nan below :func:`min_seeds` seeds (no effect can be detected) or without a spread
    (``n < 2``); 0 when the seeds do not vary (any effect shows in every seed).
    """
    if n < max(2, min_seeds(level)) or not np.isfinite(sd):
        return np.nan
    if sd <= _NO_SPREAD:
        return 0.0
    from statsmodels.stats.power import TTestPower

    d = TTestPower().solve_power(effect_size=None, nobs=n, alpha=level, power=power,
                                 alternative="larger")
    return float(d) * float(sd)


def seeds_needed(effect: float, sd: float, level: float, power: float = POWER) -> float:
    """The seeds a one-sided test at ``level`` needs to detect ``effect`` (the observed
    distance from the null, positive in the claimed direction) with ``power`` at spread ``sd``.

    nan when the effect is not in the claimed direction (no number of seeds helps) or the
    spread is unknown; at least :func:`min_seeds`; inf beyond :data:`MAX_SEEDS`.
    """
    if not (np.isfinite(effect) and np.isfinite(sd)) or effect <= 0:
        return np.nan
    floor = min_seeds(level)
    if sd <= _NO_SPREAD * effect:
        return float(floor)
    from statsmodels.stats.power import TTestPower

    def enough(n: int) -> bool:
        return float(TTestPower().power(effect_size=effect / sd, nobs=float(n), alpha=level,
                                        alternative="larger")) >= power

    # The power grows with n: double up to enough seeds, then bisect to the fewest.
    low, high = floor - 1, floor
    while not enough(high):
        if high > MAX_SEEDS:
            return np.inf
        low, high = high, 2 * high
    while high - low > 1:
        middle = (low + high) // 2
        low, high = (low, middle) if enough(middle) else (middle, high)
    return float(high)


def family_level(confidence: float, judged: int) -> float:
    """The one-sided level at which the power of a claim in a family of ``judged`` claims is
    stated: Bonferroni's, (1 - confidence) / 2 / judged, which Holm's procedure always meets."""
    return (1.0 - confidence) / 2.0 / max(1, int(judged))


def power_columns(result: SeedTest, level: float, verdict: str) -> dict[str, float]:
    """For a claim left undecided: the effect its seeds detect at 80 % power at ``level`` (a
    distance from the null in the claimed direction) and the seeds the observed effect
    would need; nan for a decided claim (its ``verdict``, after any adjustment)."""
    if verdict != UNDECIDABLE:
        return {"detectable_effect": np.nan, "seeds_needed": np.nan}
    values = np.asarray(result.values, dtype=float)
    sd = float(values.std(ddof=1)) if values.size > 1 else np.nan
    toward = (result.effect - result.null) * (1.0 if result.direction == "greater" else -1.0)
    return {"detectable_effect": detectable_effect(sd, result.n, level),
            "seeds_needed": seeds_needed(toward, sd, level)}


def material_undecided(verdicts: pd.DataFrame,
                       claims: Iterable[Mapping[str, Any]]) -> list[tuple[str, float, float]]:
    """The ``verdicts`` rows (a claims table) of the ``claims`` with a finite ``seeds_needed``
    whose observed distance from the claim's null (a rate claim's ``threshold``, a
    comparison's 0) is at least the smallest effect that matters, as ``(id, effect,
    seeds_needed)``, most seeds first.

    The smallest effect that matters is a comparison's ``margin`` and, for a rate claim, the
    claims' default margin (:data:`mcng.experiment.claims.DEFAULT_MARGIN`): a rate observed
    within it of its threshold (0.47 against 0.5) says no more than "about even", and would
    need seeds out of proportion to it (1632 for that one).
    """
    bounds = {c["id"]: (float(c.get("threshold", DEFAULT_THRESHOLD)), DEFAULT_MARGIN)
              if c["kind"] == "rate" else (0.0, float(c.get("margin", DEFAULT_MARGIN)))
              for c in claims}
    rows = []
    for row in verdicts.to_dict("records"):
        if row["id"] not in bounds or not np.isfinite(row.get("seeds_needed", np.nan)):
            continue
        null, margin = bounds[row["id"]]
        # The effects are written rounded: a margin met to 1e-9 is met.
        if abs(float(row["effect"]) - null) >= margin - 1e-9:
            rows.append((str(row["id"]), float(row["effect"]), float(row["seeds_needed"])))
    return sorted(rows, key=lambda item: -item[2])


def seeds_for_power(verdicts: pd.DataFrame, claims: Iterable[Mapping[str, Any]]) -> int:
    """The seeds a run needs so that every undecided claim whose observed effect matters
    (:func:`material_undecided`) would be detected at 80 % power: their largest
    ``seeds_needed``; 0 when no claim qualifies."""
    return int(max([0.0, *(seeds for _, _, seeds in material_undecided(verdicts, claims))]))


def main(argv: list[str] | None = None) -> int:
    """Print the seeds a run's claims table asks for, and the claims behind the number."""
    import argparse

    import pandas as pd

    from mcng.experiment.claims import load_claims

    parser = argparse.ArgumentParser(
        prog="python -m mcng.experiment.power",
        description="The seeds for config/power.yaml, from a run's claims table.")
    parser.add_argument("claims_table", help="the run's reports/tables/claims.csv")
    parser.add_argument("claims_file",
                        help="its behaviour claims (data/paper/behaviour_claims.yaml)")
    args = parser.parse_args(argv)
    verdicts = pd.read_csv(args.claims_table)
    claims = load_claims(args.claims_file)
    print(f"seeds: {seeds_for_power(verdicts, claims)}")
    for claim_id, effect, seeds in material_undecided(verdicts, claims):
        print(f"  {claim_id:45s} {seeds:8.0f}  (effect {effect:+.3f})")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
