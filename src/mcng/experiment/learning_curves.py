"""Learning curves: behaviour and winner entropy against the environment steps a robot lived.

The paper's complaint about the magnification-controlled NG (its section 6) is one of time:
with the net trained on a closed data set, "behavior may be generated only after a great number
of learning steps".  A net that learns its map while acting (an *acting* net, compared with the
closed-set net its config names in ``closed``) answers it if it gets to the closed-set net's
behaviour sooner.  Each seed's ``learning_curve`` stage freezes every net at the same
checkpoints (environment steps lived) and tries it from both starts; this module reads those
per-seed rows (:data:`PER_SEED_COLUMNS`) and

* :func:`learning_curves_table`: per net, checkpoint and side (and both sides pooled), the
  mean over seeds of the per-seed collision rate, of the winner entropy and of the collisions
  lived, with intervals over seeds; per acting net, the seed-paired difference of its rate and
  its closed net's;
* :func:`steps_to_reach_table` and :func:`steps_verdicts`: the claim "learning while acting
  reaches the closed-set net's collision rate in fewer environment steps" (``docs/method.md``,
  *The learning curves and their claim*), judged per seed like every claim
  (:func:`mcng.experiment.seedstats.seed_test`).

The seed is the unit of replication: a seed's nets share its random walk, starts and noise.
"""

from __future__ import annotations

from collections.abc import Mapping
from typing import Any

import numpy as np
import pandas as pd

from mcng.experiment.claims import DEFAULT_MARGIN
from mcng.experiment.curve_rows import PER_SEED_COLUMNS, SIDES
from mcng.experiment.multiplicity import holm_adjusted
from mcng.experiment.seedstats import INTERVAL, bootstrap_mean_interval, seed_test, verdict
from mcng.learning.kinds import BEYOND

# Both sides pooled per seed (collisions over trials): the rate the claim is judged on.
BOTH = "both"
# A net that never reaches the target is counted as reaching it at this many times the last
# checkpoint: later than any net that did, so that never reaching counts against it.
CENSOR_FACTOR = 2.0
# The smallest advantage that matters: one halving of the steps (log2 ratio 1).
STEP_MARGIN = 1.0
# Rates are ratios of counts; a rate equal to the target must not miss it by rounding.
_RATE_TOLERANCE = 1e-12
_PAPER = ("\"This implies that behavior may be generated only after a great number of "
          "learning steps.\"")


def pooled_rates(per_seed: pd.DataFrame) -> pd.DataFrame:
    """The per-seed rows with their collision rate, and per seed, net and checkpoint a row of
    side :data:`BOTH`: the left and right trials pooled (collisions over trials); the entropy
    and the collisions lived belong to the checkpoint, not to a side."""
    missing = [c for c in PER_SEED_COLUMNS if c not in per_seed.columns]
    if missing:
        raise ValueError(f"learning curve rows lack column {missing[0]!r}")
    sides = per_seed.loc[per_seed["side"].isin(SIDES), list(PER_SEED_COLUMNS)]
    pooled = (sides.groupby(["seed", "net", "learning", "steps"], sort=False, as_index=False)
              .agg(trials=("trials", "sum"), collisions=("collisions", "sum"),
                   entropy=("entropy", "first"), lived_collisions=("lived_collisions", "first"))
              .assign(side=BOTH))
    rows = pd.concat([sides, pooled[list(PER_SEED_COLUMNS)]], ignore_index=True)
    return rows.assign(collision_rate=rows["collisions"] / rows["trials"])


def _interval(values: pd.Series, confidence: float, n_bootstrap: int,
              seed: int) -> tuple[float, float]:
    # A fresh generator per interval: a row's interval does not depend on the rows before it.
    present = values.dropna().to_numpy(float)
    return bootstrap_mean_interval(present, confidence, n_bootstrap, np.random.default_rng(seed))


def _mean(values: pd.Series) -> float:
    present = values.dropna()
    return float(present.mean()) if len(present) else np.nan


def seed_rate_differences(rates: pd.DataFrame, acting: str, closed: str) -> pd.DataFrame:
    """Per checkpoint, side and seed (both nets have): ``acting``'s collision rate less
    ``closed``'s (rows of :func:`pooled_rates`)."""
    wide = rates.pivot_table(index=["steps", "side", "seed"], columns="net",
                             values="collision_rate")
    for net in (acting, closed):
        if net not in wide:
            raise ValueError(f"no learning curve of {net!r}")
    return (wide[acting] - wide[closed]).dropna().rename("difference").reset_index()


def learning_curves_table(per_seed: pd.DataFrame, closed: Mapping[str, str],
                          closed_set_end: int, confidence: float = 0.95,
                          n_bootstrap: int = 2000, seed: int = 0) -> pd.DataFrame:
    """One row per net, checkpoint and side (left, right, :data:`BOTH`): the seeds, the trials
    and collisions summed, the mean over seeds of the per-seed collision rate, of the winner
    entropy (nan for a map without units) and of the collisions lived, each mean with its
    interval over seeds; for an acting net (a key of ``closed``, its value the closed-set net
    it is compared with) the mean seed-paired difference of its rate less its closed net's,
    with its interval.  ``closed_set_end`` (the random walk's transitions: where a closed set
    is complete) is carried in every row for the figure.  Every interval draws from
    ``default_rng(seed)``."""
    rates = pooled_rates(per_seed)
    differences = {net: seed_rate_differences(rates, net, reference).set_index(["steps", "side"])
                   for net, reference in closed.items()}
    rows = []
    for (net, learning, steps, side), group in rates.groupby(
            ["net", "learning", "steps", "side"], sort=False):
        row: dict[str, Any] = {
            "net": net, "learning": learning, "closed": closed.get(net, ""),
            "steps": int(steps), "side": side, "seeds": int(group["seed"].nunique()),
            "trials": int(group["trials"].sum()), "collisions": int(group["collisions"].sum())}
        for column in ("collision_rate", "entropy"):
            prefix = column.removesuffix("_rate")
            low, high = _interval(group[column], confidence, n_bootstrap, seed)
            row.update({column: _mean(group[column]), f"{prefix}_low": low,
                        f"{prefix}_high": high})
        row["lived_collisions"] = _mean(group["lived_collisions"])
        low = high = difference = np.nan
        if net in differences and (steps, side) in differences[net].index:
            paired = differences[net].loc[[(steps, side)], "difference"]
            difference = _mean(paired)
            low, high = _interval(paired, confidence, n_bootstrap, seed)
        rows.append({**row, "difference": difference, "difference_low": low,
                     "difference_high": high, "closed_set_end": int(closed_set_end)})
    table = pd.DataFrame(rows)
    ranks = {"_net": table["net"].map({net: i for i, net in
                                       enumerate(dict.fromkeys(table["net"]))}),
             "_side": table["side"].map({side: i for i, side in enumerate((*SIDES, BOTH))})}
    return (table.assign(**ranks).sort_values([*ranks, "steps"], kind="stable")
            .drop(columns=list(ranks)).reset_index(drop=True))


def steps_to_reach(rates: pd.Series, target: float) -> tuple[float, bool]:
    """The first checkpoint (``rates``' index, environment steps) at which the rate is at or
    below ``target``, and False; if none is, :data:`CENSOR_FACTOR` times the last checkpoint,
    and True (censored)."""
    ordered = rates.sort_index()
    reached = ordered.index[ordered.to_numpy(float) <= target + _RATE_TOLERANCE]
    if len(reached):
        return float(reached[0]), False
    return CENSOR_FACTOR * float(ordered.index.max()), True


def steps_to_reach_table(per_seed: pd.DataFrame, closed: Mapping[str, str],
                         margin: float = DEFAULT_MARGIN) -> pd.DataFrame:
    """Per acting net (a key of ``closed``) and seed: the target (the closed net's collision
    rate, both sides pooled, at its full life, the largest checkpoint, plus ``margin``), each
    net's steps to reach it (:func:`steps_to_reach`; the acting net's censored when it never
    does) and ``log2_ratio`` = log2(closed net's steps / acting net's): positive when the
    acting net got there in fewer steps."""
    rates = pooled_rates(per_seed)
    both = rates.loc[rates["side"] == BOTH]
    rows = []
    for acting, reference in closed.items():
        seeds = sorted(set(both.loc[both["net"] == acting, "seed"])
                       & set(both.loc[both["net"] == reference, "seed"]))
        for s in seeds:
            mine = both.loc[both["seed"] == s]
            curve = {net: mine.loc[mine["net"] == net].set_index("steps")["collision_rate"]
                     for net in (acting, reference)}
            full_life = float(curve[reference].sort_index().iloc[-1])
            target = full_life + margin
            steps_closed, _ = steps_to_reach(curve[reference], target)
            steps_acting, censored = steps_to_reach(curve[acting], target)
            rows.append({"net": acting, "closed": reference, "seed": int(s),
                         "full_life_steps": int(curve[reference].index.max()),
                         "closed_full_life_rate": full_life, "target": target,
                         "steps_closed": steps_closed, "steps_acting": steps_acting,
                         "acting_censored": censored,
                         "log2_ratio": float(np.log2(steps_closed / steps_acting))})
    return pd.DataFrame(rows, columns=["net", "closed", "seed", "full_life_steps",
                                       "closed_full_life_rate", "target", "steps_closed",
                                       "steps_acting", "acting_censored", "log2_ratio"])


def claim_id(acting: str, closed: str) -> str:
    """The id of the claim on ``acting`` against ``closed`` in the claims table."""
    return f"learning_{acting}_reaches_{closed}_in_fewer_steps"


def steps_text(value: float) -> str:
    """Steps as the tables' sentences write them (thin-space thousands)."""
    return f"{float(value):,.0f}".replace(",", " ")


def median_steps_text(steps: pd.Series, full_life: int) -> str:
    """The median steps to reach, in words: a median past the full life is no number of steps
    but the censored seeds' (the net never got there in at least half of them)."""
    median = float(np.median(steps))
    return (f"more than {steps_text(full_life)}" if median > full_life
            else steps_text(median))


def steps_verdicts(steps: pd.DataFrame, confidence: float = 0.95, n_bootstrap: int = 2000,
                   seed: int = 0, margin: float = DEFAULT_MARGIN) -> list[dict[str, Any]]:
    """Per acting net of a :func:`steps_to_reach_table`, the verdict row (the columns of
    :data:`mcng.experiment.verdicts.VERDICT_COLUMNS`) of "learning while acting reaches the
    closed-set net's collision rate in fewer environment steps": the per-seed log2 ratio
    against 0, one-sided (greater), with the smallest advantage that matters one halving
    (:data:`STEP_MARGIN`); Holm-adjusted over the rows made here, in the family
    :data:`mcng.learning.kinds.BEYOND` (the claims stage adjusts again over the family's rows
    from every source: :func:`mcng.experiment.verdicts.merge_verdicts`)."""
    rows, tests = [], []
    for (acting, reference), group in steps.groupby(["net", "closed"], sort=False):
        values = group["log2_ratio"].to_numpy(float)
        test = seed_test(values, 0.0, "greater", STEP_MARGIN, confidence, n_bootstrap, seed)
        tests.append(test)
        never = int(group["acting_censored"].sum())
        life = int(group["full_life_steps"].max())
        rows.append({
            "id": claim_id(acting, reference), "section": "6", "status": "implied",
            "claim": (f"Learning while acting, {acting} reaches the closed-set net "
                      f"{reference}'s collision rate in fewer environment steps."),
            "paper": _PAPER,
            "test": (f"per seed log2(steps to reach of {reference} / of {acting}); the target "
                     f"{reference}'s collision rate (both starts pooled) at its full life + "
                     f"{margin:g}, never reached counted as {CENSOR_FACTOR:g} x the last "
                     f"checkpoint: exact sign-flip test over seeds, one-sided; {INTERVAL} over "
                     f"seeds; margin {STEP_MARGIN:g} (one halving)"),
            "unit": "seed", "unit_count": test.n, "group": acting, "reference": reference,
            "observed": (f"median steps to reach {median_steps_text(group['steps_acting'], life)} "
                         f"({acting}; never in {never} of {len(group)} seeds) against "
                         f"{median_steps_text(group['steps_closed'], life)} ({reference}); "
                         f"fewer in {int((values > 0).sum())}, more in "
                         f"{int((values < 0).sum())} of {len(values)} seeds"),
            "effect": test.effect, "effect_low": test.low, "effect_high": test.high,
            "p_value": test.p_value, "family": BEYOND})
    adjusted = holm_adjusted([row["p_value"] for row in rows])
    for row, test, p_adjusted in zip(rows, tests, adjusted, strict=True):
        row.update(p_adjusted=float(p_adjusted), verdict=test.judged_at(float(p_adjusted)))
    return rows


def judged_at(row: Mapping[str, Any], p_adjusted: float, confidence: float = 0.95) -> str:
    """A verdict row of :func:`steps_verdicts` judged again at ``p_adjusted`` (Holm over a
    family that holds other sources' claims too), from its interval."""
    return verdict(p_adjusted, float(row["effect_low"]), float(row["effect_high"]), 0.0,
                   "greater", STEP_MARGIN, confidence)
