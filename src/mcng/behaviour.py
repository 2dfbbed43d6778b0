"""Behaviour statistics over trials, and verdicts on the paper's behavioural claims.

The paper shows one trial per net and start (its Figure 3).  Here every net has trials over
seeds and jittered starts, summarised per net and side with Wilson 95 % intervals, and each
claim of ``data/paper/behaviour_claims.yaml`` gets a plain verdict:

* **supported** -- a one-sided test in the claimed direction rejects "no effect" at level
  ``(1 - confidence) / 2`` (so that it agrees with the two-sided interval shown);
* **not supported** -- the interval of the effect excludes every effect at least ``margin``
  in the claimed direction (the data show no effect that matters, or the opposite);
* **not decidable at this sample size** -- neither.

Tests, by the kind of claim:

* ``rate`` (a net collides / does not collide from a start): the Wilson score interval of the
  rate against ``threshold`` for every net and side named (all must agree); the exact
  binomial test's one-sided p-value is reported, the largest over the combinations (an
  intersection-union test needs no multiplicity correction).
* ``compare`` on a yes/no quantity (collided, reached_goal): Fisher's exact test, one-sided;
  effect = rate difference (group minus reference) with Newcombe's hybrid score interval
  (method 10, built from the two Wilson intervals).
* ``compare`` on a numeric quantity (first avoidance step, curvature, turn fraction,
  cumulative evaluation): Mann--Whitney U, one-sided; effect = Cliff's delta
  P(X > Y) - P(X < Y) (group X, reference Y) with a seeded percentile-bootstrap interval.
  A trial that never turned has no first avoidance step: it counts as avoiding later than
  any trial that did (+inf); other missing values are dropped.

Caveat: trials from one seed share the same trained gas and weights, so the tests treat
trials as independent *given the trained maps*.  The verdicts speak about these maps; the
per-seed table (``behaviour_table(metrics, by=("net", "side", "seed"))``) shows how much the
maps themselves vary.
"""

from __future__ import annotations

from collections.abc import Iterable, Mapping, Sequence
from pathlib import Path
from typing import Any

import numpy as np
import pandas as pd
import yaml

from mcng.trials import trial_metrics

NET_ORDER = ("ng", "mcng1", "mcng2")
SIDE_ORDER = ("left", "right")
SUPPORTED = "supported"
NOT_SUPPORTED = "not supported"
UNDECIDABLE = "not decidable at this sample size"
# Every verdict a claim can get (mcng.checks refuses a claims table with any other).
VERDICTS = (SUPPORTED, NOT_SUPPORTED, UNDECIDABLE)
BINARY_QUANTITIES = {"collided": "collision", "reached_goal": "goal"}
# A trial without any turn avoided "never": later than every trial that turned.
_MISSING_AS = {"first_avoidance_step": np.inf}
TRIAL_KEYS = ("net", "side", "seed", "start")


# ---------------------------------------------------------------------- intervals


def wilson_interval(successes: int, n: int, confidence: float = 0.95) -> tuple[float, float]:
    """Wilson score interval for a binomial proportion; (nan, nan) when ``n == 0``."""
    from scipy import stats  # here, not at the top: 0.8 s, and most importers never test
    if n == 0:
        return (np.nan, np.nan)
    if not 0 <= successes <= n:
        raise ValueError("successes must lie in [0, n]")
    z = stats.norm.ppf(0.5 + confidence / 2.0)
    p = successes / n
    denominator = 1.0 + z**2 / n
    centre = (p + z**2 / (2 * n)) / denominator
    half = z / denominator * np.sqrt(p * (1 - p) / n + z**2 / (4 * n**2))
    # At 0 and n the bounds are exactly 0 and 1; the formula only gets there up to rounding.
    low = 0.0 if successes == 0 else float(centre - half)
    high = 1.0 if successes == n else float(centre + half)
    return (low, high)


def newcombe_interval(k1: int, n1: int, k2: int, n2: int,
                      confidence: float = 0.95) -> tuple[float, float]:
    """Newcombe's hybrid score interval (method 10) for ``k1/n1 - k2/n2``."""
    p1, p2 = k1 / n1, k2 / n2
    l1, u1 = wilson_interval(k1, n1, confidence)
    l2, u2 = wilson_interval(k2, n2, confidence)
    delta = p1 - p2
    low = delta - np.hypot(p1 - l1, u2 - p2)
    high = delta + np.hypot(u1 - p1, p2 - l2)
    return (float(low), float(high))


def cliffs_delta(x: np.ndarray, y: np.ndarray) -> float:
    """P(X > Y) - P(X < Y) over all pairs; infinite values compare as usual, inf ties inf."""
    ys = np.sort(np.asarray(y, dtype=float))
    x = np.asarray(x, dtype=float)
    below = np.searchsorted(ys, x, side="left")  # y < x
    not_above = np.searchsorted(ys, x, side="right")  # y <= x
    return float((below.sum() - (ys.size - not_above).sum()) / (x.size * ys.size))


def bootstrap_delta_interval(x: np.ndarray, y: np.ndarray, confidence: float,
                             n_bootstrap: int, rng: np.random.Generator) -> tuple[float, float]:
    """Percentile-bootstrap interval of Cliff's delta, resampling each group separately."""
    draws = np.empty(n_bootstrap)
    for b in range(n_bootstrap):
        draws[b] = cliffs_delta(rng.choice(x, x.size), rng.choice(y, y.size))
    tail = (1.0 - confidence) / 2.0
    low, high = np.quantile(draws, [tail, 1.0 - tail])
    return (float(low), float(high))


# ---------------------------------------------------------------------- tables


def trial_metrics_frame(trials: pd.DataFrame) -> pd.DataFrame:
    """Metrics of every trial in a long frame of trials (one row per step).

    ``trials`` has the trial columns of :func:`mcng.trials.run_trial` plus the keys ``net``,
    ``side``, ``seed`` and ``start`` that identify a trial; returns one row per trial.
    """
    keys = [k for k in TRIAL_KEYS if k in trials.columns]
    rows = [{**dict(zip(keys, key, strict=True)), **trial_metrics(frame.sort_values("step"))}
            for key, frame in trials.groupby(keys, sort=False)]
    return pd.DataFrame(rows)


def behaviour_table(metrics: pd.DataFrame,
                    by: Sequence[str] = ("net", "side"),
                    confidence: float = 0.95) -> pd.DataFrame:
    """One row per net and side (or per ``by``): rates with Wilson intervals and summaries.

    ``median_first_avoidance_step`` is over the trials that turned at all;
    ``n_never_avoided`` counts those that did not.
    """
    rows = []
    for key, group in metrics.groupby(list(by), sort=False):
        row = dict(zip(by, key if isinstance(key, tuple) else (key,), strict=True))
        row["n_trials"] = len(group)
        for column, prefix in BINARY_QUANTITIES.items():
            k = int(group[column].astype(bool).sum())
            low, high = wilson_interval(k, len(group), confidence)
            row.update({f"{prefix}s": k, f"{prefix}_rate": k / len(group),
                        f"{prefix}_low": low, f"{prefix}_high": high})
        first = group["first_avoidance_step"].astype(float)
        row["median_first_avoidance_step"] = float(first.median()) if first.notna().any() \
            else np.nan
        row["n_never_avoided"] = int(first.isna().sum())
        for column in ("n_turns", "curvature", "cumulative_evaluation"):
            row[f"mean_{column}"] = float(group[column].astype(float).mean())
        rows.append(row)
    return _ordered(pd.DataFrame(rows), by)


def _ordered(frame: pd.DataFrame, by: Sequence[str]) -> pd.DataFrame:
    # The paper's order (NG, mcNG1, mcNG2; left, right), unknown names after, alphabetically.
    if frame.empty:
        return frame
    orders = {"net": NET_ORDER, "side": SIDE_ORDER}
    keys = {}
    for column in by:
        known = orders.get(column, ())
        keys[column] = frame[column].map(
            lambda v, known=known: (known.index(v), "") if v in known else (len(known), str(v)))
    order = pd.DataFrame(keys).apply(tuple, axis=1).sort_values().index
    return frame.loc[order].reset_index(drop=True)


# ---------------------------------------------------------------------- claims


def load_claims(path: str | Path) -> list[dict[str, Any]]:
    """The ``claims`` list of a behaviour-claims YAML file."""
    with open(path, encoding="utf-8") as handle:
        return list(yaml.safe_load(handle)["claims"])


def claim_verdicts(
    table: pd.DataFrame,
    metrics: pd.DataFrame,
    claims: Iterable[Mapping[str, Any]],
    confidence: float = 0.95,
    n_bootstrap: int = 2000,
    seed: int = 0,
) -> pd.DataFrame:
    """One row per claim: the test, the observed values, the effect with its interval, the
    one-sided p-value and the verdict.

    ``rate`` claims read the counts of ``table`` (from :func:`behaviour_table`); ``compare``
    claims test the per-trial ``metrics``.  The bootstrap is seeded by ``seed``.
    """
    rng = np.random.default_rng(seed)
    rows = []
    for claim in claims:
        if claim["kind"] == "rate":
            result = _rate_claim(table, claim, confidence)
        elif claim["kind"] == "compare":
            result = _compare_claim(metrics, claim, confidence, n_bootstrap, rng)
        else:
            raise ValueError(f"claim {claim.get('id')!r}: unknown kind {claim['kind']!r}")
        rows.append({"id": claim["id"], "section": claim.get("section", ""),
                     "claim": " ".join(str(claim.get("text", "")).split()),
                     "paper": _paper_text(claim.get("paper")), **result})
    return pd.DataFrame(rows)


def _paper_text(paper: Any) -> str:
    if isinstance(paper, Mapping):
        return "; ".join(f"{k}: {v}" for k, v in paper.items())
    return "" if paper is None else str(paper)


def _rate_claim(table: pd.DataFrame, claim: Mapping[str, Any], confidence: float) -> dict:
    from scipy import stats  # here, not at the top: 0.8 s, and most importers never test
    quantity, direction = claim["quantity"], claim["direction"]
    prefix = BINARY_QUANTITIES[quantity]
    threshold = float(claim.get("threshold", 0.5))
    parts, p_values, verdicts, weakest = [], [], [], None
    for net in claim["nets"]:
        for side in claim["sides"]:
            row = table[(table["net"] == net) & (table["side"] == side)]
            k, n = (int(row[f"{prefix}s"].iloc[0]), int(row["n_trials"].iloc[0])) \
                if len(row) else (0, 0)
            low, high = wilson_interval(k, n, confidence)
            parts.append(f"{net} {side}: {k}/{n} [{low:.2f}, {high:.2f}]")
            if n == 0:
                verdicts.append(UNDECIDABLE)
                p_values.append(np.nan)
                continue
            alternative = "greater" if direction == "greater" else "less"
            p_values.append(stats.binomtest(k, n, threshold, alternative=alternative).pvalue)
            verdicts.append(_rate_verdict(low, high, threshold, direction))
            # The combination closest to failing carries the claim's effect.
            rate = k / n
            if weakest is None or (rate < weakest[0]) == (direction == "greater"):
                weakest = (rate, low, high)
    verdict = (NOT_SUPPORTED if NOT_SUPPORTED in verdicts
               else SUPPORTED if all(v == SUPPORTED for v in verdicts) else UNDECIDABLE)
    rate, low, high = weakest if weakest is not None else (np.nan,) * 3
    return {
        "test": f"Wilson {confidence:.0%} score interval vs {threshold:g} "
                f"(exact binomial, one-sided, max over {len(verdicts)})",
        "group": ", ".join(f"{n} {s}" for n in claim["nets"] for s in claim["sides"]),
        "reference": f"rate {'>' if direction == 'greater' else '<'} {threshold:g}",
        "observed": "; ".join(parts),
        "effect": rate, "effect_low": low, "effect_high": high,
        "p_value": float(np.max(p_values)) if p_values else np.nan,
        "verdict": verdict,
    }


def _rate_verdict(low: float, high: float, threshold: float, direction: str) -> str:
    if direction == "greater":
        return SUPPORTED if low > threshold else NOT_SUPPORTED if high < threshold \
            else UNDECIDABLE
    return SUPPORTED if high < threshold else NOT_SUPPORTED if low > threshold else UNDECIDABLE


def _select(metrics: pd.DataFrame, nets: Sequence[str], sides: Sequence[str]) -> pd.DataFrame:
    return metrics[metrics["net"].isin(list(nets)) & metrics["side"].isin(list(sides))]


def _values(frame: pd.DataFrame, quantity: str) -> np.ndarray:
    values = frame[quantity].astype(float).to_numpy()
    if quantity in _MISSING_AS:
        return np.where(np.isnan(values), _MISSING_AS[quantity], values)
    return values[~np.isnan(values)]


def _compare_claim(metrics: pd.DataFrame, claim: Mapping[str, Any], confidence: float,
                   n_bootstrap: int, rng: np.random.Generator) -> dict:
    quantity, direction = claim["quantity"], claim["direction"]
    if direction not in ("less", "greater"):
        raise ValueError(f"claim {claim['id']!r}: direction must be 'less' or 'greater'")
    sides = claim["sides"]
    group = _select(metrics, claim["nets"], sides)
    reference = _select(metrics, claim["reference"], sides)
    side_text = "+".join(sides)
    base = {"group": f"{'+'.join(claim['nets'])} ({side_text})",
            "reference": f"{'+'.join(claim['reference'])} ({side_text})"}
    if quantity in BINARY_QUANTITIES:
        result = _compare_rates(group[quantity].astype(bool).to_numpy(),
                                reference[quantity].astype(bool).to_numpy(), direction,
                                confidence)
    else:
        result = _compare_values(_values(group, quantity), _values(reference, quantity),
                                 direction, confidence, n_bootstrap, rng)
    low, high = result["effect_low"], result["effect_high"]
    margin = float(claim.get("margin", 0.1))
    alpha = (1.0 - confidence) / 2.0
    result["verdict"] = _compare_verdict(result["p_value"], low, high, direction, margin, alpha)
    return {**base, **result}


def _compare_verdict(p_value: float, low: float, high: float, direction: str, margin: float,
                     alpha: float) -> str:
    if np.isnan(p_value):
        return UNDECIDABLE
    if p_value < alpha:
        return SUPPORTED
    # No effect of at least `margin` in the claimed direction is compatible with the data.
    ruled_out = low > -margin if direction == "less" else high < margin
    return NOT_SUPPORTED if ruled_out else UNDECIDABLE


def _compare_rates(x: np.ndarray, y: np.ndarray, direction: str, confidence: float) -> dict:
    from scipy import stats  # here, not at the top: 0.8 s, and most importers never test
    n1, n2 = x.size, y.size
    test = "Fisher exact, one-sided; Newcombe interval of the rate difference"
    if n1 == 0 or n2 == 0:
        return _empty_result(test, n1, n2)
    k1, k2 = int(x.sum()), int(y.sum())
    _, p_value = stats.fisher_exact([[k1, n1 - k1], [k2, n2 - k2]], alternative=direction)
    low, high = newcombe_interval(k1, n1, k2, n2, confidence)
    return {"test": test, "n_group": n1, "n_reference": n2,
            "observed": f"{k1}/{n1} = {k1 / n1:.2f} vs {k2}/{n2} = {k2 / n2:.2f}",
            "effect": k1 / n1 - k2 / n2, "effect_low": low, "effect_high": high,
            "p_value": float(p_value)}


def _compare_values(x: np.ndarray, y: np.ndarray, direction: str, confidence: float,
                    n_bootstrap: int, rng: np.random.Generator) -> dict:
    from scipy import stats  # here, not at the top: 0.8 s, and most importers never test
    test = "Mann-Whitney U, one-sided; Cliff's delta, bootstrap interval"
    if x.size < 2 or y.size < 2:
        return _empty_result(test, x.size, y.size)
    if np.all(x == x[0]) and np.all(y == x[0]):
        # Identical constant samples: no evidence either way, the effect is exactly zero.
        p_value = 1.0
    else:
        p_value = stats.mannwhitneyu(x, y, alternative=direction).pvalue
    low, high = bootstrap_delta_interval(x, y, confidence, n_bootstrap, rng)
    return {"test": test, "n_group": x.size, "n_reference": y.size,
            "observed": f"median {_median_text(x)} vs {_median_text(y)}",
            "effect": cliffs_delta(x, y), "effect_low": low, "effect_high": high,
            "p_value": float(p_value)}


def _median_text(values: np.ndarray) -> str:
    median = float(np.median(values))
    return "never" if np.isinf(median) else f"{median:.3g}"


def _empty_result(test: str, n1: int, n2: int) -> dict:
    return {"test": test, "n_group": n1, "n_reference": n2, "observed": "too few trials",
            "effect": np.nan, "effect_low": np.nan, "effect_high": np.nan, "p_value": np.nan}
